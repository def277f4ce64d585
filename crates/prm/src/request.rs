//! One planning request: the planner with its own parameters, the edge mode, the smoothing, the
//! termination, the progress and every limit, validated once. The command line (`plan`,
//! `bench plan`, `demo`), Python's `Scene.plan` and the explorer all parse into it.
//!
//! It follows OMPL's separation, kept light: the planner ([`Algorithm`], OMPL's `Planner` and
//! its parameters), the termination condition ([`Termination`], OMPL's
//! `PlannerTerminationCondition`) and the path simplifier ([`PlanRequest::smoothing`], OMPL's
//! `PathSimplifier::shortcutPath`) are separate fields of one value, as OMPL's `SimpleSetup`
//! holds them together.

use crate::params::RrtParams;
use crate::{EdgeMode, PlanError, Planner, PrmParams, Termination};
use cspace_arm::JointSpace;
use cspace_collision::Progress;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// The planner of a request, carrying its own parameters.
///
/// Its [`FromStr`](std::str::FromStr) reads the names the command line and Python use
/// (`prm`, `prm-star`, `lazy-prm`, `rrt-connect`, `grid`), each with its defaults; in JSON or
/// TOML it is an object tagged by `name`: `{"name": "prm", "samples": 500}`.
///
/// # Example
/// ```
/// use cspace_prm::Algorithm;
/// let prm: Algorithm = "prm".parse()?;
/// assert_eq!(prm, Algorithm::Prm { samples: 1000, k: 10 });
/// assert_eq!("grid".parse::<Algorithm>()?, Algorithm::Grid { resolution: 512 });
/// assert!("rrt".parse::<Algorithm>().unwrap_err().contains("rrt-connect"));
/// let read: Algorithm = serde_json::from_str(r#"{"name": "lazy-prm", "samples": 300}"#)?;
/// assert_eq!(read, Algorithm::LazyPrm { samples: 300, k: 10 });
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "name", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Algorithm {
    /// PRM: every one of `samples` collision-free nodes (OMPL's milestones) joined to its `k`
    /// nearest neighbours by checked edges, then A*.
    Prm {
        /// Collision-free roadmap nodes, 1 to [`PlanRequest::MAX_SAMPLES`].
        #[serde(default = "default_samples")]
        samples: usize,
        /// Neighbours per node (and for joining the query's start and goal), 1 to
        /// [`PlanRequest::MAX_K`].
        #[serde(default = "default_k")]
        k: usize,
    },
    /// PRM*: PRM with `k = ⌈e·(1 + 1/d)·ln n⌉` for `n` nodes in `d` dimensions.
    PrmStar {
        /// Collision-free roadmap nodes, 1 to [`PlanRequest::MAX_SAMPLES`].
        #[serde(default = "default_samples")]
        samples: usize,
    },
    /// Lazy PRM: the `k`-nearest graph with unchecked edges; a query checks the edges of the
    /// path A* proposes, removes the invalid ones and searches again.
    LazyPrm {
        /// Roadmap nodes, 1 to [`PlanRequest::MAX_SAMPLES`].
        #[serde(default = "default_samples")]
        samples: usize,
        /// Neighbours per node, 1 to [`PlanRequest::MAX_K`].
        #[serde(default = "default_k")]
        k: usize,
    },
    /// RRT-Connect as OMPL runs it (see [`rrt_connect`](crate::rrt_connect)).
    RrtConnect {
        /// The longest extension in radians, a finite number above 0; `None` for OMPL's
        /// default, `0.2 ×` the joint space's maximum extent ([`JointSpace::max_extent`]).
        #[serde(default)]
        range: Option<f64>,
    },
    /// A* on the `resolution`² C-space grid of a 2-joint arm (see
    /// [`plan_grid`](crate::plan_grid)): resolution-complete, the reference.
    Grid {
        /// Samples per joint, 2 to [`PlanRequest::MAX_GRID_RESOLUTION`].
        #[serde(default = "default_grid_resolution")]
        resolution: usize,
    },
}

fn default_samples() -> usize {
    PrmParams::default().samples
}

fn default_k() -> usize {
    PrmParams::default().k
}

