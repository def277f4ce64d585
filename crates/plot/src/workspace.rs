//! The workspace figure: obstacles, the arm at one configuration, optionally the collision-tree
//! circles.

use crate::draw::{
    ArmStyle, View, draw_arm, draw_border, fill_disc, fill_obstacles, link_width, outline_disc,
    world_chart,
};
use crate::draw::{Plot, draw_x};
use crate::layout::{
    LABEL_SIZE, Mark, Panel, PlotFrame, draw_err, draw_legend, draw_title, font, layout,
    legend_rows,
};
use crate::{Figure, PlotError, WorkspaceRect, palette};
use cspace_collision::{CircleTree, CollisionChecker, Exact, Obstacle, TreeCircle, World};
use nalgebra::Point2;
use plotters::coord::Shift;
use plotters::drawing::DrawingArea;
use plotters::element::Text;
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBAColor, ShapeStyle};

/// The circle-tree circles to overlay on the arm: those of every link at one tree depth.
#[derive(Clone, Debug, PartialEq)]
pub struct CircleOverlay {
    /// The tree level the circles were taken at (1 = the root circles), for the legend.
    pub depth: u32,
    /// The circles; those with `hit` are highlighted.
    pub circles: Vec<TreeCircle>,
}

impl CircleOverlay {
    /// The circles of level `depth` (1 = the root, `2^(depth-1)` per link) of every link's tree
    /// with the arm of `tree`'s world at `q` (clamped into `1..=tree.depth()`).
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, CircleTree, Obstacle, World};
    /// use cspace_plot::CircleOverlay;
    /// use nalgebra::Point2;
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
    /// let disc = Circle::new(Point2::new(1.9, 0.2), 0.1)?;
    /// let tree = CircleTree::new(World::new(arm, vec![Obstacle::Circle(disc)]), 4)?;
    /// let overlay = CircleOverlay::from_tree(&tree, &[0.0, 0.0], 3);
    /// assert_eq!(overlay.circles.len(), 8); // 4 per link
    /// assert!(overlay.circles.iter().any(|c| c.hit));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_tree(tree: &CircleTree, q: &[f64], depth: u32) -> Self {
        let depth = depth.clamp(1, tree.depth());
        let circles = tree
            .world()
            .arm()
            .link_poses(q)
            .flat_map(|l| tree.circles(l.start, l.end, depth))
            .collect();
        Self { depth, circles }
    }
}

/// Formats a configuration for a title: `(0.30, 1.57)`.
pub(crate) fn format_q(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|v| format!("{v:.2}")).collect();
    format!("({})", parts.join(", "))
}

/// Where an obstacle's number is written: a disc's centre, the mean of a polygon's vertices.
///
/// # Example
/// ```
/// use cspace_collision::{Circle, Obstacle};
/// use cspace_plot::obstacle_label_point;
/// use nalgebra::Point2;
/// let disc = Obstacle::Circle(Circle::new(Point2::new(0.3, 0.4), 0.1)?);
/// assert_eq!(obstacle_label_point(&disc), Point2::new(0.3, 0.4));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn obstacle_label_point(o: &Obstacle) -> Point2<f64> {
    match o {
        Obstacle::Circle(c) => c.center,
        Obstacle::Polygon(p) => {
            let n = p.vertices().len().max(1) as f64;
            let s = p
                .vertices()
                .iter()
                .fold(nalgebra::Vector2::zeros(), |s, v| s + v.coords);
            Point2::from(s / n)
        }
        Obstacle::Points(p) => {
            let n = p.len().max(1) as f64;
            let s = p
                .points()
                .iter()
                .fold(nalgebra::Vector2::zeros(), |s, v| s + v.coords);
            Point2::from(s / n)
        }
    }
}

/// Which checker decides the links a figure draws red: the exact back end (the true geometry)
/// unless the figure was told another with `colliding_by`. The one mechanism behind
/// [`WorkspaceFigure::colliding_by`], [`WorkspacePathFigure::colliding_by`](crate::WorkspacePathFigure::colliding_by)
/// and the study's arm figure, so a figure drawn for a chosen back end is that back end's answer.
#[derive(Clone, Copy, Default)]
pub(crate) struct CollidingBy<'a>(Option<&'a dyn CollisionChecker>);

