//! The original study's figures, reproduced: one link's circle tree level by level, the arm with
//! its collision circles, the study's sweep drawn as it drew it (task-space dots, C-space
//! crosses), random samples over the swept C-space, and its argument for PRM measured: the
//! cost of sweeping against PRM and against sampled maps ([`CostFigure`]).
//!
//! Joints are labelled θ1, θ2, … and links 1, 2, … as the study labels them. Red is kept for
//! collisions (a colliding link, a colliding configuration), as in the study. Every figure
//! implements [`Figure`] and renders through [`render_png`](cspace_plot::render_png) like all
//! others.

use crate::cost::CostRow;
use crate::sweep::StudySweep;
use cspace_collision::{CircleTree, CollisionChecker, TreeCircle, World};
use cspace_map::CspaceMap;
use cspace_plot::kit::{
    AngleChart, AngleRange, ArmStyle, Chart, LABEL_SIZE, Mark, TICK_SIZE, chart_builder,
    colliding_links, draw_arm, draw_border, draw_err, draw_legend, draw_title, draw_x,
    fill_obstacles, fill_raster, font, layout, legend_rows, link_width, outline_circle,
    world_frame,
};
use cspace_plot::{Axis as PlotAxis, Figure, Panel, PlotError, PlotFrame, WorkspaceRect, palette};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::{Circle as Dot, Cross, PathElement, Rectangle, Text};
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBAColor, RGBColor, ShapeStyle};

/// Pixels kept free right of a workspace plot, so its last x tick label ("1.0") does not touch
/// the canvas edge.
const RIGHT_PAD: i32 = 18;

/// `panel` less [`RIGHT_PAD`] on the right.
fn padded(panel: Panel) -> Panel {
    Panel {
        width: (panel.width - RIGHT_PAD).max(1),
        ..panel
    }
}

/// A tick label with `decimals` decimals, never "-0.0".
fn tick(v: f64, decimals: usize) -> String {
    let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
    let v = if v.abs() < half_unit { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// The chart of a workspace rectangle (x, y in metres) with its grid and axis labels, every
/// tick label with `decimals` decimals.
fn study_world_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    rect: &WorkspaceRect,
    decimals: usize,
) -> Result<Chart<'a, DB>, PlotError> {
    let mut chart = chart_builder(root, frame)
        .build_cartesian_2d(rect.min.x..rect.max.x, rect.min.y..rect.max.y)
        .map_err(draw_err)?;
    let label = |v: &f64| tick(*v, decimals);
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .axis_desc_style(font(LABEL_SIZE))
        .label_style(font(TICK_SIZE))
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .max_light_lines(1)
        .bold_line_style(RGBColor(235, 235, 235))
        .light_line_style(RGBColor(245, 245, 245))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// The colour of tree level `level` (1 = the root) in the study figures: none of them a link's
/// colour, none red (red means collision), the deepest (the leaves that decide) black.
pub fn level_color(level: u32) -> RGBColor {
    const LEVELS: [RGBColor; 4] = [
        RGBColor(150, 150, 150),
        RGBColor(230, 159, 0),
        RGBColor(204, 121, 167),
        RGBColor(0, 0, 0),
    ];
    LEVELS[(level.max(1) as usize - 1) % LEVELS.len()]
}

/// Free sweep configurations' end effectors (the study's blue dots).
pub const SWEEP_FREE: RGBColor = RGBColor(31, 90, 200);
/// Colliding sweep configurations (the study's red crosses).
pub const SWEEP_COLLIDING: RGBColor = RGBColor(214, 39, 40);
/// The swept C-space's colliding cells under PRM samples (light).
pub const SWEPT_COLLISION: RGBColor = RGBColor(215, 219, 226);

/// Figures side by side on one canvas, each in an equal-width column.
#[derive(Clone, Debug)]
pub struct Columns<F> {
    /// The figures, left to right.
    pub figures: Vec<F>,
}

impl<F> Columns<F> {
    /// The panels the figures take on a `width × height` canvas.
    pub fn panels(&self, width: u32, height: u32) -> Vec<Panel> {
        Panel::columns(width, height, self.figures.len())
    }
}

impl<F: Figure> Figure for Columns<F> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let n = self.figures.len().max(1) as i32;
        let w = panel.width / n;
        for (i, f) in self.figures.iter().enumerate() {
            let i = i as i32;
            let sub = Panel {
                x: panel.x + i * w,
                y: panel.y,
                width: if i == n - 1 { panel.width - i * w } else { w },
                height: panel.height,
            };
            f.draw(root, sub)?;
        }
        Ok(())
    }
}

/// The study's Figure 1: the circles of one link of length `length`, level by level up to
/// `level` (levels above it faint), the way they are generated: each circle has a segment as
/// its diameter, and its two children have the two halves.
#[derive(Clone, Debug)]
pub struct LinkCirclesFigure {
    length: f64,
    level: u32,
    circles: Vec<TreeCircle>,
}