fn default_grid_resolution() -> usize {
    PlanRequest::DEFAULT_GRID_RESOLUTION
}

impl Default for Algorithm {
    /// PRM with 1000 nodes and 10 neighbours.
    fn default() -> Self {
        Algorithm::Prm {
            samples: default_samples(),
            k: default_k(),
        }
    }
}

impl Algorithm {
    /// Every planner's name, as [`FromStr`](std::str::FromStr) reads them.
    pub const NAMES: [&'static str; 5] = ["prm", "prm-star", "lazy-prm", "rrt-connect", "grid"];

    /// The planner's name: `"prm"`, `"prm-star"`, `"lazy-prm"`, `"rrt-connect"` or `"grid"`.
    pub fn name(&self) -> &'static str {
        match self {
            Algorithm::Prm { .. } => "prm",
            Algorithm::PrmStar { .. } => "prm-star",
            Algorithm::LazyPrm { .. } => "lazy-prm",
            Algorithm::RrtConnect { .. } => "rrt-connect",
            Algorithm::Grid { .. } => "grid",
        }
    }

    /// The roadmap planner this is (`None` for RRT-Connect and the grid).
    pub fn roadmap_planner(&self) -> Option<Planner> {
        match self {
            Algorithm::Prm { .. } => Some(Planner::Prm),
            Algorithm::PrmStar { .. } => Some(Planner::PrmStar),
            Algorithm::LazyPrm { .. } => Some(Planner::LazyPrm),
            Algorithm::RrtConnect { .. } | Algorithm::Grid { .. } => None,
        }
    }

    /// RRT-Connect's range in force in `space`: the one asked for, else OMPL's default, `0.2 ×`
    /// the space's maximum extent ([`JointSpace::max_extent`]); `None` for other planners.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::JointSpace;
    /// use cspace_prm::Algorithm;
    /// use std::f64::consts::PI;
    /// let torus = JointSpace::torus(2);
    /// let default = Algorithm::RrtConnect { range: None }.rrt_range_in(&torus);
    /// assert!(default.is_some_and(|r| (r - 0.2 * PI * 2f64.sqrt()).abs() < 1e-12));
    /// assert_eq!(Algorithm::RrtConnect { range: Some(0.5) }.rrt_range_in(&torus), Some(0.5));
    /// assert_eq!(Algorithm::Prm { samples: 10, k: 3 }.rrt_range_in(&torus), None);
    /// ```
    pub fn rrt_range_in(&self, space: &JointSpace) -> Option<f64> {
        match *self {
            Algorithm::RrtConnect { range } => Some(
                RrtParams {
                    range,
                    ..RrtParams::default()
                }
                .range_in(space),
            ),
            _ => None,
        }
    }

    /// This planner with the parameters a front end gives, each where the planner takes it:
    /// `samples` (the roadmap planners), `k` (PRM and lazy PRM; PRM* computes its own),
    /// `range` (RRT-Connect) and `grid_resolution` (the grid planner). `None`, or a parameter
    /// this planner does not take, keeps the value it has. The command line and Python read
    /// `--planner NAME` / `planner=` with [`FromStr`](std::str::FromStr), then this.
    ///
    /// # Example
    /// ```
    /// use cspace_prm::Algorithm;
    /// let lazy = "lazy-prm".parse::<Algorithm>()?.with_parameters(Some(300), None, Some(0.5), None);
    /// assert_eq!(lazy, Algorithm::LazyPrm { samples: 300, k: 10 });
    /// let rrt = "rrt-connect".parse::<Algorithm>()?.with_parameters(Some(300), None, Some(0.5), None);
    /// assert_eq!(rrt, Algorithm::RrtConnect { range: Some(0.5) });
    /// # Ok::<(), String>(())
    /// ```
    pub fn with_parameters(
        self,
        samples: Option<usize>,
        k: Option<usize>,
        range: Option<f64>,
        grid_resolution: Option<usize>,
    ) -> Self {
        match self {
            Algorithm::Prm { samples: s, k: k0 } => Algorithm::Prm {
                samples: samples.unwrap_or(s),
                k: k.unwrap_or(k0),
            },
            Algorithm::PrmStar { samples: s } => Algorithm::PrmStar {
                samples: samples.unwrap_or(s),
            },
            Algorithm::LazyPrm { samples: s, k: k0 } => Algorithm::LazyPrm {
                samples: samples.unwrap_or(s),
                k: k.unwrap_or(k0),
            },
            Algorithm::RrtConnect { range: r } => Algorithm::RrtConnect { range: range.or(r) },
            Algorithm::Grid { resolution } => Algorithm::Grid {
                resolution: grid_resolution.unwrap_or(resolution),
            },
        }
    }

