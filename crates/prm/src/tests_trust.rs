//! What a planner may trust: roadmap files (re-validated along every path), discrete edge
//! steps (bounded), the caller's own start and goal (kept at the path's ends).

use crate::params::RrtParams;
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
use std::f64::consts::{PI, TAU};

fn arm() -> PlanarArm {
    PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25]).expect("arm")
}

/// The seed scene's three discs, and a wall of discs across the upper half.
fn walled() -> World {
    let mut obstacles: Vec<Obstacle> = [
        (0.1913, 0.6968, 0.0940),
        (0.3439, 0.2629, 0.0619),
        (0.8486, 0.5216, 0.1002),
    ]
    .iter()
    .map(|&(x, y, r)| Obstacle::Circle(Circle::new(Point2::new(x, y), r).expect("disc")))
    .collect();
    for i in 0..6 {
        let x = 0.55 + 0.08 * i as f64;
        obstacles.push(Obstacle::Circle(
            Circle::new(Point2::new(x, 0.72), 0.05).expect("disc"),
        ));
    }
    World::new(arm(), obstacles)
}

/// Configurations of the path (and between them, at a fine step) in collision.
fn colliding_points(world: &World, path: &Path) -> usize {
    let exact = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let mut q = vec![0.0; space.dim()];
    let mut bad = 0;
    for w in path.configs.windows(2) {
        let n = (space.distance(&w[0], &w[1]) / 1e-3).ceil().max(1.0) as usize;
        for i in 0..=n {
            space.interpolate_into(&w[0], &w[1], i as f64 / n as f64, &mut q);
            bad += usize::from(exact.collides(&q));
        }
    }
    bad
}

/// A roadmap "edited by hand" so that its edges are wrong for the scene: built in an empty
/// world, loaded for a world with obstacles (the fingerprint, like a checksum, can be made to
/// match). A path answered on it is re-validated, so it never collides.
#[test]
fn a_loaded_roadmap_is_revalidated_along_every_path() {
    let empty = Exact::new(World::new(arm(), vec![]));
    let world = walled();
    let walls = Exact::new(world.clone());
    // A free start, and the free configuration of a coarse grid farthest from it.
    let space = arm().joint_space();
    let grid: Vec<[f64; 2]> = (0..32)
        .flat_map(|i| (0..32).map(move |j| [i as f64 * TAU / 32.0, j as f64 * TAU / 32.0]))
        .filter(|q| !walls.collides(q))
        .collect();
    let start = grid[0];
    let goal = *grid
        .iter()
        .max_by(|a, b| {
            space
                .distance(&start, *a)
                .total_cmp(&space.distance(&start, *b))
        })
        .expect("a free goal");
    let mut trusted_collided = false;
    for mode in [EdgeMode::Certified, EdgeMode::discrete()] {
        for planner in [Planner::Prm, Planner::LazyPrm] {
            let params = PrmParams {
                planner,
                samples: 400,
                seed: 3,
                edges: mode,
                ..PrmParams::default()
            };
            let mut built = build_roadmap(&empty, &params).expect("roadmap");
            built.set_fingerprint("same");
            let mut bytes = Vec::new();
            built.save(&mut bytes).expect("save");
            // The roadmap as built trusts its edges: on the other world its path collides.
            if let Ok(a) = query(&mut built, &walls, &start, &goal) {
                trusted_collided |= colliding_points(&world, &a.path) > 0;
            }
            let mut loaded = Roadmap::load(bytes.as_slice(), "same").expect("load");
            match query(&mut loaded, &walls, &start, &goal) {
                Ok(a) => assert_eq!(
                    colliding_points(&world, &a.path),
                    0,
                    "{planner} {mode:?}: a colliding path from a loaded roadmap"
                ),
                Err(PlanError::NoPath { .. } | PlanError::LimitExceeded { .. }) => {}
                Err(e) => panic!("{planner} {mode:?}: {e}"),
            }
        }
    }
    assert!(
        trusted_collided,
        "the test needs a roadmap whose unchecked path collides"
    );
}

