//! Roadmaps: collision-free samples joined to their nearest neighbours by valid edges.

use crate::{
    EdgeMode, KdTree, MotionValidator, PlanError, PlanRequest, PlanningSpace, Stats, Stop,
    Termination,
};
use cspace_arm::JointSpace;
use cspace_collision::progress::Work;
use cspace_collision::{Observer, Progress};
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::unionfind::UnionFind;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use web_time::Instant;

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
/// wrap-aware kd-tree over its nodes.
#[derive(Clone, Debug)]
pub struct Roadmap {
    pub(crate) graph: UnGraph<Node, Edge>,
    pub(crate) params: PrmParams,
    pub(crate) space: JointSpace,
    pub(crate) fingerprint: String,
    pub(crate) components: Vec<usize>,
    pub(crate) component_count: usize,
    pub(crate) index: KdTree,
    /// Per-node per-link clearances (certified mode), NaN where not yet computed.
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
        let mut label = vec![usize::MAX; n];
        let mut next = 0;
        self.components = (0..n)
            .map(|i| {
                let r = uf.find_mut(i);
                if label[r] == usize::MAX {
                    label[r] = next;
                    next += 1;
                }
                label[r]
            })
            .collect();
        self.component_count = next;
    }

    /// The clearances of node `i`, computing them if needed (certified mode).
    pub(crate) fn node_clearances(&mut self, i: usize, v: &mut MotionValidator<'_>) -> Vec<f64> {
        let d = self.space.dim();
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
        let d = space.dim();
        let mut flat = Vec::with_capacity(graph.node_count() * d);
        for n in graph.node_weights() {
            flat.extend_from_slice(&n.q);
        }
        let index = KdTree::from_flat(&space, flat);
        let n = graph.node_count();
        let query_edges = params.edges;
        let mut r = Self {
            graph,
            params,
            space,
            fingerprint: String::new(),
            components: Vec::new(),
            component_count: 0,
            index,
            clearances: clearances.unwrap_or_else(|| vec![f64::NAN; n * d]),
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

/// Builds a roadmap for the request's roadmap planner (PRM, PRM* or lazy PRM) over the
/// free space of `space`.
///
/// Draws configurations uniformly (the torus for unlimited joints, the box for limited ones)
/// from a `ChaCha8Rng` seeded with the request's seed until `samples` of them are valid, then
/// joins every node to its `k` nearest neighbours (exact, wrap-aware kd-tree) by edges
/// validated in the request's edge mode (lazy PRM: left unchecked). The request's termination
/// condition (and time limit) is checked before every configuration and edge validated.
///
/// Progress goes to the request's [`progress`](PlanRequest::progress): one
/// [`start`](cspace_collision::Observer::start) with one unit per milestone and one per
/// neighbour slot (`samples · k`, the candidate edges before the pairs listed twice are
/// merged), an [`inc`](cspace_collision::Observer::inc) per sampling batch by the milestones
/// it found and per batch of edges checked by its share of the neighbour slots (lazy PRM checks
/// none: its slots count as done once the neighbours are known), and a
/// [`finish`](cspace_collision::Observer::finish) (also after an error). Reports come from
/// rayon's worker threads; the roadmap is the same with progress on or off.
///
/// The three phases (validating the draws, the neighbour searches, the edge checks) run on the
/// current rayon thread pool (all cores by default; run it inside
/// [`rayon::ThreadPool::install`] to choose). The result does not depend on the number of
/// threads: the draws come from one random stream in order, every check is independent of the
/// others, and the results are assembled in draw and node order, so the same request gives
/// the same roadmap, node for node and edge for edge (and the same statistics but the build
/// time) on any thread count.
///
/// # Errors
/// [`PlanError::BadParameter`] for a bad request or one for another planner,
/// [`PlanError::DrawLimit`] when the free space is too small to find the nodes,
/// [`PlanError::Terminated`] when the termination condition fires first.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Circle, Exact, Obstacle, Progress, ProgressCounter, World};
/// use cspace_prm::{Algorithm, PlanError, PlanRequest, Stop, Termination, build_roadmap};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.5, 0.5), vec![0.25, 0.25])?;
/// let disc = Circle::new(Point2::new(0.8486, 0.5216), 0.1002)?;
/// let exact = Exact::new(World::new(arm, vec![Obstacle::Circle(disc)]));
/// let request = PlanRequest::new(Algorithm::Prm { samples: 300, k: 10 });
/// let roadmap = build_roadmap(&exact, &request)?;
/// assert_eq!(roadmap.node_count(), 300);
/// assert!(roadmap.edge_count() > 300);
///
/// // One thread or four: the same roadmap.
/// let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
/// let four = rayon::ThreadPoolBuilder::new().num_threads(4).build()?;
/// let a = one.install(|| build_roadmap(&exact, &request))?;
/// let b = four.install(|| build_roadmap(&exact, &request))?;
/// assert!(a.segments().eq(b.segments()));
///
/// // Progress: the milestones and the neighbour slots, all done; the same roadmap.
/// let counter = ProgressCounter::new();
/// let reported = request.clone().with_progress(Progress::to(counter.clone()));
/// assert!(build_roadmap(&exact, &reported)?.segments().eq(roadmap.segments()));
/// assert_eq!(counter.length(), Some(300 + 300 * 10));
/// assert_eq!(counter.position(), 300 + 300 * 10);
///
/// // A termination condition stops it.
/// let capped = request.with_termination(Termination::never().with_max_iterations(50));
/// let err = build_roadmap(&exact, &capped).expect_err("capped");
/// assert!(matches!(err, PlanError::Terminated { stop: Stop::Iterations, .. }));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn build_roadmap<'a>(
    space: impl Into<PlanningSpace<'a>>,
    request: &PlanRequest,
) -> Result<Roadmap, PlanError> {
    request.validate()?;
    let params = request.roadmap_params()?;
    build(
        space.into(),
        &params,
        &request.stop_condition(),
        &request.progress,
    )
}

/// Work units of a roadmap of `params` in `dim` dimensions, as [`build`] reports them: one
/// per milestone and one per neighbour slot (`samples · k`, the candidate edges before the
/// pairs listed twice are merged).
pub(crate) fn roadmap_units(params: &PrmParams, dim: usize) -> u64 {
    let n = params.samples;
    let k = params.roadmap_k(n, dim).min(n.saturating_sub(1));
    (n as u64).saturating_add((n as u64).saturating_mul(k as u64))
}

/// Single-core nanoseconds a roadmap of `params` on `checker` may take, roughly (for a caller
/// deciding whether a bar is worth drawing, see [`cspace_collision::AUTO_BAR_THRESHOLD_NS`]):
/// a collision check costs about 20 ns per link and obstacle, a milestone about ten checks and
/// its neighbour search, a certified edge about eight checks, a discrete edge one per
/// `resolution / 0.3` (measured on the study's problem and a 7-link arm among 30 discs).
fn estimate_ns(space: PlanningSpace<'_>, params: &PrmParams, dim: usize) -> f64 {
    let obstacles = space.checker().map_or(1, |c| c.world().obstacles().len());
    let check = 20.0 * space.arm().dof() as f64 * obstacles.max(1) as f64;
    let per_edge = match params.edges {
        EdgeMode::Certified => 8.0,
        EdgeMode::Discrete { resolution } => (0.3 / resolution.max(1e-6)).min(1e4),
    };
    let edges = match params.planner {
        Planner::LazyPrm => 0.0,
        _ => (roadmap_units(params, dim) - params.samples as u64) as f64 / 2.0,
    };
    params.samples as f64 * (10.0 * check + 3000.0) + edges * per_edge * check
}

/// Builds the roadmap of `params` under `termination`, reporting to `progress`: what
/// [`build_roadmap`] runs (and the benchmark's rounds, and re-validation tests).
pub(crate) fn build(
    checker: PlanningSpace<'_>,
    params: &PrmParams,
    termination: &Termination,
    progress: &Progress,
) -> Result<Roadmap, PlanError> {
    params.validate()?;
    let started = Instant::now();
    let pool = Validators::new(checker, params, termination)?;
    let space = pool.space.clone();
    let d = space.dim();
    let certified = params.edges == EdgeMode::Certified;
    let units = roadmap_units(params, d);
    let slots = units - params.samples as u64;
    let work = Work::start(progress, units, estimate_ns(checker, params, d), "roadmap");
    let bar = work.bar();

    let nodes = sample_nodes(&pool, &space, params, bar)?;
    let n = nodes.count;
    let index = KdTree::from_flat(&space, nodes.flat.clone());
    let k = params.roadmap_k(n, d).min(n.saturating_sub(1));
    let lists = neighbour_lists(&index, &nodes.flat, d, k);
    let lazy = params.planner == Planner::LazyPrm;
    let pairs = candidate_pairs(&lists, n, k);
    let (valid, edge_checks) = if lazy || pairs.is_empty() {
        if let Some(b) = bar {
            b.inc(slots);
        }
        (vec![true; pairs.len()], 0)
    } else {
        check_edges(&pool, &nodes, d, certified, &pairs, (bar, slots))
    };
    pool.stopped("checking edges")?;

    // The costs and the nodes' vectors in parallel; the graph itself is filled in order.
    let flat = &nodes.flat;
    let costs: Vec<f64> = pairs
        .par_iter()
        .zip(valid.par_iter())
        .map(|(&(i, j), &ok)| {
            let (i, j) = (i as usize, j as usize);
            if ok {
                space.distance(&flat[i * d..(i + 1) * d], &flat[j * d..(j + 1) * d])
            } else {
                f64::NAN
            }
        })
        .collect();
    let weights: Vec<Node> = flat
        .par_chunks_exact(d.max(1))
        .take(n)
        .map(|q| Node { q: q.to_vec() })
        .collect();
    let edge_count = valid.iter().filter(|&&ok| ok).count();
    let mut graph = UnGraph::<Node, Edge>::with_capacity(n, edge_count);
    for w in weights {
        graph.add_node(w);
    }
    for ((&(i, j), ok), cost) in pairs.iter().zip(valid).zip(costs) {
        if ok {
            graph.add_edge(
                NodeIndex::new(i as usize),
                NodeIndex::new(j as usize),
                Edge {
                    cost,
                    checked: !lazy,
                },
            );
        }
    }
    let mut r = Roadmap {
        graph,
        params: params.clone(),
        space,
        fingerprint: String::new(),
        components: Vec::new(),
        component_count: 0,
        index,
        clearances: if certified {
            nodes.clear
        } else {
            vec![f64::NAN; n * d]
        },
        draws: nodes.draws,
        build_checks: nodes.checks + edge_checks,
        build_ms: 0.0,
        untrusted: false,
        query_edges: params.edges,
    };
    r.recompute_components();
    r.build_ms = started.elapsed().as_secs_f64() * 1e3;
    Ok(r)
}

/// Motion validators shared by the worker threads of one build: a task takes one (or makes
/// one when all are taken) and gives it back, so at most one per thread is ever made. A
/// validator keeps no state between checks but its counter, so which one checks what does not
/// change any answer.
struct Validators<'a> {
    checker: PlanningSpace<'a>,
    params: &'a PrmParams,
    space: cspace_arm::JointSpace,
    termination: Termination,
    idle: Mutex<Vec<MotionValidator<'a>>>,
    stop: Mutex<Option<Stop>>,
}