    /// The roadmap planner `planner` with `samples` nodes and `k` neighbours (PRM* computes its
    /// own `k`).
    pub fn roadmap(planner: Planner, samples: usize, k: usize) -> Self {
        match planner {
            Planner::Prm => Algorithm::Prm { samples, k },
            Planner::PrmStar => Algorithm::PrmStar { samples },
            Planner::LazyPrm => Algorithm::LazyPrm { samples, k },
        }
    }
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    /// The planner named `s` with its default parameters.
    fn from_str(s: &str) -> Result<Self, String> {
        let (samples, k) = (default_samples(), default_k());
        Ok(match s {
            "prm" => Algorithm::Prm { samples, k },
            "prm-star" => Algorithm::PrmStar { samples },
            "lazy-prm" => Algorithm::LazyPrm { samples, k },
            "rrt-connect" => Algorithm::RrtConnect { range: None },
            "grid" => Algorithm::Grid {
                resolution: default_grid_resolution(),
            },
            other => {
                return Err(format!(
                    "unknown planner `{other}`: expected prm, prm-star, lazy-prm, rrt-connect \
                     or grid"
                ));
            }
        })
    }
}

/// A whole planning run but the problem: the planner and its parameters, the sampler's seed,
/// the edge mode, the smoothing, the time limit, and (not serialized) the termination
/// condition and the progress reports. Build one with [`PlanRequest::new`] and the `with_`
/// methods, or read one with `serde`; [`validate`](Self::validate) checks every field against
/// its limit, and every planner validates its request before any work.
///
/// # Example
/// ```
/// use cspace_collision::{Circle, Exact, Obstacle, World};
/// use cspace_prm::{Algorithm, EdgeMode, Goal, PlanRequest, plan};
/// use nalgebra::Point2;
///
/// let arm = cspace_arm::PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.85, 0.52), 0.1)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let request = PlanRequest::new("rrt-connect".parse()?)
///     .with_seed(3)
///     .with_edges(EdgeMode::discrete());
/// request.validate()?;
/// let result = plan(&exact, &[1.5, 0.0], &Goal::Config(vec![4.5, 0.0]), &request)?;
/// assert!(result.path.length <= result.path.length_before_smoothing);
///
/// // The data parts round-trip through JSON; a bad value is refused naming its field.
/// let text = serde_json::to_string(&request)?;
/// let back: PlanRequest = serde_json::from_str(&text)?;
/// assert_eq!(back.planner, request.planner);
/// let bad = PlanRequest::new(Algorithm::Grid { resolution: 1 });
/// assert!(bad.validate().unwrap_err().to_string().contains("grid_resolution"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanRequest {
    /// The planner and its own parameters.
    pub planner: Algorithm,
    /// Seed of the sampler (roadmaps, RRT-Connect's draws) and of the smoothing's random
    /// shortcuts: the same seed gives the same path.
    pub seed: u64,
    /// How edges are validated (the grid planner checks cells, not edges).
    pub edges: EdgeMode,
    /// Random shortcut attempts after the greedy pass, at most [`Self::MAX_SMOOTHING`]; `None`
    /// leaves the path as the planner found it.
    pub smoothing: Option<usize>,
    /// The most configurations a roadmap's sampling may draw; `None` means
    /// `max(100·samples, 10 000)`.
    pub max_draws: Option<usize>,
    /// Seconds after which planning gives up ([`PlanError::Terminated`]), above 0 and at most
    /// [`Self::MAX_TIME_LIMIT`]; counted from the start of each call that takes the request.
    pub time_limit: Option<f64>,
    /// When else to give up: a cancel flag, an iteration cap, a deadline shared by several
    /// calls. Checked inside roadmap construction, the query, the trees and smoothing.
    #[serde(skip)]
    pub termination: Termination,
    /// Where roadmap construction (or the grid planner's map) reports its progress; hidden by
    /// default. The result does not depend on it.
    #[serde(skip)]
    pub progress: Progress,
}

