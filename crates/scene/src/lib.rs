//! `cspace-scene` owns the scene files: a planar arm, its obstacles, the plotting frame and an
//! optional query, read from TOML (or JSON, by extension), validated, and written back.
//!
//! It builds on `cspace-arm` and `cspace-collision` and is used only above them (the CLI and the
//! explorer); the map, planning and plotting crates never read files themselves.
//!
//! # The format
//! All lengths in metres, angles in radians. Every table denies unknown fields, and tables must
//! be tables (serde's positional array form, `circle = [[0, 0], 1]`, is refused). Integers are
//! read as numbers (`base = [0, 1]` is fine).
//! ```toml
//! name = "seed"                 # optional, default: the file name without extension
//! [arm]
//! base = [0.5, 0.5]             # required
//! links = [0.25, 0.25]          # required, at least one, each > 0
//! link_radius = 0.0             # optional, default 0 (segments); > 0 makes capsules
//! angles = "absolute"           # optional, "relative" (default) or "absolute"
//! # limits = [[-3.0, 3.0], [-2.5, 2.5]]  # optional: one [lo, hi] per joint, all joints limited
//! self_collision = false        # optional, default false
//! max_velocity = [1.0, 1.5]     # optional, rad/s per joint, default 1 (trajectories)
//! max_acceleration = [2.0, 2.0] # optional, rad/s² per joint, default 2 (trajectories)
//! [workspace]                   # optional, default min [0,0] max [1,1]; the plotting frame
//! min = [0.0, 0.0]
//! max = [1.0, 1.0]
//! [[obstacles]]                 # any number, each one of circle / polygon / occupancy / scan / points
//! circle = { center = [0.1913, 0.6968], radius = 0.0940 }
//! [[obstacles]]
//! polygon = [[0.70, 0.05], [0.95, 0.05], [0.82, 0.25]]
//! # [[obstacles]]
//! # occupancy = "lab.yaml"      # a ROS map_server occupancy grid, relative to this file
//! # unknown = "free"            # optional: unknown cells are "occupied" (default) or "free"
//! # [[obstacles]]
//! # scan = "scan.yaml"          # a sensor_msgs/LaserScan as `ros2 topic echo --once` prints it
//! # pose = [0.3, 0.2, 0.0]      # the sensor's pose: x, y, yaw
//! # point_radius = 0.01         # every point a disc of this radius (required, >= 0)
//! # [[obstacles]]
//! # points = "cloud.npy"        # NumPy (N, 2) float32/float64, or "cloud.csv", or [[x, y], ...]
//! # point_radius = 0.0
//! # thin = 0.02                 # optional, scan or points: merge the points of each 2 cm cell
//! [query]                       # optional
//! start = [1.5707963267948966, 1.5707963267948966]
//! goal = [3.141592653589793, 3.141592653589793]
//! # goal_point = [0.2, 0.3]     # or an end-effector goal instead of `goal`
//! ```
//!
//! # The rules
//! - Every number is finite (TOML's `nan` and `inf` are refused). Coordinates lie within
//!   ±[`MAX_COORDINATE`] (10⁶ m); lengths and radii are at most that too.
//! - Link lengths and circle radii are `> 0`; the link radius is `≥ 0`.
//! - Points (`base`, `center`, polygon vertices, `workspace.min/max`, `goal_point`) are
//!   exactly 2 numbers.
//! - Polygons: at least 3 and at most [`MAX_POLYGON_VERTICES`] vertices (and
//!   [`MAX_TOTAL_POLYGON_VERTICES`] in the whole scene), all distinct, a non-zero area, no two edges touching or
//!   crossing except neighbours at their shared vertex (no bow-ties). Either orientation.
//! - Limits: one `[lo, hi]` pair per joint (a partly limited arm is not expressible in files),
//!   each obeying [`cspace_arm::JointLimit::validate`]: `lo < hi`, both within ±4π, and
//!   `hi − lo ≤ 2π`.
//! - Trajectory limits (`max_velocity`, `max_acceleration`): one per joint, each finite and
//!   from 10⁻⁶ to 10⁶ ([`cspace_arm::JointRateLimits::MIN_LIMIT`], `MAX_LIMIT`); the defaults
//!   are [`cspace_arm::JointRateLimits::DEFAULT_MAX_VELOCITY`] and `DEFAULT_MAX_ACCELERATION`.
//! - Workspace: `min < max` in both x and y, each side at least [`MIN_WORKSPACE_EXTENT`] and at
//!   least 1/[`MAX_WORKSPACE_ASPECT`] of the other.
//! - Arm: at most [`MAX_LINKS`] links.
//! - Occupancy maps: the YAML file in ROS `map_server`'s format (`image`, `resolution`,
//!   `origin = [x, y, yaw]`, `occupied_thresh`, `free_thresh`, `negate`; see [`load_map`] for
//!   the rules), its path relative to the scene file and the image's relative to the YAML
//!   file. The occupied cells (and the unknown ones unless `unknown = "free"`) become rectangle
//!   polygons, runs of cells merged ([`OccupancyMap::rectangles`]): their union is exactly
//!   those cells. They take the place of the entry in [`Scene::obstacles`] (so obstacle
//!   indices count rectangles); [`Scene::occupancy`] says which. At most [`MAX_MAP_PIXELS`]
//!   pixels and [`MAX_MAP_RECTANGLES`] rectangles per map.
//! - Scans and point files (see [`load_scan`], [`load_points`]): the file relative to the scene
//!   file; `point_radius` required (`≥ 0`), `pose = [x, y, yaw]` with a scan only; the points
//!   finite within ±[`MAX_COORDINATE`], at most [`MAX_POINTS`] in the scene; files at most
//!   [`MAX_SCAN_YAML_BYTES`] / [`MAX_POINTS_FILE_BYTES`], checked from the metadata. Each entry
//!   is one obstacle, an [`Obstacle::Points`]. `thin = cell` (optional, `> 0` metres) merges the
//!   points of each `cell`-metre grid cell into one point whose disc covers every disc it
//!   replaces ([`PointCloud::thinned`](cspace_collision::PointCloud::thinned)): answers stay
//!   conservative (no contact is lost, clearances only shrink, so certified motions stay
//!   certified), the discs reach at most `cell·√2` farther out, and a dense scan becomes at
//!   most one point per cell;
//!   [`Scene::clouds`] says where it came from.
//! - Query: `start` required; exactly one of `goal` (a configuration) and `goal_point` (an
//!   end-effector point). Configurations have one finite angle per joint, inside the joint's
//!   limits where it has some; a goal point must lie in the arm's reach annulus (joint limits
//!   and obstacles ignored). Whether start and goal are collision-free is not a file rule (a
//!   scene being edited may have them in collision): ask [`Scene::check_query_free`].
//!
//! # Example
//! ```
//! use cspace_scene::{Goal, Scene};
//! let scene = Scene::from_toml_str(
//!     "[arm]\nbase = [0.0, 0.0]\nlinks = [1.0, 0.5]\n\
//!      [[obstacles]]\ncircle = { center = [1.0, 1.0], radius = 0.2 }\n\
//!      [query]\nstart = [0.0, 0.0]\ngoal_point = [0.0, 1.2]\n",
//!     "demo.toml",
//! )?;
//! assert_eq!(scene.name, "demo");
//! assert_eq!(scene.arm.dof(), 2);
//! assert!(matches!(scene.query.as_ref().map(|q| &q.goal), Some(Goal::Point { .. })));
//!
//! let bad = Scene::from_toml_str("[arm]\nbase = [0, 0]\nlinks = [1.0, -2.0]\n", "bad.toml");
//! let err = bad.unwrap_err();
//! assert_eq!(err.field, "arm.links[1]");
//! assert!(err.to_string().starts_with("bad.toml: arm.links[1]: link length -2.0 is not allowed"));
//! # Ok::<(), cspace_scene::SceneError>(())
//! ```

