//! Start and goal: setting them from the arm, and whether each can be planned from (the
//! exact back end's verdict, the C-space map's connectivity), as the side panel and the status
//! line tell it.

use super::Explorer;
use super::status::Cause;
use cspace_collision::{CollisionChecker, Hit};
use cspace_prm::Goal;
use nalgebra::Point2;

/// Whether one end of the query (start or goal) can be planned from.
#[derive(Clone, Debug, PartialEq)]
pub enum EndState {
    /// Collision-free.
    Free,
    /// In collision with these (obstacle indices from 0, other links).
    Colliding(Vec<Hit>),
    /// A goal point out of the arm's reach.
    OutOfReach,
    /// A goal point every pose reaching it collides there.
    NoFreePose,
}

impl EndState {
    /// Whether planning can use it.
    pub fn is_free(&self) -> bool {
        matches!(self, EndState::Free)
    }

    /// A sentence about end `what` ("start", "goal", "goal point") in this state: "the goal
    /// is in collision (hits obstacle 2)", "every pose reaching the goal point collides".
    pub fn sentence(&self, what: &str) -> String {
        match self {
            EndState::NoFreePose => format!("every pose reaching the {what} collides"),
            other => format!("the {what} is {}", other.describe()),
        }
    }

    /// A short phrase for the side panel: "free", "hits obstacle 2", … Obstacles are numbered
    /// from 1, as the workspace pane labels them.
    pub fn describe(&self) -> String {
        match self {
            EndState::Free => "free".into(),
            EndState::Colliding(hits) => {
                let mut obstacles: Vec<usize> = hits
                    .iter()
                    .filter_map(|h| match h {
                        Hit::Obstacle(o) => Some(o + 1),
                        Hit::Link(_) => None,
                    })
                    .collect();
                obstacles.sort_unstable();
                obstacles.dedup();
                let mut parts = Vec::new();
                if !obstacles.is_empty() {
                    let list: Vec<String> = obstacles.iter().map(|o| o.to_string()).collect();
                    parts.push(format!(
                        "hits obstacle{} {}",
                        if obstacles.len() > 1 { "s" } else { "" },
                        list.join(", ")
                    ));
                }
                if hits.iter().any(|h| matches!(h, Hit::Link(_))) {
                    parts.push("the arm hits itself".into());
                }
                format!("in collision ({})", parts.join("; "))
            }
            EndState::OutOfReach => "out of reach".into(),
            EndState::NoFreePose => "every pose reaching it collides".into(),
        }
    }
}

/// What the C-space map says about whether start and goal can be joined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Connectivity {
    /// The map cannot tell (no map yet, a slice of a longer arm, an end on a colliding cell).
    Unknown,
    /// Start and goal lie in one free region of the map.
    Connected,
    /// Start and goal lie in different free regions: no path exists at this resolution.
    Separate,
}

/// The query as the side panel shows it before and after planning.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryCheck {
    /// The start, if set.
    pub start: Option<EndState>,
    /// The goal, if set.
    pub goal: Option<EndState>,
    /// Whether the map joins them.
    pub connectivity: Connectivity,
}

impl Explorer {
    /// Uses the current configuration as the plan's start.
    pub fn set_start_here(&mut self) {
        self.planning.set_start(self.q.clone());
        self.say_query();
    }

    /// Uses the current configuration as the plan's goal.
    pub fn set_goal_here(&mut self) {
        self.planning.set_goal(Goal::Config(self.q.clone()));
        self.say_query();
    }

    /// Uses the end-effector point `p` as the plan's goal (the modifier-click in the workspace).
    pub fn set_goal_point(&mut self, p: Point2<f64>) {
        self.planning.set_goal(Goal::point(p));
        self.say_query();
    }

    /// Puts what is wrong with the query (if anything) on the status line.
    pub(super) fn say_query(&mut self) {
        if let Some(problem) = self.query_problem() {
            self.say(problem, Cause::Query);
        }
    }

