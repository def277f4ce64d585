//! The fixed colours of every figure, so that tests (and readers) can look for exact values.
//! The explorer paints its panes in these colours too, so exported PNGs look like the screen.
//!
//! Everything is drawn opaque in these colours except the faint roadmap and the arm ghosts of
//! path figures, which are blended over the background.

use plotters::style::RGBColor;

/// Figure background (and free C-space cells).
pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
/// Text, axes and frames.
pub const TEXT: RGBColor = RGBColor(0, 0, 0);
/// Filled obstacles in the workspace; also the collision cells of the C-space (the C-obstacles
/// are the obstacles seen from the joints).
pub const OBSTACLE: RGBColor = RGBColor(96, 108, 128);
/// Obstacle outlines (task-space figure).
pub const OBSTACLE_OUTLINE: RGBColor = RGBColor(30, 36, 48);
/// Collision cells of the C-space.
pub const COLLISION: RGBColor = OBSTACLE;
/// Link colours, link `i` drawn in `LINKS[i % LINKS.len()]`. None of them is red.
pub const LINKS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(227, 119, 194),
    RGBColor(0, 82, 110),
];
/// A link that touches an obstacle (or another link).
pub const COLLIDING: RGBColor = RGBColor(214, 39, 40);
/// Joint markers (base and elbows).
pub const JOINT: RGBColor = RGBColor(20, 20, 20);
/// The end-effector marker: the dot in the workspace, the X in the task space.
pub const END_EFFECTOR: RGBColor = RGBColor(230, 0, 126);
/// The current configuration in the C-space.
pub const CONFIGURATION: RGBColor = RGBColor(0, 0, 0);
/// Collision-tree circles that touch no obstacle.
pub const TREE_CIRCLE: RGBColor = RGBColor(150, 150, 150);
/// Collision-tree circles that touch an obstacle: red, as a colliding link is (orange is the
/// explorer's selection outline).
pub const TREE_HIT: RGBColor = RGBColor(214, 39, 40);
/// The circle the arm can reach, about its base (drawn faint).
pub const REACH: RGBColor = RGBColor(190, 190, 190);
/// Task space: some collision-free configuration reaches the point.
pub const FREE: RGBColor = RGBColor(198, 233, 192);
/// Task space: reachable, but only by colliding configurations.
pub const BLOCKED: RGBColor = RGBColor(247, 168, 120);
/// Task space: out of the arm's reach.
pub const UNREACHABLE: RGBColor = RGBColor(222, 222, 222);
/// Roadmap edges and nodes (drawn faint).
pub const ROADMAP: RGBColor = RGBColor(120, 140, 200);
/// The planned path in the C-space, and the end-effector trace in the workspace.
pub const PATH: RGBColor = RGBColor(230, 0, 126);
/// Start configuration marker.
pub const START: RGBColor = RGBColor(0, 158, 115);
/// Goal configuration marker.
pub const GOAL: RGBColor = RGBColor(86, 20, 160);

/// The explorer: the selected obstacle's outline.
pub const SELECTED: RGBColor = RGBColor(255, 170, 0);
/// The explorer: an obstacle being drawn.
pub const DRAWING: RGBColor = RGBColor(200, 0, 160);

/// The colour of link `index`.
pub fn link_color(index: usize) -> RGBColor {
    LINKS[index % LINKS.len()]
}

/// The colour as `[r, g, b]` bytes, as found in a decoded RGB image.
pub const fn rgb(color: RGBColor) -> [u8; 3] {
    [color.0, color.1, color.2]
}