mod cloud;
mod error;
mod input;
mod occupancy;
mod raw;
mod spec;
mod validate;
mod write;

pub use cloud::{
    LaserScan, MAX_POINTS, MAX_POINTS_FILE_BYTES, MAX_SCAN_YAML_BYTES, load_points, load_scan,
    parse_csv, parse_npy, parse_scan,
};
pub use error::{ErrorKind, Location, SceneError};
pub use input::{InputFileError, read_input_file};
pub use occupancy::{
    Cell, CellRect, MAX_MAP_IMAGE_BYTES, MAX_MAP_PIXELS, MAX_MAP_RECTANGLES, MAX_MAP_YAML_BYTES,
    MAX_MAP_YAML_DEPTH, MAX_SCENE_MAP_PIXELS, OccupancyMap, load_map,
};
pub use spec::{ArmSpec, ObstacleSpec, QuerySpec, SceneSpec};

use cspace_arm::{JointRateLimits, PlanarArm};
use cspace_collision::{CollisionChecker, Exact, Obstacle, World};
use nalgebra::Point2;
use std::path::Path;

/// The largest coordinate, length or radius a scene may hold, in metres. Anything larger is
/// refused as a typo or a generator bug: geometry at 10⁶ m with millimetre features already
/// loses most of an `f64`'s precision in squared distances.
pub const MAX_COORDINATE: f64 = 1e6;

