//! Path figures: the roadmap and path in the C-space, arm ghosts along the path in the
//! workspace, and the frames of the animation.

use crate::cspace::{
    angle_chart, check_2d, check_roadmap, draw_cells, draw_configuration, draw_marker,
    draw_roadmap, map_frame, plot_axes,
};
use crate::draw::{
    ArmStyle, Plot, View, draw_arm, draw_border, fill_obstacles, link_width, stroke_clipped,
    world_chart,
};
use crate::layout::{Mark, Panel, PlotFrame, draw_legend, draw_title};
use crate::seam::split_polyline;
use crate::workspace::{
    CircleOverlay, CollidingBy, WorkspaceExtras, check_point, colliding_links, world_frame,
};
use crate::{Figure, PlotError, WorkspaceRect, palette};
use cspace_arm::JointSpace;
use cspace_collision::{CollisionChecker, World};
use cspace_map::CspaceMap;
use cspace_prm::{Path, Roadmap};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBAColor, ShapeStyle};

fn check_path(path: &Path, dof: usize) -> Result<(), PlotError> {
    if path.configs.is_empty() {
        return Err(PlotError::Invalid("the path has no waypoints".to_string()));
    }
    if let Some(bad) = path
        .configs
        .iter()
        .find(|q| q.len() != dof || q.iter().any(|v| !v.is_finite()))
    {
        return Err(PlotError::Invalid(format!(
            "every waypoint needs {dof} finite angles, got {bad:?}"
        )));
    }
    Ok(())
}

/// The C-space with a path: the map's collision cells, a roadmap (optional) faint, the path
/// bold, split where it wraps across 0/2π so no line crosses the whole plot, start and goal
/// marked, and (optionally) a marker at one configuration (the animation's moving dot).
#[derive(Clone, Debug)]
pub struct CspacePathFigure<'a> {
    map: &'a CspaceMap,
    path: &'a Path,
    roadmap: Option<&'a Roadmap>,
    marker: Option<Vec<f64>>,
    title: Option<String>,
}

impl<'a> CspacePathFigure<'a> {
    /// The figure of `path` (full configurations) over the 2-D `map` (its two axis joints are
    /// the plotted ones).
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Exact, World};
    /// use cspace_map::{MapRequest, Progress, build_map};
    /// use cspace_plot::{CspacePathFigure, render_png};
    /// use cspace_prm::Path;
    /// use nalgebra::Point2;
    ///
    /// let world = World::new(PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?, vec![]);
    /// let map = build_map(&Exact::new(world.clone()), &MapRequest::new(32).progress(Progress::Hidden))?;
    /// // θ1 from 6.0 to 0.5 goes the short way, across 2π: two pieces, none across the plot.
    /// let path = Path::new(&world.arm().joint_space(), vec![vec![6.0, 1.0], vec![0.5, 1.2]]);
    /// let figure = CspacePathFigure::new(&map, &path)?;
    /// assert_eq!(figure.path_pieces().len(), 2);
    /// let png = render_png(&figure, 400, 400)?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(map: &'a CspaceMap, path: &'a Path) -> Result<Self, PlotError> {
        check_2d(map)?;
        check_path(path, map.fixed().len())?;
        Ok(Self {
            map,
            path,
            roadmap: None,
            marker: None,
            title: None,
        })
    }

    /// The same figure with `roadmap`'s nodes and edges drawn faint under the path.
    pub fn with_roadmap(mut self, roadmap: &'a Roadmap) -> Result<Self, PlotError> {
        check_roadmap(self.map, roadmap)?;
        self.roadmap = Some(roadmap);
        Ok(self)
    }

    /// The same figure with a black dot at configuration `q`.
    pub fn with_marker(mut self, q: &[f64]) -> Result<Self, PlotError> {
        crate::cspace::check_q(self.map, q)?;
        self.marker = Some(q.to_vec());
        Ok(self)
    }

    /// The same figure with another title.
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// The title the figure will carry.
    pub fn title(&self) -> String {
        if let Some(t) = &self.title {
            return t.clone();
        }
        let over = match self.roadmap {
            Some(r) => format!(
                ", {} roadmap of {} nodes",
                r.params().planner,
                r.node_count()
            ),
            None => String::new(),
        };
        let base = crate::cspace::map_title(self.map, "C-space");
        format!(
            "{base}: path {:.2} rad (unsmoothed {:.2}){over}",
            self.path.length, self.path.length_before_smoothing
        )
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let mut entries = vec![("collision".to_string(), Mark::Fill(palette::COLLISION))];
        if self.roadmap.is_some() {
            entries.push(("roadmap".to_string(), Mark::Line(palette::ROADMAP)));
        }
        entries.push(("path".to_string(), Mark::Line(palette::PATH)));
        entries.push(("start".to_string(), Mark::Dot(palette::START)));
        entries.push(("goal".to_string(), Mark::Dot(palette::GOAL)));
        if self.marker.is_some() {
            entries.push(("arm now".to_string(), Mark::Dot(palette::CONFIGURATION)));
        }
        entries
    }

    /// Where the plot lies on a `width × height` canvas.
    pub fn frame(&self, width: u32, height: u32) -> Result<PlotFrame, PlotError> {
        self.frame_in(Panel::full(width, height))
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        map_frame(panel, self.map, &self.legend())
    }

    /// The path's pieces in the plot: its waypoints projected on the two axis joints, split at
    /// the seam.
    pub fn path_pieces(&self) -> Vec<Vec<Point2<f64>>> {
        let pts: Vec<Point2<f64>> = self.path.configs.iter().map(|q| self.project(q)).collect();
        split_polyline(&pts, plot_axes(self.map))
    }

    fn project(&self, q: &[f64]) -> Point2<f64> {
        let (j0, j1) = (self.map.axes()[0].joint, self.map.axes()[1].joint);
        Point2::new(q[j0], q[j1])
    }
}

