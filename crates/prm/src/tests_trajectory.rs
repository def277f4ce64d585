//! Trajectories: within the limits at every instant, at rest at both ends, time-optimal where
//! the optimum is known in closed form, and certified blends that never collide.

#[allow(unused_imports)]
use crate::tests_compat::{
    build_roadmap, build_roadmap_until, build_roadmap_with_progress, plan_rrt_connect, query,
    query_goal, query_point, request_of, roadmap_units, rrt_connect, rrt_connect_point,
    rrt_connect_until, smooth_answer,
};
use crate::*;
use cspace_arm::PlanarArm;
use cspace_collision::{Circle, CollisionChecker, Exact, Obstacle, World};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// The largest ratio of |velocity| and |acceleration| to their limits over samples at `dt`.
fn worst_ratio(tr: &Trajectory, dt: f64) -> (f64, f64) {
    let p = tr.params();
    let mut worst = (0.0f64, 0.0f64);
    for s in tr.sample(dt).expect("samples") {
        for j in 0..tr.dof() {
            worst.0 = worst.0.max(s.v[j].abs() / p.limits.max_velocity[j]);
            worst.1 = worst.1.max(s.a[j].abs() / p.limits.max_acceleration[j]);
        }
    }
    worst
}

/// Velocities from differences of positions agree with the reported velocities.
fn consistent(tr: &Trajectory) {
    let h = 1e-6;
    let n = 200;
    for k in 1..n {
        let t = tr.duration() * k as f64 / n as f64;
        let (a, b, m) = (tr.at(t - h), tr.at(t + h), tr.at(t));
        for j in 0..tr.dof() {
            let fd = (b.q[j] - a.q[j]) / (2.0 * h);
            assert!(
                (fd - m.v[j]).abs() < 1e-4,
                "t {t}: joint {j}: {fd} vs {}",
                m.v[j]
            );
        }
    }
}

fn free_arm(links: usize) -> (PlanarArm, Exact) {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0 / links as f64; links]).expect("arm");
    let exact = Exact::new(World::new(arm.clone(), vec![]));
    (arm, exact)
}

#[test]
fn one_straight_move_is_the_trapezoid() {
    // 1 rad at 1 rad/s, 2 rad/s²: 0.5 s up (0.25 rad), 0.5 s cruising, 0.5 s down.
    let space = cspace_arm::JointSpace::torus(1);
    let path = Path::new(&space, vec![vec![0.0], vec![1.0]]);
    let tr = time_parameterize_in(&space, &path, &TrajectoryParams::uniform(1, 1.0, 2.0))
        .expect("trajectory");
    assert!((tr.duration() - 1.5).abs() < 1e-6, "{}", tr.duration());
    // Too short to cruise: 0.1 rad takes 2·√(0.1/2) s.
    let short = Path::new(&space, vec![vec![0.0], vec![0.1]]);
    let tr = time_parameterize_in(&space, &short, &TrajectoryParams::uniform(1, 1.0, 2.0))
        .expect("trajectory");
    let expected = 2.0 * (0.1f64 / 2.0).sqrt();
    // The greedy pass switches from accelerating to braking within one of 1000 stages.
    assert!(tr.duration() >= expected - 1e-9);
    assert!(
        tr.duration() < expected * 1.002,
        "{} vs {expected}",
        tr.duration()
    );
    let mid = tr.at(0.5 * tr.duration());
    assert!((mid.q[0] - 0.05).abs() < 1e-3);
}