impl std::fmt::Debug for CollidingBy<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CollidingBy({})", self.name())
    }
}

impl<'a> CollidingBy<'a> {
    /// Links judged by `checker`.
    pub fn checker(checker: &'a dyn CollisionChecker) -> Self {
        Self(Some(checker))
    }

    /// The checker's display name (`"exact"` by default), for legends.
    pub fn name(&self) -> &'static str {
        self.0.map_or("exact", |c| c.name())
    }

    /// Whether the verdicts are those of the true geometry (the exact back end, or a checker
    /// that says its verdicts are exact): legends and titles then need not name the checker.
    pub fn is_exact(&self) -> bool {
        self.0
            .is_none_or(|c| c.verdicts() == cspace_collision::Verdicts::Exact)
    }

    /// The legend entry of a red link: "colliding link", naming a checker that is not exact.
    pub fn legend(&self) -> String {
        if self.is_exact() {
            "colliding link".to_string()
        } else {
            format!("colliding link ({})", self.name())
        }
    }

    /// Runs `f` with the checker over `world` (the exact back end built for it when none was
    /// given, once per call, so callers judge many configurations inside one `f`).
    pub fn with<R>(&self, world: &World, f: impl FnOnce(&dyn CollisionChecker) -> R) -> R {
        match self.0 {
            Some(c) => f(c),
            None => f(&Exact::new(world.clone())),
        }
    }
}

/// One flag per link of `world`'s arm: whether `checker` finds that link in contact at `q`
/// (with an obstacle or, self-collision on, another link).
pub fn colliding_links(checker: &dyn CollisionChecker, world: &World, q: &[f64]) -> Vec<bool> {
    let mut colliding = vec![false; world.arm().dof()];
    for c in checker.report(q).contacts {
        if let Some(flag) = colliding.get_mut(c.link) {
            *flag = true;
        }
    }
    colliding
}

/// What both workspace figures may add to the obstacles and the arm, as the explorer's
/// workspace pane shows them: the arm's reach, the obstacles' numbers, the tree circles and
/// a goal point.
#[derive(Clone, Debug, Default)]
pub(crate) struct WorkspaceExtras {
    pub overlay: Option<CircleOverlay>,
    pub goal_point: Option<Point2<f64>>,
    pub numbers: bool,
    pub reach: bool,
}

impl WorkspaceExtras {
    /// The legend entries of what is shown.
    pub fn legend(&self, entries: &mut Vec<(String, Mark)>) {
        if self.reach {
            entries.push(("arm's reach".to_string(), Mark::Ring(palette::REACH)));
        }
        if let Some(o) = &self.overlay {
            entries.push((
                format!("tree circle (depth {})", o.depth),
                Mark::Ring(palette::TREE_CIRCLE),
            ));
            entries.push(("hit circle".to_string(), Mark::Ring(palette::TREE_HIT)));
        }
        if self.goal_point.is_some() {
            entries.push(("goal point".to_string(), Mark::Cross(palette::GOAL)));
        }
    }

    /// What goes right over the obstacles: the reach circle and the numbers.
    pub fn draw_over_obstacles<DB: DrawingBackend>(
        &self,
        plot: &Plot<DB>,
        world: &World,
    ) -> Result<(), PlotError> {
        let Some(view) = View::of(plot) else {
            return Ok(());
        };
        if self.reach {
            let arm = world.arm();
            let ring = ShapeStyle::from(&palette::REACH).stroke_width(1);
            outline_disc(plot, &view, arm.base(), arm.reach(), ring)?;
        }
        if self.numbers {
            let style = font(LABEL_SIZE)
                .color(&palette::BACKGROUND)
                .pos(Pos::new(HPos::Center, VPos::Center));
            for (i, o) in world.obstacles().iter().enumerate() {
                let p = obstacle_label_point(o);
                if view.contains(p) {
                    // Numbered from 1, as the explorer's messages name them.
                    plot.draw(&Text::new(format!("{}", i + 1), (p.x, p.y), style.clone()))
                        .map_err(draw_err)?;
                }
            }
        }
        Ok(())
    }