impl<'a> Validators<'a> {
    fn new(
        checker: PlanningSpace<'a>,
        params: &'a PrmParams,
        termination: &Termination,
    ) -> Result<Self, PlanError> {
        let first = Self::make(checker, params, termination)?;
        Ok(Self {
            checker,
            params,
            space: first.space().clone(),
            termination: termination.clone(),
            idle: Mutex::new(vec![first]),
            stop: Mutex::new(None),
        })
    }

    fn make(
        checker: PlanningSpace<'a>,
        params: &PrmParams,
        termination: &Termination,
    ) -> Result<MotionValidator<'a>, PlanError> {
        Ok(MotionValidator::new(checker, params.edges)?
            .with_probe_limit(params.probe_limit)
            .with_termination(termination.clone()))
    }

    /// `Err(Terminated)` once some validator has been stopped by the termination condition.
    fn stopped(&self, during: &'static str) -> Result<(), PlanError> {
        let stop = self.stop.lock().ok().and_then(|s| *s);
        match stop {
            Some(stop) => Err(PlanError::Terminated { stop, during }),
            None => Ok(()),
        }
    }

    /// Runs `f` with a validator; returns its result and the collision checks it made.
    fn with<R>(&self, f: impl FnOnce(&mut MotionValidator<'a>) -> R) -> (R, u64) {
        let taken = self.idle.lock().ok().and_then(|mut idle| idle.pop());
        let mut v = match taken {
            Some(v) => v,
            // The parameters were validated when the first one was made: this cannot fail.
            #[allow(clippy::expect_used)]
            None => Self::make(self.checker, self.params, &self.termination)
                .expect("validated parameters"),
        };
        let before = v.checks();
        let r = f(&mut v);
        let checks = v.checks() - before;
        if let Some(stop) = v.stopped()
            && let Ok(mut s) = self.stop.lock()
        {
            s.get_or_insert(stop);
        }
        if let Ok(mut idle) = self.idle.lock() {
            idle.push(v);
        }
        (r, checks)
    }
}