/// The most vertices one polygon may have. Splitting a non-convex polygon into convex parts costs
/// up to cubic time in its vertex count (a 512-vertex star takes ~30 ms, 2000 vertices ~2 s),
/// so larger outlines are refused: split them into several polygons.
pub const MAX_POLYGON_VERTICES: usize = 512;

/// The most polygon vertices a scene may have in all, which bounds the load time of a generated
/// scene (obstacle count itself is not limited: 10 000 discs load in well under a second).
pub const MAX_TOTAL_POLYGON_VERTICES: usize = 100_000;

/// The most links an arm may have. Self-collision checks every pair of non-adjacent links and
/// every map computes the arm's pose at every cell, so time grows with the square of the link
/// count: 64 links keep a 512² map with self-collision within seconds.
pub const MAX_LINKS: usize = 64;

/// The smallest side of the workspace (the plotting frame), in metres: a narrower frame cannot
/// be drawn (its pixel coordinates would overflow).
pub const MIN_WORKSPACE_EXTENT: f64 = 1e-6;

/// The largest ratio of the workspace's longer side to its shorter one.
pub const MAX_WORKSPACE_ASPECT: f64 = 1e6;

/// The most obstacles a scene may have, counted while the file is read (10 000 discs load in
/// well under a second).
pub const MAX_OBSTACLES: usize = 100_000;

/// The largest JSON scene file [`Scene::load`] reads, in bytes (16 MiB; [`MAX_OBSTACLES`] discs
/// take about 6 MB). Reading takes about 10 times the file's size in memory.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// The largest TOML scene file [`Scene::load`] reads, in bytes (8 MiB; [`MAX_OBSTACLES`] discs
/// as `[[obstacles]]` tables take about 7 MB). TOML is parsed into a document tree first, which
/// takes about 60 times the file's size in memory, hence the lower limit.
pub const MAX_TOML_BYTES: u64 = 8 * 1024 * 1024;

/// The plotting frame of a scene: the rectangle figures show. Not walls: the arm may leave it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// Lower-left corner.
    pub min: Point2<f64>,
    /// Upper-right corner, above `min` in both coordinates.
    pub max: Point2<f64>,
}

impl Default for Workspace {
    /// The unit square.
    fn default() -> Self {
        Self {
            min: Point2::new(0.0, 0.0),
            max: Point2::new(1.0, 1.0),
        }
    }
}

/// Where a query wants the arm to end: `cspace-arm`'s goal type, the one the planners take (a
/// file's `goal_point` has the default tolerance and inverse-kinematics search).
pub use cspace_arm::Goal;

/// A planning query: from a start configuration to a goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// The start configuration, one angle per joint.
    pub start: Vec<f64>,
    /// The goal.
    pub goal: Goal,
}