    /// The tree circles (under the arm).
    pub fn draw_circles<DB: DrawingBackend>(&self, plot: &Plot<DB>) -> Result<(), PlotError> {
        let (Some(overlay), Some(view)) = (&self.overlay, View::of(plot)) else {
            return Ok(());
        };
        // Faint circles first, hit circles over them.
        for hit in [false, true] {
            for c in overlay.circles.iter().filter(|c| c.hit == hit) {
                let color = if hit {
                    palette::TREE_HIT
                } else {
                    palette::TREE_CIRCLE
                };
                if hit {
                    fill_disc(plot, &view, c.center, c.radius, color.mix(0.25).filled())?;
                }
                let ring = ShapeStyle::from(&color).stroke_width(if hit { 2 } else { 1 });
                outline_disc(plot, &view, c.center, c.radius, ring)?;
            }
        }
        Ok(())
    }

    /// The goal point (over the arm).
    pub fn draw_goal<DB: DrawingBackend>(&self, plot: &Plot<DB>) -> Result<(), PlotError> {
        match self.goal_point {
            Some(g) => draw_x(plot, g, 8, palette::GOAL),
            None => Ok(()),
        }
    }
}

/// Checks a goal point: both coordinates finite.
pub(crate) fn check_point(p: Point2<f64>) -> Result<Point2<f64>, PlotError> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(p)
    } else {
        Err(PlotError::Invalid(format!(
            "a goal point needs finite coordinates, got ({}, {})",
            p.x, p.y
        )))
    }
}

/// The workspace: obstacles filled, the arm at configuration `q` with each link in its own
/// colour and colliding links red (by the exact back end, or the checker given to
/// [`colliding_by`](Self::colliding_by)), joints and the end effector marked; optionally the
/// collision-tree circles, hit circles highlighted. Equal aspect ratio.
#[derive(Clone, Debug)]
pub struct WorkspaceFigure<'a> {
    world: &'a World,
    rect: WorkspaceRect,
    q: Vec<f64>,
    colliding: Vec<bool>,
    by: CollidingBy<'a>,
    extras: WorkspaceExtras,
    title: Option<String>,
}

impl<'a> WorkspaceFigure<'a> {
    /// The figure of `world` inside `rect` with the arm at `q` (one finite angle per joint).
    pub fn new(world: &'a World, rect: WorkspaceRect, q: &[f64]) -> Result<Self, PlotError> {
        world.check_configuration(q)?;
        let by = CollidingBy::default();
        let colliding = by.with(world, |c| colliding_links(c, world, q));
        Ok(Self {
            world,
            rect,
            q: q.to_vec(),
            colliding,
            by,
            extras: WorkspaceExtras::default(),
            title: None,
        })
    }

