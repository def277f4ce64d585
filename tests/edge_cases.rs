//! Numeric edge cases through the library API: tangent contact, an obstacle touching a joint,
//! nanometre links, a 50-link arm, 10 000 obstacles, obstacles far away, angles of ±1e6 rad,
//! and a query whose start is its goal.

use cspace::arm::{AngleConvention, PlanarArm, wrap_angle};
use cspace::collision::{
    Circle, CircleTree, CollisionChecker, Exact, Hit, Obstacle, Parry, Polygon, World,
};
use cspace::map::{MapRequest, Progress, TaskRequest, build_map, task_map};
use cspace::prm::{
    Algorithm, Goal, PlanRequest, Planner, PrmParams, Termination, build_roadmap, plan, query,
};
use cspace::scene::Scene;
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn disc(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle::Circle(Circle::new(p(x, y), r).expect("a valid disc"))
}

fn poly(v: &[(f64, f64)]) -> Obstacle {
    Obstacle::Polygon(Polygon::new(v.iter().map(|&(x, y)| p(x, y)).collect()).expect("a polygon"))
}

fn arm(base: (f64, f64), links: Vec<f64>) -> PlanarArm {
    PlanarArm::new(p(base.0, base.1), links).expect("a valid arm")
}

/// The three back ends on one world (the tree at its default depth).
fn backends(world: &World) -> [Box<dyn CollisionChecker>; 3] {
    [
        Box::new(CircleTree::with_default_depth(world.clone())),
        Box::new(Exact::new(world.clone())),
        Box::new(Parry::new(world.clone())),
    ]
}

fn hidden(n: usize) -> MapRequest {
    MapRequest::new(n).progress(Progress::Hidden)
}

#[test]
fn tangent_contact_collides_in_every_backend() {
    // A 1-link arm along +x from the origin: the segment (0,0)–(1,0) exactly (cos 0 = 1).
    let a = arm((0.0, 0.0), vec![1.0]);
    let cases = [
        ("disc tangent from above", disc(0.5, 0.25, 0.25)),
        ("disc tangent at the tip", disc(1.25, 0.0, 0.25)),
        (
            "square edge lying on the link",
            poly(&[(0.4, 0.0), (0.6, 0.0), (0.6, 0.2), (0.4, 0.2)]),
        ),
        (
            "triangle vertex on the link",
            poly(&[(0.5, 0.0), (0.6, 0.2), (0.4, 0.2)]),
        ),
    ];
    for (what, obstacle) in cases {
        let world = World::new(a.clone(), vec![obstacle]);
        let exact = Exact::new(world.clone());
        assert_eq!(exact.clearance(&[0.0]), 0.0, "{what}: clearance exactly 0");
        for b in backends(&world) {
            assert!(
                b.collides(&[0.0]),
                "{what}: {} says free at clearance 0",
                b.name()
            );
            let report = b.report(&[0.0]);
            assert_eq!(report.contacts.len(), 1, "{what}: {}", b.name());
            assert_eq!(report.contacts[0].with, Hit::Obstacle(0));
        }
    }
    // A hair away (1e-9 m) the exact back ends say free; the tree may still say collides
    // (it is conservative), never the other way round.
    let world = World::new(a, vec![disc(0.5, 0.25 + 1e-9, 0.25)]);
    assert!(!Exact::new(world.clone()).collides(&[0.0]));
    assert!(!Parry::new(world.clone()).collides(&[0.0]));
    assert!(CircleTree::new(world, 5).expect("depth 5").collides(&[0.0]));
}

#[test]
fn an_obstacle_touching_a_joint_collides() {
    // Elbow at (1, 0); the forearm points straight up (relative π/2). The disc's leftmost
    // point is the elbow.
    let a = arm((0.0, 0.0), vec![1.0, 1.0]);
    let world = World::new(a, vec![disc(1.5, 0.0, 0.5)]);
    let q = [0.0, FRAC_PI_2];
    for b in backends(&world) {
        let report = b.report(&q);
        assert!(report.collides(), "{}", b.name());
        let links: Vec<usize> = report.contacts.iter().map(|c| c.link).collect();
        assert!(
            links.contains(&0),
            "{}: the upper arm ends on the disc: {links:?}",
            b.name()
        );
    }
    assert!(Exact::new(world.clone()).clearance(&q) <= 1e-15);
    // Turn the upper arm slightly away: the joint leaves the disc, everything is free.
    let q = [0.01, FRAC_PI_2];
    assert!(!Exact::new(world.clone()).collides(&q));
    assert!(!Parry::new(world).collides(&q));
}

