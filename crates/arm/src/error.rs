use thiserror::Error;

/// What can be wrong with an arm or with a configuration handed to it.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ArmError {
    /// An arm needs at least one link.
    #[error("an arm needs at least one link, got none")]
    NoLinks,
    /// A link length that is not a finite number above zero.
    #[error("link {} has length {length}: a link length must be a finite number > 0", .index + 1)]
    BadLinkLength {
        /// Which link.
        index: usize,
        /// The offending length.
        length: f64,
    },
    /// A link radius that is negative or not finite.
    #[error("link radius {radius} is not allowed: it must be a finite number >= 0")]
    BadLinkRadius {
        /// The offending radius.
        radius: f64,
    },
    /// A base point with a non-finite coordinate.
    #[error("base ({x}, {y}) is not allowed: both coordinates must be finite")]
    BadBase {
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
    },
    /// A joint limit that breaks a rule of [`crate::JointLimit::validate`].
    #[error("joint {joint} limits: {rule}")]
    BadLimit {
        /// Which joint.
        joint: usize,
        /// The rule that fails, as a sentence.
        rule: String,
    },
    /// A vector of the wrong length.
    #[error("{what} has {got} entries, the arm has {expected} joints")]
    WrongDimension {
        /// What was given (`"configuration"`, `"limits"`, …).
        what: &'static str,
        /// The number of joints.
        expected: usize,
        /// The number of entries given.
        got: usize,
    },
    /// A joint angle that is NaN or infinite.
    #[error("joint {joint} angle is {value}: angles must be finite numbers")]
    NonFiniteAngle {
        /// Which joint.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// Analytic inverse kinematics exists here for 2-link arms only.
    #[error("analytic inverse kinematics needs a 2-link arm, this one has {dof} links")]
    IkNeedsTwoLinks {
        /// The arm's number of links.
        dof: usize,
    },
}
