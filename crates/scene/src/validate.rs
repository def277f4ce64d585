//! From the raw serde structs to a typed, validated [`Scene`].

use crate::occupancy::{self, OccupancyMap};
use crate::raw::{RawArm, RawObstacle, RawPoints, RawQuery, RawScene, RawWorkspace, Table};
use crate::{
    CloudObstacles, CloudSource, Goal, MAX_COORDINATE, MAX_POLYGON_VERTICES,
    MAX_TOTAL_POLYGON_VERTICES, OccupancyObstacles, Query, Scene, SceneError, Workspace,
};
use cspace_arm::{AngleConvention, ArmError, JointLimit, PlanarArm};
use cspace_collision::{Circle, Obstacle, PointCloud, Polygon, ShapeError};
use nalgebra::Point2;

/// Validation context: the file name, for every error.
pub(crate) struct Ctx<'a> {
    pub file: &'a str,
}

impl Ctx<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::invalid(self.file, field, message)
    }

    /// A length-like number: finite, `> 0` (or `≥ 0` when `zero_ok`), at most `MAX_COORDINATE`.
    fn length(
        &self,
        field: &str,
        value: f64,
        what: &str,
        zero_ok: bool,
    ) -> Result<f64, SceneError> {
        let ok_sign = if zero_ok { value >= 0.0 } else { value > 0.0 };
        if !value.is_finite() || !ok_sign || value > MAX_COORDINATE {
            let rule = if zero_ok { ">= 0" } else { "> 0" };
            return Err(self.err(
                field,
                format!(
                    "{what} {value:?} is not allowed: it must be a finite number {rule} and at most {MAX_COORDINATE:e} m"
                ),
            ));
        }
        Ok(value)
    }

    /// A coordinate: finite and within `±MAX_COORDINATE`.
    fn coordinate(&self, field: &str, value: f64) -> Result<f64, SceneError> {
        if !value.is_finite() || value.abs() > MAX_COORDINATE {
            return Err(self.err(
                field,
                format!(
                    "coordinate {value:?} is not allowed: coordinates must be finite numbers within ±{MAX_COORDINATE:e} m"
                ),
            ));
        }
        Ok(value)
    }

    /// A point given as `[x, y]`.
    fn point(&self, field: &str, v: &[f64]) -> Result<Point2<f64>, SceneError> {
        if v.len() != 2 {
            return Err(self.err(
                field,
                format!(
                    "{} is not a point: expected 2 numbers [x, y], got {}",
                    fmt_list(v),
                    v.len()
                ),
            ));
        }
        let x = self.coordinate(field, v[0])?;
        let y = self.coordinate(field, v[1])?;
        Ok(Point2::new(x, y))
    }
}

/// `[a, b, c]` with round-trip precision.
pub(crate) fn fmt_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