/// The valid draws of a roadmap: configurations (flat, `d` numbers each), their per-link
/// clearances (certified mode, else empty), how many draws it took and the checks spent.
struct Samples {
    flat: Vec<f64>,
    clear: Vec<f64>,
    count: usize,
    draws: usize,
    checks: u64,
}

/// Draws in one parallel batch at most (bounds the memory of a batch).
const MAX_BATCH: usize = 1 << 16;

/// Draws per parallel task: enough work to be worth a task, few enough to balance.
const TASK_DRAWS: usize = 64;

/// Samples `params.samples` valid configurations. The draws come from one seeded stream in
/// order, in batches; each batch is validated in parallel and its results are taken in draw
/// order up to the one that completes the roadmap, exactly as drawing and checking them one by
/// one would (the draws after it are checked but do not count, in the draws or in the checks).
fn sample_nodes(
    pool: &Validators<'_>,
    space: &cspace_arm::JointSpace,
    params: &PrmParams,
    bar: Option<&dyn Observer>,
) -> Result<Samples, PlanError> {
    let d = space.dim();
    let certified = params.edges == EdgeMode::Certified;
    let limit = params.draw_limit();
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut out = Samples {
        flat: Vec::with_capacity(params.samples * d),
        clear: Vec::with_capacity(if certified { params.samples * d } else { 0 }),
        count: 0,
        draws: 0,
        checks: 0,
    };
    let mut batch: Vec<f64> = Vec::new();
    let mut q = vec![0.0; d];
    while out.count < params.samples {
        pool.stopped("sampling")?;
        if out.draws >= limit {
            return Err(PlanError::DrawLimit {
                draws: out.draws,
                found: out.count,
                wanted: params.samples,
            });
        }
        // Enough draws for the nodes still missing at the free fraction seen so far, plus a
        // margin; the size depends only on what came before, never on the thread count.
        let wanted = params.samples - out.count;
        let rate = if out.count == 0 {
            1.0
        } else {
            out.count as f64 / out.draws as f64
        };
        let size = ((wanted as f64 / rate * 1.1) as usize + TASK_DRAWS)
            .clamp(TASK_DRAWS, MAX_BATCH)
            .min(limit - out.draws);
        batch.clear();
        for _ in 0..size {
            space.sample_into(&mut rng, &mut q);
            batch.extend_from_slice(&q);
        }
        let mut valid = vec![false; size];
        let mut checks = vec![0u64; size];
        let mut clear = vec![f64::NAN; size * d];
        batch
            .par_chunks(TASK_DRAWS * d)
            .zip(valid.par_chunks_mut(TASK_DRAWS))
            .zip(checks.par_chunks_mut(TASK_DRAWS))
            .zip(clear.par_chunks_mut(TASK_DRAWS * d))
            .for_each(|(((qs, ok), ch), cl)| {
                pool.with(|v| {
                    for (((q, ok), ch), c) in qs
                        .chunks_exact(d)
                        .zip(ok.iter_mut())
                        .zip(ch.iter_mut())
                        .zip(cl.chunks_exact_mut(d))
                    {
                        let before = v.checks();
                        *ok = v.valid_with_clearances(q, c);
                        *ch = v.checks() - before;
                    }
                });
            });
        let found = out.count;
        for t in 0..size {
            out.draws += 1;
            out.checks += checks[t];
            if valid[t] {
                out.flat.extend_from_slice(&batch[t * d..(t + 1) * d]);
                if certified {
                    out.clear.extend_from_slice(&clear[t * d..(t + 1) * d]);
                }
                out.count += 1;
                if out.count == params.samples {
                    break;
                }
            }
        }
        if let Some(b) = bar {
            b.inc((out.count - found) as u64);
        }
    }
    pool.stopped("sampling")?;
    Ok(out)
}

