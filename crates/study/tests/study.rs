//! The study's figures and data, checked where the geometry predicts them: the arm's pixels in
//! Figures 2 and 8, an obstacle in Figure 3, a colliding cell of the exact C-space, and the
//! measured rows of the cost table.

use cspace_collision::{Circle, CircleTree, CollisionChecker, Obstacle, World};
use cspace_map::{MapRequest, Progress, build_map};
use cspace_plot::{CspaceFigure, Panel, PlotFrame, WorkspaceRect, palette};
use cspace_study::{
    COLLIDING_EXAMPLE, CostRow, EXAMPLE, FIGURES, START, StudyArmFigure, StudyOptions, StudySetup,
    cost_growth, run_study, study_world,
};
use image::RgbImage;
use nalgebra::Point2;

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

const DISCS: [((f64, f64), f64); 3] = [
    ((0.1913, 0.6968), 0.0940),
    ((0.3439, 0.2629), 0.0619),
    ((0.8486, 0.5216), 0.1002),
];

fn discs() -> Vec<Obstacle> {
    DISCS
        .iter()
        .map(|&((x, y), r)| Obstacle::Circle(Circle::new(p(x, y), r).expect("disc")))
        .collect()
}

fn rect() -> WorkspaceRect {
    WorkspaceRect::new(p(0.0, 0.0), p(1.0, 1.0)).expect("rect")
}

fn setup() -> StudySetup {
    StudySetup {
        world: study_world(discs()).expect("world"),
        rect: rect(),
        clutter: vec![
            Obstacle::Circle(Circle::new(p(0.5, 0.85), 0.06).expect("disc")),
            Obstacle::Circle(Circle::new(p(0.2, 0.3), 0.05).expect("disc")),
        ],
        clutter_base: p(0.5, 0.5),
        chain_length: 0.4,
    }
}

fn quick() -> StudyOptions {
    StudyOptions {
        cost_resolution: 12,
        cost_joints: 2..=4,
        measure_limit_ms: 2000.0,
        prm_seeds: 3,
        sample_counts: vec![50, 500],
        heldout: 2_000,
        ..StudyOptions::default()
    }
}

fn decode(bytes: &[u8]) -> RgbImage {
    image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .expect("a PNG")
        .to_rgb8()
}

fn at(img: &RgbImage, frame: &PlotFrame, q: Point2<f64>) -> [u8; 3] {
    let (x, y) = frame.to_pixel(q);
    img.get_pixel(x as u32, y as u32).0
}

fn file<'a>(files: &'a [(String, Vec<u8>)], name: &str) -> &'a [u8] {
    &files
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("{name} missing"))
        .1
}