pub(crate) fn validate(raw: RawScene, ctx: &Ctx<'_>) -> Result<Scene, SceneError> {
    let Some(Table(mut raw_arm)) = raw.arm else {
        return Err(ctx.err(
            "arm",
            "missing: a scene needs an [arm] table with at least `base = [x, y]` and `links = [...]`",
        ));
    };
    let speed_limits = (raw_arm.max_velocity.take(), raw_arm.max_acceleration.take());
    let (arm, self_collision) = validate_arm(raw_arm, ctx)?;
    let max_velocity = joint_rates(ctx, "arm.max_velocity", speed_limits.0, arm.dof(), "rad/s")?;
    let max_acceleration = joint_rates(
        ctx,
        "arm.max_acceleration",
        speed_limits.1,
        arm.dof(),
        "rad/s²",
    )?;
    let workspace = validate_workspace(raw.workspace.map(|t| t.0), ctx)?;
    let total: usize = raw
        .obstacles
        .iter()
        .filter_map(|o| o.0.polygon.as_ref().map(Vec::len))
        .sum();
    if total > MAX_TOTAL_POLYGON_VERTICES {
        return Err(ctx.err(
            "obstacles",
            format!(
                "the polygons have {total} vertices in all, more than the {MAX_TOTAL_POLYGON_VERTICES} a scene may have"
            ),
        ));
    }
    let mut obstacles = Vec::with_capacity(raw.obstacles.len());
    let mut occupancy = Vec::new();
    let mut clouds = Vec::new();
    let mut total_points = 0usize;
    let mut pixels_left = crate::MAX_SCENE_MAP_PIXELS;
    for (i, o) in raw.obstacles.iter().enumerate() {
        if o.0.scan.is_some() || o.0.points.is_some() {
            let (cloud, source) = validate_cloud(i, &o.0, ctx, &mut total_points)?;
            clouds.push(CloudObstacles {
                source,
                obstacle: obstacles.len(),
                entry: i,
                point_radius: o.0.point_radius.unwrap_or(cloud.radius()),
                thin: o.0.thin,
                cloud: cloud.clone(),
            });
            obstacles.push(Obstacle::Points(cloud));
            continue;
        }
        if o.0.thin.is_some() {
            return Err(ctx.err(
                format!("obstacles[{i}].thin"),
                "goes with `scan` or `points` only: it merges a point set's nearby points",
            ));
        }
        match &o.0.occupancy {
            Some(reference) if o.0.circle.is_none() && o.0.polygon.is_none() => {
                let grid = validate_occupancy(
                    i,
                    reference,
                    o.0.unknown.as_deref(),
                    o.0.map.as_ref(),
                    pixels_left,
                    ctx,
                )?;
                pixels_left -= (grid.0.0.width as u64 * grid.0.0.height as u64).min(pixels_left);
                let start = obstacles.len();
                if start + grid.1.len() > crate::MAX_MAP_RECTANGLES {
                    return Err(ctx.err(
                        format!("obstacles[{i}].occupancy"),
                        format!(
                            "with this map the scene would have {} obstacles (each map rectangle counts as one), more than the {} allowed",
                            start + grid.1.len() + raw.obstacles.len() - i - 1,
                            crate::MAX_MAP_RECTANGLES
                        ),
                    ));
                }
                obstacles.extend(grid.1);
                occupancy.push(OccupancyObstacles {
                    reference: reference.clone(),
                    unknown_free: grid.0.1,
                    obstacles: start..obstacles.len(),
                    entry: i,
                    map: grid.0.0,
                    digest: String::new(),
                });
            }
            _ => obstacles.push(validate_obstacle(i, &o.0, ctx)?),
        }
    }
    for o in &mut occupancy {
        o.digest = crate::write::obstacles_digest(&obstacles[o.obstacles.clone()]);
    }
    let query = raw
        .query
        .map(|q| validate_query(q.0, &arm, ctx))
        .transpose()?;
    let name = match raw.name {
        Some(name) => name,
        None => default_name(ctx.file),
    };
    Ok(Scene {
        name,
        origin: ctx.file.to_owned(),
        arm,
        obstacles,
        occupancy,
        clouds,
        self_collision,
        workspace,
        query,
        max_velocity,
        max_acceleration,
    })
}

/// `arm.max_velocity` / `arm.max_acceleration`: one limit per joint, each finite and within
/// [`cspace_arm::JointRateLimits::MIN_LIMIT`] to `MAX_LIMIT` ([`cspace_arm::JointRateLimits::allows`]).
fn joint_rates(
    ctx: &Ctx<'_>,
    field: &str,
    values: Option<Vec<f64>>,
    dof: usize,
    unit: &str,
) -> Result<Option<Vec<f64>>, SceneError> {
    let Some(values) = values else {
        return Ok(None);
    };
    if values.len() != dof {
        return Err(ctx.err(
            field,
            format!(
                "{} values given for an arm of {dof} joints: give one limit per joint, in {unit}",
                values.len()
            ),
        ));
    }
    let (lo, hi) = (
        cspace_arm::JointRateLimits::MIN_LIMIT,
        cspace_arm::JointRateLimits::MAX_LIMIT,
    );
    for (j, &v) in values.iter().enumerate() {
        if !cspace_arm::JointRateLimits::allows(v) {
            return Err(ctx.err(
                format!("{field}[{j}]"),
                format!("limit {v:?} is not allowed: it must be a finite number from {lo:e} to {hi:e} {unit}"),
            ));
        }
    }
    Ok(Some(values))
}