impl LinkCirclesFigure {
    /// The circles of a link of `length` metres (`> 0`, finite) along +x, at levels 1 to
    /// `level` (`1..=`[`CircleTree::MAX_DEPTH`]).
    ///
    /// # Example
    /// ```
    /// use cspace_study::LinkCirclesFigure;
    /// let figure = LinkCirclesFigure::new(0.25, 4)?;
    /// assert_eq!(figure.circles().len(), 1 + 2 + 4 + 8);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(length: f64, level: u32) -> Result<Self, PlotError> {
        if !(length.is_finite() && length > 0.0) {
            return Err(PlotError::Invalid(format!(
                "a link length must be a finite number > 0, got {length}"
            )));
        }
        let arm = cspace_arm::PlanarArm::new(Point2::origin(), vec![length])?;
        let tree = CircleTree::new(World::new(arm, vec![]), level)
            .map_err(|e| PlotError::Invalid(e.to_string()))?;
        let (a, b) = (Point2::origin(), Point2::new(length, 0.0));
        let circles = (1..=level).flat_map(|k| tree.circles(a, b, k)).collect();
        Ok(Self {
            length,
            level,
            circles,
        })
    }

    /// Every circle drawn, level by level.
    pub fn circles(&self) -> &[TreeCircle] {
        &self.circles
    }

    fn rect(&self) -> WorkspaceRect {
        let pad = 0.08 * self.length;
        WorkspaceRect {
            min: Point2::new(-pad, -0.5 * self.length - pad),
            max: Point2::new(self.length + pad, 0.5 * self.length + pad),
        }
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        vec![
            ("link 1".to_string(), Mark::Line(palette::link_color(0))),
            (
                format!("level {}", self.level),
                Mark::Ring(level_color(self.level)),
            ),
        ]
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        world_frame(padded(panel), &self.rect(), &self.legend())
    }
}

impl Figure for LinkCirclesFigure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        let count = 1u64 << (self.level - 1);
        let title = format!(
            "depth {}: {count} circle{} of radius L/{}",
            self.level,
            if count == 1 { "" } else { "s" },
            1u64 << self.level
        );
        draw_title(root, panel, &title)?;
        let rect = self.rect();
        let chart = study_world_chart(root, &frame, &rect, 2)?;
        let plot = chart.plotting_area();
        for c in &self.circles {
            let current = c.level == self.level;
            let color = if current {
                level_color(c.level).to_rgba()
            } else {
                RGBAColor(190, 190, 190, 1.0)
            };
            let style = ShapeStyle::from(&color).stroke_width(if current { 2 } else { 1 });
            outline_circle(plot, c.center, c.radius, style)?;
        }
        plot.draw(&PathElement::new(
            vec![(0.0, 0.0), (self.length, 0.0)],
            ShapeStyle::from(&palette::link_color(0)).stroke_width(4),
        ))
        .map_err(draw_err)?;
        for c in self.circles.iter().filter(|c| c.level == self.level) {
            plot.draw(&Dot::new(
                (c.center.x, c.center.y),
                3,
                level_color(c.level).filled(),
            ))
            .map_err(draw_err)?;
        }
        draw_border(root, &frame)?;
        draw_legend(root, padded(panel), &self.legend())
    }
}

/// The study's arm figures (2, 3, 5 and 8): the obstacles, the arm at a configuration with links
/// labelled 1, 2, … and coloured red where a given checker says they collide, the end effector,
/// and optionally collision-tree circles of several levels.
#[derive(Clone, Debug)]
pub struct StudyArmFigure<'a> {
    world: &'a World,
    rect: WorkspaceRect,
    q: Vec<f64>,
    colliding: Vec<bool>,
    checker_name: Option<&'static str>,
    circles: Vec<TreeCircle>,
    placing: Option<(Point2<f64>, Option<Point2<f64>>)>,
    title: String,
}

impl<'a> StudyArmFigure<'a> {
    /// The arm of `world` at `q` inside `rect`, no link marked colliding, titled `title`.
    pub fn new(
        world: &'a World,
        rect: WorkspaceRect,
        q: &[f64],
        title: impl Into<String>,
    ) -> Result<Self, PlotError> {
        world.check_configuration(q)?;
        Ok(Self {
            world,
            rect,
            q: q.to_vec(),
            colliding: vec![false; world.arm().dof()],
            checker_name: None,
            circles: Vec::new(),
            placing: None,
            title: title.into(),
        })
    }

    /// The same figure with the links `checker` finds in contact drawn red (the study's
    /// `draw_robot_arm` with obstacles), as [`WorkspaceFigure::colliding_by`](cspace_plot::WorkspaceFigure::colliding_by)
    /// does; `checker` should be over this figure's world.
    pub fn colliding_by(mut self, checker: &dyn CollisionChecker) -> Self {
        self.colliding = colliding_links(checker, self.world, &self.q);
        self.checker_name = Some(checker.name());
        self
    }

    /// The same figure with the circles of levels `1..=levels` of `tree`'s trees over every link
    /// (the study's Figure 5).
    pub fn with_tree_levels(mut self, tree: &CircleTree, levels: u32) -> Self {
        let levels = levels.clamp(1, tree.depth());
        self.circles = tree
            .world()
            .arm()
            .link_poses(&self.q)
            .flat_map(|l| (1..=levels).flat_map(move |k| tree.circles(l.start, l.end, k)))
            .collect();
        self
    }

    /// The same figure with a disc being placed the way the study's mouse handler places one:
    /// its centre clicked at `center` (a cross), and with `pointer` the pointer moved to set
    /// the radius (a line from the centre and the circle it would make).
    pub fn placing(mut self, center: Point2<f64>, pointer: Option<Point2<f64>>) -> Self {
        self.placing = Some((center, pointer));
        self
    }

    /// Which links are drawn red.
    pub fn colliding_links(&self) -> &[bool] {
        &self.colliding
    }

