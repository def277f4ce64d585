//! A scene of the workspace's `scenes/` with an arm and discs only (`seed`, `seed-relative`,
//! `clutter7`) as a [`World`], for `verdict_digest`, which digests the back ends on them without
//! the scene crate (a crate above this one). The examples run in the workspace, where `scenes/`
//! is.

use cspace_arm::{AngleConvention, PlanarArm};
use cspace_collision::{Circle, Obstacle, World};
use nalgebra::Point2;

/// `scenes/{name}.toml` (its arm: base, links, angle convention; its obstacles: discs) as a
/// world.
pub fn scene(name: &str) -> Result<World, Box<dyn std::error::Error>> {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.toml"));
    let v: toml::Table = std::fs::read_to_string(&file)?.parse()?;
    let float = |x: &toml::Value| x.as_float().ok_or("not a number");
    let arm = &v["arm"];
    let base = arm["base"].as_array().ok_or("base")?;
    let links = arm["links"].as_array().ok_or("links")?;
    let mut a = PlanarArm::new(
        Point2::new(float(&base[0])?, float(&base[1])?),
        links.iter().map(float).collect::<Result<_, _>>()?,
    )?;
    if arm.get("angles").and_then(|s| s.as_str()) == Some("absolute") {
        a = a.with_convention(AngleConvention::Absolute);
    }
    let mut obstacles = Vec::new();
    for o in v["obstacles"].as_array().ok_or("obstacles")? {
        let c = &o["circle"];
        let center = c["center"].as_array().ok_or("center")?;
        obstacles.push(Obstacle::Circle(Circle::new(
            Point2::new(float(&center[0])?, float(&center[1])?),
            float(&c["radius"])?,
        )?));
    }
    Ok(World::new(a, obstacles))
}