/// An `occupancy = "map.yaml"` entry: the map read, whether unknown cells are free, and its
/// rectangle obstacles.
type Occupancy = ((OccupancyMap, bool), Vec<Obstacle>);

fn validate_occupancy(
    i: usize,
    reference: &str,
    unknown: Option<&str>,
    read: Option<&OccupancyMap>,
    pixels_left: u64,
    ctx: &Ctx<'_>,
) -> Result<Occupancy, SceneError> {
    let field = format!("obstacles[{i}].occupancy");
    let unknown_free = match unknown {
        None | Some("occupied") => false,
        Some("free") => true,
        Some(other) => {
            return Err(ctx.err(
                format!("obstacles[{i}].unknown"),
                format!(
                    "`{other}` is not allowed: unknown cells are \"occupied\" (the default: planning stays safe) or \"free\""
                ),
            ));
        }
    };
    if reference.trim().is_empty() {
        return Err(ctx.err(
            &field,
            "is empty: give the map's YAML file (ROS map_server format), relative to this scene file",
        ));
    }
    if let Some(map) = read {
        let obstacles = occupancy::obstacles(map, unknown_free, ctx.file, &field)?;
        return Ok(((map.clone(), unknown_free), obstacles));
    }
    let yaml = occupancy::resolve(std::path::Path::new(ctx.file), reference);
    if !yaml.is_file() {
        return Err(ctx.err(
            &field,
            format!(
                "the map file {} (`{reference}`, relative to this scene file) cannot be read: {}",
                yaml.display(),
                match std::fs::metadata(&yaml) {
                    Ok(m) => match crate::input::check(&m, u64::MAX) {
                        Err(e) => format!("it {e}"),
                        Ok(()) => "it is not a file".to_owned(),
                    },
                    Err(e) => e.to_string(),
                }
            ),
        ));
    }
    let map = occupancy::load_map_within(&yaml, pixels_left)?;
    let obstacles = occupancy::obstacles(&map, unknown_free, ctx.file, &field)?;
    Ok(((map, unknown_free), obstacles))
}