    /// The circles drawn.
    pub fn circles(&self) -> &[TreeCircle] {
        &self.circles
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let mut entries = Vec::new();
        if !self.world.obstacles().is_empty() {
            entries.push(("obstacle".to_string(), Mark::Fill(palette::OBSTACLE)));
        }
        for i in 0..self.world.arm().dof() {
            entries.push((
                format!("link {}", i + 1),
                Mark::Line(palette::link_color(i)),
            ));
        }
        if self.colliding.iter().any(|&c| c) {
            let by = match self.checker_name {
                Some("tree") => "circle tree, depth 4".to_string(),
                Some(name) => name.to_string(),
                None => "checker".to_string(),
            };
            entries.push((
                format!("red: link in collision ({by})"),
                Mark::Line(palette::COLLIDING),
            ));
        }
        entries.push(("end effector".to_string(), Mark::Dot(palette::END_EFFECTOR)));
        if self.placing.is_some() {
            entries.push(("new disc".to_string(), Mark::Cross(PLACING)));
        }
        let mut levels: Vec<u32> = self.circles.iter().map(|c| c.level).collect();
        levels.sort_unstable();
        levels.dedup();
        for k in levels {
            entries.push((format!("level {k}"), Mark::Ring(level_color(k))));
        }
        entries
    }

    /// Where the plot lies on a `width × height` canvas.
    pub fn frame(&self, width: u32, height: u32) -> Result<PlotFrame, PlotError> {
        self.frame_in(Panel::full(width, height))
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        world_frame(padded(panel), &self.rect, &self.legend())
    }

    fn draw_circles<DB: DrawingBackend>(
        &self,
        plot: &cspace_plot::kit::Plot<DB>,
        leaves: bool,
    ) -> Result<(), PlotError> {
        let deepest = self.circles.iter().map(|c| c.level).max().unwrap_or(0);
        // Coarse levels first, so the small circles stay visible on top.
        let mut circles: Vec<&TreeCircle> = self
            .circles
            .iter()
            .filter(|c| (c.level == deepest) == leaves)
            .collect();
        circles.sort_by_key(|c| c.level);
        for c in circles {
            let width = if c.level == deepest { 2 } else { 1 };
            let style = ShapeStyle::from(&level_color(c.level)).stroke_width(width);
            outline_circle(plot, c.center, c.radius, style)?;
        }
        Ok(())
    }

    fn draw_placing<DB: DrawingBackend>(
        &self,
        plot: &cspace_plot::kit::Plot<DB>,
    ) -> Result<(), PlotError> {
        let Some((center, pointer)) = self.placing else {
            return Ok(());
        };
        if let Some(p) = pointer {
            let radius = (p - center).norm();
            let rim = ShapeStyle::from(&PLACING.mix(0.8)).stroke_width(2);
            outline_circle(plot, center, radius, rim)?;
            plot.draw(&PathElement::new(
                vec![(center.x, center.y), (p.x, p.y)],
                ShapeStyle::from(&PLACING).stroke_width(2),
            ))
            .map_err(draw_err)?;
            // The pointer: a small arrow head at the rim.
            plot.draw(&Dot::new((p.x, p.y), 4, PLACING.filled()))
                .map_err(draw_err)?;
        }
        plot.draw(&Cross::new(
            (center.x, center.y),
            7,
            ShapeStyle::from(&PLACING).stroke_width(3),
        ))
        .map_err(draw_err)
    }
}

/// The disc being placed in Figure 3.
const PLACING: RGBColor = RGBColor(200, 0, 160);

impl Figure for StudyArmFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title)?;
        let chart = study_world_chart(root, &frame, &self.rect, 1)?;
        let plot = chart.plotting_area();
        fill_obstacles(plot, self.world.obstacles(), palette::OBSTACLE)?;
        // The coarse levels under the links, the leaves (which decide) over them.
        self.draw_circles(plot, false)?;
        let colliding = &self.colliding;
        let link = |i: usize| -> RGBAColor {
            if colliding.get(i).copied().unwrap_or(false) {
                palette::COLLIDING.to_rgba()
            } else {
                palette::link_color(i).to_rgba()
            }
        };
        draw_arm(
            plot,
            self.world.arm(),
            &self.q,
            &ArmStyle {
                link: &link,
                width: link_width(self.world.arm(), &frame).max(5),
                markers: true,
            },
        )?;
        self.draw_circles(plot, true)?;
        self.draw_placing(plot)?;
        draw_border(root, &frame)?;
        draw_legend(root, padded(panel), &self.legend())
    }
}

/// The study's task-space plot (Figures 6 and 9): a dot at the end effector of every free
/// configuration of its sweep, the obstacles filled, optionally a red X at one configuration's
/// end effector. As in the study, a point some colliding configuration also reaches shows as
/// free: the three-class [`TaskspaceFigure`](cspace_plot::TaskspaceFigure) resolves that.
#[derive(Clone, Debug)]
pub struct SweepTaskFigure<'a> {
    world: &'a World,
    rect: WorkspaceRect,
    sweep: &'a StudySweep,
    end_effector: Option<Point2<f64>>,
    title: String,
}

impl<'a> SweepTaskFigure<'a> {
    /// The free end effectors of `sweep` (a sweep of `world`'s arm) inside `rect`, grown by 3 %
    /// on every side so the dots on the edge of the arm's reach are drawn whole.
    pub fn new(
        world: &'a World,
        rect: WorkspaceRect,
        sweep: &'a StudySweep,
        title: impl Into<String>,
    ) -> Self {
        let pad = 0.03 * rect.width().max(rect.height());
        let grow = nalgebra::Vector2::new(pad, pad);
        Self {
            world,
            rect: WorkspaceRect {
                min: rect.min - grow,
                max: rect.max + grow,
            },
            sweep,
            end_effector: None,
            title: title.into(),
        }
    }