#[test]
fn a_diagonal_move_is_limited_by_its_slowest_joint() {
    // Joint 1 moves twice as far as joint 0: it alone is at its limits.
    let space = cspace_arm::JointSpace::torus(2);
    let path = Path::new(&space, vec![vec![0.0, 0.0], vec![1.0, 2.0]]);
    let params = TrajectoryParams::uniform(2, 1.0, 2.0);
    let tr = time_parameterize_in(&space, &path, &params).expect("trajectory");
    // Joint 1: 2 rad at 1 rad/s and 2 rad/s²: 0.5 + 1.5 + 0.5 s.
    assert!((tr.duration() - 2.5).abs() < 1e-6, "{}", tr.duration());
    let (v, a) = worst_ratio(&tr, 1e-3);
    assert!(v <= 1.0 + 1e-6 && v > 0.999, "{v}");
    assert!(a <= 1.0 + 1e-6 && a > 0.999, "{a}");
}

#[test]
fn random_paths_stay_within_limits_and_end_at_rest() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for links in 2..=7 {
        let (arm, exact) = free_arm(links);
        let space = arm.joint_space();
        let configs: Vec<Vec<f64>> = (0..6)
            .map(|_| (0..links).map(|_| rng.random::<f64>() * TAU).collect())
            .collect();
        let path = Path::new(&space, configs.clone());
        let vmax: Vec<f64> = (0..links).map(|_| 0.5 + rng.random::<f64>()).collect();
        let amax: Vec<f64> = (0..links)
            .map(|_| 0.5 + 3.0 * rng.random::<f64>())
            .collect();
        let params = TrajectoryParams {
            limits: cspace_arm::JointRateLimits {
                max_velocity: vmax,
                max_acceleration: amax,
            },
            blend: 0.2,
        };
        let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
        let tr = time_parameterize(&path, &params, Some(&mut v)).expect("trajectory");
        assert!(tr.certified());
        let (wv, wa) = worst_ratio(&tr, 1e-3);
        assert!(wv <= 1.0 + 1e-6, "{links} links: velocity ratio {wv}");
        assert!(wa <= 1.0 + 1e-6, "{links} links: acceleration ratio {wa}");
        // Somewhere at a limit: time-optimal.
        assert!(wv > 0.99 || wa > 0.99, "{links} links: {wv} {wa}");
        let start = tr.at(0.0);
        let end = tr.at(tr.duration());
        assert_eq!(start.q, configs[0]);
        assert!(start.v.iter().chain(&end.v).all(|&v| v == 0.0));
        // The goal, unwrapped: the same angles up to whole turns.
        for (e, g) in end.q.iter().zip(&configs[configs.len() - 1]) {
            let turns = (e - g) / TAU;
            assert!((turns - turns.round()).abs() < 1e-12, "{e} vs {g}");
        }
        consistent(&tr);
        assert_eq!(tr.blends() + tr.stops(), configs.len() - 2);
    }
}

#[test]
fn an_unwrapped_path_is_used_as_it_is_and_a_wrapped_one_is_unwrapped() {
    let (arm, _) = free_arm(2);
    let space = arm.joint_space();
    // Across the seam: 6.2 → 0.1 is +0.183 the short way.
    let wrapped = Path::new(&space, vec![vec![6.0, 1.0], vec![0.1, 1.5], vec![0.5, 0.5]]);
    let unwrapped = Path::new(
        &space,
        vec![vec![6.0, 1.0], vec![0.1 + TAU, 1.5], vec![0.5 + TAU, 0.5]],
    );
    let params = TrajectoryParams::defaults(2);
    let a = time_parameterize_in(&space, &wrapped, &params).expect("trajectory");
    let b = time_parameterize_in(&space, &unwrapped, &params).expect("trajectory");
    assert!((a.duration() - b.duration()).abs() < 1e-12);
    assert!(a.duration() < 5.0, "the short way: {}", a.duration());
    assert_eq!(b.at(b.duration()).q, vec![0.5 + TAU, 0.5]);
}