#[test]
fn nanometre_links() {
    let a = arm((0.5, 0.5), vec![1e-9, 1e-9]);
    // Far obstacles: everything free, maps and plans work.
    let free = World::new(
        a.clone(),
        vec![
            disc(0.2, 0.2, 0.1),
            poly(&[(0.7, 0.1), (0.9, 0.1), (0.8, 0.3)]),
        ],
    );
    for b in backends(&free) {
        assert!(!b.collides(&[0.3, 2.0]), "{}", b.name());
        let map = build_map(b.as_ref(), &hidden(32)).expect("a map");
        assert_eq!(map.colliding_count(), 0, "{}", b.name());
    }
    let exact = Exact::new(free.clone());
    let planning = PlanRequest::from(PrmParams {
        samples: 30,
        seed: 3,
        ..PrmParams::default()
    });
    let r = plan(
        &exact,
        &[0.0, 0.0],
        &Goal::Config(vec![3.0, 1.0]),
        &planning,
    )
    .expect("a plan in an empty space");
    assert!(r.path.length > 0.0 && r.path.length.is_finite());
    // A disc over the base: everything collides.
    let covered = World::new(a.clone(), vec![disc(0.5, 0.5, 1e-12)]);
    for b in backends(&covered) {
        let map = build_map(b.as_ref(), &hidden(16)).expect("a map");
        assert_eq!(map.colliding_count(), map.len(), "{}", b.name());
    }
    // A disc of 1.5 nm radius at 2.5 nm from the base: only some configurations reach it.
    let near = World::new(a, vec![disc(0.5 + 2.5e-9, 0.5, 1.5e-9)]);
    let exact = Exact::new(near.clone());
    let parry = Parry::new(near.clone());
    assert!(exact.collides(&[0.0, 0.0]));
    assert!(!exact.collides(&[PI, 0.0]));
    let map = build_map(&exact, &hidden(64)).expect("a map");
    assert!(map.colliding_count() > 0 && map.colliding_count() < map.len());
    for (idx, colliding) in map.iter().step_by(7) {
        let q = map.configuration(&idx);
        if exact.clearance(&q) > 1e-15 {
            assert_eq!(colliding, parry.collides(&q), "cell {idx:?}");
        }
    }
    // The scene file accepts nanometre links.
    let scene = Scene::from_toml_str(
        "[arm]\nbase = [0.5, 0.5]\nlinks = [1e-9, 1e-9]\n",
        "tiny.toml",
    )
    .expect("1e-9 m links are valid");
    assert_eq!(scene.arm.links(), &[1e-9, 1e-9]);
}

fn fifty_link_world() -> World {
    let a = arm((0.5, 0.5), vec![0.01; 50]);
    World::new(
        a,
        vec![
            disc(0.5, 0.9, 0.05),
            disc(0.5, 0.56, 0.03),
            disc(0.1, 0.5, 0.05),
            poly(&[(0.7, 0.1), (0.9, 0.1), (0.8, 0.3)]),
        ],
    )
}

#[test]
fn fifty_links_check() {
    let world = fifty_link_world();
    let [tree, exact, parry] = backends(&world);
    let space = world.arm().joint_space();
    let mut rng = ChaCha8Rng::seed_from_u64(50);
    let e = Exact::new(world.clone());
    let mut collisions = 0;
    for _ in 0..2000 {
        let q = space.sample(&mut rng);
        let (t, x, y) = (tree.collides(&q), exact.collides(&q), parry.collides(&q));
        collisions += usize::from(x);
        assert_eq!(x, y, "exact and parry disagree at {q:?}");
        assert!(t || !x, "the tree misses a contact at {q:?}");
        assert_eq!(e.report(&q).collides(), x);
    }
    // Straight up the arm runs into the discs above; pointing down-right it is free.
    assert!(exact.collides(&[&[FRAC_PI_2][..], &[0.0; 49][..]].concat()));
    assert!(!exact.collides(&[&[-FRAC_PI_2 + 0.3][..], &[0.0; 49][..]].concat()));
    assert!(
        collisions > 0,
        "random 50-link configurations sometimes collide"
    );
}

