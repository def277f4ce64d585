//! Writes preview figures into the folder given as the first argument (default `out/preview`).

use cspace_arm::PlanarArm;

use cspace_collision::{Circle, Exact, Obstacle, Polygon, World};
use cspace_map::{MapRequest, Progress, TaskRequest, build_map, task_map};
use cspace_plot::{
    CspaceFigure, CspacePathFigure, ExploreFigure, GifOptions, TaskspaceFigure, WorkspaceFigure,
    WorkspacePathFigure, WorkspaceRect, animation_frame, path_gif, render_png, render_svg,
    write_atomic,
};
use cspace_prm::{Goal, PlanRequest, PrmParams, plan};
use nalgebra::Point2;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "out/preview".into()),
    );
    let p = Point2::new;
    let arm = PlanarArm::new(p(0.5, 0.5), vec![0.25, 0.25])?;
    let world = World::new(
        arm,
        vec![
            Obstacle::Circle(Circle::new(p(0.5, 0.9), 0.08)?),
            Obstacle::Polygon(Polygon::new(vec![
                p(0.1, 0.1),
                p(0.3, 0.1),
                p(0.3, 0.3),
                p(0.2, 0.2),
                p(0.1, 0.3),
            ])?),
        ],
    );
    let rect = WorkspaceRect::new(p(0.0, 0.0), p(1.0, 1.0))?;
    let fig = WorkspaceFigure::new(&world, rect, &[1.5, 0.1])?;
    write_atomic(&dir.join("workspace.png"), &render_png(&fig, 600, 600)?)?;
    write_atomic(
        &dir.join("workspace.svg"),
        render_svg(&fig, 600, 600)?.as_bytes(),
    )?;
    let exact = Exact::new(world.clone());
    let cmap = build_map(&exact, &MapRequest::new(256).progress(Progress::Hidden))?;
    let q = [1.5, 0.1];
    let cfig = CspaceFigure::new(&cmap)?.with_configuration(&q)?;
    write_atomic(&dir.join("cspace.png"), &render_png(&cfig, 600, 600)?)?;
    let tmap = task_map(
        &exact,
        &TaskRequest::new(rect.min, rect.max, 256).progress(Progress::Hidden),
    )?;
    let tfig = TaskspaceFigure::new(&tmap, &world)?.with_configuration(&q)?;
    write_atomic(&dir.join("taskspace.png"), &render_png(&tfig, 600, 600)?)?;
    let explore = ExploreFigure::new(fig, tfig, cfig);
    write_atomic(&dir.join("explore.png"), &render_png(&explore, 1500, 520)?)?;
    write_atomic(
        &dir.join("explore.svg"),
        render_svg(&explore, 1500, 520)?.as_bytes(),
    )?;

    let params = PrmParams {
        samples: 400,
        seed: 3,
        ..PrmParams::default()
    };
    let start = [0.3, 0.2];
    let goal = [3.0, 5.5];
    let result = plan(
        &exact,
        &start,
        &Goal::Config(goal.to_vec()),
        &PlanRequest::from(params),
    )?;
    let t = Instant::now();
    let cp = CspacePathFigure::new(&cmap, &result.path)?
        .with_roadmap(result.roadmap.as_ref().ok_or("a roadmap")?)?;
    write_atomic(&dir.join("cspace-path.png"), &render_png(&cp, 700, 700)?)?;
    let wp = WorkspacePathFigure::new(&world, rect, &result.path)?;
    write_atomic(&dir.join("workspace-path.png"), &render_png(&wp, 700, 700)?)?;
    println!("path figures: {:?}", t.elapsed());
    let t = Instant::now();
    let gif = path_gif(&world, rect, &cmap, &result.path, &GifOptions::default())?;
    write_atomic(&dir.join("path.gif"), &gif)?;
    println!("gif: {:?}, {} bytes", t.elapsed(), gif.len());
    let big = PrmParams {
        samples: 5000,
        seed: 3,
        ..PrmParams::default()
    };
    let big = plan(
        &exact,
        &start,
        &Goal::Config(goal.to_vec()),
        &PlanRequest::from(big),
    )?;
    let cmap1024 = build_map(&exact, &MapRequest::new(1024).progress(Progress::Hidden))?;
    let t = Instant::now();
    let cp = CspacePathFigure::new(&cmap1024, &big.path)?
        .with_roadmap(big.roadmap.as_ref().ok_or("a roadmap")?)?;
    let png = render_png(&cp, 800, 800)?;
    println!(
        "cspace-path 800² over 1024² map, {} nodes / {} edges: {:?}",
        big.roadmap.as_ref().map_or(0, |r| r.node_count()),
        big.roadmap.as_ref().map_or(0, |r| r.edge_count()),
        t.elapsed()
    );
    write_atomic(&dir.join("cspace-path-big.png"), &png)?;
    let t = Instant::now();
    let svg = render_svg(&cp, 800, 800)?;
    println!("same as SVG: {:?}, {} bytes", t.elapsed(), svg.len());
    let t = Instant::now();
    let c = CspaceFigure::new(&cmap1024)?.with_configuration(&q)?;
    let _ = render_png(&c, 800, 800)?;
    println!("cspace 800² over 1024² map: {:?}", t.elapsed());
    let arm7 = PlanarArm::new(p(0.5, 0.5), vec![0.07; 7])?.with_limits(vec![
        Some(
            cspace_arm::JointLimit { lo: -2.0, hi: 2.0 }
        );
        7
    ])?;
    let world7 = World::new(arm7, world.obstacles().to_vec());
    let q7 = [0.3, 0.4, 0.5, 0.6, -0.4, 0.9, 1.0];
    let f7 = WorkspaceFigure::new(&world7, rect, &q7)?;
    write_atomic(&dir.join("workspace7.png"), &render_png(&f7, 500, 500)?)?;
    let slice = build_map(
        &Exact::new(world7.clone()),
        &MapRequest::new(200)
            .slice(1, 3, q7.to_vec())
            .progress(Progress::Hidden),
    )?;
    let c7 = CspaceFigure::new(&slice)?.with_configuration(&q7)?;
    write_atomic(&dir.join("cspace7.png"), &render_png(&c7, 500, 500)?)?;
    let frame = animation_frame(&world, rect, &cmap, &result.path, &result.path.configs[1])?;
    write_atomic(&dir.join("frame.png"), &render_png(&frame, 640, 320)?)?;
    Ok(())
}