/// A validated scene: an arm among obstacles, a plotting frame and an optional query.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The scene's name (the file name without extension when the file gives none).
    pub name: String,
    /// Where the scene came from (a path, or a name such as `seed.toml`), used in errors.
    pub origin: String,
    /// The arm.
    pub arm: PlanarArm,
    /// The obstacles, in file order (contacts refer to them by index); an occupancy map's
    /// entry stands for its rectangles, in order.
    pub obstacles: Vec<Obstacle>,
    /// The occupancy maps among the obstacles: which file, how read, which obstacles.
    pub occupancy: Vec<OccupancyObstacles>,
    /// The point sets among the obstacles (scans, point files, inline points): where each
    /// came from and which obstacle it is.
    pub clouds: Vec<CloudObstacles>,
    /// Whether non-adjacent links may collide with each other.
    pub self_collision: bool,
    /// The plotting frame.
    pub workspace: Workspace,
    /// The query, if the file has one.
    pub query: Option<Query>,
    /// `arm.max_velocity`: each joint's speed limit in rad/s, if the file gives them
    /// ([`Scene::rate_limits`] fills in the default).
    pub max_velocity: Option<Vec<f64>>,
    /// `arm.max_acceleration`: each joint's acceleration limit in rad/s², if the file gives
    /// them.
    pub max_acceleration: Option<Vec<f64>>,
}

/// The point-set obstacle a `scan = "scan.yaml"` or `points = ...` entry gave.
#[derive(Clone, Debug, PartialEq)]
pub struct CloudObstacles {
    /// Where the points came from; [`Scene::to_toml`] writes the reference back while the
    /// obstacle still holds these points.
    pub source: CloudSource,
    /// The index of the obstacle in [`Scene::obstacles`].
    pub obstacle: usize,
    /// The index of the `[[obstacles]]` entry in the file.
    pub entry: usize,
    /// The obstacle's points as made (shared with the obstacle): as read, or thinned when
    /// [`Self::thin`] is set.
    pub cloud: cspace_collision::PointCloud,
    /// The entry's `point_radius` (the thinned cloud's radius is larger).
    pub point_radius: f64,
    /// The entry's `thin = cell`, when the points were thinned
    /// ([`PointCloud::thinned`](cspace_collision::PointCloud::thinned)).
    pub thin: Option<f64>,
}

/// Where a point set came from.
#[derive(Clone, Debug, PartialEq)]
pub enum CloudSource {
    /// A laser scan file seen from a sensor pose.
    Scan {
        /// The file as the scene wrote it (relative to the scene file, or absolute).
        reference: String,
        /// The sensor's pose `[x, y, yaw]`.
        pose: [f64; 3],
    },
    /// A point file (`.npy` or `.csv`).
    File {
        /// The file as the scene wrote it.
        reference: String,
    },
    /// Points written in the scene file itself (`points = [[x, y], ...]`), or added in code.
    Inline,
}

/// The obstacles an `occupancy = "map.yaml"` entry gave.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyObstacles {
    /// The map's path as the scene file wrote it (relative to the scene file, or absolute);
    /// [`Scene::to_toml`] writes it back.
    pub reference: String,
    /// Whether unknown cells were read as free (`unknown = "free"`).
    pub unknown_free: bool,
    /// The entries of [`Scene::obstacles`] made from the map.
    pub obstacles: std::ops::Range<usize>,
    /// The index of the `[[obstacles]]` entry in the file.
    pub entry: usize,
    /// The map as read.
    pub map: OccupancyMap,
    /// A digest of the obstacles as made: [`Scene::to_toml`] writes the reference only while
    /// they are unchanged (an edited map is written out as its polygons).
    pub(crate) digest: String,
}

impl Scene {
    /// The text of the seed scene (`crates/scene/seed.toml`, which `scenes/seed.toml` links to),
    /// embedded: the default scene of every command.
    pub const SEED_TOML: &'static str = include_str!("../seed.toml");

