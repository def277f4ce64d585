//! Painting the scene and the maps, in the colours of [`cspace_plot::palette`] (so the panes
//! and the exported figures look alike), and small formatting helpers.

use super::View;
use crate::state::{Drawing, Explorer};
use cspace_arm::JointSpace;
use cspace_collision::Obstacle;
use cspace_map::TaskClass;
use cspace_plot::palette;
use cspace_prm::Goal;
use egui::{Align2, Color32, ColorImage, FontId, Pos2, Shape, Stroke, Vec2};

macro_rules! c32 {
    ($c:expr) => {
        Color32::from_rgb($c.0, $c.1, $c.2)
    };
}

/// Obstacles in the workspace.
pub(crate) const OBSTACLE_C: Color32 = c32!(palette::OBSTACLE);
/// Obstacle outlines.
pub(crate) const OUTLINE_C: Color32 = c32!(palette::OBSTACLE_OUTLINE);
/// The selected obstacle's outline.
pub(crate) const SELECTED_C: Color32 = c32!(palette::SELECTED);
/// A link touching something; also warnings.
pub(crate) const COLLIDING_C: Color32 = c32!(palette::COLLIDING);
/// The colour of free C-space cells.
pub(crate) const FREE_COLOR: Color32 = c32!(palette::BACKGROUND);
/// Colliding C-space cells.
pub(crate) const COLLIDE_C: Color32 = c32!(palette::COLLISION);
/// Task space, free.
pub(crate) const TASK_FREE_C: Color32 = c32!(palette::FREE);
/// Task space, blocked.
pub(crate) const TASK_BLOCKED_C: Color32 = c32!(palette::BLOCKED);
/// Task space, out of reach.
pub(crate) const TASK_UNREACHABLE_C: Color32 = c32!(palette::UNREACHABLE);
/// The arm's reach.
pub(crate) const REACH_C: Color32 = c32!(palette::REACH);
/// The configuration in the C-space.
pub const CONFIGURATION_C: Color32 = c32!(palette::CONFIGURATION);
/// Marker outlines.
pub(crate) const TEXT_C: Color32 = c32!(palette::TEXT);
/// The planned path.
pub(crate) const PATH_C: Color32 = c32!(palette::PATH);
/// The start marker.
pub(crate) const START_C: Color32 = c32!(palette::START);
/// The goal marker.
pub(crate) const GOAL_C: Color32 = c32!(palette::GOAL);
/// The end effector marker.
pub(crate) const END_EFFECTOR_C: Color32 = c32!(palette::END_EFFECTOR);
/// Joints.
pub(crate) const JOINT_C: Color32 = c32!(palette::JOINT);
/// Tree circles touching nothing.
pub(crate) const TREE_C: Color32 = c32!(palette::TREE_CIRCLE);
/// Tree circles touching an obstacle.
pub(crate) const TREE_HIT_C: Color32 = c32!(palette::TREE_HIT);
/// A shape being drawn.
pub(crate) const DRAWING_C: Color32 = c32!(palette::DRAWING);

/// Link `i`'s colour.
pub(crate) fn link_color(i: usize) -> Color32 {
    c32!(palette::link_color(i))
}

/// The largest texture side the C-space pane uploads; bigger grids are reduced (a texel
/// collides when any of its cells does).
pub(crate) const MAX_TEXTURE: usize = 1024;

/// The C-space grid as an image: x along axis 0, y up along axis 1, reduced to at most
/// [`MAX_TEXTURE`] texels a side.
pub(crate) fn cspace_image(map: &cspace_map::CspaceMap) -> ColorImage {
    let n = map.resolution();
    let t = n.min(MAX_TEXTURE);
    let mut pixels = vec![FREE_COLOR; t * t];
    if map.dims() == 2 {
        for i in 0..n {
            let x = i * t / n;
            // Walk the set bits of the packed row only.
            for (w, &word) in map.row_bits(i).iter().enumerate() {
                let mut bits = word;
                while bits != 0 {
                    let j = w * 64 + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if j < n {
                        let y = t - 1 - j * t / n;
                        pixels[y * t + x] = COLLIDE_C;
                    }
                }
            }
        }
    }
    ColorImage::new([t, t], pixels)
}

/// The task-space map as an image (row 0 at the top, as the map stores it).
pub(crate) fn task_image(map: &cspace_map::TaskMap) -> ColorImage {
    let w = map.width();
    let pixels = map
        .classes()
        .iter()
        .map(|c| match c {
            TaskClass::Free => TASK_FREE_C,
            TaskClass::Blocked => TASK_BLOCKED_C,
            TaskClass::Unreachable => TASK_UNREACHABLE_C,
        })
        .collect();
    ColorImage::new([w, w], pixels)
}