#[test]
fn fifty_links_slice_map_and_plan() {
    let world = fifty_link_world();
    let exact = Exact::new(world.clone());
    let at = vec![0.0; 50];
    let map = build_map(&exact, &hidden(32).slice(0, 49, at.clone())).expect("a slice map");
    assert_eq!(map.dims(), 2);
    for (idx, colliding) in map.iter().step_by(5) {
        assert_eq!(
            colliding,
            exact.collides(&map.configuration(&idx)),
            "cell {idx:?}"
        );
    }
    // A small plan from pointing right to pointing down-left, re-checked densely.
    let start = vec![0.0; 50];
    let mut goal = vec![0.0; 50];
    goal[0] = -2.0;
    let params = PrmParams {
        samples: 40,
        k: 8,
        seed: 5,
        ..PrmParams::default()
    };
    match plan(
        &exact,
        &start,
        &Goal::Config(goal.to_vec()),
        &PlanRequest::from(params.clone()).with_smoothing(Some(200)),
    ) {
        Ok(r) => {
            let space = world.arm().joint_space();
            for q in r.path.densify(&space, 1e-3) {
                assert!(!exact.collides(&q), "a colliding point on the 50-link path");
            }
        }
        Err(e) => {
            // 40 samples in 50 dimensions may not connect; the error must say so.
            assert!(e.to_string().contains("no path"), "{e}");
        }
    }
}

/// 10 000 small discs on a jittered grid over the unit square, none closer than 5 cm to the
/// base (0.5, 0.5).
fn crowd() -> Vec<Obstacle> {
    let mut rng = ChaCha8Rng::seed_from_u64(10_000);
    let mut out = Vec::with_capacity(10_000);
    let (mut i, n) = (0usize, 110usize);
    while out.len() < 10_000 {
        let (gx, gy) = ((i % n) as f64, (i / n) as f64);
        i += 1;
        let x = (gx + rng.random_range(0.3..0.7)) / n as f64;
        let y = (gy + rng.random_range(0.3..0.7)) / n as f64;
        if (x - 0.5).hypot(y - 0.5) > 0.05 {
            out.push(disc(x, y, 5e-4));
        }
    }
    out
}

#[test]
fn ten_thousand_obstacles_check_and_map() {
    let obstacles = crowd();
    assert_eq!(obstacles.len(), 10_000);
    // The scene file route: 10 000 discs validate.
    let mut text = String::from("[arm]\nbase = [0.5, 0.5]\nlinks = [0.02, 0.02]\n");
    for o in &obstacles {
        if let Obstacle::Circle(c) = o {
            text.push_str(&format!(
                "[[obstacles]]\ncircle = {{ center = [{:?}, {:?}], radius = {:?} }}\n",
                c.center.x, c.center.y, c.radius
            ));
        }
    }
    let scene = Scene::from_toml_str(&text, "crowd.toml").expect("10 000 discs load");
    assert_eq!(scene.obstacles.len(), 10_000);
    // A short arm (reach 4 cm) never touches a disc; a long one (reach 0.5 m) mostly does.
    let short = scene.world();
    let long = World::new(arm((0.5, 0.5), vec![0.25, 0.25]), obstacles);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let space = long.arm().joint_space();
    for world in [&short, &long] {
        let [tree, exact, parry] = backends(world);
        for _ in 0..300 {
            let q = space.sample(&mut rng);
            let (t, x, y) = (tree.collides(&q), exact.collides(&q), parry.collides(&q));
            assert_eq!(x, y, "exact and parry disagree at {q:?}");
            assert!(t || !x, "the tree misses a contact at {q:?}");
            if world.arm().reach() < 0.05 {
                assert!(!x);
            }
        }
        for b in [&tree, &exact] {
            let map = build_map(b.as_ref(), &hidden(48)).expect("a map");
            if world.arm().reach() < 0.05 {
                assert_eq!(map.colliding_count(), 0);
            } else {
                assert!(
                    map.free_fraction() < 0.5,
                    "{}: {}",
                    b.name(),
                    map.free_fraction()
                );
            }
        }
        let task = task_map(
            exact.as_ref(),
            &TaskRequest::new(p(0.0, 0.0), p(1.0, 1.0), 32).progress(Progress::Hidden),
        )
        .expect("a task map");
        assert_eq!(task.width(), 32);
    }
}