#[test]
fn a_path_keeps_the_callers_start_and_goal() {
    let exact = Exact::new(World::new(arm(), vec![]));
    let mut roadmap = build_roadmap(
        &exact,
        &PrmParams {
            samples: 100,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    let (start, goal) = ([7.0, -1.0], [PI + TAU, -2.0]);
    let a = query(&mut roadmap, &exact, &start, &goal).expect("query");
    assert_eq!(a.path.configs.first().map(Vec::as_slice), Some(&start[..]));
    assert_eq!(a.path.configs.last().map(Vec::as_slice), Some(&goal[..]));
}

#[test]
fn discrete_steps_per_edge_are_bounded() {
    let exact = Exact::new(World::new(arm(), vec![]));
    let longest = arm().joint_space().max_extent();
    assert!((longest - PI * 2f64.sqrt()).abs() < 1e-12);
    let least = longest / MAX_DISCRETE_STEPS as f64;
    for bad in [1e-9, least * 0.99] {
        assert!(matches!(
            MotionValidator::new(&exact, EdgeMode::Discrete { resolution: bad }),
            Err(PlanError::BadParameter {
                name: "resolution",
                ..
            })
        ));
    }
    let mut v = MotionValidator::new(&exact, EdgeMode::Discrete { resolution: least })
        .expect("the least step is allowed");
    // The longest edge takes at most the bound's checks.
    assert!(v.motion_valid(&[0.0, 0.0], &[PI, PI]));
    assert!(
        v.checks() <= MAX_DISCRETE_STEPS as u64 + 2,
        "{}",
        v.checks()
    );
}

/// The checksum is checked on the file's bytes before the content is parsed: a damaged file
/// whose content is not even a roadmap says so by its checksum.
#[test]
fn the_checksum_is_checked_before_the_content_is_parsed() {
    let exact = Exact::new(World::new(arm(), vec![]));
    let mut r = build_roadmap(
        &exact,
        &PrmParams {
            samples: 30,
            ..PrmParams::default()
        },
    )
    .expect("roadmap");
    r.set_fingerprint("f");
    let mut bytes = Vec::new();
    r.save(&mut bytes).expect("save");
    let text = String::from_utf8(bytes).expect("utf-8");
    let at = text.find("\"content\":").expect("content") + "\"content\":".len();
    let junk = format!("{}{}}}", &text[..at], "[0,0,0,0]");
    match Roadmap::load(junk.as_bytes(), "f") {
        Err(PlanError::CorruptRoadmap { reason }) => {
            assert!(reason.contains("checksum"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

/// A discrete step is at most `EdgeMode::MAX_RESOLUTION`: a coarser one (100 rad, 1e300)
/// checks little more than an edge's ends and is refused by every planner's validation.
#[test]
fn a_discrete_step_coarser_than_the_bound_is_refused() {
    let exact = Exact::new(World::new(arm(), vec![]));
    for bad in [EdgeMode::MAX_RESOLUTION * 1.01, 1.0, 100.0, 1e300] {
        let edges = EdgeMode::Discrete { resolution: bad };
        let refused = |e: PlanError| {
            matches!(
                e,
                PlanError::BadParameter {
                    name: "resolution",
                    ..
                }
            )
        };
        assert!(edges.validate().is_err_and(refused), "{bad}");
        assert!(MotionValidator::new(&exact, edges).is_err(), "{bad}");
        let prm = PrmParams {
            edges,
            ..PrmParams::default()
        };
        assert!(prm.validate().is_err_and(refused), "{bad}");
        let rrt = RrtParams {
            edges,
            ..RrtParams::default()
        };
        assert!(rrt.validate().is_err_and(refused), "{bad}");
        // The message stays short for a huge value.
        let message = edges.validate().expect_err("refused").to_string();
        assert!(message.len() < 300, "{message}");
    }
    let at_bound = EdgeMode::Discrete {
        resolution: EdgeMode::MAX_RESOLUTION,
    };
    assert!(at_bound.validate().is_ok());
}

/// Tiny discs spread over the arm's reach: a roadmap of coarse discrete edges passes through
/// them.
fn dusty() -> World {
    let mut obstacles = Vec::new();
    for i in 0..12 {
        for j in 0..12 {
            let (x, y) = (0.05 + 0.075 * i as f64, 0.05 + 0.075 * j as f64);
            let d = ((x - 0.5f64).powi(2) + (y - 0.5f64).powi(2)).sqrt();
            if d > 0.2 && d < 0.48 {
                obstacles.push(Obstacle::Circle(
                    Circle::new(Point2::new(x, y), 0.003).expect("disc"),
                ));
            }
        }
    }
    World::new(arm(), obstacles)
}

/// A roadmap built with coarse discrete edges and queried with certified ones validates its
/// path certified: the coarse roadmap's own paths pass through obstacles, the certified
/// query's never do, in memory and loaded from a file alike.
#[test]
fn a_roadmap_queried_in_another_edge_mode_validates_in_that_mode() {
    let world = dusty();
    let exact = Exact::new(world.clone());
    let coarse = EdgeMode::Discrete {
        resolution: EdgeMode::MAX_RESOLUTION,
    };
    let params = PrmParams {
        samples: 300,
        seed: 5,
        edges: coarse,
        ..PrmParams::default()
    };
    let mut built = build_roadmap(&exact, &params).expect("roadmap");
    built.set_fingerprint("dusty");
    let mut bytes = Vec::new();
    built.save(&mut bytes).expect("save");
    let mut certified = built.clone();
    certified
        .set_query_edges(EdgeMode::Certified)
        .expect("mode");
    assert_eq!(certified.query_edges(), EdgeMode::Certified);
    assert_eq!(certified.params().edges, coarse, "the build mode is kept");
    let mut loaded = Roadmap::load(bytes.as_slice(), "dusty").expect("load");
    loaded.set_query_edges(EdgeMode::Certified).expect("mode");
    let space = world.arm().joint_space();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(9);
    let (mut coarse_collided, mut answered) = (0, 0);
    for _ in 0..30 {
        let (s, g) = loop {
            let s = space.sample(&mut rng);
            let g = space.sample(&mut rng);
            if exact.clearance(&s) > 1e-3 && exact.clearance(&g) > 1e-3 {
                break (s, g);
            }
        };
        if let Ok(a) = query(&mut built, &exact, &s, &g) {
            coarse_collided += usize::from(colliding_points(&world, &a.path) > 0);
        }
        for (name, roadmap) in [("in memory", &mut certified), ("loaded", &mut loaded)] {
            match query(roadmap, &exact, &s, &g) {
                Ok(a) => {
                    answered += 1;
                    let (path, _) =
                        smooth_answer(&exact, roadmap, a, &Smoothing::default()).expect("smooth");
                    assert_eq!(colliding_points(&world, &path), 0, "{name}: {s:?} → {g:?}");
                }
                Err(PlanError::NoPath { .. }) => {}
                Err(e) => panic!("{name}: {e}"),
            }
        }
    }
    assert!(
        coarse_collided > 0,
        "the coarse roadmap's paths must collide for the test to bite"
    );
    assert!(answered > 0, "some certified queries are answered");
}

// ---- The certified step against an adversarial edge (issue 28.25). ----

/// A validity whose only invalid configurations are a band of joint 2 angles
/// `|θ₂ − CENTRE| ≤ HALF_WIDTH`, far narrower than the shrink of the certified step
/// (`HALF_WIDTH / CENTRE ≪ 10⁻⁶`). Its clearance bounds are exact for the arm's motion
/// bounds: link 2 (length 1) may swing `gap` radians, `gap` metres at its tip, before it
/// reaches the band, and link 1 the same (the band is in link 2's angle, so link 1's
/// clearance counts the other link's motion, as the contract says); a step of exactly that
/// size ends on the band's edge. Any step larger than the documented one (no shrink, the
/// other links' motion not added, or added with the wrong sign) jumps the whole band from an
/// end of the edge, and the edge through it is accepted.
struct Band;

const CENTRE: f64 = 1.0;
const HALF_WIDTH: f64 = 1e-8;

impl Band {
    fn gap(q: &[f64]) -> f64 {
        ((q[1] - CENTRE).abs() - HALF_WIDTH).max(0.0)
    }
}

impl cspace_collision::Validity for Band {
    fn is_valid(&self, q: &[f64]) -> bool {
        Self::gap(q) > 0.0
    }

    fn link_clearance_bounds(&self, q: &[f64], out: &mut [f64]) -> bool {
        // The tip of link 2 (length 1) is the point that moves most for a turn of joint 2.
        out[0] = Self::gap(q);
        out[1] = f64::INFINITY;
        true
    }
}

#[test]
fn a_certified_edge_never_steps_over_a_band_narrower_than_its_shrink() {
    use cspace_collision::Validity;
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0]).expect("arm");
    let band = Band;
    let space = PlanningSpace::new(&arm, &band);
    let mut v = MotionValidator::new(space, EdgeMode::Certified).expect("certified");
    // Straight through the band, joint 1 still: each end's own step, (1 − 10⁻⁸)·(1 − 10⁻⁶)
    // rad of joint 2, stops 10⁻⁶ rad short of the band; an unshrunk step (or one that drops
    // the moving link's bound from link 1's) would reach 10⁻⁶ rad past it.
    let (a, b) = ([0.5, 0.0], [0.5, 2.0]);
    assert!(band.is_valid(&a) && band.is_valid(&b));
    assert!(
        !v.motion_valid(&a, &b),
        "a certified edge stepped over the band at θ₂ = {CENTRE}"
    );
    // The band off-centre, so that neither end's step nor the screening lands on it.
    let (a, b) = ([0.5, 0.3], [0.5, 2.9]);
    assert!(!v.motion_valid(&a, &b), "off-centre band stepped over");
    // Motions that stay on one side of the band are accepted: the refusal is the band's.
    assert!(v.motion_valid(&[0.5, 0.0], &[0.5, 1.0 - 1e-3]));
    assert!(v.motion_valid(&[0.5, 1.0 + 1e-3], &[0.5, 2.0]));
    // Joint 1 turning too: link 2 is carried, its bound grows, the step shrinks, still never
    // across the band.
    assert!(!v.motion_valid(&[0.0, 0.0], &[1.0, 2.0]));
}

/// A certified curve that is a straight edge (speed = the edge's joint differences) takes the
/// same steps as the edge: wherever the edge is certified over many probes, so is the curve
/// (the curve's probe loop, not only its ends, is exercised: mutation testing found it
/// untested).
#[test]
fn a_straight_certified_curve_is_accepted_where_its_edge_is() {
    let world = walled();
    let exact = Exact::new(world.clone());
    let space = world.arm().joint_space();
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("certified");
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(28);
    let mut probed = 0;
    for _ in 0..400 {
        let a: Vec<f64> = (0..2)
            .map(|_| rand::Rng::random_range(&mut rng, 0.0..TAU))
            .collect();
        let b: Vec<f64> = (0..2)
            .map(|_| rand::Rng::random_range(&mut rng, 0.0..TAU))
            .collect();
        let before = v.checks();
        if !v.motion_valid(&a, &b) || v.checks() - before < 8 {
            continue;
        }
        let mut delta = vec![0.0; 2];
        space.difference_into(&a, &b, &mut delta);
        let speed: Vec<f64> = delta.iter().map(|d| d.abs()).collect();
        let at = |t: f64, q: &mut [f64]| {
            for ((q, x), d) in q.iter_mut().zip(&a).zip(&delta) {
                *q = x + t * d;
            }
        };
        assert!(v.curve_valid(&at, &speed), "{a:?} -> {b:?}");
        probed += 1;
    }
    assert!(probed >= 5, "only {probed} certified edges needed probes");
}

// ---- The points a validator tests are the edge's own (mutation testing, issue 28.25). ----

/// Invalid only for joint 1 in `[1.0, 1.05]`, without clearances: a discrete edge over it is
/// checked by the validator's plain loop (no checker, so neither a rake nor culling).
struct Joint1Band;

impl cspace_collision::Validity for Joint1Band {
    fn is_valid(&self, q: &[f64]) -> bool {
        !(1.0..=1.05).contains(&q[0])
    }
}

/// Mutation testing found the plain loop's interpolation untested: with `x * t * d` for
/// `x + t * d` every point lay between 0 and the start, and edges through the band passed.
#[test]
fn a_discrete_edge_over_a_validity_tests_the_points_of_the_edge() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0]).expect("arm");
    let band = Joint1Band;
    let mode = EdgeMode::Discrete { resolution: 0.01 };
    let mut v = MotionValidator::new(PlanningSpace::new(&arm, &band), mode).expect("discrete");
    assert!(
        !v.motion_valid(&[0.5, 0.3], &[1.5, 0.3]),
        "forward through the band"
    );
    assert!(
        !v.motion_valid(&[1.5, 0.3], &[0.5, 0.3]),
        "backward through the band"
    );
    assert!(
        v.motion_valid(&[0.5, 0.3], &[0.95, 0.3]),
        "short of the band"
    );
    assert!(v.motion_valid(&[1.1, 0.3], &[2.0, 0.3]), "beyond the band");
}

/// Invalid for joint 2 in `[0.4, 0.6]` or `[1.9, 2.1]`, with exact clearance bounds (the
/// pattern of [`Band`]): a certified edge from θ₂ = 0.8 to 1.7 lies between the bands.
struct TwoBands;

impl TwoBands {
    fn gap(q: &[f64]) -> f64 {
        let below = (q[1] - 0.6).max(0.4 - q[1]);
        let above = (q[1] - 2.1).max(1.9 - q[1]);
        below.min(above).max(0.0)
    }
}

impl cspace_collision::Validity for TwoBands {
    fn is_valid(&self, q: &[f64]) -> bool {
        Self::gap(q) > 0.0
    }

    fn link_clearance_bounds(&self, q: &[f64], out: &mut [f64]) -> bool {
        out[0] = Self::gap(q);
        out[1] = f64::INFINITY;
        true
    }
}

/// The screening pass of a certified edge tests points of the edge's open stretch, and only a
/// collision there refuses it. Mutation testing found that testing points off the edge (before
/// its start, `x − m·d`, or past its end, `lo + t + (hi − lo)`) refused free edges unnoticed.
/// The ends' steps leave the stretch `[0.22, 0.78]` of this edge open; its screens at 0.25 and
/// 0.5 of it, mirrored before the start or shifted past the end, land in a band.
#[test]
fn the_certified_screen_tests_points_of_the_edge_only() {
    use cspace_collision::Validity;
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0]).expect("arm");
    let bands = TwoBands;
    let mut v = MotionValidator::new(PlanningSpace::new(&arm, &bands), EdgeMode::Certified)
        .expect("certified");
    let (a, b) = ([0.5, 0.8], [0.5, 1.7]);
    // The bite: the points the wrong screens would test are in a band.
    assert!(!bands.is_valid(&[0.5, 0.8 - 0.9 * (0.22 + 0.25 * 0.56)]));
    assert!(!bands.is_valid(&[0.5, 0.8 + 0.9 * (0.78 + 0.5)]));
    assert!(
        v.motion_valid(&a, &b),
        "a free certified edge between two bands"
    );
    assert!(v.motion_valid(&b, &a), "the same edge backwards");
    // Through a band it is still refused.
    assert!(!v.motion_valid(&[0.5, 0.8], &[0.5, 2.3]));
}