#[test]
fn blending_is_faster_than_stopping_and_a_blend_of_zero_stops() {
    let space = cspace_arm::JointSpace::torus(2);
    let path = Path::new(
        &space,
        vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![1.0, 1.0],
            vec![2.0, 1.0],
        ],
    );
    let params = TrajectoryParams::uniform(2, 1.0, 2.0);
    let blended = time_parameterize_in(&space, &path, &params).expect("trajectory");
    let stopped =
        time_parameterize_in(&space, &path, &params.clone().with_blend(0.0)).expect("trajectory");
    assert_eq!(blended.blends(), 2);
    assert_eq!(stopped.stops(), 2);
    // Three rest-to-rest moves of 1 rad: 1.5 s each.
    assert!(
        (stopped.duration() / 4.5 - 1.0).abs() < 1e-4,
        "{}",
        stopped.duration()
    );
    assert!(blended.duration() < stopped.duration() - 0.3);
    // The stopped one is at rest at the corners.
    let at_corner = stopped
        .sample(1e-3)
        .expect("samples")
        .into_iter()
        .filter(|s| (s.q[0] - 1.0).abs() < 1e-9 && s.q[1].abs() < 1e-9)
        .count();
    assert!(at_corner >= 1);
    let (v, a) = worst_ratio(&blended, 1e-3);
    assert!(v <= 1.0 + 1e-6 && a <= 1.0 + 1e-6, "{v} {a}");
    // The blend deviates at most its bound from the corner (1, 0).
    let closest = blended
        .sample(1e-4)
        .expect("samples")
        .iter()
        .map(|s| ((s.q[0] - 1.0).powi(2) + s.q[1].powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(closest <= 0.1 + 1e-6 && closest > 0.09, "{closest}");
}

#[test]
fn sample_times_step_by_dt_and_end_at_the_duration() {
    let space = cspace_arm::JointSpace::torus(1);
    let path = Path::new(&space, vec![vec![0.0], vec![1.0]]);
    let tr = time_parameterize_in(&space, &path, &TrajectoryParams::uniform(1, 1.0, 2.0))
        .expect("trajectory");
    let times = tr.sample_times(0.01).expect("times");
    assert_eq!(times[0], 0.0);
    assert_eq!(*times.last().expect("last"), tr.duration());
    assert!(
        times
            .windows(2)
            .all(|w| w[1] > w[0] && w[1] - w[0] <= 0.01 + 1e-12)
    );
    assert!((times.len() as f64 - (tr.duration() / 0.01).ceil() - 1.0).abs() <= 1.0);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-9] {
        assert!(matches!(
            tr.sample_times(bad),
            Err(PlanError::BadParameter { name: "dt", .. })
        ));
    }
    // A path that does not move: one sample at 0, at the start.
    let still = Path::new(&space, vec![vec![0.5], vec![0.5]]);
    let tr = time_parameterize_in(&space, &still, &TrajectoryParams::defaults(1)).expect("ok");
    assert_eq!(tr.duration(), 0.0);
    let s = tr.sample(0.01).expect("samples");
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].q, vec![0.5]);
}

#[test]
fn bad_limits_name_their_field() {
    let space = cspace_arm::JointSpace::torus(2);
    let path = Path::new(&space, vec![vec![0.0, 0.0], vec![1.0, 0.0]]);
    let mut p = TrajectoryParams::defaults(2);
    p.limits.max_velocity = vec![1.0];
    assert!(matches!(
        time_parameterize_in(&space, &path, &p),
        Err(PlanError::WrongDimension {
            what: "max_velocity",
            expected: 2,
            got: 1
        })
    ));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e7] {
        let mut p = TrajectoryParams::defaults(2);
        p.limits.max_acceleration[1] = bad;
        let e = time_parameterize_in(&space, &path, &p).expect_err("refused");
        assert!(
            matches!(&e, PlanError::BadParameter { name: "max_acceleration", value, .. } if value.contains("joint 1")),
            "{e}"
        );
    }
    let p = TrajectoryParams::defaults(2).with_blend(-0.1);
    assert!(matches!(
        time_parameterize_in(&space, &path, &p),
        Err(PlanError::BadParameter { name: "blend", .. })
    ));
}