#[test]
fn obstacles_far_outside_the_workspace() {
    let a = arm((0.5, 0.5), vec![0.25, 0.25]);
    // Far away: nothing collides anywhere.
    let far = World::new(
        a.clone(),
        vec![
            disc(1e5, 1e5, 1.0),
            disc(-1e6, 0.0, 10.0),
            poly(&[(1e6, 1e6), (9.9e5, 1e6), (1e6, 9.9e5)]),
        ],
    );
    for b in backends(&far) {
        let map = build_map(b.as_ref(), &hidden(32)).expect("a map");
        assert_eq!(map.colliding_count(), 0, "{}", b.name());
    }
    assert!(Exact::new(far.clone()).clearance(&[0.0, 0.0]) > 1e4);
    // A huge disc centred far away whose rim passes at x = 0.6: exact and parry agree away
    // from the rim, and the map has both classes.
    let rim = World::new(a, vec![disc(1e6, 0.5, 1e6 - 0.6)]);
    let exact = Exact::new(rim.clone());
    let parry = Parry::new(rim.clone());
    assert!(exact.collides(&[0.0, 0.0]));
    assert!(!exact.collides(&[PI, 0.0]));
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let space = rim.arm().joint_space();
    for _ in 0..2000 {
        let q = space.sample(&mut rng);
        if exact.clearance(&q) > 1e-6 || exact.collides(&q) && parry.collides(&q) {
            assert_eq!(exact.collides(&q), parry.collides(&q), "{q:?}");
        }
    }
    let map = build_map(&exact, &hidden(64)).expect("a map");
    assert!(map.colliding_count() > 0 && map.colliding_count() < map.len());
}

#[test]
fn huge_angles_give_the_wrapped_answer() {
    let scene = Scene::seed();
    let world = scene.world();
    let exact = Exact::new(world.clone());
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut checked = 0;
    for _ in 0..500 {
        let base = [rng.random_range(-PI..PI), rng.random_range(-PI..PI)];
        for big in [1e6, -1e6, 123_456.789, -987_654.321] {
            let q = [base[0] + big, base[1] - big];
            let w = [wrap_angle(q[0]), wrap_angle(q[1])];
            assert!(w.iter().all(|a| (-PI..PI).contains(a)));
            // Reducing 1e6 rad loses ~1e-10 rad: compare only where the exact verdict is the
            // same 1e-7 rad around `w` (not at the boundary of a C-space obstacle).
            let robust = [[1e-7, 0.0], [-1e-7, 0.0], [0.0, 1e-7], [0.0, -1e-7]]
                .iter()
                .all(|d| exact.collides(&[w[0] + d[0], w[1] + d[1]]) == exact.collides(&w));
            if !robust {
                continue;
            }
            checked += 1;
            for b in backends(&world) {
                assert_eq!(
                    b.collides(&q),
                    b.collides(&w),
                    "{} at {q:?} vs {w:?}",
                    b.name()
                );
            }
        }
    }
    assert!(checked > 1500);
    // Maps find the cell of a huge angle, planning starts from one.
    let map = build_map(&exact, &hidden(64)).expect("a map");
    let start = [
        FRAC_PI_2 + 2.0 * PI * 159_160.0,
        FRAC_PI_2 - 2.0 * PI * 159_160.0,
    ];
    assert!(start[0] > 1e6 && start[1] < -1e6);
    assert_eq!(
        map.nearest_cell(&start).expect("a cell"),
        map.nearest_cell(&[FRAC_PI_2, FRAC_PI_2]).expect("a cell")
    );
    let goal = [PI, PI];
    let params = PrmParams {
        samples: 100,
        seed: 1,
        ..PrmParams::default()
    };
    let r = plan(
        &exact,
        &start,
        &Goal::Config(goal.to_vec()),
        &PlanRequest::from(params.clone()).with_smoothing(Some(200)),
    )
    .expect("a plan from a huge angle");
    let space = scene.arm.joint_space();
    assert!(space.distance(&r.path.configs[0], &start) < 1e-6);
    assert!(
        r.path.length < 4.0 * PI,
        "the short way round, not a million radians: {}",
        r.path.length
    );
    for q in r.path.densify(&space, 1e-3) {
        assert!(!exact.collides(&q));
    }
    // The scene file accepts them too, and check agrees with the wrapped query.
    let s = Scene::from_toml_str(
        &format!(
            "{}\n[query]\nstart = [1e6, -1e6]\ngoal = [0.0, 0.0]\n",
            Scene::SEED_TOML.split("[query]").next().expect("text")
        ),
        "big.toml",
    )
    .expect("huge finite angles are valid");
    let q = s.query.expect("a query").start;
    assert_eq!(
        exact.collides(&q),
        exact.collides(&[wrap_angle(1e6), wrap_angle(-1e6)])
    );
}