#[test]
fn the_study_renders_every_figure_where_the_geometry_puts_it() {
    let setup = setup();
    let out = run_study(&setup, &quick(), &mut |_| {}).expect("study");
    let names: Vec<&str> = out.files.iter().map(|(n, _)| n.as_str()).collect();
    let mut expected: Vec<&str> = FIGURES.to_vec();
    expected.extend(["study.md", "study.json"]);
    assert_eq!(names, expected);
    let world = &setup.world;

    // Figure 2: the arm straight up from (0.5, 0.5), link 1 then link 2, no obstacles.
    let empty = World::new(world.arm().clone(), vec![]);
    let fig2 = decode(file(&out.files, "fig2-start.png"));
    let frame = StudyArmFigure::new(&empty, rect(), &START, "")
        .expect("figure")
        .frame(640, 700)
        .expect("frame");
    assert_eq!(
        at(&fig2, &frame, p(0.5, 0.625)),
        palette::rgb(palette::link_color(0))
    );
    assert_eq!(
        at(&fig2, &frame, p(0.5, 0.875)),
        palette::rgb(palette::link_color(1))
    );
    let obstacle = palette::rgb(palette::OBSTACLE);
    assert!(
        !fig2.pixels().any(|px| px.0 == obstacle),
        "no obstacles in Figure 2"
    );

    // Figure 3, its last panel: every default disc's centre is drawn in the obstacle colour; in
    // the first two the third disc is still being placed, so its centre is not filled.
    let fig3 = decode(file(&out.files, "fig3-obstacles.png"));
    let tree = CircleTree::with_default_depth(world.clone());
    let panels = Panel::columns(1650, 640, 3);
    let frame = StudyArmFigure::new(world, rect(), &START, "")
        .expect("figure")
        .colliding_by(&tree)
        .frame_in(panels[2])
        .expect("frame");
    for ((x, y), _) in DISCS {
        assert_eq!(at(&fig3, &frame, p(x, y)), obstacle);
    }
    let placing = World::new(world.arm().clone(), discs()[..2].to_vec());
    let frame = StudyArmFigure::new(&placing, rect(), &START, "")
        .expect("figure")
        .placing(p(DISCS[2].0.0, DISCS[2].0.1), None)
        .frame_in(panels[0])
        .expect("frame");
    let ((x, y), r) = DISCS[2];
    assert_eq!(
        at(&fig3, &frame, p(x, y - 0.6 * r)),
        palette::rgb(palette::BACKGROUND)
    );
    assert_eq!(at(&fig3, &frame, p(DISCS[0].0.0, DISCS[0].0.1)), obstacle);

    // Figure 8: the example pose and the colliding one, each link red exactly when the tree
    // says it collides; the colliding pose has a red link.
    let fig8 = decode(file(&out.files, "fig8-workspace.png"));
    let panels = Panel::columns(1280, 700, 2);
    let mut red_links = 0;
    for (q, panel) in [(EXAMPLE, panels[0]), (COLLIDING_EXAMPLE, panels[1])] {
        let figure = StudyArmFigure::new(world, rect(), &q, "")
            .expect("figure")
            .colliding_by(&tree);
        let frame = figure.frame_in(panel).expect("frame");
        let contacts = tree.report(&q).contacts;
        for link in world.arm().link_poses(&q) {
            let mid = link.start + (link.end - link.start) * 0.5;
            let red = contacts.iter().any(|c| c.link == link.index);
            red_links += usize::from(red && q == COLLIDING_EXAMPLE);
            let expected = if red {
                palette::COLLIDING
            } else {
                palette::link_color(link.index)
            };
            assert_eq!(
                at(&fig8, &frame, mid),
                palette::rgb(expected),
                "link {} at {q:?}",
                link.index + 1
            );
        }
    }
    assert!(
        red_links > 0,
        "the colliding pose of Figure 8 shows no collision"
    );

    // The exact C-space: θ = (0.05, 0.05) stretches both links through the right-hand disc, a
    // collision; the start (π/2, π/2) is free.
    let exact = cspace_collision::Exact::new(world.clone());
    assert!(exact.collides(&[0.05, 0.05]) && !exact.collides(&START));
    let map = build_map(&exact, &MapRequest::new(512).progress(Progress::Hidden)).expect("map");
    let fig7 = decode(file(&out.files, "fig7-cspace-exact.png"));
    let frame = CspaceFigure::new(&map)
        .expect("figure")
        .with_title("")
        .frame(680, 720)
        .expect("frame");
    assert_eq!(
        at(&fig7, &frame, p(0.05, 0.05)),
        palette::rgb(palette::COLLISION)
    );
    assert_eq!(
        at(&fig7, &frame, p(START[0], START[1])),
        palette::rgb(palette::BACKGROUND)
    );

    // Every PNG decodes; the report links every figure.
    let md = String::from_utf8(file(&out.files, "study.md").to_vec()).expect("utf-8");
    for name in FIGURES {
        decode(file(&out.files, name));
        assert!(
            md.contains(&format!("]({name})")),
            "study.md does not show {name}"
        );
    }
    for bug in [
        "obsstacles",
        "get_circles_of_depth",
        "thetal",
        "0:(2*pi)/resolution:2*pi",
        "up to a minute",
    ] {
        assert!(md.contains(bug), "the report does not name `{bug}`");
    }
    // The study's own words where the report quotes them, and what it leaves out.
    for text in [
        "show some areas as both collision-free and collided",
        "The study has no Figure 4",
        "sampling configurations randomly and then marking their collision result",
        "not a roadmap",
    ] {
        assert!(md.contains(text), "the report does not say `{text}`");
    }
}