/// A 2-link arm whose corner passes close by a disc: the blend toward the disc must shrink (or
/// stop), and no instant of the certified trajectory collides.
#[test]
fn certified_blends_shrink_near_obstacles_and_never_collide() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0]).expect("arm");
    let space = arm.joint_space();
    // Bending the elbow, then turning the bent arm: the blend's tips pass outside both sweeps.
    let path = Path::new(&space, vec![vec![0.0, 0.0], vec![0.0, 1.0], vec![1.0, 1.0]]);
    let params = TrajectoryParams::uniform(2, 1.0, 2.0).with_blend(0.3);
    // A small disc at the tip of a configuration on the full blend, where neither edge goes.
    let unchecked = time_parameterize_in(&space, &path, &params).expect("trajectory");
    let exact = unchecked
        .sample(0.01)
        .expect("samples")
        .iter()
        .filter(|s| s.q[0] > 0.05 && s.q[1] < 0.95)
        .find_map(|s| {
            let tip = arm.end_effector(&s.q).expect("tip");
            let disc = Circle::new(tip, 0.003).expect("disc");
            let exact = Exact::new(World::new(arm.clone(), vec![Obstacle::Circle(disc)]));
            let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
            (v.motion_valid(&path.configs[0], &path.configs[1])
                && v.motion_valid(&path.configs[1], &path.configs[2]))
            .then_some(exact)
        })
        .expect("a disc on the blend, off both edges");
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    let params = TrajectoryParams::uniform(2, 1.0, 2.0).with_blend(0.3);
    let tr = time_parameterize(&path, &params, Some(&mut v)).expect("trajectory");
    assert!(tr.certified());
    assert!(tr.blends() + tr.stops() == 1);
    assert!(tr.duration() > unchecked.duration());
    let hits = tr
        .sample(1e-4)
        .expect("samples")
        .iter()
        .filter(|s| exact.collides(&s.q))
        .count();
    assert_eq!(hits, 0);
    // The unchecked blend of the same size does cut through the disc.
    let hits = unchecked
        .sample(1e-4)
        .expect("samples")
        .iter()
        .filter(|s| exact.collides(&s.q))
        .count();
    assert!(
        hits > 0,
        "the test's disc should be in the way of the full blend"
    );
    assert!(!unchecked.certified());
}

#[test]
fn curve_valid_checks_arcs_in_both_modes() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
    let disc = Circle::new(Point2::new(0.0, 1.5), 0.1).expect("disc");
    let near = Circle::new(Point2::new(0.0, 0.9), 0.05).expect("disc");
    // A quarter turn of the one joint, as a curve: out of the far disc's reach, into the near
    // one's.
    let at = |l: f64, out: &mut [f64]| out[0] = l * std::f64::consts::FRAC_PI_2;
    let speed = [std::f64::consts::FRAC_PI_2];
    for mode in [EdgeMode::Certified, EdgeMode::discrete()] {
        let far = Exact::new(World::new(arm.clone(), vec![Obstacle::Circle(disc)]));
        let mut v = MotionValidator::new(&far, mode).expect("validator");
        assert!(v.curve_valid(&at, &speed), "{mode:?}");
        let blocked = Exact::new(World::new(arm.clone(), vec![Obstacle::Circle(near)]));
        let mut v = MotionValidator::new(&blocked, mode).expect("validator");
        assert!(!v.curve_valid(&at, &speed), "{mode:?}");
        assert!(!v.curve_valid(&at, &[f64::NAN]));
    }
}

