//! Writing a scene back: TOML text and the geometry fingerprint.

use crate::{CloudSource, Goal, Scene};
use cspace_arm::AngleConvention;
use cspace_collision::Obstacle;
use sha2::{Digest, Sha256};
use std::fmt::Write as _;

/// A float as TOML with round-trip precision (`{:?}` always keeps a `.` or an exponent, which
/// TOML reads as a float).
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = v.into_iter().map(num).collect();
    format!("[{}]", items.join(", "))
}

fn point(p: &nalgebra::Point2<f64>) -> String {
    list([p.x, p.y])
}

pub(crate) fn to_toml(scene: &Scene) -> String {
    let mut s = String::new();
    let arm = &scene.arm;
    // `Value::String`'s Display quotes and escapes.
    let _ = writeln!(s, "name = {}", toml::Value::String(scene.name.clone()));
    let _ = writeln!(s, "\n[arm]");
    let _ = writeln!(s, "base = {}", point(&arm.base()));
    let _ = writeln!(s, "links = {}", list(arm.links().iter().copied()));
    let _ = writeln!(s, "link_radius = {}", num(arm.link_radius()));
    let angles = match arm.convention() {
        AngleConvention::Relative => "relative",
        AngleConvention::Absolute => "absolute",
    };
    let _ = writeln!(s, "angles = \"{angles}\"");
    if arm.limits().iter().any(Option::is_some) {
        // Files express all-or-nothing limits; a partly limited arm (built in code) is written
        // with its free joints as [0, 2π], which is a different space: only all-limited arms
        // round-trip exactly.
        let pairs: Vec<String> = arm
            .limits()
            .iter()
            .map(|l| match l {
                Some(l) => list([l.lo, l.hi]),
                None => list([0.0, std::f64::consts::TAU]),
            })
            .collect();
        let _ = writeln!(s, "limits = [{}]", pairs.join(", "));
    }
    let _ = writeln!(s, "self_collision = {}", scene.self_collision);
    if let Some(v) = &scene.max_velocity {
        let _ = writeln!(s, "max_velocity = {}", list(v.iter().copied()));
    }
    if let Some(a) = &scene.max_acceleration {
        let _ = writeln!(s, "max_acceleration = {}", list(a.iter().copied()));
    }
    let _ = writeln!(s, "\n[workspace]");
    let _ = writeln!(s, "min = {}", point(&scene.workspace.min));
    let _ = writeln!(s, "max = {}", point(&scene.workspace.max));
    let mut skip_to = 0;
    for (i, o) in scene.obstacles.iter().enumerate() {
        if i < skip_to {
            continue;
        }
        if let Some(grid) = scene.occupancy.iter().find(|g| {
            g.obstacles.start == i
                && !g.obstacles.is_empty()
                && scene
                    .obstacles
                    .get(g.obstacles.clone())
                    .is_some_and(|os| obstacles_digest(os) == g.digest)
        }) {
            let _ = writeln!(s, "\n[[obstacles]]");
            let _ = writeln!(
                s,
                "occupancy = {}",
                toml::Value::String(grid.reference.clone())
            );
            if grid.unknown_free {
                let _ = writeln!(s, "unknown = \"free\"");
            }
            skip_to = grid.obstacles.end;
            continue;
        }
        let _ = writeln!(s, "\n[[obstacles]]");
        match o {
            Obstacle::Circle(c) => {
                let _ = writeln!(
                    s,
                    "circle = {{ center = {}, radius = {} }}",
                    point(&c.center),
                    num(c.radius)
                );
            }
            Obstacle::Polygon(p) => {
                let vs: Vec<String> = p.vertices().iter().map(point).collect();
                let _ = writeln!(s, "polygon = [{}]", vs.join(", "));
            }
            Obstacle::Points(p) => {
                // The file reference while the obstacle still holds the points made from it
                // (thinned again on loading, from the entry's own radius).
                let entry = scene
                    .clouds
                    .iter()
                    .find(|c| c.cloud == *p)
                    .filter(|c| !matches!(c.source, CloudSource::Inline));
                match entry.map(|c| &c.source) {
                    Some(CloudSource::Scan { reference, pose }) => {
                        let _ = writeln!(s, "scan = {}", toml::Value::String(reference.clone()));
                        let _ = writeln!(s, "pose = {}", list(pose.iter().copied()));
                    }
                    Some(CloudSource::File { reference }) => {
                        let _ = writeln!(s, "points = {}", toml::Value::String(reference.clone()));
                    }
                    Some(CloudSource::Inline) | None => {
                        let vs: Vec<String> = p.points().iter().map(point).collect();
                        let _ = writeln!(s, "points = [{}]", vs.join(", "));
                    }
                }
                match entry {
                    Some(c) => {
                        let _ = writeln!(s, "point_radius = {}", num(c.point_radius));
                        if let Some(cell) = c.thin {
                            let _ = writeln!(s, "thin = {}", num(cell));
                        }
                    }
                    None => {
                        let _ = writeln!(s, "point_radius = {}", num(p.radius()));
                    }
                }
            }
        }
    }
    if let Some(q) = &scene.query {
        let _ = writeln!(s, "\n[query]");
        let _ = writeln!(s, "start = {}", list(q.start.iter().copied()));
        match &q.goal {
            Goal::Config(g) => {
                let _ = writeln!(s, "goal = {}", list(g.iter().copied()));
            }
            Goal::Point { target: p, .. } => {
                let _ = writeln!(s, "goal_point = {}", point(p));
            }
        }
    }
    s
}