impl Figure for CspacePathFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title())?;
        let axes = plot_axes(self.map);
        let joints = [self.map.axes()[0].joint, self.map.axes()[1].joint];
        let chart = angle_chart(root, &frame, axes, joints)?;
        draw_cells(root, &frame, self.map)?;
        let plot = chart.plotting_area();
        let Some(view) = View::of(plot) else {
            return Err(PlotError::Invalid(
                "the C-space plot has an empty range".to_string(),
            ));
        };
        if let Some(roadmap) = self.roadmap {
            draw_roadmap(plot, &view, &frame, self.map, roadmap)?;
        }
        let bold = ShapeStyle::from(&palette::PATH).stroke_width(3);
        for piece in self.path_pieces() {
            let pts: Vec<(f64, f64)> = piece.iter().map(|p| (p.x, p.y)).collect();
            stroke_clipped(plot, &view, &pts, bold)?;
        }
        let place = |q: &[f64]| {
            let p = self.project(q);
            Point2::new(axes[0].place(p.x), axes[1].place(p.y))
        };
        if let (Some(s), Some(g)) = (self.path.configs.first(), self.path.configs.last()) {
            draw_marker(plot, place(s), 6, palette::START)?;
            draw_marker(plot, place(g), 6, palette::GOAL)?;
        }
        if let Some(q) = &self.marker {
            draw_configuration(plot, place(q))?;
        }
        draw_border(root, &frame)?;
        draw_legend(root, panel, &self.legend())
    }
}

/// The workspace with a path: obstacles, arm ghosts at configurations evenly spaced along the
/// path (fading in from the start; the last, at the goal, opaque), and the end-effector trace.
/// With [`at`](Self::at) it draws the animation's frame instead: the arm at one configuration
/// and the trace up to it.
#[derive(Clone, Debug)]
pub struct WorkspacePathFigure<'a> {
    world: &'a World,
    rect: WorkspaceRect,
    path: &'a Path,
    space: JointSpace,
    ghosts: usize,
    trace: Vec<Point2<f64>>,
    now: Option<(Vec<f64>, usize)>,
    arm: Option<Vec<f64>>,
    by: CollidingBy<'a>,
    extras: WorkspaceExtras,
    title: Option<String>,
}

impl<'a> WorkspacePathFigure<'a> {
    /// Ghosts drawn by default.
    pub const DEFAULT_GHOSTS: usize = 8;
    /// Joint-space step (rad) of the dense end-effector trace.
    pub const TRACE_STEP: f64 = 0.01;
    /// The most trace points kept (the step grows on very long paths).
    pub const MAX_TRACE: usize = 20_000;