/// A `scan = "scan.yaml"` or `points = ...` entry: its point set and where it came from.
/// `total` counts the scene's points so far.
fn validate_cloud(
    i: usize,
    raw: &RawObstacle,
    ctx: &Ctx<'_>,
    total: &mut usize,
) -> Result<(PointCloud, CloudSource), SceneError> {
    let field = format!("obstacles[{i}]");
    let kind = if raw.scan.is_some() { "scan" } else { "points" };
    if raw.circle.is_some() || raw.polygon.is_some() || raw.occupancy.is_some() {
        return Err(ctx.err(
            &field,
            format!("gives `{kind}` beside `circle`, `polygon` or `occupancy`: each obstacle is exactly one of circle, polygon, occupancy, scan and points"),
        ));
    }
    if raw.scan.is_some() && raw.points.is_some() {
        return Err(ctx.err(
            &field,
            "gives both `scan` and `points`: each obstacle is exactly one of them",
        ));
    }
    if raw.unknown.is_some() {
        return Err(ctx.err(
            format!("{field}.unknown"),
            "goes with `occupancy = \"map.yaml\"` only: it says how an occupancy map's unknown cells count",
        ));
    }
    if raw.scan.is_none() && raw.pose.is_some() {
        return Err(ctx.err(
            format!("{field}.pose"),
            "goes with `scan = \"scan.yaml\"` only: it places the sensor; a point file's points are already in scene coordinates",
        ));
    }
    let radius = match raw.point_radius {
        Some(r) => ctx.length(&format!("{field}.point_radius"), r, "point radius", true)?,
        None => {
            return Err(ctx.err(
                format!("{field}.point_radius"),
                format!("missing: a `{kind}` entry needs `point_radius = r`, the radius in metres of the disc each point stands for (the sensor's noise or a safety distance; 0 allowed)"),
            ));
        }
    };
    let scene = std::path::Path::new(ctx.file);
    let file_field = format!("{field}.{kind}");
    // A data file's error names the file and its row; the scene entry that named it is added.
    let named_by = |mut e: SceneError| {
        e.message = format!("{} (read for {} {file_field})", e.message, ctx.file);
        e
    };
    let resolved = |reference: &str| {
        if reference.trim().is_empty() {
            return Err(ctx.err(
                &file_field,
                format!("is empty: give the {kind} file, relative to this scene file"),
            ));
        }
        let path = occupancy::resolve(scene, reference);
        if !path.is_file() {
            return Err(ctx.err(
                &file_field,
                format!(
                    "the file {} (`{reference}`, relative to this scene file) cannot be read: {}",
                    path.display(),
                    match std::fs::metadata(&path) {
                        Ok(_) => "it is not a file".to_owned(),
                        Err(e) => e.to_string(),
                    }
                ),
            ));
        }
        Ok(path)
    };
    let (points, source) = match (&raw.scan, &raw.points) {
        (Some(reference), _) => {
            let pfield = format!("{field}.pose");
            let pose = match &raw.pose {
                Some(p) if p.len() == 3 => {
                    ctx.coordinate(&pfield, p[0])?;
                    ctx.coordinate(&pfield, p[1])?;
                    if !p[2].is_finite() {
                        return Err(ctx.err(
                            &pfield,
                            format!("yaw {:?} is not allowed: a finite angle in radians", p[2]),
                        ));
                    }
                    [p[0], p[1], p[2]]
                }
                Some(p) => {
                    return Err(ctx.err(
                        &pfield,
                        format!("{} is not a pose: expected 3 numbers [x, y, yaw] (metres, metres, radians), got {}", fmt_list(p), p.len()),
                    ));
                }
                None => {
                    return Err(ctx.err(
                        &pfield,
                        "missing: a scan needs the sensor's pose in the scene, `pose = [x, y, yaw]`",
                    ));
                }
            };
            let path = resolved(reference)?;
            let scan = crate::cloud::load_scan(&path).map_err(named_by)?;
            let points = scan.points(pose);
            if let Some(p) = points
                .iter()
                .find(|p| p.x.abs() > MAX_COORDINATE || p.y.abs() > MAX_COORDINATE)
            {
                return Err(ctx.err(
                    &file_field,
                    format!("the scan {} seen from {} puts a point at [{:?}, {:?}], beyond ±{MAX_COORDINATE:e} m", path.display(), fmt_list(&pose), p.x, p.y),
                ));
            }
            (
                points,
                CloudSource::Scan {
                    reference: reference.clone(),
                    pose,
                },
            )
        }
        (None, Some(RawPoints::File(reference))) => {
            let path = resolved(reference)?;
            (
                crate::cloud::load_points(&path).map_err(named_by)?,
                CloudSource::File {
                    reference: reference.clone(),
                },
            )
        }
        (None, Some(RawPoints::Inline(list))) => {
            if list.len() > crate::MAX_POINTS {
                return Err(ctx.err(
                    &file_field,
                    format!(
                        "{} points is more than the {} a scene may hold",
                        list.len(),
                        crate::MAX_POINTS
                    ),
                ));
            }
            let points = list
                .iter()
                .enumerate()
                .map(|(k, v)| ctx.point(&format!("{file_field}[{k}]"), v))
                .collect::<Result<Vec<_>, _>>()?;
            (points, CloudSource::Inline)
        }
        (None, None) => {
            return Err(ctx.err(&field, "gives neither `scan` nor `points`"));
        }
    };
    *total += points.len();
    if *total > crate::MAX_POINTS {
        return Err(ctx.err(
            &file_field,
            format!(
                "with these {} points the scene would hold {} points, more than the {} allowed (MAX_POINTS)",
                points.len(),
                *total,
                crate::MAX_POINTS
            ),
        ));
    }
    let cloud = PointCloud::new(points, radius).map_err(|e| ctx.err(&file_field, e.to_string()))?;
    let cloud = match raw.thin {
        Some(cell) => {
            let tfield = format!("{field}.thin");
            let cell = ctx.length(&tfield, cell, "thinning cell", false)?;
            cloud
                .thinned(cell)
                .map_err(|e| ctx.err(&tfield, e.to_string()))?
        }
        None => cloud,
    };
    Ok((cloud, source))
}