impl Default for PlanRequest {
    /// PRM (1000 nodes, 10 neighbours), seed 0, certified edges, 200 shortcut attempts, no
    /// time limit.
    fn default() -> Self {
        Self::new(Algorithm::default())
    }
}

impl From<Algorithm> for PlanRequest {
    fn from(planner: Algorithm) -> Self {
        Self::new(planner)
    }
}

impl From<PrmParams> for PlanRequest {
    /// The request that builds the roadmap of `params` (its planner, samples, `k`, seed, edge
    /// mode and draw limit; the lazy rounds and the probe limit stay at their defaults), with
    /// the default smoothing: `build_roadmap(space, &roadmap.params().clone().into())` builds
    /// the same roadmap again.
    fn from(params: PrmParams) -> Self {
        Self {
            planner: Algorithm::roadmap(params.planner, params.samples, params.k),
            seed: params.seed,
            edges: params.edges,
            max_draws: params.max_draws,
            ..Self::default()
        }
    }
}

impl PlanRequest {
    /// The most roadmap nodes (memory grows with `samples · k`).
    pub const MAX_SAMPLES: usize = PrmParams::MAX_SAMPLES;
    /// The most neighbours per node.
    pub const MAX_K: usize = PrmParams::MAX_K;
    /// The grid planner's default samples per joint.
    pub const DEFAULT_GRID_RESOLUTION: usize = 512;
    /// The grid planner's largest grid per joint: its A* keeps about 40 bytes per cell.
    pub const MAX_GRID_RESOLUTION: usize = 4096;
    /// The most random shortcut attempts of the smoothing.
    pub const MAX_SMOOTHING: usize = 1_000_000;
    /// The longest time limit, in seconds (about 116 days).
    pub const MAX_TIME_LIMIT: f64 = 1e7;

    /// `planner` with seed 0, certified edges, 200 shortcut attempts, no time limit, no
    /// termination condition and no progress reports.
    pub fn new(planner: Algorithm) -> Self {
        Self {
            planner,
            seed: 0,
            edges: EdgeMode::Certified,
            smoothing: Some(crate::Smoothing::default().iterations),
            max_draws: None,
            time_limit: None,
            termination: Termination::never(),
            progress: Progress::Hidden,
        }
    }

    /// The same request with another seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The same request with another edge mode.
    pub fn with_edges(mut self, edges: EdgeMode) -> Self {
        self.edges = edges;
        self
    }

    /// The same request with `attempts` random shortcut attempts (`None`: no smoothing).
    pub fn with_smoothing(mut self, attempts: Option<usize>) -> Self {
        self.smoothing = attempts;
        self
    }

    /// The same request giving up after `seconds`.
    pub fn with_time_limit(mut self, seconds: f64) -> Self {
        self.time_limit = Some(seconds);
        self
    }

    /// The same request under another termination condition.
    pub fn with_termination(mut self, termination: Termination) -> Self {
        self.termination = termination;
        self
    }

    /// The same request reporting its progress to `progress`.
    pub fn with_progress(mut self, progress: Progress) -> Self {
        self.progress = progress;
        self
    }