    /// The same figure with the end effector of configuration `q` marked by an X.
    pub fn with_configuration(mut self, q: &[f64]) -> Result<Self, PlotError> {
        self.world.check_configuration(q)?;
        self.end_effector = Some(self.world.arm().end_effector(q)?);
        Ok(self)
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let mut entries = vec![
            ("obstacle".to_string(), Mark::Fill(palette::OBSTACLE)),
            (
                "end effector of a free configuration".to_string(),
                Mark::Dot(SWEEP_FREE),
            ),
        ];
        if self.end_effector.is_some() {
            entries.push(("end effector".to_string(), Mark::Cross(palette::COLLIDING)));
        }
        entries
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        world_frame(padded(panel), &self.rect, &self.legend())
    }
}

impl Figure for SweepTaskFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title)?;
        let chart = study_world_chart(root, &frame, &self.rect, 1)?;
        let plot = chart.plotting_area();
        fill_obstacles(plot, self.world.obstacles(), palette::OBSTACLE)?;
        let radius = if self.sweep.samples.len() > 2000 {
            1
        } else {
            2
        };
        for s in self.sweep.samples.iter().filter(|s| !s.colliding) {
            plot.draw(&Dot::new(
                (s.end_effector.x, s.end_effector.y),
                radius,
                SWEEP_FREE.filled(),
            ))
            .map_err(draw_err)?;
        }
        if let Some(p) = self.end_effector {
            draw_x(plot, p, 7, palette::COLLIDING)?;
        }
        draw_border(root, &frame)?;
        draw_legend(root, padded(panel), &self.legend())
    }
}

/// Radians the study's C-space plots show beyond `[0, 2π]` on every side, so its crosses at 0
/// and 2π (the same angle, swept twice) are drawn whole instead of half hidden under the frame.
const ANGLE_PAD: f64 = 0.12;

/// Tick labels of the study's C-space plots, pixels (larger than other figures': its labels
/// are the readers' only way to tell θ1 from θ2 after the study swapped them).
const ANGLE_TICK_SIZE: f64 = 15.0;

/// The C-space chart of the study figures: θ1 across, θ2 up, both over `[0, 2π]` (grown by
/// `pad` on every side), ticks at multiples of π/2.
fn study_angle_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    pad: f64,
) -> Result<AngleChart<'a, DB>, PlotError> {
    let mut chart = chart_builder(root, frame)
        .build_cartesian_2d(
            AngleRange::padded(PlotAxis::Wrapping, pad),
            AngleRange::padded(PlotAxis::Wrapping, pad),
        )
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("θ1 (rad)")
        .y_desc("θ2 (rad)")
        .axis_desc_style(font(LABEL_SIZE))
        .label_style(font(ANGLE_TICK_SIZE))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// The frame of a `[0, 2π]²` C-space plot (grown by `pad`) inside `panel` above `legend`.
fn angle_frame(panel: Panel, legend: &[(String, Mark)], pad: f64) -> Result<PlotFrame, PlotError> {
    let panel = padded(panel);
    let rows = legend_rows(panel, legend)?;
    let full = (-pad, std::f64::consts::TAU + pad);
    Ok(layout(panel, full, full, true, rows))
}

/// The study's C-space plot (Figures 7 and 10): a cross at every colliding configuration of its
/// sweep, θ1 across and θ2 up (the study plotted them so but labelled the axes the other way
/// round), optionally a black dot at one configuration.
#[derive(Clone, Debug)]
pub struct SweepCspaceFigure<'a> {
    sweep: &'a StudySweep,
    q: Option<[f64; 2]>,
    title: String,
}

impl<'a> SweepCspaceFigure<'a> {
    /// The colliding configurations of `sweep` (of a 2-joint arm).
    pub fn new(sweep: &'a StudySweep, title: impl Into<String>) -> Result<Self, PlotError> {
        if sweep.samples.iter().any(|s| s.q.len() != 2) {
            return Err(PlotError::Invalid(
                "the study's C-space plot needs a sweep of a 2-joint arm".to_string(),
            ));
        }
        Ok(Self {
            sweep,
            q: None,
            title: title.into(),
        })
    }

    /// The same figure with configuration `q` (two angles, placed in `[0, 2π)`) as a black dot.
    pub fn with_configuration(mut self, q: &[f64]) -> Result<Self, PlotError> {
        match q {
            [a, b] if a.is_finite() && b.is_finite() => {
                self.q = Some([PlotAxis::Wrapping.place(*a), PlotAxis::Wrapping.place(*b)]);
                Ok(self)
            }
            _ => Err(PlotError::Invalid(format!(
                "a configuration of 2 finite angles is needed, got {q:?}"
            ))),
        }
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let mut entries = vec![(
            "colliding configuration".to_string(),
            Mark::Cross(SWEEP_COLLIDING),
        )];
        if self.q.is_some() {
            entries.push((
                "configuration".to_string(),
                Mark::Dot(palette::CONFIGURATION),
            ));
        }
        entries
    }

    /// Where the plot lies on a `width × height` canvas: the map from (θ1, θ2) to pixels.
    pub fn frame(&self, width: u32, height: u32) -> Result<PlotFrame, PlotError> {
        self.frame_in(Panel::full(width, height))
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        angle_frame(panel, &self.legend(), ANGLE_PAD)
    }
}

impl Figure for SweepCspaceFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title)?;
        let chart = study_angle_chart(root, &frame, ANGLE_PAD)?;
        let plot = chart.plotting_area();
        let size = if self.sweep.resolution > 50 { 2 } else { 4 };
        for s in self.sweep.samples.iter().filter(|s| s.colliding) {
            plot.draw(&Cross::new(
                (s.q[0], s.q[1]),
                size,
                ShapeStyle::from(&SWEEP_COLLIDING).stroke_width(1),
            ))
            .map_err(draw_err)?;
        }
        if let Some([a, b]) = self.q {
            plot.draw(&Dot::new((a, b), 6, palette::CONFIGURATION.filled()))
                .map_err(draw_err)?;
        }
        draw_border(root, &frame)?;
        draw_legend(root, padded(panel), &self.legend())
    }
}