/// The file stem of `origin`, or `"scene"`.
fn default_name(origin: &str) -> String {
    std::path::Path::new(origin)
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty())
        .unwrap_or("scene")
        .to_owned()
}

fn validate_arm(raw: RawArm, ctx: &Ctx<'_>) -> Result<(PlanarArm, bool), SceneError> {
    let base = match &raw.base {
        Some(b) => ctx.point("arm.base", b)?,
        None => {
            return Err(ctx.err(
                "arm.base",
                "missing: give the base point as `base = [x, y]`",
            ));
        }
    };
    let links = match raw.links {
        Some(l) if !l.is_empty() => l,
        Some(_) => {
            return Err(ctx.err(
                "arm.links",
                "an arm needs at least one link, got none: give `links = [length, ...]` in metres",
            ));
        }
        None => {
            return Err(ctx.err(
                "arm.links",
                "missing: give the link lengths as `links = [length, ...]` in metres",
            ));
        }
    };
    if links.len() > crate::MAX_LINKS {
        return Err(ctx.err(
            "arm.links",
            format!(
                "an arm may have at most {} links, got {}",
                crate::MAX_LINKS,
                links.len()
            ),
        ));
    }
    for (i, &l) in links.iter().enumerate() {
        ctx.length(&format!("arm.links[{i}]"), l, "link length", false)?;
    }
    let n = links.len();
    let radius = match raw.link_radius {
        Some(r) => ctx.length("arm.link_radius", r, "link radius", true)?,
        None => 0.0,
    };
    let convention = raw.angles.unwrap_or(AngleConvention::Relative);
    let arm_err = |field: &str, e: ArmError| ctx.err(field, e.to_string());
    let mut arm = PlanarArm::new(base, links)
        .map_err(|e| arm_err("arm", e))?
        .with_link_radius(radius)
        .map_err(|e| arm_err("arm.link_radius", e))?
        .with_convention(convention);
    if let Some(limits) = raw.limits {
        if limits.len() != n {
            return Err(ctx.err(
                "arm.limits",
                format!(
                    "{} limits given for an arm of {n} joints: give one [lo, hi] pair per joint (every joint is then limited)",
                    limits.len()
                ),
            ));
        }
        let mut typed = Vec::with_capacity(n);
        for (j, pair) in limits.iter().enumerate() {
            let field = format!("arm.limits[{j}]");
            if pair.len() != 2 {
                return Err(ctx.err(
                    &field,
                    format!(
                        "{} is not a limit: expected 2 numbers [lo, hi] in radians, got {}",
                        fmt_list(pair),
                        pair.len()
                    ),
                ));
            }
            let limit = JointLimit {
                lo: pair[0],
                hi: pair[1],
            };
            limit.validate().map_err(|rule| ctx.err(&field, rule))?;
            typed.push(Some(limit));
        }
        arm = arm
            .with_limits(typed)
            .map_err(|e| arm_err("arm.limits", e))?;
    }
    Ok((arm, raw.self_collision.unwrap_or(false)))
}

