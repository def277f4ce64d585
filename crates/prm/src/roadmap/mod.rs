//! Roadmaps: collision-free samples joined to their nearest neighbours by valid edges.
//!
//! One concern per file: the planners and their parameters (`params`), the build in sequence
//! (`build`), the validators its threads share (`validators`), sampling the milestones
//! (`sampling`), the neighbour lists and candidate edges (`neighbours`) and the edge checks
//! (`edges`); the roadmap itself and its accessors live here.

mod assembly;
mod build;
mod edges;
mod neighbours;
mod sampling;
mod validators;

pub use crate::params::{Planner, PrmParams};
pub(crate) use build::build;
pub use build::build_roadmap;
#[cfg(test)]
pub(crate) use build::roadmap_units;

use crate::{EdgeMode, KdTree, MotionValidator, PlanError, Stats};
use cspace_arm::JointSpace;
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::unionfind::UnionFind;
use serde::{Deserialize, Serialize};

/// A roadmap node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// The configuration, in the arm's convention, wrapping angles in `[0, 2π)`.
    pub q: Vec<f64>,
}

/// A roadmap edge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// Its cost: the joint-space distance between its ends.
    pub cost: f64,
    /// Whether it has been validated (always, except lazy PRM edges not yet used).
    pub checked: bool,
}

/// A probabilistic roadmap over one arm's joint space: an undirected petgraph graph of
/// collision-free configurations and edges weighted by joint-space distance, with a
/// wrap-aware nearest-neighbour index over its nodes ([`KdTree`]).
#[derive(Clone, Debug)]
pub struct Roadmap {
    pub(crate) graph: UnGraph<Node, Edge>,
    pub(crate) params: PrmParams,
    pub(crate) space: JointSpace,
    pub(crate) fingerprint: String,
    pub(crate) components: Vec<usize>,
    pub(crate) component_count: usize,
    pub(crate) index: KdTree,
    /// Per-node per-link clearances (certified mode), NaN where not yet computed; empty (none
    /// computed) until a certified query first asks for one, so that a discrete build neither
    /// fills nor pages in `n · dim` numbers it may never use.
    pub(crate) clearances: Vec<f64>,
    pub(crate) draws: usize,
    pub(crate) build_checks: u64,
    pub(crate) build_ms: f64,
    /// Read from a file ([`Roadmap::load`]): its nodes and edges are re-validated along every
    /// path a query returns.
    pub(crate) untrusted: bool,
    /// The edge mode queries validate in ([`Roadmap::set_query_edges`]); the build mode unless
    /// set.
    pub(crate) query_edges: EdgeMode,
}