/// PRM's picture of the C-space: random configurations as dots coloured by collision over the
/// swept C-space (its colliding cells light), titled with the free fraction the samples estimate
/// against the sweep's.
#[derive(Clone, Debug)]
pub struct SamplesFigure<'a> {
    map: &'a CspaceMap,
    samples: &'a [(Vec<f64>, bool)],
    title: String,
}

impl<'a> SamplesFigure<'a> {
    /// `samples` (configurations of the 2-joint arm of `map` with their verdicts) over `map`, a
    /// full 2-D map of the same arm.
    pub fn new(
        map: &'a CspaceMap,
        samples: &'a [(Vec<f64>, bool)],
        title: impl Into<String>,
    ) -> Result<Self, PlotError> {
        if map.dims() != 2 || map.is_slice() {
            return Err(PlotError::Invalid(
                "PRM samples are drawn over a full 2-joint C-space map".to_string(),
            ));
        }
        if samples
            .iter()
            .any(|(q, _)| q.len() != 2 || q.iter().any(|v| !v.is_finite()))
        {
            return Err(PlotError::Invalid(
                "every sample must be 2 finite angles".to_string(),
            ));
        }
        Ok(Self {
            map,
            samples,
            title: title.into(),
        })
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        vec![
            ("free sample".to_string(), Mark::Dot(SWEEP_FREE)),
            ("colliding sample".to_string(), Mark::Dot(SWEEP_COLLIDING)),
            ("swept C-obstacle".to_string(), Mark::Fill(SWEPT_COLLISION)),
        ]
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        angle_frame(panel, &self.legend(), 0.0)
    }
}

impl Figure for SamplesFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title)?;
        let chart = study_angle_chart(root, &frame, 0.0)?;
        let n = self.map.resolution();
        let [a0, a1] = [self.map.axes()[0], self.map.axes()[1]];
        fill_raster(root, &frame, |p| {
            let (i, j) = (a0.nearest(p.x, n), a1.nearest(p.y, n));
            self.map.collides2(i, j).then_some(SWEPT_COLLISION)
        })?;
        let plot = chart.plotting_area();
        let radius = match self.samples.len() {
            0..=300 => 3,
            301..=3000 => 2,
            _ => 1,
        };
        for (q, colliding) in self.samples {
            let color = if *colliding {
                SWEEP_COLLIDING
            } else {
                SWEEP_FREE
            };
            let (x, y) = (
                PlotAxis::Wrapping.place(q[0]),
                PlotAxis::Wrapping.place(q[1]),
            );
            plot.draw(&Dot::new((x, y), radius, color.filled()))
                .map_err(draw_err)?;
        }
        draw_border(root, &frame)?;
        draw_legend(root, padded(panel), &self.legend())
    }
}

/// One colour per chain length in the cost figure's accuracy panels (n = 2, 3, …; none red).
const CHAIN_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
];

/// The colour of the chain of `joints` joints in the cost figure, `first` the shortest chain.
fn chain_color(joints: usize, first: usize) -> RGBColor {
    CHAIN_COLORS[joints.saturating_sub(first) % CHAIN_COLORS.len()]
}

/// PRM's marks.
const PRM_COLOR: RGBColor = RGBColor(31, 90, 200);
/// The sampled maps' marks in the time panel.
const SAMPLED_COLOR: RGBColor = RGBColor(0, 140, 90);

/// The time ticks of the cost figure, one readable unit per decade: (milliseconds, label).
const TIME_TICKS: [(f64, &str); 17] = [
    (0.01, "10 µs"),
    (0.1, "100 µs"),
    (1.0, "1 ms"),
    (10.0, "10 ms"),
    (100.0, "100 ms"),
    (1e3, "1 s"),
    (1e4, "10 s"),
    (6e4, "1 min"),
    (6e5, "10 min"),
    (3.6e6, "1 h"),
    (3.6e7, "10 h"),
    (8.64e7, "1 day"),
    (8.64e8, "10 days"),
    (3.156e10, "1 year"),
    (3.156e11, "10 years"),
    (3.156e12, "100 years"),
    (3.156e13, "1000 years"),
];

/// A count as a power of ten ("10²", "10⁴"), for ticks at powers of ten.
fn pow10_label(exponent: i32) -> String {
    const SUPER: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let digits: String = exponent
        .unsigned_abs()
        .to_string()
        .chars()
        .filter_map(|c| c.to_digit(10).map(|d| SUPER[d as usize]))
        .collect();
    format!("10{}{digits}", if exponent < 0 { "⁻" } else { "" })
}

/// The study's argument for PRM measured, in three panels under one caption: (a) the time of a
/// full sweep of n joints (measured filled, extrapolated hollow on a dashed line) against PRM
/// solving one query (median over the seeds, a bar from the fastest to the slowest seed, every
/// attempt of its retry loop counted) and against drawing a sampled map; (b) the error of the
/// free fraction a sampled map estimates and (c) the share of held-out configurations its
/// nearest sample classifies correctly, against the configurations checked, the sweep's own
/// grid scored the same way where it was measured.
#[derive(Clone, Debug)]
pub struct CostFigure<'a> {
    rows: &'a [CostRow],
    caption: String,
}