/// The arc's per-joint speed bound: never below the sinusoid's largest magnitude over the
/// arc's angles (dense sampling), never above its amplitude, and tight (within the sampling's
/// error) for arcs short of a peak.
#[test]
fn the_arc_speed_bound_covers_the_arc_and_is_tight() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..2000 {
        let (a, b) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let angle: f64 = rng.random_range(0.0..std::f64::consts::PI);
        let bound = crate::trajectory::sinusoid_max(a, b, angle);
        let n = 2000;
        let dense = (0..=n)
            .map(|k| {
                let phi = angle * k as f64 / n as f64;
                (-phi.sin() * a + phi.cos() * b).abs()
            })
            .fold(0.0, f64::max);
        let amplitude = f64::hypot(a, b);
        assert!(bound >= dense, "{a} {b} {angle}: {bound} < {dense}");
        assert!(bound <= amplitude * (1.0 + 1e-9), "{a} {b} {angle}");
        // Between samples the sinusoid can rise by at most amplitude·(1 − cos(step/2)).
        let step = angle / n as f64;
        assert!(
            bound <= dense + amplitude * (1.0 - (0.5 * step).cos()) + 1e-12,
            "{a} {b} {angle}: {bound} vs {dense}"
        );
    }
}

/// A shallow corner gets a short blend of large radius (far below the deviation bound), which
/// costs no speed: the motion is the straight trapezoid of the blended path's length.
#[test]
fn a_shallow_corner_gets_a_small_blend_that_costs_no_time() {
    let space = cspace_arm::JointSpace::torus(2);
    let path = Path::new(
        &space,
        vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![2.0, 0.02]],
    );
    let params = TrajectoryParams::uniform(2, 1.0, 2.0);
    let tr = time_parameterize_in(&space, &path, &params).expect("trajectory");
    assert_eq!(tr.blends(), 1);
    // The deviation bound alone would reach half of each segment (0.5 rad; a deviation of
    // 0.0025 rad); the speed-sized blend reaches about tan(α/2) ≈ 0.01 rad.
    let closest = tr
        .sample(1e-4)
        .expect("samples")
        .iter()
        .map(|s| ((s.q[0] - 1.0).powi(2) + s.q[1].powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 1e-4, "{closest}");
    // Up to 1 rad/s in 0.5 s (0.25 rad), cruise, down in 0.5 s: length + 0.5 s (the second
    // line allows a hair faster than 1 rad/s, so at most that).
    let trapezoid = tr.length() + 0.5;
    assert!(
        tr.duration() <= trapezoid + 1e-6 && tr.duration() > trapezoid - 1e-3,
        "{} vs {trapezoid}",
        tr.duration()
    );
    let (v, a) = worst_ratio(&tr, 1e-3);
    assert!(v <= 1.0 + 1e-6 && a <= 1.0 + 1e-6, "{v} {a}");
}

/// A curve grazing a disc at 1e-7 m is proven free by the full conservative advancement, but
/// needs far more probes than a blend attempt may take: within the budget it is refused (a
/// refusal, never a false "free"), and a colliding curve is refused by the screen.
#[test]
fn a_grazing_curve_is_refused_within_the_probe_budget() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0]).expect("arm");
    let graze = Circle::new(Point2::new(0.0, 1.1 + 1e-7), 0.1).expect("disc");
    let exact = Exact::new(World::new(arm.clone(), vec![Obstacle::Circle(graze)]));
    // A half turn of the one joint: the tip passes under the disc at the quarter turn.
    let at = |l: f64, out: &mut [f64]| out[0] = l * std::f64::consts::PI;
    let speed = [std::f64::consts::PI];
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    assert!(v.curve_valid(&at, &speed));
    let full = v.checks();
    assert!(full > 10 * crate::trajectory::BLEND_PROBES as u64, "{full}");
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    assert!(!v.curve_valid_within(&at, &speed, crate::trajectory::BLEND_PROBES));
    assert!(v.checks() < 2 * crate::trajectory::BLEND_PROBES as u64);
    // Touching (the disc 1e-7 m lower): refused by a screen test, in a handful of checks.
    let touch = Circle::new(Point2::new(0.0, 1.1 - 1e-7), 0.1).expect("disc");
    let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(touch)]));
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("validator");
    assert!(!v.curve_valid(&at, &speed));
    assert!(v.checks() <= 8, "{}", v.checks());
}