/// Draws the motion from `p` to `q` (the short way round on wrapping joints) projected on
/// joints `[a, b]`, split where it crosses the 0/2π seam.
#[allow(clippy::too_many_arguments)]
pub(crate) fn cspace_segment(
    painter: &egui::Painter,
    space: &JointSpace,
    [a, b]: [usize; 2],
    p: &[f64],
    q: &[f64],
    to_screen: &dyn Fn(&[f64]) -> Pos2,
    color: Color32,
    width: f32,
) {
    let d = space.difference(p, q);
    let (da, db) = (d[a], d[b]);
    // Break into pieces small enough that each stays on one side of a seam.
    let pieces = ((da.abs().max(db.abs())) / 0.2).ceil().max(1.0) as usize;
    let mut prev_s = to_screen(p);
    for k in 1..=pieces {
        let cur = space.interpolate(p, q, k as f64 / pieces as f64);
        let cur_s = to_screen(&cur);
        // A jump over more than half the pane means a seam crossing: skip it.
        let jump = (cur_s - prev_s).abs();
        let limit = 0.5 * painter.clip_rect().width();
        if jump.x < limit && jump.y < limit {
            painter.line_segment([prev_s, cur_s], Stroke::new(width, color));
        }
        prev_s = cur_s;
    }
}

pub(crate) use cspace_plot::obstacle_label_point;

/// Paints obstacle `o`, filled with `fill` if given.
pub(crate) fn paint_obstacle(
    painter: &egui::Painter,
    view: &View,
    o: &Obstacle,
    fill: Option<Color32>,
    stroke: Stroke,
) {
    match o {
        Obstacle::Circle(c) => {
            let center = view.to_screen(c.center);
            let r = (c.radius * view.scale()) as f32;
            if let Some(f) = fill {
                painter.circle_filled(center, r, f);
            }
            painter.circle_stroke(center, r, stroke);
        }
        Obstacle::Polygon(p) => {
            if let Some(f) = fill {
                for part in p.convex_parts() {
                    let pts = part.iter().map(|v| view.to_screen(*v)).collect();
                    painter.add(Shape::convex_polygon(pts, f, Stroke::new(1.0, f)));
                }
            }
            let mut pts: Vec<Pos2> = p.vertices().iter().map(|v| view.to_screen(*v)).collect();
            if let Some(&first) = pts.first() {
                pts.push(first);
            }
            painter.add(Shape::line(pts, stroke));
        }
        Obstacle::Points(p) => {
            // Each point its disc, at least a dot: a scan is seen whatever its point radius.
            let r = ((p.radius() * view.scale()) as f32).max(1.5);
            let color = fill.unwrap_or(stroke.color);
            let clip = painter.clip_rect().expand(r);
            for &q in p.points() {
                let c = view.to_screen(q);
                if clip.contains(c) {
                    painter.circle_filled(c, r, color);
                }
            }
        }
    }
}

/// A start or goal marker as the figures draw it: a filled dot with a dark outline.
pub(crate) fn end_marker(painter: &egui::Painter, c: Pos2, color: Color32) {
    painter.circle_filled(c, 6.0, color);
    painter.circle_stroke(c, 6.0, Stroke::new(1.0, TEXT_C));
}

/// A cross marker.
pub(crate) fn cross(painter: &egui::Painter, c: Pos2, s: f32, stroke: Stroke) {
    painter.line_segment([c + Vec2::new(-s, -s), c + Vec2::new(s, s)], stroke);
    painter.line_segment([c + Vec2::new(-s, s), c + Vec2::new(s, -s)], stroke);
}