    /// The state of one end: configuration `q` free or colliding with what, by the exact
    /// back end the planner uses (see [`shown`](Self::shown) for why).
    pub(super) fn end_state(&self, q: &[f64]) -> EndState {
        let report = self.exact.report(q);
        if report.contacts.is_empty() {
            EndState::Free
        } else {
            EndState::Colliding(report.contacts.iter().map(|c| c.with).collect())
        }
    }

    /// The configurations that put the end effector at `p` (2-link arms: both elbows;
    /// `None` for longer arms, where the explorer cannot list them).
    pub(super) fn goal_poses(&self, p: Point2<f64>) -> Option<Vec<Vec<f64>>> {
        let arm = &self.scene().arm;
        (arm.dof() == 2).then(|| {
            arm.inverse_kinematics(p)
                .map(|s| s.iter().map(|s| s.angles.to_vec()).collect())
                .unwrap_or_default()
        })
    }

    /// Start and goal, each free or in collision, and whether the C-space map joins them
    /// (computed on the torus of a 2-link arm's whole C-space; unknown on slices).
    pub fn query_check(&self) -> QueryCheck {
        let start = self.planning.start().map(|s| self.end_state(s));
        let mut goal_configs: Vec<Vec<f64>> = Vec::new();
        let goal = self.planning.goal().map(|g| match g {
            Goal::Config(q) => {
                goal_configs.push(q.clone());
                self.end_state(q)
            }
            Goal::Point { target, .. } => match self.goal_poses(*target) {
                None => EndState::Free,
                Some(poses) if poses.is_empty() => EndState::OutOfReach,
                Some(poses) => {
                    goal_configs = poses
                        .into_iter()
                        .filter(|q| !self.exact.collides(q))
                        .collect();
                    if goal_configs.is_empty() {
                        EndState::NoFreePose
                    } else {
                        EndState::Free
                    }
                }
            },
        });
        let connectivity = match (&self.components, self.planning.start(), &start, &goal) {
            (Some((_, comps)), Some(s), Some(EndState::Free), Some(EndState::Free))
                if !goal_configs.is_empty() =>
            {
                let map = self.jobs.cspace().map(|v| &v.map);
                let label = |q: &[f64]| {
                    map.and_then(|m| m.nearest_cell(q).ok())
                        .and_then(|c| comps.label(c[0], c[1]))
                };
                match label(s) {
                    None => Connectivity::Unknown,
                    Some(ls) => {
                        let goals: Vec<Option<usize>> =
                            goal_configs.iter().map(|g| label(g)).collect();
                        if goals.contains(&Some(ls)) {
                            Connectivity::Connected
                        } else if goals.iter().all(|g| g.is_some()) {
                            Connectivity::Separate
                        } else {
                            Connectivity::Unknown
                        }
                    }
                }
            }
            _ => Connectivity::Unknown,
        };
        QueryCheck {
            start,
            goal,
            connectivity,
        }
    }

    /// Why planning cannot succeed, as a sentence, when the state already tells: an end in
    /// collision or out of reach, or start and goal in different free regions of the map.
    pub fn query_problem(&self) -> Option<String> {
        let check = self.query_check();
        if let Some(s) = check.start.as_ref().filter(|s| !s.is_free()) {
            return Some(format!("{}: move it first", s.sentence("start")));
        }
        if let Some(g) = check.goal.as_ref().filter(|g| !g.is_free()) {
            let what = match self.planning.goal() {
                Some(Goal::Point { .. }) => "goal point",
                _ => "goal",
            };
            return Some(format!("{}: move it first", g.sentence(what)));
        }
        if check.connectivity == Connectivity::Separate {
            let n = self.jobs.cspace().map_or(0, |v| v.map.resolution());
            return Some(format!(
                "start and goal lie in different free regions of the {n}² C-space map: no path \
                 exists at this resolution (no number of roadmap samples finds one; move an obstacle)"
            ));
        }
        None
    }
}