impl<'a> CostFigure<'a> {
    /// The figure of `rows` (one per chain length, times `> 0`), under `caption` (which should
    /// say the scene, the sweep's resolution and the back end).
    pub fn new(rows: &'a [CostRow], caption: impl Into<String>) -> Result<Self, PlotError> {
        if rows.is_empty() {
            return Err(PlotError::Invalid("no cost rows to draw".to_string()));
        }
        let ok = |t: f64| t.is_finite() && t > 0.0;
        if rows.iter().any(|r| {
            !ok(r.sweep_ms)
                || ![r.prm_ms_median, r.prm_ms_min, r.prm_ms_max]
                    .iter()
                    .all(|t| t.is_none_or(ok))
                || r.sampled.iter().any(|s| !ok(s.ms) || s.samples == 0)
        }) {
            return Err(PlotError::Invalid(
                "cost rows need finite times > 0 and sampled maps of at least one sample"
                    .to_string(),
            ));
        }
        Ok(Self {
            rows,
            caption: caption.into(),
        })
    }

    /// The three panels on a canvas of `panel`, below the caption strip.
    pub fn panels(&self, panel: Panel) -> Vec<Panel> {
        let strip = 28;
        let inner = Panel {
            y: panel.y + strip,
            height: (panel.height - strip).max(1),
            ..panel
        };
        let w = inner.width / 3;
        // The time panel a little wider: its legend is the longest.
        let widths = [inner.width - 2 * (w - w / 12), w - w / 12, w - w / 12];
        let mut x = inner.x;
        widths
            .iter()
            .map(|&width| {
                let p = Panel { x, width, ..inner };
                x += width;
                p
            })
            .collect()
    }

    fn first_joints(&self) -> usize {
        self.rows.iter().map(|r| r.joints).min().unwrap_or(2)
    }

    fn runs(&self) -> usize {
        self.rows.iter().map(|r| r.prm_runs).max().unwrap_or(0)
    }

    fn time_legend(&self) -> Vec<(String, Mark)> {
        let r = self.rows[0].resolution;
        let mut legend = vec![
            (
                format!("full sweep, {r} per joint, measured"),
                Mark::Dot(palette::COLLIDING),
            ),
            (
                "full sweep, extrapolated".to_string(),
                Mark::Ring(palette::COLLIDING),
            ),
            (
                format!(
                    "PRM solving the query: median of {} seeds, bar min–max",
                    self.runs()
                ),
                Mark::Fill(PRM_COLOR),
            ),
        ];
        if self.rows.iter().any(|r| r.prm_solved < r.prm_runs) {
            legend.push((
                "PRM, some seeds not solved (k/n solved)".to_string(),
                Mark::Box(PRM_COLOR),
            ));
        }
        if let Some(s) = self.rows[0].sampled.last() {
            legend.push((
                format!("sampled map of {} configurations", s.samples),
                Mark::Dot(SAMPLED_COLOR),
            ));
        }
        legend
    }

    fn accuracy_legend(&self) -> Vec<(String, Mark)> {
        let first = self.first_joints();
        let mut legend: Vec<(String, Mark)> = self
            .rows
            .iter()
            .map(|r| {
                (
                    format!("n = {}", r.joints),
                    Mark::Line(chain_color(r.joints, first)),
                )
            })
            .collect();
        legend.push(("sampled map".to_string(), Mark::Dot(palette::TEXT)));
        legend.push((
            format!("full sweep, {} per joint", self.rows[0].resolution),
            Mark::Ring(palette::TEXT),
        ));
        legend
    }