    /// The figure of `path` (waypoints in the arm's convention) in `world`, inside `rect`.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::World;
    /// use cspace_plot::{WorkspacePathFigure, WorkspaceRect, render_png};
    /// use cspace_prm::Path;
    /// use nalgebra::Point2;
    ///
    /// let world = World::new(PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?, vec![]);
    /// let path = Path::new(&world.arm().joint_space(), vec![vec![0.0, 0.0], vec![1.5, 0.5]]);
    /// let rect = WorkspaceRect::new(Point2::new(-2.0, -2.0), Point2::new(2.0, 2.0))?;
    /// let figure = WorkspacePathFigure::new(&world, rect, &path)?.with_ghosts(5);
    /// assert_eq!(figure.ghost_configurations().len(), 5);
    /// // The trace starts at the end effector of the first waypoint.
    /// assert!((figure.trace()[0] - Point2::new(2.0, 0.0)).norm() < 1e-12);
    /// let png = render_png(&figure, 400, 400)?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(world: &'a World, rect: WorkspaceRect, path: &'a Path) -> Result<Self, PlotError> {
        check_path(path, world.arm().dof())?;
        let space = world.arm().joint_space();
        let step = Self::TRACE_STEP.max(path.length / Self::MAX_TRACE as f64);
        let trace = path
            .densify(&space, step)
            .iter()
            .filter_map(|q| world.arm().end_effector(q).ok())
            .collect();
        Ok(Self {
            world,
            rect,
            path,
            space,
            ghosts: Self::DEFAULT_GHOSTS,
            trace,
            now: None,
            arm: None,
            by: CollidingBy::default(),
            extras: WorkspaceExtras::default(),
            title: None,
        })
    }

    /// The same figure with `count` ghosts (at least 2: start and goal).
    pub fn with_ghosts(mut self, count: usize) -> Self {
        self.ghosts = count.max(2);
        self
    }

    /// The same figure as an animation frame: the arm at `q` only, and the trace drawn up to
    /// the trace point nearest the end effector (searched from the start).
    pub fn at(mut self, q: &[f64]) -> Result<Self, PlotError> {
        self.world.check_configuration(q)?;
        let ee = self.world.arm().end_effector(q)?;
        let upto = self
            .trace
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - ee).norm().total_cmp(&(b.1 - ee).norm()))
            .map_or(0, |(i, _)| i);
        self.now = Some((q.to_vec(), upto));
        Ok(self)
    }

    /// The same figure with the arm also drawn at `q`, opaque and with its joints and end
    /// effector marked, over the ghosts and the whole trace (all ghosts then fade, the goal's
    /// too): the path with the arm where the playback has it. Fails unless `q` has one finite
    /// angle per joint.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::World;
    /// use cspace_plot::{WorkspacePathFigure, WorkspaceRect, palette, render_rgb};
    /// use cspace_prm::Path;
    /// use nalgebra::Point2;
    ///
    /// let world = World::new(PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?, vec![]);
    /// let path = Path::new(&world.arm().joint_space(), vec![vec![0.0, 0.0], vec![1.5, 0.5]]);
    /// let rect = WorkspaceRect::new(Point2::new(-2.0, -2.0), Point2::new(2.0, 2.0))?;
    /// let q = [0.7, 0.2];
    /// let figure = WorkspacePathFigure::new(&world, rect, &path)?.with_arm(&q)?;
    /// let image = render_rgb(&figure, 400, 400)?;
    /// // The end effector's dot where the arm is now, not only at the ends of the path.
    /// let tip = world.arm().end_effector(&q)?;
    /// let (x, y) = figure.frame(400, 400)?.to_pixel(tip);
    /// assert_eq!(image.get_pixel(x as u32, y as u32).0, palette::rgb(palette::END_EFFECTOR));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_arm(mut self, q: &[f64]) -> Result<Self, PlotError> {
        self.world.check_configuration(q)?;
        self.arm = Some(q.to_vec());
        Ok(self)
    }

    /// The same figure with the links `checker` finds in contact drawn red (on the ghosts and
    /// the arm), instead of those the exact back end finds: the figure of a plan made with
    /// `checker` is that checker's answer. The legend names a checker whose verdicts are not
    /// exact. `checker` should be over this figure's world.
    pub fn colliding_by(mut self, checker: &'a dyn CollisionChecker) -> Self {
        self.by = CollidingBy::checker(checker);
        self
    }

    /// The same figure with the collision-tree circles drawn (under the arm).
    pub fn with_circles(mut self, overlay: CircleOverlay) -> Self {
        self.extras.overlay = Some(overlay);
        self
    }

    /// The same figure with an end-effector goal point marked by an X (in the goal's colour).
    /// Fails unless both coordinates are finite.
    pub fn with_goal_point(mut self, p: Point2<f64>) -> Result<Self, PlotError> {
        self.extras.goal_point = Some(check_point(p)?);
        Ok(self)
    }

    /// The same figure with each obstacle's number (from 1) written on it in white.
    pub fn with_obstacle_numbers(mut self) -> Self {
        self.extras.numbers = true;
        self
    }

    /// The same figure with the circle the arm can reach (about its base) drawn faint.
    pub fn with_reach(mut self) -> Self {
        self.extras.reach = true;
        self
    }

    /// The same figure with another title.
    pub fn with_title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// The configurations the ghosts are drawn at, start first, goal last.
    pub fn ghost_configurations(&self) -> Vec<Vec<f64>> {
        self.path.sample(&self.space, self.ghosts)
    }

    /// Whether some ghost collides (its links are then drawn red; a certified path never does),
    /// by the exact back end or the checker given to [`colliding_by`](Self::colliding_by).
    pub fn ghosts_collide(&self) -> bool {
        let ghosts = self.ghost_configurations();
        self.by
            .with(self.world, |c| ghosts.iter().any(|q| c.collides(q)))
    }

    /// The end-effector trace (dense points along the path).
    pub fn trace(&self) -> &[Point2<f64>] {
        &self.trace
    }

    /// The title the figure will carry.
    pub fn title(&self) -> String {
        if let Some(t) = &self.title {
            return t.clone();
        }
        match (&self.now, &self.arm) {
            (Some((q, _)), _) => format!("Workspace at θ = {} rad", crate::workspace::format_q(q)),
            (None, Some(q)) => format!(
                "Workspace at θ = {} rad on a path of {} waypoints, {:.2} rad",
                crate::workspace::format_q(q),
                self.path.configs.len(),
                self.path.length
            ),
            (None, None) => format!(
                "Workspace: path of {} waypoints, {:.2} rad, arm ghosts and end-effector trace",
                self.path.configs.len(),
                self.path.length
            ),
        }
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let mut entries = vec![
            ("obstacle".to_string(), Mark::Fill(palette::OBSTACLE)),
            ("end-effector trace".to_string(), Mark::Line(palette::PATH)),
        ];
        if self.now.is_none() {
            entries.push(("start".to_string(), Mark::Dot(palette::START)));
            entries.push(("goal".to_string(), Mark::Dot(palette::GOAL)));
            let arm_collides = self
                .arm
                .as_ref()
                .is_some_and(|q| self.by.with(self.world, |c| c.collides(q)));
            if arm_collides || self.ghosts_collide() {
                entries.push((self.by.legend(), Mark::Line(palette::COLLIDING)));
            }
        }
        if self.now.is_none() && self.arm.is_some() {
            entries.push(("end effector".to_string(), Mark::Dot(palette::END_EFFECTOR)));
        }
        self.extras.legend(&mut entries);
        entries
    }

    /// Where the plot lies on a `width × height` canvas: the map from world coordinates to
    /// pixels.
    pub fn frame(&self, width: u32, height: u32) -> Result<PlotFrame, PlotError> {
        self.frame_in(Panel::full(width, height))
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        world_frame(panel, &self.rect, &self.legend())
    }

    fn draw_arm_at<DB: DrawingBackend>(
        &self,
        plot: &Plot<DB>,
        checker: &dyn CollisionChecker,
        q: &[f64],
        alpha: f64,
        width: u32,
        markers: bool,
    ) -> Result<(), PlotError> {
        let hits = colliding_links(checker, self.world, q);
        let link = |i: usize| -> RGBAColor {
            let c = if hits.get(i).copied().unwrap_or(false) {
                palette::COLLIDING
            } else {
                palette::link_color(i)
            };
            c.mix(alpha)
        };
        draw_arm(
            plot,
            self.world.arm(),
            q,
            &ArmStyle {
                link: &link,
                width,
                markers,
            },
        )
    }
}