/// A hex SHA-256 of obstacles' exact geometry.
pub(crate) fn obstacles_digest(obstacles: &[Obstacle]) -> String {
    let mut h = Sha256::new();
    for o in obstacles {
        put_obstacle(&mut h, o);
    }
    hex(&h.finalize())
}

fn hex(digest: &[u8]) -> String {
    let mut out = String::with_capacity(2 * digest.len());
    for b in digest {
        let _ = write!(out, "{b:02x}");
    }
    out
}

fn put_obstacle(h: &mut Sha256, o: &Obstacle) {
    match o {
        Obstacle::Circle(c) => {
            h.update(b"C");
            put(h, c.center.x);
            put(h, c.center.y);
            put(h, c.radius);
        }
        Obstacle::Polygon(p) => {
            h.update(b"P");
            h.update((p.vertices().len() as u64).to_le_bytes());
            for v in p.vertices() {
                put(h, v.x);
                put(h, v.y);
            }
        }
        Obstacle::Points(p) => {
            h.update(b"S");
            put(h, p.radius());
            h.update((p.len() as u64).to_le_bytes());
            for v in p.points() {
                put(h, v.x);
                put(h, v.y);
            }
        }
    }
}

/// Appends the exact bits of `x` (−0 read as +0) to the hash input.
fn put(h: &mut Sha256, x: f64) {
    let x = if x == 0.0 { 0.0 } else { x };
    h.update(x.to_bits().to_le_bytes());
}

pub(crate) fn fingerprint(scene: &Scene) -> String {
    let mut h = Sha256::new();
    h.update(b"cspace-scene geometry v1\0");
    let arm = &scene.arm;
    put(&mut h, arm.base().x);
    put(&mut h, arm.base().y);
    h.update((arm.links().len() as u64).to_le_bytes());
    for &l in arm.links() {
        put(&mut h, l);
    }
    put(&mut h, arm.link_radius());
    h.update(match arm.convention() {
        AngleConvention::Relative => b"R",
        AngleConvention::Absolute => b"A",
    });
    for l in arm.limits() {
        match l {
            None => h.update(b"-"),
            Some(l) => {
                h.update(b"L");
                put(&mut h, l.lo);
                put(&mut h, l.hi);
            }
        }
    }
    h.update([u8::from(scene.self_collision)]);
    h.update((scene.obstacles.len() as u64).to_le_bytes());
    for o in &scene.obstacles {
        put_obstacle(&mut h, o);
    }
    hex(&h.finalize())
}