    /// The time range shown, as log10 of milliseconds, and the ticks inside it.
    fn time_range(&self) -> ((f64, f64), Vec<(f64, &'static str)>) {
        let times = self.rows.iter().flat_map(|r| {
            [Some(r.sweep_ms), r.prm_ms_min, r.prm_ms_max]
                .into_iter()
                .flatten()
                .chain(r.sampled.last().map(|s| s.ms))
        });
        let (lo, hi) = times.fold((f64::INFINITY, 0.0f64), |(lo, hi), t| {
            (lo.min(t), hi.max(t))
        });
        let below = TIME_TICKS
            .iter()
            .rev()
            .find(|(t, _)| *t <= lo)
            .map_or(TIME_TICKS[0].0, |(t, _)| *t);
        let above = TIME_TICKS
            .iter()
            .find(|(t, _)| *t >= hi)
            .map_or(TIME_TICKS[TIME_TICKS.len() - 1].0, |(t, _)| *t);
        // Half a tick's distance beyond the outer ticks, so no mark sits on the frame.
        let range = (below.log10() - 0.3, above.log10() + 0.3);
        let ticks = TIME_TICKS
            .iter()
            .filter(|(t, _)| *t >= below && *t <= above)
            .map(|&(t, l)| (t.log10(), l))
            .collect();
        (range, ticks)
    }

    /// The range of configurations checked shown, as log10.
    fn count_range(&self) -> (f64, f64) {
        let counts = self.rows.iter().flat_map(|r| {
            r.sampled
                .iter()
                .map(|s| s.samples as f64)
                .chain(r.sweep_nearest_correct.is_some().then_some(r.cells as f64))
        });
        let (lo, hi) = counts.fold((f64::INFINITY, 0.0f64), |(lo, hi), c| {
            (lo.min(c), hi.max(c))
        });
        if !(lo.is_finite() && hi > 0.0) {
            return (1.0, 5.0);
        }
        (lo.log10().floor() - 0.3, hi.log10().ceil() + 0.3)
    }

    fn draw_time<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let legend = self.time_legend();
        let rows = legend_rows(panel, &legend)?;
        let lo_n = self.first_joints() as f64;
        let hi_n = self.rows.iter().map(|r| r.joints).max().unwrap_or(7) as f64;
        let (y, ticks) = self.time_range();
        let frame = layout(panel, (lo_n - 0.5, hi_n + 0.5), y, false, rows);
        draw_title(
            root,
            panel,
            "(a) time: the sweep against PRM and a sampled map",
        )?;
        let mut chart = chart_builder(root, &frame)
            .build_cartesian_2d(frame.x_range.0..frame.x_range.1, y.0..y.1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_x_mesh()
            .x_desc("joints n (a chain of n equal links)")
            .y_desc("time (log scale)")
            .axis_desc_style(font(LABEL_SIZE))
            .label_style(font(TICK_SIZE))
            .x_labels(self.rows.len() + 1)
            .x_label_formatter(&|v| {
                if (v - v.round()).abs() < 1e-9 {
                    format!("{}", v.round() as i64)
                } else {
                    String::new()
                }
            })
            .y_labels(0)
            .y_label_formatter(&|_| String::new())
            .draw()
            .map_err(draw_err)?;
        y_ticks(root, &frame, &ticks)?;
        let plot = chart.plotting_area();
        let at = |n: usize, ms: f64| (n as f64, ms.log10());
        // The sweep: solid through the measured points, dashed on to the extrapolated ones.
        let sweep: Vec<(f64, f64)> = self.rows.iter().map(|r| at(r.joints, r.sweep_ms)).collect();
        for (pair, rows) in sweep.windows(2).zip(self.rows.windows(2)) {
            if rows[1].sweep_measured {
                plot.draw(&PathElement::new(
                    pair.to_vec(),
                    ShapeStyle::from(&palette::COLLIDING).stroke_width(2),
                ))
                .map_err(draw_err)?;
            } else {
                dashed(plot, pair[0], pair[1], palette::COLLIDING)?;
            }
        }
        // The sampled maps of the largest size, left of the sweep's marks.
        const OFFSET: f64 = 0.2;
        let sampled: Vec<(f64, f64)> = self
            .rows
            .iter()
            .filter_map(|r| {
                r.sampled
                    .last()
                    .map(|s| (r.joints as f64 - OFFSET, s.ms.log10()))
            })
            .collect();
        plot.draw(&PathElement::new(
            sampled.clone(),
            ShapeStyle::from(&SAMPLED_COLOR).stroke_width(2),
        ))
        .map_err(draw_err)?;
        for p in &sampled {
            plot.draw(&Dot::new(*p, 5, SAMPLED_COLOR.filled()))
                .map_err(draw_err)?;
        }
        // PRM, right of the sweep's marks: the median joined by a line, min–max bars.
        let medians: Vec<(f64, f64)> = self
            .rows
            .iter()
            .filter_map(|r| {
                r.prm_ms_median
                    .map(|t| (r.joints as f64 + OFFSET, t.log10()))
            })
            .collect();
        plot.draw(&PathElement::new(
            medians,
            ShapeStyle::from(&PRM_COLOR).stroke_width(2),
        ))
        .map_err(draw_err)?;
        for r in self.rows {
            let x = r.joints as f64 + OFFSET;
            if let (Some(lo), Some(hi)) = (r.prm_ms_min, r.prm_ms_max) {
                let bar = ShapeStyle::from(&PRM_COLOR).stroke_width(2);
                plot.draw(&PathElement::new(
                    vec![(x, lo.log10()), (x, hi.log10())],
                    bar,
                ))
                .map_err(draw_err)?;
                for t in [lo, hi] {
                    let (cx, cy) = plot.map_coordinate(&(x, t.log10()));
                    root.draw(&PathElement::new(vec![(cx - 5, cy), (cx + 5, cy)], bar))
                        .map_err(draw_err)?;
                }
            }
            if let Some(m) = r.prm_ms_median {
                let (cx, cy) = plot.map_coordinate(&(x, m.log10()));
                let all = r.prm_solved == r.prm_runs;
                let style = if all {
                    PRM_COLOR.filled()
                } else {
                    ShapeStyle::from(&PRM_COLOR).stroke_width(2)
                };
                root.draw(&Rectangle::new([(cx - 5, cy - 5), (cx + 5, cy + 5)], style))
                    .map_err(draw_err)?;
                if !all {
                    root.draw(&Text::new(
                        format!("{}/{}", r.prm_solved, r.prm_runs),
                        (cx + 8, cy),
                        font(TICK_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
                    ))
                    .map_err(draw_err)?;
                }
            }
            let style = if r.sweep_measured {
                palette::COLLIDING.filled()
            } else {
                ShapeStyle::from(&palette::COLLIDING).stroke_width(2)
            };
            plot.draw(&Dot::new(at(r.joints, r.sweep_ms), 6, style))
                .map_err(draw_err)?;
        }
        draw_border(root, &frame)?;
        draw_legend(root, panel, &legend)
    }

    /// Panel (b) with `error = true`, else (c).
    fn draw_accuracy<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
        error: bool,
    ) -> Result<(), PlotError> {
        let legend = self.accuracy_legend();
        let rows = legend_rows(panel, &legend)?;
        let x = self.count_range();
        // Percentage points of error, or percent classified correctly.
        let value = |s: &crate::cost::SampledMap| {
            100.0
                * if error {
                    s.free_fraction_error
                } else {
                    s.nearest_correct
                }
        };
        let sweep_value = |r: &CostRow| {
            if error {
                r.sweep_free_fraction
                    .map(|f| 100.0 * (f - r.heldout_free_fraction).abs())
            } else {
                r.sweep_nearest_correct.map(|c| 100.0 * c)
            }
        };
        let values: Vec<f64> = self
            .rows
            .iter()
            .flat_map(|r| r.sampled.iter().map(value).chain(sweep_value(r)))
            .collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(0.0f64, f64::max);
        let y = if error {
            (0.0, (hi * 1.1).max(0.5))
        } else {
            ((lo - 3.0).clamp(0.0, 97.0).floor(), 100.0)
        };
        let frame = layout(panel, x, y, false, rows);
        let title = if error {
            "(b) error of the free fraction a map estimates"
        } else {
            "(c) held-out configurations its nearest sample gets right"
        };
        draw_title(root, panel, title)?;
        let mut chart = chart_builder(root, &frame)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc("configurations checked (log scale)")
            .y_desc(if error {
                "error (percentage points)"
            } else {
                "classified correctly (%)"
            })
            .axis_desc_style(font(LABEL_SIZE))
            .label_style(font(TICK_SIZE))
            .x_labels(0)
            .x_label_formatter(&|_| String::new())
            .y_labels(6)
            .y_label_formatter(&|v| tick(*v, usize::from(error && y.1 < 5.0)))
            .bold_line_style(RGBColor(230, 230, 230))
            .light_line_style(RGBColor(245, 245, 245))
            .draw()
            .map_err(draw_err)?;
        let first = x.0.ceil() as i32;
        let last = x.1.floor() as i32;
        let ticks: Vec<(f64, String)> =
            (first..=last).map(|k| (k as f64, pow10_label(k))).collect();
        x_ticks(root, &frame, &ticks)?;
        let plot = chart.plotting_area();
        let first_n = self.first_joints();
        for r in self.rows {
            let color = chain_color(r.joints, first_n);
            let points: Vec<(f64, f64)> = r
                .sampled
                .iter()
                .map(|s| ((s.samples as f64).log10(), value(s)))
                .collect();
            plot.draw(&PathElement::new(
                points.clone(),
                ShapeStyle::from(&color).stroke_width(2),
            ))
            .map_err(draw_err)?;
            for p in points {
                plot.draw(&Dot::new(p, 4, color.filled()))
                    .map_err(draw_err)?;
            }
            if let Some(v) = sweep_value(r) {
                plot.draw(&Dot::new(
                    ((r.cells as f64).log10(), v),
                    6,
                    ShapeStyle::from(&color).stroke_width(2),
                ))
                .map_err(draw_err)?;
            }
        }
        draw_border(root, &frame)?;
        draw_legend(root, panel, &legend)
    }
}

impl Figure for CostFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        draw_title(root, panel, &self.caption)?;
        let panels = self.panels(panel);
        self.draw_time(root, panels[0])?;
        self.draw_accuracy(root, panels[1], true)?;
        self.draw_accuracy(root, panels[2], false)
    }
}

