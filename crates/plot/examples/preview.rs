//! Writes preview figures into the folder given as the first argument (default `out/preview`).

use cspace_arm::PlanarArm;
use cspace_collision::{Circle, Obstacle, Polygon, World};
use cspace_plot::{WorkspaceFigure, WorkspaceRect, render_png, render_svg, write_atomic};
use nalgebra::Point2;
use std::path::PathBuf;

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
    Ok(())
}
