//! A generated 2-D room seen by a planar lidar, as `ros2 topic echo --once` or ROS 1's
//! `rostopic echo -n1` prints the `sensor_msgs/LaserScan`: shared by `tests/planning.rs`,
//! `examples/scan_timing.rs` and `scenes/scan-room.yaml` (written by that example with
//! `--write-scene`).
//!
//! The room is the seed scene's unit square: walls at 0.05 and 0.95 in x and y, and a box
//! `[0.70, 0.80] × [0.62, 0.72]`; the sensor sits at `SENSOR` looking along `+x` turned by its
//! yaw, and sees the walls within `RANGE_MAX` (farther directions are `inf`, no return) and the
//! box's near faces (the wall behind the box is in its shadow).

#![allow(dead_code)]

use nalgebra::{Point2, Vector2};

/// The sensor's pose `[x, y, yaw]` in the scene.
pub const SENSOR: [f64; 3] = [0.3, 0.22, 0.3];

/// The longest range the sensor reports: farther walls are `inf`.
pub const RANGE_MAX: f64 = 0.62;

/// The room's surfaces as segments.
fn surfaces() -> Vec<(Point2<f64>, Point2<f64>)> {
    let p = Point2::new;
    let (lo, hi) = (0.05, 0.95);
    let (bx0, bx1, by0, by1) = (0.70, 0.80, 0.62, 0.72);
    vec![
        (p(lo, lo), p(hi, lo)),
        (p(hi, lo), p(hi, hi)),
        (p(hi, hi), p(lo, hi)),
        (p(lo, hi), p(lo, lo)),
        (p(bx0, by0), p(bx1, by0)),
        (p(bx1, by0), p(bx1, by1)),
        (p(bx1, by1), p(bx0, by1)),
        (p(bx0, by1), p(bx0, by0)),
    ]
}

/// The range along the ray from `o` in direction `d` (unit) to the nearest surface, `inf` when
/// none within `RANGE_MAX`.
fn cast(o: Point2<f64>, d: Vector2<f64>) -> f64 {
    let mut best = f64::INFINITY;
    for (a, b) in surfaces() {
        let e = b - a;
        let den = d.perp(&e);
        if den.abs() < 1e-15 {
            continue;
        }
        let w = a - o;
        let t = w.perp(&e) / den;
        let u = w.perp(&d) / den;
        if t > 0.0 && (0.0..=1.0).contains(&u) {
            best = best.min(t);
        }
    }
    if best <= RANGE_MAX {
        best
    } else {
        f64::INFINITY
    }
}

/// The scan's ranges: `returns` rays over a full turn, the first along the sensor's `-π`.
pub fn ranges(returns: usize) -> (f64, f64, Vec<f64>) {
    let angle_min = -std::f64::consts::PI;
    let inc = std::f64::consts::TAU / returns as f64;
    let o = Point2::new(SENSOR[0], SENSOR[1]);
    let r = (0..returns)
        .map(|i| {
            let a = SENSOR[2] + angle_min + i as f64 * inc;
            cast(o, Vector2::new(a.cos(), a.sin()))
        })
        .collect();
    (angle_min, inc, r)
}

/// The world points of the valid returns of `returns` rays (what the scan's YAML gives, without
/// writing and parsing it).
pub fn points(returns: usize) -> Vec<Point2<f64>> {
    let (angle_min, inc, r) = ranges(returns);
    let o = Point2::new(SENSOR[0], SENSOR[1]);
    r.iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .map(|(i, &r)| {
            let a = SENSOR[2] + angle_min + i as f64 * inc;
            o + Vector2::new(a.cos(), a.sin()) * r
        })
        .collect()
}

/// The scan as the echo prints it: ROS 2's block lists (`- 1.25`, `- .inf`) or ROS 1's flow
/// lists (`[1.25, inf]`), with a header and intensities that are read and ignored.
pub fn scan_yaml(returns: usize, ros1: bool) -> String {
    use std::fmt::Write as _;
    let (angle_min, inc, r) = ranges(returns);
    let angle_max = angle_min + inc * (returns.max(1) - 1) as f64;
    let mut s = String::with_capacity(returns * 24 + 512);
    if ros1 {
        s.push_str("header: \n  seq: 7\n  stamp: \n    secs: 1700000000\n    nsecs: 5\n  frame_id: \"laser\"\n");
    } else {
        s.push_str("header:\n  stamp:\n    sec: 1700000000\n    nanosec: 5\n  frame_id: laser\n");
    }
    let _ = writeln!(s, "angle_min: {angle_min:?}");
    let _ = writeln!(s, "angle_max: {angle_max:?}");
    let _ = writeln!(s, "angle_increment: {inc:?}");
    s.push_str("time_increment: 0.0\nscan_time: 0.1\n");
    let _ = writeln!(s, "range_min: 0.02");
    let _ = writeln!(s, "range_max: {RANGE_MAX:?}");
    if ros1 {
        let items: Vec<String> = r
            .iter()
            .map(|v| {
                if v.is_finite() {
                    format!("{v:?}")
                } else {
                    "inf".to_owned()
                }
            })
            .collect();
        let _ = writeln!(s, "ranges: [{}]", items.join(", "));
        s.push_str("intensities: []\n");
    } else {
        s.push_str("ranges:\n");
        for v in &r {
            if v.is_finite() {
                let _ = writeln!(s, "- {v:?}");
            } else {
                s.push_str("- .inf\n");
            }
        }
        s.push_str("intensities:\n");
        for _ in &r {
            s.push_str("- 1.0\n");
        }
    }
    s.push_str("---\n");
    s
}

/// The scene text around a scan file (`scan.yaml` beside it): the seed arm in the room, a
/// query from reaching left-up to reaching down-right.
pub fn scene_toml(scan_file: &str, point_radius: f64) -> String {
    format!(
        "name = \"scan-room\"\n\n[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\nangles = \"absolute\"\n\n\
         [[obstacles]]\nscan = \"{scan_file}\"\npose = [{:?}, {:?}, {:?}]\npoint_radius = {point_radius:?}\n\n\
         [query]\nstart = [1.5707963267948966, 3.141592653589793]\ngoal = [-1.5707963267948966, 0.0]\n",
        SENSOR[0], SENSOR[1], SENSOR[2]
    )
}

/// The same points as an `.npy` file's bytes (`float64`, C order, shape `(N, 2)`).
pub fn npy_bytes(points: &[Point2<f64>]) -> Vec<u8> {
    let mut dict = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, 2), }}",
        points.len()
    );
    while (10 + dict.len() + 1) % 64 != 0 {
        dict.push(' ');
    }
    dict.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    for p in points {
        out.extend_from_slice(&p.x.to_le_bytes());
        out.extend_from_slice(&p.y.to_le_bytes());
    }
    out
}