/// The same over a checker with a batch path, whose screens run as one batch: a 2-link arm
/// sweeping the upper half-plane (θ₁ from 0.5 to 2.5) above a large disc. The batch screen at
/// 0.75 of the open stretch `[0.25, 0.75]`, mirrored before the start, would test θ₁ = −0.75,
/// inside the disc.
#[test]
fn the_batched_certified_screen_tests_points_of_the_edge_only() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0]).expect("arm");
    let world = World::new(
        arm,
        vec![Obstacle::Circle(
            Circle::new(Point2::new(0.0, -2.1), 1.6).expect("disc"),
        )],
    );
    let exact = Exact::new(world);
    assert!(exact.batches(), "the test needs the batch path");
    assert!(
        exact.collides(&[-0.75, 0.0]),
        "the mirrored screen point collides"
    );
    let mut v = MotionValidator::new(&exact, EdgeMode::Certified).expect("certified");
    assert!(
        v.motion_valid(&[0.5, 0.0], &[2.5, 0.0]),
        "a free certified sweep"
    );
    assert!(
        v.motion_valid(&[2.5, 0.0], &[0.5, 0.0]),
        "the same sweep backwards"
    );
}

/// Numbers in messages: plain up to 24 characters, scientific beyond.
#[test]
fn messages_show_numbers_plainly_up_to_24_characters() {
    use crate::motion::short_number;
    assert_eq!(short_number(0.5), "0.5");
    assert_eq!(short_number(1e23), "100000000000000000000000");
    assert_eq!(short_number(1e24), "1e24");
    assert_eq!(short_number(1e300), "1e300");
    assert_eq!(EdgeMode::discrete().name(), "discrete");
    assert_eq!(EdgeMode::Certified.name(), "certified");
}