/// Nodes per parallel neighbour-search task.
const TASK_NODES: usize = 64;

/// The `k` nearest other nodes of every node (`u32::MAX` where fewer exist), `k` per node, in
/// node order. The searches run in parallel, in the tree's order (neighbouring queries visit
/// the same nodes), each into the fixed slot of its node.
fn neighbour_lists(index: &KdTree, flat: &[f64], d: usize, k: usize) -> Vec<u32> {
    let n = flat.len() / d.max(1);
    let mut lists = vec![u32::MAX; n * k];
    if k == 0 {
        return lists;
    }
    let order = index.tree_order();
    let mut by_tree = vec![u32::MAX; n * k];
    by_tree
        .par_chunks_mut(TASK_NODES * k)
        .zip(order.par_chunks(TASK_NODES))
        .for_each_init(
            || (Vec::with_capacity(k), crate::knn::Scratch::default()),
            |(buf, scratch), (slots, ids)| {
                for (row, &i) in slots.chunks_exact_mut(k).zip(ids) {
                    let i = i as usize;
                    index.nearest_with(&flat[i * d..(i + 1) * d], k, Some(i), buf, scratch);
                    for (slot, &(_, j)) in row.iter_mut().zip(buf.iter()) {
                        *slot = j;
                    }
                }
            },
        );
    for (row, &i) in by_tree.chunks_exact(k).zip(order) {
        let i = i as usize;
        lists[i * k..(i + 1) * k].copy_from_slice(row);
    }
    lists
}