fn check_rows(rows: &[CostRow], r: usize) {
    for row in rows {
        assert_eq!(row.resolution, r);
        assert_eq!(row.cells, (r as u128).pow(row.joints as u32));
        assert!(row.sweep_ms > 0.0 && row.sweep_ns_per_cell > 0.0);
        if row.sweep_measured {
            let colliding = row.sweep_colliding.expect("measured rows count collisions");
            assert!(colliding <= row.cells);
            assert!(
                row.sweep_joins.is_some(),
                "a measured sweep answers whether it joins"
            );
        } else {
            assert_eq!(row.sweep_colliding, None);
            assert_eq!(row.sweep_joins, None);
        }
        // PRM over every seed: median within min–max, each run's time at least the sum of
        // its attempts, the last attempt the one that solved (or the largest roadmap).
        assert_eq!(row.prm.len(), row.prm_runs);
        assert_eq!(
            row.prm_solved,
            row.prm.iter().filter(|run| run.solved).count()
        );
        if row.prm_runs > 0 {
            let (lo, m, hi) = (
                row.prm_ms_min.expect("min"),
                row.prm_ms_median.expect("median"),
                row.prm_ms_max.expect("max"),
            );
            assert!(0.0 < lo && lo <= m && m <= hi, "{row:?}");
        }
        for run in &row.prm {
            let sum: f64 = run.attempts.iter().map(|a| a.ms).sum();
            assert!(run.ms >= sum, "{run:?}");
            let last = run.attempts.last().expect("an attempt");
            assert_eq!((last.solved, last.nodes), (run.solved, run.nodes));
        }
        // Sampled maps: one per size, scored on the held-out set.
        assert!(row.heldout > 0 && (0.0..=1.0).contains(&row.heldout_free_fraction));
        for s in &row.sampled {
            assert!(s.ms > 0.0 && s.free_fraction_error <= 1.0);
            assert!(
                (s.free_fraction_error - (s.free_fraction - row.heldout_free_fraction).abs()).abs()
                    < 1e-12
            );
            assert!((0.0..=1.0).contains(&s.nearest_correct));
        }
        assert_eq!(row.sweep_nearest_correct.is_some(), row.sweep_measured);
    }
}

#[test]
fn the_cost_table_measures_what_it_can_and_extrapolates_the_rest() {
    let setup = setup();
    // Everything small enough is measured.
    let rows = cost_growth(&setup, &quick(), &mut |_| {}).expect("rows");
    assert_eq!(rows.iter().map(|r| r.joints).collect::<Vec<_>>(), [2, 3, 4]);
    check_rows(&rows, 12);
    assert!(rows.iter().all(|r| r.sweep_measured));
    assert!(
        rows.iter()
            .all(|r| r.prm_solved == r.prm_runs && r.prm_runs == 3),
        "{rows:?}"
    );
    // More samples describe the C-space better: the largest map classifies the held-out set
    // better than chance and than the smallest, on every chain.
    for r in &rows {
        let (small, large) = (&r.sampled[0], &r.sampled[1]);
        assert!(large.nearest_correct > 0.5, "{r:?}");
        assert!(
            large.nearest_correct >= small.nearest_correct - 0.02,
            "{r:?}"
        );
    }
    // PRM's certified path exists, and the sweep's free cells join the ends too.
    assert!(rows.iter().all(|r| r.sweep_joins == Some(true)), "{rows:?}");
    // With no time allowed only the first chain is measured; the others are the first's
    // per-cell rate × n / 2 × their cells.
    let options = StudyOptions {
        measure_limit_ms: 0.0,
        ..quick()
    };
    let rows = cost_growth(&setup, &options, &mut |_| {}).expect("rows");
    check_rows(&rows, 12);
    assert!(rows[0].sweep_measured && !rows[1].sweep_measured && !rows[2].sweep_measured);
    for row in &rows[1..] {
        let ns = rows[0].sweep_ns_per_cell * row.joints as f64 / 2.0;
        assert!((row.sweep_ns_per_cell - ns).abs() <= 1e-9 * ns);
        assert!((row.sweep_ms - ns * row.cells as f64 / 1e6).abs() <= 1e-9 * row.sweep_ms);
    }
    // A sweep over the memory budget is not run either.
    let options = StudyOptions {
        memory_budget: 100,
        ..quick()
    };
    let rows = cost_growth(&setup, &options, &mut |_| {}).expect("rows");
    // 12² bits fit in 18 bytes, 12³ need 216: only the first is measured.
    assert!(rows[0].sweep_measured && !rows[1].sweep_measured);
}