/// A discrete curve is checked at steps of at most the resolution along its whole length:
/// mutation testing found that a step count of `len % resolution` (one step, ends only) passed
/// every test.
#[test]
fn a_discrete_curve_is_checked_between_its_ends() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0]).expect("arm");
    let band = Joint1Band;
    let mode = EdgeMode::Discrete { resolution: 0.01 };
    let mut v = MotionValidator::new(PlanningSpace::new(&arm, &band), mode).expect("discrete");
    let through = |t: f64, q: &mut [f64]| {
        q[0] = 0.5 + t;
        q[1] = 0.3;
    };
    assert!(
        !v.curve_valid(&through, &[1.0, 0.0]),
        "a curve through the band"
    );
    let short = |t: f64, q: &mut [f64]| {
        q[0] = 0.5 + 0.45 * t;
        q[1] = 0.3;
    };
    assert!(
        v.curve_valid(&short, &[0.45, 0.0]),
        "a curve short of the band"
    );
}

/// A world of more discs than the rake takes (so discrete edges run through the culled lanes,
/// `EdgeLanes`), for an arm of three capsules in `convention`, every length times `scale`
/// (links shorter and longer than 1 m: a culling radius that confuses `l/2` with `1/(2l)` is
/// wrong only for one of them).
fn many_discs(convention: cspace_arm::AngleConvention, scale: f64) -> World {
    let arm = PlanarArm::new(
        Point2::new(0.0, 0.0),
        vec![0.4 * scale, 0.3 * scale, 0.3 * scale],
    )
    .expect("arm")
    .with_link_radius(0.01 * scale)
    .expect("radius")
    .with_convention(convention);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(40);
    let obstacles = (0..40)
        .map(|_| {
            let rho = rand::Rng::random_range(&mut rng, 0.3..1.0);
            let phi = rand::Rng::random_range(&mut rng, 0.0..TAU);
            let r = rand::Rng::random_range(&mut rng, 0.01..0.04);
            let c = Point2::new(scale * rho * phi.cos(), scale * rho * phi.sin());
            Obstacle::Circle(Circle::new(c, scale * r).expect("disc"))
        })
        .collect();
    World::new(arm, obstacles)
}

