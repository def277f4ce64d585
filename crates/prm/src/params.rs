//! The planners' parameters: the roadmap planners' ([`PrmParams`]) and RRT-Connect's, which a
//! [`PlanRequest`](crate::PlanRequest) gives the planners (below both, so neither imports the
//! other).

use crate::{EdgeMode, MotionValidator, PlanError};
use cspace_arm::JointSpace;
use serde::{Deserialize, Serialize};

/// Which roadmap planner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Planner {
    /// PRM: every node joined to its `k` nearest neighbours by checked edges.
    #[default]
    Prm,
    /// PRM*: like PRM with `k = ⌈e·(1 + 1/d)·ln n⌉` for `n` nodes in `d` dimensions.
    PrmStar,
    /// Lazy PRM: the `k`-nearest graph with unchecked edges; a query checks the edges of the
    /// path A* proposes, removes the invalid ones and searches again.
    LazyPrm,
}

impl Planner {
    /// Every planner.
    pub const ALL: [Planner; 3] = [Planner::Prm, Planner::PrmStar, Planner::LazyPrm];

    /// The planner's name: `"prm"`, `"prm-star"` or `"lazy-prm"`.
    pub fn name(self) -> &'static str {
        match self {
            Planner::Prm => "prm",
            Planner::PrmStar => "prm-star",
            Planner::LazyPrm => "lazy-prm",
        }
    }
}

impl std::fmt::Display for Planner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Planner {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "prm" => Ok(Planner::Prm),
            "prm-star" => Ok(Planner::PrmStar),
            "lazy-prm" => Ok(Planner::LazyPrm),
            other => Err(format!(
                "unknown planner `{other}`: expected prm, prm-star or lazy-prm"
            )),
        }
    }
}

/// Parameters of a roadmap.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrmParams {
    /// The planner.
    pub planner: Planner,
    /// Number of collision-free roadmap nodes (OMPL's milestones), not of draws. `≥ 1`.
    pub samples: usize,
    /// Neighbours per node for PRM and lazy PRM, and for connecting a query's start and goal.
    /// `≥ 1`. PRM* computes its own for the roadmap.
    pub k: usize,
    /// Seed of the sampler: the same seed gives the same roadmap.
    pub seed: u64,
    /// How edges are validated.
    pub edges: EdgeMode,
    /// The most configurations sampling may draw; `None` means `max(100·samples, 10 000)`.
    pub max_draws: Option<usize>,
    /// The most search rounds (A* runs) of one lazy query.
    pub max_lazy_rounds: usize,
    /// The most probes one certified edge may take before it is refused.
    pub probe_limit: usize,
}

impl Default for PrmParams {
    fn default() -> Self {
        Self {
            planner: Planner::Prm,
            samples: 1000,
            k: 10,
            seed: 0,
            edges: EdgeMode::Certified,
            max_draws: None,
            max_lazy_rounds: 10_000,
            probe_limit: MotionValidator::DEFAULT_PROBE_LIMIT,
        }
    }
}

impl PrmParams {
    /// The most samples a roadmap may ask for (memory grows with `samples · k`).
    pub const MAX_SAMPLES: usize = 10_000_000;

    /// The most neighbours per node (memory and time grow with `samples · k`).
    pub const MAX_K: usize = 10_000;

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name, value: usize, rule| PlanError::BadParameter {
            name,
            value: value.to_string(),
            rule,
        };
        if self.samples == 0 {
            return Err(bad("samples", 0, "a roadmap needs at least one sample"));
        }
        if self.samples > Self::MAX_SAMPLES {
            return Err(bad(
                "samples",
                self.samples,
                "a roadmap may have at most 10 000 000 samples",
            ));
        }
        if self.k == 0 {
            return Err(bad("k", 0, "each node needs at least one neighbour"));
        }
        if self.k > Self::MAX_K {
            return Err(bad(
                "k",
                self.k,
                "a node may have at most 10 000 neighbours",
            ));
        }
        if self.max_draws == Some(0) {
            return Err(bad("max_draws", 0, "the draw limit must be at least 1"));
        }
        if self.max_lazy_rounds == 0 {
            return Err(bad(
                "max_lazy_rounds",
                0,
                "a lazy query needs at least one round",
            ));
        }
        if self.probe_limit == 0 {
            return Err(bad(
                "probe_limit",
                0,
                "a certified edge needs at least one probe",
            ));
        }
        self.edges.validate()
    }

    /// The draw limit in force.
    pub fn draw_limit(&self) -> usize {
        self.max_draws
            .unwrap_or_else(|| self.samples.saturating_mul(100).max(10_000))
    }

    /// The number of neighbours the roadmap joins each node to, for `n` nodes in `dim`
    /// dimensions: `k`, or PRM*'s `⌈e·(1 + 1/d)·ln n⌉`.
    pub fn roadmap_k(&self, n: usize, dim: usize) -> usize {
        match self.planner {
            Planner::PrmStar => {
                let d = dim.max(1) as f64;
                let n = n.max(2) as f64;
                ((std::f64::consts::E * (1.0 + 1.0 / d) * n.ln()).ceil() as usize).max(1)
            }
            _ => self.k,
        }
    }
}

/// OMPL's default RRT-Connect range as a fraction of the space's maximum extent.
pub(crate) const RANGE_FRACTION: f64 = 0.2;

/// Parameters of an RRT-Connect run (`PlanRequest::rrt_connect_params` gives a request's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct RrtParams {
    /// The longest extension, in radians (joint-space distance); `None` for OMPL's default,
    /// `0.2 ×` [`JointSpace::max_extent`].
    pub range: Option<f64>,
    /// Add the states along each extension (at `0.01 ×` the extent) as tree nodes, as OMPL's
    /// `intermediate_states` does. Off by default, as in OMPL.
    pub intermediate_states: bool,
    /// Seed of the sampler: the same seed gives the same trees.
    pub seed: u64,
    /// How edges are validated.
    pub edges: EdgeMode,
    /// The most iterations (random samples) before giving up.
    pub max_iterations: usize,
    /// The most probes one certified edge may take before it is refused.
    pub probe_limit: usize,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            range: None,
            intermediate_states: false,
            seed: 0,
            edges: EdgeMode::Certified,
            max_iterations: 1_000_000,
            probe_limit: MotionValidator::DEFAULT_PROBE_LIMIT,
        }
    }
}

impl RrtParams {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), PlanError> {
        if let Some(r) = self.range
            && (!r.is_finite() || r <= 0.0)
        {
            return Err(PlanError::BadParameter {
                name: "range",
                value: r.to_string(),
                rule: "the RRT-Connect range must be a finite number > 0",
            });
        }
        if self.max_iterations == 0 {
            return Err(PlanError::BadParameter {
                name: "max_iterations",
                value: "0".into(),
                rule: "RRT-Connect needs at least one iteration",
            });
        }
        if self.probe_limit == 0 {
            return Err(PlanError::BadParameter {
                name: "probe_limit",
                value: "0".into(),
                rule: "a certified edge needs at least one probe",
            });
        }
        self.edges.validate()
    }

    /// The range in force for `space`.
    pub fn range_in(&self, space: &JointSpace) -> f64 {
        self.range
            .unwrap_or_else(|| RANGE_FRACTION * space.max_extent())
    }
}