    /// The embedded default scene (the original study's scene, see [`Scene::SEED_TOML`]).
    ///
    /// # Example
    /// ```
    /// let seed = cspace_scene::Scene::seed();
    /// assert_eq!(seed.name, "seed");
    /// assert_eq!(seed.obstacles.len(), 3);
    /// ```
    pub fn seed() -> Scene {
        // The embedded text is tested to validate; this cannot fail at run time.
        #[allow(clippy::expect_used)]
        Self::from_toml_str(Self::SEED_TOML, "seed.toml").expect("the embedded seed scene is valid")
    }

    /// Reads and validates a scene file: JSON when the extension is `.json` (any case), TOML
    /// otherwise. Errors name the path.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let origin = path.display().to_string();
        let io = |message: String| SceneError {
            file: origin.clone(),
            field: "(file)".to_owned(),
            message,
            location: None,
            kind: ErrorKind::Io,
        };
        let is_json = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let (limit, format) = if is_json {
            (MAX_FILE_BYTES, "a JSON")
        } else {
            (MAX_TOML_BYTES, "a TOML")
        };
        // A regular file only, its size from the metadata first: a large (or sparse) file is
        // refused unread, and a FIFO or a device (`/dev/zero`) is never opened for reading.
        let bytes = read_input_file(path, limit).map_err(|e| {
            io(match e {
                InputFileError::Folder => "is a folder, not a scene file".to_owned(),
                InputFileError::TooLarge { len, limit } => format!(
                    "the file has {len} bytes, more than the {limit} {format} scene file may have"
                ),
                InputFileError::Overlong { limit } => {
                    format!(
                        "the file holds more than the {limit} bytes {format} scene file may have"
                    )
                }
                InputFileError::Io(e) => format!("cannot read the scene file: {e}"),
                e => format!("the scene file {e}"),
            })
        })?;
        let text = String::from_utf8(bytes).map_err(|e| {
            io(format!(
                "the file is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ))
        })?;
        if is_json {
            Self::from_json_str(&text, &origin)
        } else {
            Self::from_toml_str(&text, &origin)
        }
    }

    /// Parses and validates a TOML scene; `origin` (a file name) is used in errors and gives the
    /// default name.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        let de = toml::Deserializer::parse(text).map_err(|e| {
            let mut err = syntax_error_toml(text, origin, "(document)", e);
            err.message = format!("not valid TOML: {}", err.message);
            err
        })?;
        let raw::Table(raw) = serde_path_to_error::deserialize(de).map_err(|e| {
            let field = path_field(e.path());
            let long = long_keys(e.path());
            shorten_keys(
                syntax_error_toml(text, origin, &field, e.into_inner()),
                &long,
            )
        })?;
        validate::validate(raw, &validate::Ctx { file: origin })
    }

    /// Parses and validates a JSON scene (same schema as TOML: an object with `name`, `arm`,
    /// `workspace`, `obstacles`, `query`).
    pub fn from_json_str(text: &str, origin: &str) -> Result<Scene, SceneError> {
        // A UTF-8 byte order mark is not JSON, but editors write it; TOML accepts it too.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let json_err = |field: String, e: serde_json::Error| {
            let location = (e.line() > 0 && !text.trim().is_empty()).then_some(Location {
                line: e.line(),
                column: e.column(),
            });
            SceneError {
                file: origin.to_owned(),
                field,
                message: json_message(&e, text),
                location,
                kind: ErrorKind::Syntax,
            }
        };
        if let Some(first) = text.trim_start().chars().next()
            && first != '{'
        {
            return Err(SceneError {
                file: origin.to_owned(),
                field: "(document)".to_owned(),
                message: format!(
                    "a JSON scene is one object {{\"arm\": {{...}}, ...}}, the text starts with `{first}`"
                ),
                location: Some(Location { line: 1, column: 1 }),
                kind: ErrorKind::Syntax,
            });
        }
        let mut de = serde_json::Deserializer::from_str(text);
        let raw::Table(raw) = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let field = path_field(e.path());
            let long = long_keys(e.path());
            shorten_keys(json_err(field, e.into_inner()), &long)
        })?;
        de.end().map_err(|e| json_err("(document)".to_owned(), e))?;
        validate::validate(raw, &validate::Ctx { file: origin })
    }

    /// The joint rate limits of this scene's arm: its `max_velocity` and `max_acceleration`
    /// (the defaults of [`JointRateLimits`] where the file gives none), what a trajectory of
    /// it is timed under (`cspace_prm::TrajectoryParams::new` adds the default blend).
    ///
    /// # Example
    /// ```
    /// let seed = cspace_scene::Scene::seed();
    /// let limits = seed.rate_limits();
    /// assert_eq!(limits.max_velocity, vec![1.0, 1.0]);
    /// assert_eq!(limits.max_acceleration, vec![2.0, 2.0]);
    /// ```
    pub fn rate_limits(&self) -> JointRateLimits {
        let mut limits = JointRateLimits::defaults(self.arm.dof());
        if let Some(v) = &self.max_velocity {
            limits.max_velocity = v.clone();
        }
        if let Some(a) = &self.max_acceleration {
            limits.max_acceleration = a.clone();
        }
        limits
    }

    /// The arm, obstacles and self-collision flag as a collision [`World`].
    pub fn world(&self) -> World {
        World::new(self.arm.clone(), self.obstacles.clone())
            .with_self_collision(self.self_collision)
    }

    /// Checks that `q` is a configuration of this scene's arm: one finite angle per joint, inside
    /// the joint's limits where it has some. `field` names where `q` came from (`query.start`,
    /// `--theta`) in the error.
    ///
    /// # Example
    /// ```
    /// let seed = cspace_scene::Scene::seed();
    /// assert!(seed.check_configuration("--theta", &[0.1, 0.2]).is_ok());
    /// let err = seed.check_configuration("--theta", &[0.1]).unwrap_err();
    /// assert_eq!(err.field, "--theta");
    /// assert!(err.message.contains("2 joints"));
    /// ```
    pub fn check_configuration(&self, field: &str, q: &[f64]) -> Result<(), SceneError> {
        validate::check_configuration(&self.arm, field, q, &validate::Ctx { file: &self.origin })
    }

    /// Checks that the query's start and (configuration) goal are collision-free under the
    /// [`Exact`] back end. Passes when there is no query. A `goal_point` goal is only checked for
    /// reach (at load time), since many configurations reach a point.
    pub fn check_query_free(&self) -> Result<(), SceneError> {
        let Some(query) = &self.query else {
            return Ok(());
        };
        let exact = Exact::new(self.world());
        let check = |field: &str, q: &[f64]| {
            let report = exact.report(q);
            if let Some(c) = report.contacts.first() {
                let what = match c.with {
                    // Counted from 1 in words, from 0 in the field path.
                    cspace_collision::Hit::Obstacle(o) => {
                        format!("obstacle {} (obstacles[{o}])", o + 1)
                    }
                    cspace_collision::Hit::Link(l) => format!("link {} (self-collision)", l + 1),
                };
                return Err(SceneError::invalid(
                    &self.origin,
                    field,
                    format!(
                        "{} is in collision (link {} touches {what}): a query's start and goal must be collision-free",
                        validate::fmt_list(q),
                        c.link + 1
                    ),
                ));
            }
            Ok(())
        };
        check("query.start", &query.start)?;
        if let Goal::Config(goal) = &query.goal {
            check("query.goal", goal)?;
        }
        Ok(())
    }

    /// The distances from the base the end effector can reach, `(inner, outer)` (joint limits
    /// and obstacles ignored).
    pub fn reach_annulus(&self) -> (f64, f64) {
        validate::reach_annulus(&self.arm)
    }

    /// The scene as TOML text that [`Scene::from_toml_str`] reads back into an equal scene
    /// (numbers are written with round-trip precision). Comments of the original file are not
    /// kept. Files cannot express an arm with only some joints limited; such an arm (built in
    /// code) is written with its free joints limited to `[0, 2π]`.
    ///
    /// # Example
    /// ```
    /// use cspace_scene::Scene;
    /// let seed = Scene::seed();
    /// let again = Scene::from_toml_str(&seed.to_toml(), "seed.toml")?;
    /// assert_eq!(again, seed);
    /// # Ok::<(), cspace_scene::SceneError>(())
    /// ```
    pub fn to_toml(&self) -> String {
        write::to_toml(self)
    }

    /// A stable hex SHA-256 of the scene's geometry: the arm (base, links, radius, convention,
    /// limits), the obstacles in order, and the self-collision flag. The name, origin, workspace
    /// and query do not enter it, so a roadmap built for one scene can be matched to it after a
    /// rename. Exact bit patterns of the numbers are hashed (with −0 read as 0), so any change of
    /// geometry changes it.
    ///
    /// # Example
    /// ```
    /// use cspace_scene::Scene;
    /// let seed = Scene::seed();
    /// let mut renamed = seed.clone();
    /// renamed.name = "other".into();
    /// assert_eq!(seed.fingerprint(), renamed.fingerprint());
    /// assert_eq!(seed.fingerprint().len(), 64);
    /// ```
    pub fn fingerprint(&self) -> String {
        write::fingerprint(self)
    }
}