/// Paints the workspace: frame, obstacles with their numbers, shape in progress, swept path,
/// arm, tree circles, goal point.
pub(crate) fn paint_workspace(st: &Explorer, painter: &egui::Painter, view: &View) {
    painter.rect_filled(view.rect, 0.0, Color32::WHITE);
    painter.rect_stroke(
        view.rect,
        0.0,
        Stroke::new(1.0, Color32::DARK_GRAY),
        egui::StrokeKind::Outside,
    );
    let arm = &st.scene().arm;
    let base = view.to_screen(arm.base());
    painter.circle_stroke(
        base,
        (arm.reach() * view.scale()) as f32,
        Stroke::new(1.0, REACH_C),
    );
    let font = FontId::proportional(12.0);
    for (i, o) in st.scene().obstacles.iter().enumerate() {
        let selected = st.editor().selected() == Some(i);
        paint_obstacle(
            painter,
            view,
            o,
            Some(OBSTACLE_C),
            if selected {
                Stroke::new(2.5, SELECTED_C)
            } else {
                Stroke::new(1.0, OUTLINE_C)
            },
        );
        // Numbered from 1, as the messages name them.
        painter.text(
            view.to_screen(obstacle_label_point(o)),
            Align2::CENTER_CENTER,
            format!("{}", i + 1),
            font.clone(),
            Color32::WHITE,
        );
    }
    // Shape in progress, with the live radius line.
    match st.editor().drawing() {
        Drawing::None => {}
        Drawing::Circle { center } => {
            let c = view.to_screen(*center);
            painter.circle_filled(c, 3.0, DRAWING_C);
            if let Some(p) = st.editor().pointer() {
                let r = ((p - center).norm() * view.scale()) as f32;
                painter.line_segment([c, view.to_screen(p)], Stroke::new(1.5, DRAWING_C));
                painter.circle_stroke(c, r, Stroke::new(1.0, DRAWING_C));
            }
        }
        Drawing::Polygon { vertices } => {
            let mut pts: Vec<Pos2> = vertices.iter().map(|v| view.to_screen(*v)).collect();
            if let Some(first) = pts.first() {
                painter.circle_stroke(*first, 8.0, Stroke::new(1.0, DRAWING_C));
            }
            if let Some(p) = st.editor().pointer() {
                pts.push(view.to_screen(p));
            }
            painter.add(Shape::line(pts, Stroke::new(1.5, DRAWING_C)));
        }
    }
    // The swept arm along the plan (ghosts fading in from the start, links that collide in
    // red), the end-effector trace and its two ends, as the exported figure draws them.
    let link_width = ((arm.link_radius() * 2.0 * view.scale()) as f32).max(3.0);
    if let Some(swept) = st.swept() {
        let n = swept.ghosts.len();
        for (k, ghost) in swept.ghosts.iter().enumerate() {
            let alpha = 0.15 + 0.55 * k as f32 / (n.max(2) - 1) as f32;
            for (i, w) in ghost.joints.windows(2).enumerate() {
                let color = if ghost.colliding.get(i).copied().unwrap_or(false) {
                    COLLIDING_C
                } else {
                    link_color(i)
                };
                painter.line_segment(
                    [view.to_screen(w[0]), view.to_screen(w[1])],
                    Stroke::new(link_width, color.gamma_multiply(alpha)),
                );
            }
        }
        let trace: Vec<Pos2> = swept.trace.iter().map(|p| view.to_screen(*p)).collect();
        if let (Some(&first), Some(&last)) = (trace.first(), trace.last()) {
            painter.add(Shape::line(trace, Stroke::new(2.0, PATH_C)));
            end_marker(painter, first, START_C);
            end_marker(painter, last, GOAL_C);
        }
    }
    // Tree circles; deep levels' circles are smaller than a pixel, and are drawn a pixel and
    // a half wide so they still show (as a chain along the link).
    for c in st.tree_circles() {
        painter.circle_stroke(
            view.to_screen(c.center),
            ((c.radius * view.scale()) as f32).max(1.5),
            Stroke::new(1.0, if c.hit { TREE_HIT_C } else { TREE_C }),
        );
    }
    // The arm.
    let hits = st.link_collisions();
    let joints = st.joint_positions();
    let width = link_width;
    for (i, w) in joints.windows(2).enumerate() {
        let color = if hits.get(i).copied().unwrap_or(false) {
            COLLIDING_C
        } else {
            link_color(i)
        };
        painter.line_segment(
            [view.to_screen(w[0]), view.to_screen(w[1])],
            Stroke::new(width, color),
        );
    }
    for p in &joints {
        painter.circle_filled(view.to_screen(*p), 3.5, JOINT_C);
    }
    if let Some(tip) = joints.last() {
        let t = view.to_screen(*tip);
        painter.circle_filled(t, 3.5, END_EFFECTOR_C);
        painter.circle_stroke(t, 7.0, Stroke::new(1.5, JOINT_C));
    }
    if let Some(Goal::Point { target: g, .. }) = st.planning().goal() {
        cross(painter, view.to_screen(*g), 6.0, Stroke::new(2.5, GOAL_C));
    }
}

/// `x` as a percentage with one decimal.
pub(crate) fn percent(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

pub(crate) use crate::plan::fmt_q;

/// An axis tick: multiples of π by name, other angles with two decimals.
pub(crate) fn angle_label(x: f64) -> String {
    let turns = x / std::f64::consts::PI;
    if (turns - turns.round()).abs() < 1e-9 {
        match turns.round() as i64 {
            0 => "0".into(),
            1 => "π".into(),
            -1 => "-π".into(),
            k => format!("{k}π"),
        }
    } else {
        format!("{x:.2}")
    }
}

/// The side of the roadmap picture for a pane `pixels` physical pixels wide: the next power of
/// two from 256 up to 2048, so a resized window redraws the roadmap only when the pane crosses
/// a power of two (the texture is drawn smoothly scaled in between).
pub(crate) fn roadmap_side(pixels: f32) -> usize {
    let wanted = pixels.max(1.0).ceil() as usize;
    wanted.next_power_of_two().clamp(256, 2048)
}

pub use crate::raster::roadmap_image;