impl Roadmap {
    /// The graph.
    pub fn graph(&self) -> &UnGraph<Node, Edge> {
        &self.graph
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &PrmParams {
        &self.params
    }

    /// The edge mode queries and smoothing validate in: the build mode ([`PrmParams::edges`])
    /// unless [`set_query_edges`](Self::set_query_edges) chose another.
    pub fn query_edges(&self) -> EdgeMode {
        self.query_edges
    }

    /// Validates every later query (its connections, and the path it returns, node by node and
    /// edge by edge) and the smoothing of its path in edge mode `edges`, whatever the roadmap
    /// was built with: a roadmap built (or saved) with discrete edges answers with certified
    /// paths when asked for them. When `edges` differs from the build mode, every path is
    /// re-validated as for a roadmap read from a file, an edge that fails is removed and the
    /// search repeated; the cost is the path's edges only.
    ///
    /// # Errors
    /// [`PlanError::BadParameter`] for a discrete step out of range ([`EdgeMode::validate`]).
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Circle, Exact, Obstacle, World};
    /// use cspace_prm::{Algorithm, EdgeMode, Goal, PlanRequest, Termination, build_roadmap, query};
    /// use nalgebra::Point2;
    ///
    /// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
    /// let disc = Circle::new(Point2::new(0.8486, 0.5216), 0.1002)?;
    /// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
    /// let request = PlanRequest::new(Algorithm::Prm { samples: 300, k: 10 })
    ///     .with_edges(EdgeMode::discrete());
    /// let mut roadmap = build_roadmap(&exact, &request)?;
    /// roadmap.set_query_edges(EdgeMode::Certified)?;
    /// assert_eq!(roadmap.query_edges(), EdgeMode::Certified);
    /// let goal = Goal::Config(vec![4.0, 0.0]);
    /// let answer = query(&mut roadmap, &exact, &[1.5, 0.0], &goal, &Termination::never())?;
    /// assert!(answer.path.configs.len() >= 2);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn set_query_edges(&mut self, edges: EdgeMode) -> Result<(), PlanError> {
        edges.validate()?;
        self.query_edges = edges;
        Ok(())
    }

    /// Whether a query must re-validate the path it finds: the roadmap came from a file, or
    /// queries validate in another mode than the edges were built in.
    pub(crate) fn revalidates(&self) -> bool {
        self.untrusted || self.query_edges != self.params.edges
    }

    /// Its joint space.
    pub fn space(&self) -> &JointSpace {
        &self.space
    }

    /// The scene fingerprint the caller attached (empty unless set).
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// Attaches a scene fingerprint, saved with the roadmap and checked on loading.
    pub fn set_fingerprint(&mut self, fingerprint: impl Into<String>) {
        self.fingerprint = fingerprint.into();
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.graph.node_count()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.graph.edge_count()
    }

    /// Number of connected components.
    pub fn component_count(&self) -> usize {
        self.component_count
    }

    /// The component label of every node, `0..component_count()`, labelled in node order.
    pub fn components(&self) -> &[usize] {
        &self.components
    }

    /// The configuration of node `i`.
    pub fn config(&self, i: NodeIndex) -> &[f64] {
        &self.graph[i].q
    }

    /// Every edge as the configurations of its two ends (for drawing the roadmap; each edge is
    /// the short-way motion between them).
    pub fn segments(&self) -> impl Iterator<Item = (&[f64], &[f64])> + '_ {
        self.graph.edge_indices().filter_map(|e| {
            let (a, b) = self.graph.edge_endpoints(e)?;
            Some((self.graph[a].q.as_slice(), self.graph[b].q.as_slice()))
        })
    }

    /// Configurations drawn while sampling.
    pub fn draws(&self) -> usize {
        self.draws
    }

    /// The neighbours per node used to build it.
    pub fn k(&self) -> usize {
        self.params.roadmap_k(self.node_count(), self.space.dim())
    }

    /// The `k` nodes nearest to `q` under the wrap-around metric, as `(distance, node)`.
    pub fn nearest(&self, q: &[f64], k: usize) -> Vec<(f64, NodeIndex)> {
        self.index
            .nearest(q, k, None)
            .into_iter()
            .map(|(d, i)| (d, NodeIndex::new(i)))
            .collect()
    }

    /// Build statistics: draws, nodes, edges, components, collision checks, build time.
    pub fn stats(&self) -> Stats {
        Stats {
            samples: self.draws,
            nodes: self.node_count(),
            edges: self.edge_count(),
            components: self.component_count,
            collision_checks: self.build_checks,
            build_ms: self.build_ms,
            query_ms: 0.0,
            smooth_ms: 0.0,
        }
    }

    /// Recomputes the components from the current edges.
    pub(crate) fn recompute_components(&mut self) {
        let n = self.graph.node_count();
        let mut uf = UnionFind::<usize>::new(n);
        for e in self.graph.edge_indices() {
            if let Some((a, b)) = self.graph.edge_endpoints(e) {
                uf.union(a.index(), b.index());
            }
        }
        (self.components, self.component_count) = assembly::component_labels(&mut uf);
    }

    /// The clearances of node `i`, computing them if needed (certified mode).
    pub(crate) fn node_clearances(&mut self, i: usize, v: &mut MotionValidator<'_>) -> Vec<f64> {
        let d = self.space.dim();
        let all = self.graph.node_count() * d;
        if self.clearances.len() < all {
            self.clearances.resize(all, f64::NAN);
        }
        let slot = &mut self.clearances[i * d..(i + 1) * d];
        if slot.iter().any(|c| c.is_nan()) {
            let q = self.graph[NodeIndex::new(i)].q.clone();
            if !v.valid_with_clearances(&q, slot) {
                // A node that is not valid for this checker: no edge from it can be certified.
                slot.fill(0.0);
            }
        }
        slot.to_vec()
    }

    /// Assembles a roadmap from parts (used by building and loading).
    pub(crate) fn assemble(
        graph: UnGraph<Node, Edge>,
        params: PrmParams,
        space: JointSpace,
        clearances: Option<Vec<f64>>,
    ) -> Self {
        let mut flat = Vec::with_capacity(graph.node_count() * space.dim());
        for n in graph.node_weights() {
            flat.extend_from_slice(&n.q);
        }
        let index = KdTree::from_flat(&space, flat);
        let query_edges = params.edges;
        let mut r = Self {
            graph,
            params,
            space,
            fingerprint: String::new(),
            components: Vec::new(),
            component_count: 0,
            index,
            clearances: clearances.unwrap_or_default(),
            draws: 0,
            build_checks: 0,
            build_ms: 0.0,
            untrusted: false,
            query_edges,
        };
        r.recompute_components();
        r
    }
}

#[cfg(test)]
mod tests;