/// Light grid lines and labels at `ticks` (data y, label) left of `frame`.
fn y_ticks<DB: DrawingBackend, L: AsRef<str>>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    ticks: &[(f64, L)],
) -> Result<(), PlotError> {
    for (v, label) in ticks {
        let (_, y) = frame.to_pixel(Point2::new(frame.x_range.0, *v));
        root.draw(&PathElement::new(
            vec![(frame.left, y), (frame.right - 1, y)],
            ShapeStyle::from(&RGBColor(230, 230, 230)).stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw(&PathElement::new(
            vec![(frame.left - 5, y), (frame.left, y)],
            ShapeStyle::from(&palette::TEXT).stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(
            label.as_ref().to_string(),
            (frame.left - 8, y),
            font(TICK_SIZE).pos(Pos::new(HPos::Right, VPos::Center)),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Tick marks and labels at `ticks` (data x, label) below `frame`.
fn x_ticks<DB: DrawingBackend, L: AsRef<str>>(
    root: &DrawingArea<DB, Shift>,
    frame: &PlotFrame,
    ticks: &[(f64, L)],
) -> Result<(), PlotError> {
    for (v, label) in ticks {
        let (x, _) = frame.to_pixel(Point2::new(*v, frame.y_range.0));
        root.draw(&PathElement::new(
            vec![(x, frame.bottom), (x, frame.bottom + 5)],
            ShapeStyle::from(&palette::TEXT).stroke_width(1),
        ))
        .map_err(draw_err)?;
        root.draw(&Text::new(
            label.as_ref().to_string(),
            (x, frame.bottom + 8),
            font(TICK_SIZE).pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// A dashed line from `a` to `b` (data coordinates): twelve dashes evenly spaced.
fn dashed<DB: DrawingBackend, C>(
    plot: &DrawingArea<DB, C>,
    a: (f64, f64),
    b: (f64, f64),
    color: RGBColor,
) -> Result<(), PlotError>
where
    C: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    const DASHES: usize = 12;
    let at = |s: f64| (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
    for k in 0..DASHES {
        let s0 = k as f64 / DASHES as f64;
        let s1 = s0 + 0.6 / DASHES as f64;
        plot.draw(&PathElement::new(
            vec![at(s0), at(s1)],
            ShapeStyle::from(&color).stroke_width(2),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// A time in milliseconds for the report: `0.25 ms`, `12.5 ms`, `3.20 s`, `4.5 min`, `2.1 h`.
pub fn format_ms(ms: f64) -> String {
    if !ms.is_finite() {
        "–".to_string()
    } else if ms >= 3.6e6 {
        format!("{:.1} h", ms / 3.6e6)
    } else if ms >= 6e4 {
        format!("{:.1} min", ms / 6e4)
    } else if ms >= 1e3 {
        format!("{:.2} s", ms / 1e3)
    } else if ms >= 1.0 {
        format!("{ms:.1} ms")
    } else {
        format!("{ms:.3} ms")
    }
}