fn validate_workspace(raw: Option<RawWorkspace>, ctx: &Ctx<'_>) -> Result<Workspace, SceneError> {
    let default = Workspace::default();
    let Some(raw) = raw else {
        return Ok(default);
    };
    let min = match &raw.min {
        Some(v) => ctx.point("workspace.min", v)?,
        None => default.min,
    };
    let max = match &raw.max {
        Some(v) => ctx.point("workspace.max", v)?,
        None => default.max,
    };
    if min.x >= max.x || min.y >= max.y {
        return Err(ctx.err(
            "workspace.max",
            format!(
                "workspace max [{:?}, {:?}] must be above min [{:?}, {:?}] in both x and y",
                max.x, max.y, min.x, min.y
            ),
        ));
    }
    // A frame narrower than this cannot be drawn: pixel coordinates would overflow.
    let (w, h) = (max.x - min.x, max.y - min.y);
    let least = crate::MIN_WORKSPACE_EXTENT.max(w.max(h) * crate::MAX_WORKSPACE_ASPECT.recip());
    if w < least || h < least {
        return Err(ctx.err(
            "workspace.max",
            format!(
                "the workspace is {w:e} × {h:e} m: each side must be at least {:e} m and at least 1/{:e} of the other side, or the figures cannot be drawn",
                crate::MIN_WORKSPACE_EXTENT,
                crate::MAX_WORKSPACE_ASPECT
            ),
        ));
    }
    Ok(Workspace { min, max })
}

fn validate_obstacle(i: usize, raw: &RawObstacle, ctx: &Ctx<'_>) -> Result<Obstacle, SceneError> {
    let field = format!("obstacles[{i}]");
    let given = [
        raw.circle.is_some(),
        raw.polygon.is_some(),
        raw.occupancy.is_some(),
    ];
    if raw.occupancy.is_some() && given.iter().filter(|&&g| g).count() > 1 {
        return Err(ctx.err(
            &field,
            "gives `occupancy` beside `circle` or `polygon`: each obstacle is exactly one of circle, polygon and occupancy",
        ));
    }
    if raw.unknown.is_some() {
        return Err(ctx.err(
            format!("{field}.unknown"),
            "goes with `occupancy = \"map.yaml\"` only: it says how an occupancy map's unknown cells count",
        ));
    }
    if raw.pose.is_some() {
        return Err(ctx.err(
            format!("{field}.pose"),
            "goes with `scan = \"scan.yaml\"` only: it places the sensor",
        ));
    }
    if raw.point_radius.is_some() {
        return Err(ctx.err(
            format!("{field}.point_radius"),
            "goes with `scan` or `points` only: it is the radius of each point's disc",
        ));
    }
    match (&raw.circle, &raw.polygon) {
        (Some(_), Some(_)) => Err(ctx.err(
            &field,
            "gives both `circle` and `polygon`: each obstacle is exactly one of them",
        )),
        (None, None) => Err(ctx.err(
            &field,
            "is empty: give `circle = { center = [x, y], radius = r }`, `polygon = [[x, y], ...]`, `occupancy = \"map.yaml\"`, `scan = \"scan.yaml\"` or `points = \"cloud.npy\"`",
        )),
        (Some(Table(c)), None) => {
            let center = match &c.center {
                Some(v) => ctx.point(&format!("{field}.circle.center"), v)?,
                None => {
                    return Err(ctx.err(
                        format!("{field}.circle.center"),
                        "missing: give the centre as `center = [x, y]`",
                    ));
                }
            };
            let radius = match c.radius {
                Some(r) => ctx.length(&format!("{field}.circle.radius"), r, "circle radius", false)?,
                None => {
                    return Err(ctx.err(
                        format!("{field}.circle.radius"),
                        "missing: give the radius as `radius = r` (metres, > 0)",
                    ));
                }
            };
            Circle::new(center, radius)
                .map(Obstacle::Circle)
                .map_err(|e| ctx.err(format!("{field}.circle"), e.to_string()))
        }
        (None, Some(vertices)) => {
            let pfield = format!("{field}.polygon");
            if vertices.len() < 3 {
                return Err(ctx.err(
                    &pfield,
                    format!(
                        "a polygon needs at least 3 vertices [[x, y], ...], got {}",
                        vertices.len()
                    ),
                ));
            }
            if vertices.len() > MAX_POLYGON_VERTICES {
                return Err(ctx.err(
                    &pfield,
                    format!(
                        "a polygon may have at most {MAX_POLYGON_VERTICES} vertices, got {}: split it into several polygons",
                        vertices.len()
                    ),
                ));
            }
            let points = vertices
                .iter()
                .enumerate()
                .map(|(k, v)| ctx.point(&format!("{pfield}[{k}]"), v))
                .collect::<Result<Vec<_>, _>>()?;
            for a in 0..points.len() {
                for b in a + 1..points.len() {
                    if points[a] == points[b] {
                        return Err(ctx.err(
                            &pfield,
                            format!(
                                "vertices {a} and {b} are the same point [{:?}, {:?}]: every vertex must be distinct",
                                points[a].x, points[a].y
                            ),
                        ));
                    }
                }
            }
            Polygon::new(points)
                .map(Obstacle::Polygon)
                .map_err(|e| {
                    let rule = match e {
                        ShapeError::ZeroArea => {
                            "the polygon has zero area (are its vertices collinear?): a polygon must enclose an area".to_owned()
                        }
                        ShapeError::SelfIntersecting { first, second } => format!(
                            "edges {first} and {second} touch or cross (a self-intersecting polygon, like a bow-tie): a polygon must be simple"
                        ),
                        other => other.to_string(),
                    };
                    ctx.err(&pfield, rule)
                })
        }
    }
}

