//! The errors planning can end in.

use cspace_collision::{Contact, Hit};
use thiserror::Error;

/// Which end of a query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum End {
    /// The start configuration.
    Start,
    /// The goal configuration.
    Goal,
}

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            End::Start => "start",
            End::Goal => "goal",
        })
    }
}

/// Why a configuration can't be used: the contacts, written out for people (links and
/// obstacles counted from 1, as every message of the project counts them).
pub(crate) fn describe_contacts(contacts: &[Contact]) -> String {
    if contacts.is_empty() {
        return "it lies closer than the certified clearance margin to an obstacle".to_string();
    }
    contacts
        .iter()
        .filter(|c| match c.with {
            // Each self pair is listed twice; say it once.
            Hit::Link(other) => c.link < other,
            Hit::Obstacle(_) => true,
        })
        .map(|c| match c.with {
            Hit::Obstacle(o) => format!("link {} touches obstacle {}", c.link + 1, o + 1),
            Hit::Link(other) => format!("link {} touches link {}", c.link + 1, other + 1),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Everything that can go wrong while building a roadmap, querying it, or loading one.
#[derive(Debug, Error)]
pub enum PlanError {
    /// The start or goal configuration collides (or, with certified edges, lies within the
    /// clearance margin of an obstacle).
    #[error("the {end} configuration {config:?} is in collision: {}", describe_contacts(.contacts))]
    InCollision {
        /// Start or goal.
        end: End,
        /// The configuration.
        config: Vec<f64>,
        /// What touches what (from the back end's report).
        contacts: Vec<Contact>,
    },
    /// A query with no answer on this roadmap.
    #[error(
        "no path: {}; roadmap of {nodes} nodes, {edges} edges, {components} components; try more samples",
        if !*.start_connected { "the start could not be connected to the roadmap".to_string() }
        else if !*.goal_connected { "the goal could not be connected to the roadmap".to_string() }
        else if *.different_components { "start and goal lie in different roadmap components".to_string() }
        else { "every candidate path had an invalid edge".to_string() }
    )]
    NoPath {
        /// Whether the start connected to at least one roadmap node.
        start_connected: bool,
        /// Whether the goal connected to at least one roadmap node.
        goal_connected: bool,
        /// Whether start and goal ended up in different components.
        different_components: bool,
        /// Roadmap size.
        nodes: usize,
        /// Roadmap edges.
        edges: usize,
        /// Roadmap components.
        components: usize,
    },
    /// The grid planner's free cells do not join the start's cell to the goal's: no path at
    /// this resolution.
    #[error(
        "no path on the {resolution}×{resolution} grid: the start and goal cells are not connected by free cells (or one of them is a colliding cell at this resolution); try a finer grid resolution"
    )]
    NoGridPath {
        /// Samples per joint of the map searched.
        resolution: usize,
    },
    /// A vector of the wrong length.
    #[error("{what} has {got} entries, the arm has {expected} joints")]
    WrongDimension {
        /// What was given.
        what: &'static str,
        /// The arm's number of joints.
        expected: usize,
        /// The number of entries given.
        got: usize,
    },
    /// A configuration with a non-finite angle or outside the joint limits.
    #[error("the {end} configuration {config:?} is not in the joint space: {reason}")]
    BadConfiguration {
        /// Start or goal.
        end: End,
        /// The configuration.
        config: Vec<f64>,
        /// Why.
        reason: String,
    },
    /// A parameter outside its allowed range.
    #[error("bad parameter {name} = {value}: {rule}")]
    BadParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value, printed.
        value: String,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// Sampling drew as many configurations as allowed without finding enough free ones.
    #[error(
        "drew {draws} configurations (the limit) and found only {found} of the {wanted} collision-free samples asked for; the free space may be tiny: raise the draw limit or ask for fewer samples"
    )]
    DrawLimit {
        /// Configurations drawn.
        draws: usize,
        /// Free ones found.
        found: usize,
        /// Free ones asked for.
        wanted: usize,
    },
    /// A bounded loop ran out (lazy re-planning rounds, goal sampling, …).
    #[error("{what} reached its limit of {limit}")]
    LimitExceeded {
        /// What ran out.
        what: &'static str,
        /// The limit.
        limit: usize,
    },
    /// A goal given as an end-effector point that no free configuration reaches.
    #[error("no collision-free configuration puts the end effector at ({x}, {y}): {reason}")]
    GoalUnreachable {
        /// Target x.
        x: f64,
        /// Target y.
        y: f64,
        /// Why.
        reason: String,
    },
    /// The roadmap was built for another scene.
    #[error(
        "the roadmap was built for scene `{found}`, not for `{expected}`: build a new roadmap for this scene"
    )]
    FingerprintMismatch {
        /// The fingerprint asked for.
        expected: String,
        /// The fingerprint in the file.
        found: String,
    },
    /// The roadmap's joint space differs from the arm's.
    #[error("the roadmap's joint space does not match the arm's: {reason}")]
    SpaceMismatch {
        /// What differs.
        reason: String,
    },
    /// A roadmap file that is damaged, truncated, or not a roadmap.
    #[error("the roadmap file is corrupt: {reason}")]
    CorruptRoadmap {
        /// What is wrong.
        reason: String,
    },
    /// The termination condition fired before the planner finished.
    #[error("planning stopped before it finished ({during}): {stop}")]
    Terminated {
        /// Why it stopped.
        stop: crate::Stop,
        /// What the planner was doing.
        during: &'static str,
    },
    /// Certified edges asked of a checker that computes no clearances.
    #[error(
        "the `{checker}` collision checker cannot certify edges: it computes no clearance lower bounds; use discrete edges, or a checker with clearances (exact, parry)"
    )]
    CannotCertify {
        /// The checker's name.
        checker: String,
    },
    /// Reading or writing failed.
    #[error("roadmap I/O failed: {0}")]
    Io(#[from] std::io::Error),
}

impl PlanError {
    /// The exit status a command line should end with: `1` when there is no path (the query
    /// was fine, the roadmap too small or the goal unreachable in it), `2` for everything the
    /// user must change first (start or goal in collision, bad input, bad files).
    pub fn exit_code(&self) -> i32 {
        match self {
            PlanError::NoPath { .. } | PlanError::Terminated { .. } => 1,
            _ => 2,
        }
    }
}