/// Every unordered pair of neighbours once, `(i, j)` from node `i`'s list, in node order then
/// list order: from the lower index, or from the higher one when the lower does not list it.
/// Listed in parallel, chunk by chunk of nodes, and joined in node order.
fn candidate_pairs(lists: &[u32], n: usize, k: usize) -> Vec<(u32, u32)> {
    let chunks: Vec<Vec<(u32, u32)>> = (0..n.div_ceil(TASK_NODES))
        .into_par_iter()
        .map(|c| {
            let mut pairs = Vec::with_capacity(TASK_NODES * k);
            for i in c * TASK_NODES..((c + 1) * TASK_NODES).min(n) {
                for &j in &lists[i * k..(i + 1) * k] {
                    if j == u32::MAX {
                        continue;
                    }
                    let ju = j as usize;
                    if ju < i && lists[ju * k..(ju + 1) * k].contains(&(i as u32)) {
                        continue;
                    }
                    pairs.push((i as u32, j));
                }
            }
            pairs
        })
        .collect();
    let mut pairs = Vec::with_capacity(chunks.iter().map(Vec::len).sum());
    for c in chunks {
        pairs.extend_from_slice(&c);
    }
    pairs
}

/// Edges per parallel edge-check task.
const TASK_EDGES: usize = 32;

/// Validates every candidate edge in parallel: whether each is valid, in order, and the
/// collision checks spent. Each batch checked advances `bar` by its share of `slots` units
/// (the shares of all batches add up to `slots` exactly, in whatever order they finish).
fn check_edges(
    pool: &Validators<'_>,
    nodes: &Samples,
    d: usize,
    certified: bool,
    pairs: &[(u32, u32)],
    (bar, slots): (Option<&dyn Observer>, u64),
) -> (Vec<bool>, u64) {
    let done = AtomicU64::new(0);
    let total = pairs.len().max(1) as u128;
    let share = |pairs_done: u64| (slots as u128 * pairs_done as u128 / total) as u64;
    let none: [f64; 0] = [];
    let flat = &nodes.flat;
    let clear = &nodes.clear;
    let mut valid = vec![false; pairs.len()];
    let checks: u64 = pairs
        .par_chunks(TASK_EDGES)
        .zip(valid.par_chunks_mut(TASK_EDGES))
        .map(|(ps, ok)| {
            let checks = pool
                .with(|v| {
                    for (&(i, j), ok) in ps.iter().zip(ok.iter_mut()) {
                        let (i, j) = (i as usize, j as usize);
                        let (a, b) = (&flat[i * d..(i + 1) * d], &flat[j * d..(j + 1) * d]);
                        *ok = if certified {
                            v.motion_valid_between(
                                a,
                                &clear[i * d..(i + 1) * d],
                                b,
                                &clear[j * d..(j + 1) * d],
                            )
                        } else {
                            v.motion_valid_between(a, &none, b, &none)
                        };
                    }
                })
                .1;
            // A batch cut short by the termination condition is not done.
            if let Some(b) = bar
                && pool.stopped("").is_ok()
            {
                let len = ps.len() as u64;
                let after = done.fetch_add(len, Ordering::Relaxed) + len;
                let units = share(after) - share(after - len);
                if units > 0 {
                    b.inc(units);
                }
            }
            checks
        })
        .sum();
    (valid, checks)
}