/// Discrete edges over culled lanes give the verdict of checking each of their points with the
/// checker itself, and single configurations the checker's own: mutation testing found the
/// lanes' interpolation, their forward kinematics and the culling radius untested by the
/// crate's own tests.
#[test]
fn culled_discrete_edges_answer_as_the_checker_point_by_point() {
    use cspace_arm::AngleConvention;
    let worlds = [
        (AngleConvention::Relative, 1.0),
        (AngleConvention::Absolute, 1.0),
        (AngleConvention::Relative, 5.0),
    ];
    for (convention, scale) in worlds {
        let world = many_discs(convention, scale);
        let exact = Exact::new(world.clone());
        assert!(
            !exact.batches(),
            "the test needs the culled lanes, not the rake"
        );
        let space = world.arm().joint_space();
        let resolution = 0.02;
        let mode = EdgeMode::Discrete { resolution };
        let mut v = MotionValidator::new(&exact, mode).expect("discrete");
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(41);
        let (mut refused, mut accepted, mut single) = (0, 0, 0);
        let mut delta = vec![0.0; 3];
        for _ in 0..600 {
            let a: Vec<f64> = (0..3)
                .map(|_| rand::Rng::random_range(&mut rng, 0.0..TAU))
                .collect();
            // Short edges, so that both verdicts are common.
            let b: Vec<f64> = a
                .iter()
                .map(|x| x + rand::Rng::random_range(&mut rng, -0.6..0.6))
                .collect();
            assert_eq!(v.is_valid(&a), !exact.collides(&a), "{a:?}");
            single += 1;
            if exact.collides(&a) || exact.collides(&b) {
                continue;
            }
            space.difference_into(&a, &b, &mut delta);
            let len = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
            let n = (len / resolution).ceil().max(1.0) as u32;
            let inv = 1.0 / n as f64;
            let free = (1..n).all(|k| {
                let t = k as f64 * inv;
                let q: Vec<f64> = a.iter().zip(&delta).map(|(x, d)| x + t * d).collect();
                !exact.collides(&q)
            });
            assert_eq!(
                v.motion_valid(&a, &b),
                free,
                "{convention:?} {a:?} -> {b:?}"
            );
            if free {
                accepted += 1;
            } else {
                refused += 1;
            }
        }
        assert!(
            accepted > 15 && refused > 15 && single == 600,
            "{convention:?}: {accepted} accepted, {refused} refused"
        );
    }
}