#[test]
fn a_start_equal_to_the_goal_gives_a_trivial_path() {
    let scene = Scene::seed();
    let exact = Exact::new(scene.world());
    let q = [FRAC_PI_2, FRAC_PI_2];
    for planner in Planner::ALL {
        let params = PrmParams {
            planner,
            samples: 50,
            seed: 2,
            ..PrmParams::default()
        };
        let r = plan(
            &exact,
            &q,
            &Goal::Config(q.to_vec()),
            &PlanRequest::from(params.clone()).with_smoothing(Some(200)),
        )
        .expect("a trivial plan");
        assert!(
            r.path.length.abs() < 1e-12,
            "{planner:?}: length {}",
            r.path.length
        );
        assert!(
            r.path.configs.len() <= 2,
            "{planner:?}: {} waypoints",
            r.path.configs.len()
        );
        assert!(r.path.configs.iter().all(|c| c.as_slice() == q));
        // The same configuration written another way round the torus.
        let mut roadmap = build_roadmap(&exact, &params.clone().into()).expect("a roadmap");
        let other = [q[0] + 2.0 * PI, q[1] - 4.0 * PI];
        let other = Goal::Config(other.to_vec());
        let a = query(&mut roadmap, &exact, &q, &other, &Termination::never())
            .expect("a trivial query");
        assert!(a.path.length < 1e-9, "{planner:?}: {}", a.path.length);
    }
    // The grid planner: start cell = goal cell (q is the centre of its cell at 64²), so the
    // path stays in that one cell.
    let grid = PlanRequest::new(Algorithm::Grid { resolution: 64 });
    let path = plan(&exact, &q, &Goal::Config(q.to_vec()), &grid)
        .expect("a trivial grid plan")
        .path;
    assert_eq!(path.length, 0.0);
    assert!(path.configs.len() <= 2);
    assert!(path.configs.iter().all(|c| c.as_slice() == q));
}

#[test]
fn tangent_contact_in_the_absolute_convention() {
    // The tangent contact again, in the absolute convention with a 2-link arm folded flat.
    let a = arm((0.0, 0.0), vec![0.5, 0.5]).with_convention(AngleConvention::Absolute);
    let world = World::new(a, vec![disc(0.75, 0.25, 0.25)]);
    for b in backends(&world) {
        // (At [0, 2π] the rounding of sin 2π = -2.4e-16 moves the forearm off the tangent:
        // only exactly representable contacts are asserted.)
        assert!(b.collides(&[0.0, 0.0]), "{}", b.name());
        assert_eq!(b.report(&[0.0, 0.0]).contacts.len(), 1, "{}", b.name());
    }
}