    /// Checks every field against its limit. The error is a [`PlanError::BadParameter`]
    /// naming the field as the command line's flag names it without its dashes
    /// (`samples`, `k`, `max_draws`, `resolution`, `range`, `grid_resolution`, `smoothing`,
    /// `time_limit`), the value and the allowed range.
    ///
    /// # Errors
    /// [`PlanError::BadParameter`] for the first field out of range.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name, value: String, rule| Err(PlanError::BadParameter { name, value, rule });
        match self.planner {
            Algorithm::Prm { samples, k } | Algorithm::LazyPrm { samples, k } => {
                self.prm_params(samples, k, Planner::Prm).validate()?;
            }
            Algorithm::PrmStar { samples } => {
                self.prm_params(samples, default_k(), Planner::PrmStar)
                    .validate()?;
            }
            Algorithm::RrtConnect { range } => self.rrt_params(range).validate()?,
            Algorithm::Grid { resolution } => {
                if !(2..=Self::MAX_GRID_RESOLUTION).contains(&resolution) {
                    return bad(
                        "grid_resolution",
                        resolution.to_string(),
                        "must be at least 2 and at most 4096 (the grid planner needs about 40 \
                         bytes of memory per cell)",
                    );
                }
                self.edges.validate()?;
            }
        }
        if self.max_draws == Some(0) {
            return bad("max_draws", "0".into(), "the draw limit must be at least 1");
        }
        if let Some(n) = self.smoothing
            && n > Self::MAX_SMOOTHING
        {
            return bad(
                "smoothing",
                n.to_string(),
                "at most 1000000 shortcut attempts",
            );
        }
        if let Some(s) = self.time_limit
            && !(s.is_finite() && s > 0.0 && s <= Self::MAX_TIME_LIMIT)
        {
            return bad(
                "time_limit",
                fmt_number(s),
                "a number of seconds above 0 (at most 1e7)",
            );
        }
        Ok(())
    }

    /// The time limit as a duration (after [`validate`](Self::validate)).
    pub(crate) fn time_limit_duration(&self) -> Option<Duration> {
        self.time_limit
            .filter(|s| s.is_finite() && *s > 0.0 && *s <= Self::MAX_TIME_LIMIT)
            .map(Duration::from_secs_f64)
    }

    /// The termination condition of one call: [`Self::termination`] with the time limit
    /// counted from now.
    pub fn stop_condition(&self) -> Termination {
        // No deadline without a time limit: a cancel flag alone stops every phase promptly
        // (the roadmap build polls it between its collision checks too), and a deadline would
        // cost a clock read per check.
        match self.time_limit_duration() {
            Some(limit) => self.termination.clone().with_timeout(limit),
            None => self.termination.clone(),
        }
    }

    fn prm_params(&self, samples: usize, k: usize, planner: Planner) -> PrmParams {
        PrmParams {
            planner,
            samples,
            k,
            seed: self.seed,
            edges: self.edges,
            max_draws: self.max_draws,
            ..PrmParams::default()
        }
    }

    fn rrt_params(&self, range: Option<f64>) -> RrtParams {
        RrtParams {
            range,
            seed: self.seed,
            edges: self.edges,
            ..RrtParams::default()
        }
    }

    /// The roadmap's parameters, for a roadmap planner.
    ///
    /// # Errors
    /// [`PlanError::BadParameter`] naming `planner` for RRT-Connect and the grid.
    pub fn roadmap_params(&self) -> Result<PrmParams, PlanError> {
        match self.planner {
            Algorithm::Prm { samples, k } => Ok(self.prm_params(samples, k, Planner::Prm)),
            Algorithm::LazyPrm { samples, k } => Ok(self.prm_params(samples, k, Planner::LazyPrm)),
            Algorithm::PrmStar { samples } => {
                Ok(self.prm_params(samples, default_k(), Planner::PrmStar))
            }
            Algorithm::RrtConnect { .. } | Algorithm::Grid { .. } => Err(PlanError::BadParameter {
                name: "planner",
                value: self.planner.name().to_string(),
                rule: "a roadmap is built by prm, prm-star or lazy-prm",
            }),
        }
    }

    /// RRT-Connect's parameters (OMPL's defaults for what the request does not set).
    ///
    /// # Errors
    /// [`PlanError::BadParameter`] naming `planner` for any other planner.
    pub(crate) fn rrt_connect_params(&self) -> Result<RrtParams, PlanError> {
        match self.planner {
            Algorithm::RrtConnect { range } => Ok(self.rrt_params(range)),
            _ => Err(PlanError::BadParameter {
                name: "planner",
                value: self.planner.name().to_string(),
                rule: "these are RRT-Connect's parameters",
            }),
        }
    }

    /// The smoothing, seeded by the request's seed.
    pub(crate) fn shortcuts(&self) -> Option<crate::Smoothing> {
        self.smoothing.map(|iterations| crate::Smoothing {
            iterations,
            seed: self.seed,
        })
    }
}