impl Figure for WorkspacePathFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title())?;
        let chart = world_chart(root, &frame, &self.rect)?;
        let plot = chart.plotting_area();
        let Some(view) = View::of(plot) else {
            return Err(PlotError::Invalid(
                "the workspace plot has an empty range".to_string(),
            ));
        };
        fill_obstacles(plot, self.world.obstacles(), palette::OBSTACLE)?;
        self.extras.draw_over_obstacles(plot, self.world)?;
        let width = link_width(self.world.arm(), &frame);
        let trace_style = ShapeStyle::from(&palette::PATH).stroke_width(2);
        self.by
            .with(self.world, |checker| -> Result<(), PlotError> {
                match &self.now {
                    Some((q, upto)) => {
                        let pts: Vec<(f64, f64)> = self.trace
                            [..=*upto.min(&(self.trace.len().saturating_sub(1)))]
                            .iter()
                            .map(|p| (p.x, p.y))
                            .collect();
                        stroke_clipped(plot, &view, &pts, trace_style)?;
                        self.extras.draw_circles(plot)?;
                        self.draw_arm_at(plot, checker, q, 1.0, width, true)?;
                    }
                    None => {
                        let ghosts = self.ghost_configurations();
                        let n = ghosts.len();
                        // With the arm drawn elsewhere, the goal's ghost fades like the others.
                        let faint = if self.arm.is_some() { n } else { n - 1 };
                        for (k, q) in ghosts[..faint].iter().enumerate() {
                            let alpha = 0.15 + 0.55 * k as f64 / (n - 1).max(1) as f64;
                            self.draw_arm_at(plot, checker, q, alpha, width, false)?;
                        }
                        let pts: Vec<(f64, f64)> = self.trace.iter().map(|p| (p.x, p.y)).collect();
                        stroke_clipped(plot, &view, &pts, trace_style)?;
                        self.extras.draw_circles(plot)?;
                        if self.arm.is_none() {
                            self.draw_arm_at(plot, checker, &ghosts[n - 1], 1.0, width, false)?;
                        }
                        if let (Some(s), Some(g)) = (self.trace.first(), self.trace.last()) {
                            draw_marker(plot, *s, 6, palette::START)?;
                            draw_marker(plot, *g, 6, palette::GOAL)?;
                        }
                        // The arm now goes over everything of the path.
                        if let Some(q) = &self.arm {
                            self.draw_arm_at(plot, checker, q, 1.0, width, true)?;
                        }
                    }
                }
                Ok(())
            })?;
        self.extras.draw_goal(plot)?;
        draw_border(root, &frame)?;
        draw_legend(root, panel, &self.legend())
    }
}

/// One frame of the path animation: the workspace with the arm at a configuration on the left,
/// the C-space with the path and a moving marker on the right.
#[derive(Clone, Debug)]
pub struct AnimationFrame<'a> {
    /// The left panel.
    pub workspace: WorkspacePathFigure<'a>,
    /// The right panel.
    pub cspace: CspacePathFigure<'a>,
}

impl AnimationFrame<'_> {
    /// The plot frames of both panels on a `width × height` canvas.
    pub fn frames(&self, width: u32, height: u32) -> Result<[PlotFrame; 2], PlotError> {
        let panels = Panel::columns(width, height, 2);
        Ok([
            self.workspace.frame_in(panels[0])?,
            self.cspace.frame_in(panels[1])?,
        ])
    }
}

impl Figure for AnimationFrame<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let w = panel.width / 2;
        let left = Panel { width: w, ..panel };
        let right = Panel {
            x: panel.x + w,
            width: panel.width - w,
            ..panel
        };
        self.workspace.draw(root, left)?;
        self.cspace.draw(root, right)
    }
}