    /// The same figure with the links `checker` finds in contact drawn red, instead of those
    /// the exact back end finds: the figure of a map or plan made with `checker` (say the
    /// circle tree, whose margin reports contacts a little before the true geometry does) is
    /// then that checker's answer. The legend and title name a checker whose verdicts are not
    /// exact. `checker` should be over this figure's world.
    ///
    /// # Example
    /// A disc 0.2 m above a straight 1 m link: free, but inside the margin of a tree of depth 1
    /// (one circle of radius 0.5 m around the link).
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, CircleTree, Obstacle, World};
    /// use cspace_plot::{WorkspaceFigure, WorkspaceRect};
    /// use nalgebra::Point2;
    ///
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0])?;
    /// let disc = Circle::new(Point2::new(0.5, 0.25), 0.05)?;
    /// let world = World::new(arm, vec![Obstacle::Circle(disc)]);
    /// let rect = WorkspaceRect::new(Point2::new(-1.5, -1.5), Point2::new(1.5, 1.5))?;
    /// let figure = WorkspaceFigure::new(&world, rect, &[0.0])?;
    /// assert_eq!(figure.colliding_links(), &[false]); // exact
    /// let tree = CircleTree::new(world.clone(), 1)?;
    /// assert_eq!(figure.colliding_by(&tree).colliding_links(), &[true]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn colliding_by(mut self, checker: &'a dyn CollisionChecker) -> Self {
        self.by = CollidingBy::checker(checker);
        self.colliding = colliding_links(checker, self.world, &self.q);
        self
    }

    /// The same figure with the collision-tree circles drawn.
    pub fn with_circles(mut self, overlay: CircleOverlay) -> Self {
        self.extras.overlay = Some(overlay);
        self
    }

    /// The same figure with an end-effector goal point marked by an X (in the goal's colour).
    /// Fails unless both coordinates are finite.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::World;
    /// use cspace_plot::{WorkspaceFigure, WorkspaceRect, palette, render_rgb};
    /// use nalgebra::Point2;
    ///
    /// let world = World::new(PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?, vec![]);
    /// let rect = WorkspaceRect::new(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0))?;
    /// let goal = Point2::new(0.2, 0.8);
    /// let figure = WorkspaceFigure::new(&world, rect, &[0.0, 0.0])?.with_goal_point(goal)?;
    /// let image = render_rgb(&figure, 400, 400)?;
    /// let (x, y) = figure.frame(400, 400)?.to_pixel(goal);
    /// assert_eq!(image.get_pixel(x as u32, y as u32).0, palette::rgb(palette::GOAL));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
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

    /// Which links collide (by the exact back end, or the checker given to
    /// [`colliding_by`](Self::colliding_by)), one flag per link: those drawn red.
    pub fn colliding_links(&self) -> &[bool] {
        &self.colliding
    }

    fn legend(&self) -> Vec<(String, Mark)> {
        let n = self.world.arm().dof();
        let mut entries = vec![("obstacle".to_string(), Mark::Fill(palette::OBSTACLE))];
        for i in 0..n {
            entries.push((
                format!("link {}", i + 1),
                Mark::Line(palette::link_color(i)),
            ));
        }
        if self.colliding.iter().any(|&c| c) {
            entries.push((self.by.legend(), Mark::Line(palette::COLLIDING)));
        }
        entries.push(("joint".to_string(), Mark::Dot(palette::JOINT)));
        entries.push(("end effector".to_string(), Mark::Dot(palette::END_EFFECTOR)));
        self.extras.legend(&mut entries);
        entries
    }

    fn title(&self) -> String {
        if let Some(t) = &self.title {
            return t.clone();
        }
        let hits: Vec<String> = self
            .colliding
            .iter()
            .enumerate()
            .filter(|(_, c)| **c)
            .map(|(i, _)| (i + 1).to_string())
            .collect();
        let state = if hits.is_empty() {
            "free".to_string()
        } else if hits.len() == 1 {
            format!("link {} collides", hits[0])
        } else {
            format!("links {} collide", hits.join(", "))
        };
        let state = if hits.is_empty() || self.by.is_exact() {
            state
        } else {
            format!("{state} (by the {})", self.by.name())
        };
        format!("Workspace at θ = {} rad: {state}", format_q(&self.q))
    }

    /// Where the plot of this figure lies on a `width × height` canvas: the map from world
    /// coordinates to pixels.
    pub fn frame(&self, width: u32, height: u32) -> Result<PlotFrame, PlotError> {
        self.frame_in(Panel::full(width, height))
    }

    /// Where the plot lies within `panel`.
    pub fn frame_in(&self, panel: Panel) -> Result<PlotFrame, PlotError> {
        world_frame(panel, &self.rect, &self.legend())
    }
}

impl Figure for WorkspaceFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: Panel,
    ) -> Result<(), PlotError> {
        let frame = self.frame_in(panel)?;
        draw_title(root, panel, &self.title())?;
        let chart = world_chart(root, &frame, &self.rect)?;
        let plot = chart.plotting_area();
        fill_obstacles(plot, self.world.obstacles(), palette::OBSTACLE)?;
        self.extras.draw_over_obstacles(plot, self.world)?;
        self.extras.draw_circles(plot)?;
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
                width: link_width(self.world.arm(), &frame),
                markers: true,
            },
        )?;
        self.extras.draw_goal(plot)?;
        draw_border(root, &frame)?;
        draw_legend(root, panel, &self.legend())
    }
}

/// The frame of a figure over the workspace rectangle `rect` inside `panel` (equal aspect),
/// below its title and above `legend`.
pub fn world_frame(
    panel: Panel,
    rect: &WorkspaceRect,
    legend: &[(String, Mark)],
) -> Result<PlotFrame, PlotError> {
    let rows = legend_rows(panel, legend)?;
    Ok(layout(
        panel,
        (rect.min.x, rect.max.x),
        (rect.min.y, rect.max.y),
        true,
        rows,
    ))
}