/// A number for a message: as written when it is of everyday size, in exponent form otherwise
/// (`1e300`, not three hundred digits).
pub(crate) fn fmt_number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(fmt_number(2.5), "2.5");
        assert_eq!(fmt_number(1e300), "1e300");
        assert_eq!(fmt_number(-1e-9), "-1e-9");
    }

    #[test]
    fn every_limit_is_checked_once_naming_its_field() {
        let named = |r: PlanRequest| match r.validate() {
            Err(PlanError::BadParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let prm = |samples, k| PlanRequest::new(Algorithm::Prm { samples, k });
        assert_eq!(named(prm(0, 10)), "samples");
        assert_eq!(named(prm(PlanRequest::MAX_SAMPLES + 1, 10)), "samples");
        assert_eq!(named(prm(10, 0)), "k");
        assert_eq!(named(prm(10, PlanRequest::MAX_K + 1)), "k");
        assert_eq!(
            named(prm(10, 10).with_smoothing(Some(1_000_001))),
            "smoothing"
        );
        assert!(
            prm(10, 10)
                .with_smoothing(Some(1_000_000))
                .validate()
                .is_ok()
        );
        assert_eq!(named(prm(10, 10).with_time_limit(0.0)), "time_limit");
        assert_eq!(named(prm(10, 10).with_time_limit(1e300)), "time_limit");
        assert!(prm(10, 10).with_time_limit(1e7).validate().is_ok());
        let grid = |resolution| PlanRequest::new(Algorithm::Grid { resolution });
        assert_eq!(named(grid(1)), "grid_resolution");
        assert_eq!(named(grid(4097)), "grid_resolution");
        assert!(grid(2).validate().is_ok() && grid(4096).validate().is_ok());
        let rrt = |range| PlanRequest::new(Algorithm::RrtConnect { range: Some(range) });
        assert_eq!(named(rrt(-3.0)), "range");
        assert_eq!(named(rrt(f64::NAN)), "range");
        let coarse = EdgeMode::Discrete {
            resolution: EdgeMode::MAX_RESOLUTION * 2.0,
        };
        assert_eq!(named(prm(10, 10).with_edges(coarse)), "resolution");
        let mut draws = prm(10, 10);
        draws.max_draws = Some(0);
        assert_eq!(named(draws), "max_draws");
        // The rule names the allowed range.
        let text = grid(1).validate().expect_err("too small").to_string();
        assert!(text.contains("at least 2 and at most 4096"), "{text}");
    }

    #[test]
    fn planner_names_parse_and_requests_round_trip() {
        for name in Algorithm::NAMES {
            let a: Algorithm = name.parse().expect("a planner");
            assert_eq!(a.name(), name);
            assert_eq!(a.to_string(), name);
            let r = PlanRequest::new(a.clone())
                .with_seed(9)
                .with_time_limit(2.5);
            let back: PlanRequest =
                serde_json::from_str(&serde_json::to_string(&r).expect("json")).expect("read");
            assert_eq!(back.planner, a);
            assert_eq!((back.seed, back.time_limit), (9, Some(2.5)));
        }
        let e = "rrt".parse::<Algorithm>().expect_err("unknown");
        assert!(
            e.contains("`rrt`") && e.contains("rrt-connect or grid"),
            "{e}"
        );
        // Unknown fields are refused, missing ones take their defaults.
        assert!(serde_json::from_str::<PlanRequest>(r#"{"planer": {"name": "prm"}}"#).is_err());
        let r: PlanRequest =
            serde_json::from_str(r#"{"planner": {"name": "prm-star"}}"#).expect("read");
        assert_eq!(r.planner, Algorithm::PrmStar { samples: 1000 });
        assert_eq!(r.smoothing, Some(200));
        // A roadmap planner's parameters are its own.
        assert!(
            PlanRequest::new("grid".parse().expect("grid"))
                .roadmap_params()
                .is_err()
        );
        assert!(
            PlanRequest::new("prm".parse().expect("prm"))
                .rrt_connect_params()
                .is_err()
        );
    }
}