/// The longest key a message shows whole, in characters; a longer one (an unknown key of a
/// megabyte) is shown by its beginning.
const MAX_KEY_SHOWN: usize = 40;

/// A key as messages show it: whole up to [`MAX_KEY_SHOWN`] characters, else its beginning and
/// its length.
fn shown_key(key: &str) -> String {
    let n = key.chars().count();
    if n <= MAX_KEY_SHOWN {
        return key.to_owned();
    }
    let head: String = key.chars().take(MAX_KEY_SHOWN / 2).collect();
    format!("{head}… ({n} characters)")
}

/// The keys of `path` too long to show whole.
fn long_keys(path: &serde_path_to_error::Path) -> Vec<String> {
    use serde_path_to_error::Segment;
    path.iter()
        .filter_map(|seg| match seg {
            Segment::Map { key } | Segment::Enum { variant: key }
                if key.chars().count() > MAX_KEY_SHOWN =>
            {
                Some(key.clone())
            }
            _ => None,
        })
        .collect()
}

/// `err` with each long key of its message shortened as its field path shows it.
fn shorten_keys(mut err: SceneError, long: &[String]) -> SceneError {
    for key in long {
        err.message = err.message.replace(key.as_str(), &shown_key(key));
    }
    err
}

/// serde_path_to_error's path as a field path: `obstacles[2].circle.radius`, `(document)` for the
/// root; a long key shortened ([`shown_key`]).
fn path_field(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(&shown_key(key));
            }
            // Where the parser did not know the field (a syntax error), say nothing.
            Segment::Unknown => {}
        }
    }
    if out.is_empty() {
        "(document)".to_owned()
    } else {
        out
    }
}