/// Checks that `q` is a configuration of `arm`: one finite angle per joint, within the joint's
/// limits where it has some.
pub(crate) fn check_configuration(
    arm: &PlanarArm,
    field: &str,
    q: &[f64],
    ctx: &Ctx<'_>,
) -> Result<(), SceneError> {
    if q.len() != arm.dof() {
        return Err(ctx.err(
            field,
            format!(
                "{} has {} angles, the arm has {} joints: give one angle (radians) per joint",
                fmt_list(q),
                q.len(),
                arm.dof()
            ),
        ));
    }
    for (j, (&a, limit)) in q.iter().zip(arm.limits()).enumerate() {
        if !a.is_finite() {
            return Err(ctx.err(
                format!("{field}[{j}]"),
                format!("angle {a:?} is not allowed: angles must be finite numbers (radians)"),
            ));
        }
        if let Some(l) = limit
            && (a < l.lo || a > l.hi)
        {
            return Err(ctx.err(
                format!("{field}[{j}]"),
                format!(
                    "angle {a:?} is outside joint {j}'s limits [{:?}, {:?}]",
                    l.lo, l.hi
                ),
            ));
        }
    }
    Ok(())
}

/// The end-effector distances from the base an arm can reach: `[inner, outer]`.
pub(crate) fn reach_annulus(arm: &PlanarArm) -> (f64, f64) {
    let total = arm.reach();
    let longest = arm.links().iter().copied().fold(0.0, f64::max);
    ((2.0 * longest - total).max(0.0), total)
}

fn validate_query(raw: RawQuery, arm: &PlanarArm, ctx: &Ctx<'_>) -> Result<Query, SceneError> {
    let Some(start) = raw.start else {
        return Err(ctx.err(
            "query.start",
            "missing: a query needs `start = [angles...]`, one angle (radians) per joint",
        ));
    };
    check_configuration(arm, "query.start", &start, ctx)?;
    let goal = match (raw.goal, raw.goal_point) {
        (Some(_), Some(_)) => {
            return Err(ctx.err(
                "query",
                "gives both `goal` and `goal_point`: give exactly one (a configuration or an end-effector point)",
            ));
        }
        (None, None) => {
            return Err(ctx.err(
                "query.goal",
                "missing: give `goal = [angles...]` or `goal_point = [x, y]`",
            ));
        }
        (Some(goal), None) => {
            check_configuration(arm, "query.goal", &goal, ctx)?;
            Goal::Config(goal)
        }
        (None, Some(p)) => {
            let p = ctx.point("query.goal_point", &p)?;
            let d = (p - arm.base()).norm();
            let (inner, outer) = reach_annulus(arm);
            let tol = 1e-9 * outer.max(1.0);
            if d > outer + tol || d < inner - tol {
                return Err(ctx.err(
                    "query.goal_point",
                    format!(
                        "point [{:?}, {:?}] is out of reach: it is {d:.6} m from the base, the end effector reaches from {inner:.6} m to {outer:.6} m",
                        p.x, p.y
                    ),
                ));
            }
            Goal::point(p)
        }
    };
    Ok(Query { start, goal })
}
