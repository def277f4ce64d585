//! Statistics of a planning run.

use serde::{Deserialize, Serialize};

/// What one planning run did: the `"stats"` object of `path.json`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Configurations drawn while sampling the roadmap (free or not).
    pub samples: usize,
    /// Roadmap nodes (collision-free samples).
    pub nodes: usize,
    /// Roadmap edges.
    pub edges: usize,
    /// Connected components of the roadmap.
    pub components: usize,
    /// Configurations evaluated by the collision checker, over every phase.
    pub collision_checks: u64,
    /// Time to build the roadmap, in milliseconds (0 for a loaded one).
    pub build_ms: f64,
    /// Time to answer the query, in milliseconds.
    pub query_ms: f64,
    /// Time to smooth the path, in milliseconds.
    pub smooth_ms: f64,
}