fn syntax_error_toml(text: &str, origin: &str, field: &str, e: toml::de::Error) -> SceneError {
    let location = e.span().map(|s| error::location_of(text, s.start));
    let mut message = e.message().trim().to_owned();
    if text.trim().is_empty() {
        message =
            "the file is empty: a scene needs at least an [arm] table with `base` and `links`"
                .to_owned();
    }
    SceneError {
        file: origin.to_owned(),
        field: field.to_owned(),
        message,
        location,
        kind: ErrorKind::Syntax,
    }
}

fn json_message(e: &serde_json::Error, text: &str) -> String {
    if text.trim().is_empty() {
        return "the file is empty: a scene needs at least an \"arm\" object with \"base\" and \"links\"".to_owned();
    }
    // serde_json appends " at line L column C"; the location is kept separately.
    let full = e.to_string();
    let message = match full.rfind(" at line ") {
        Some(i) => full[..i].to_owned(),
        None => full,
    };
    if e.is_syntax() || e.is_eof() {
        format!("not valid JSON: {message}")
    } else {
        message
    }
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn location_counts_lines_and_chars() {
        let text = "a = 1\nbé = x\n";
        let at = text.find('x').expect("x");
        assert_eq!(
            error::location_of(text, at),
            Location { line: 2, column: 6 }
        );
    }
}

/// The README's example, run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
