//! The status line: a message and what it is about, so it is cleared when its cause goes.

use super::Drawing;
use super::Explorer;
use cspace_prm::Goal;

/// What a status message is about, so it goes when its cause does.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Cause {
    /// Nothing that changes by itself (what was saved, exported, …).
    Plain,
    /// What is wrong with the query: re-read every frame, cleared once nothing is.
    Query,
    /// A plan that failed on this scene generation with this start and goal: cleared when
    /// either changes.
    Plan {
        generation: u64,
        start: Option<Vec<f64>>,
        goal: Option<Goal>,
    },
    /// A shape being drawn that was refused: cleared when the drawing is dropped or done.
    Drawing,
}

impl Explorer {
    pub(super) fn report(&mut self, r: Result<(), String>) {
        if let Err(e) = r {
            self.say(e, Cause::Drawing);
        }
    }

    /// Puts `message` on the status line, to be cleared when `cause` goes.
    pub(super) fn say(&mut self, message: impl Into<String>, cause: Cause) {
        self.status = message.into();
        self.cause = (cause, self.status.clone());
    }

    /// Clears the status message when what it described has changed: a query problem that is
    /// fixed (or another now), a failed plan whose scene, start or goal changed, a refused
    /// shape that was dropped.
    pub(super) fn follow_status(&mut self) {
        if self.cause.1 != self.status {
            // Replaced by a message that is not followed.
            return;
        }
        match &self.cause.0 {
            Cause::Plain => {}
            Cause::Query => match self.query_problem() {
                Some(p) => self.say(p, Cause::Query),
                None => self.say("", Cause::Plain),
            },
            Cause::Plan {
                generation,
                start,
                goal,
            } => {
                if *generation != self.edit.generation()
                    || start.as_deref() != self.planning.start()
                    || goal.as_ref() != self.planning.goal()
                {
                    self.say("", Cause::Plain);
                }
            }
            Cause::Drawing => {
                if self.edit.drawing() == &Drawing::None {
                    self.say("", Cause::Plain);
                }
            }
        }
    }

    /// The last message for the status line (errors, what was saved).
    pub fn status(&self) -> &str {
        &self.status
    }

    /// Sets the status line.
    pub fn set_status(&mut self, message: impl Into<String>) {
        self.say(message, Cause::Plain);
    }
}
