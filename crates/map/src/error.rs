use thiserror::Error;

/// Formats a byte count for people: `1.50 GiB`, `12.0 MiB`, `512 B`.
pub fn human_bytes(bytes: u128) -> String {
    const KIB: f64 = 1024.0;
    let b = bytes as f64;
    if b >= KIB * KIB * KIB {
        format!("{:.2} GiB", b / (KIB * KIB * KIB))
    } else if b >= KIB * KIB {
        format!("{:.1} MiB", b / (KIB * KIB))
    } else if b >= KIB {
        format!("{:.1} KiB", b / KIB)
    } else {
        format!("{bytes} B")
    }
}

/// What can go wrong when building or using a map.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MapError {
    /// The grid would need more memory than the budget allows.
    #[error(
        "the grid would need {} ({needed} bytes), more than the memory budget of {} ({budget} bytes): lower the resolution or raise the budget",
        human_bytes(*needed), human_bytes(*budget)
    )]
    OverBudget {
        /// Bytes the grid would take.
        needed: u128,
        /// The budget, in bytes.
        budget: u128,
    },
    /// Fewer than 2 samples per joint.
    #[error("resolution {resolution} is too small: a map needs at least 2 samples per joint")]
    ResolutionTooSmall {
        /// The resolution asked for.
        resolution: usize,
    },
    /// A full grid was asked for an arm with more than 3 joints.
    #[error(
        "a full grid covers at most 3 joints, this arm has {dof}: take a 2-D slice through two joints instead"
    )]
    TooManyJoints {
        /// The arm's number of joints.
        dof: usize,
    },
    /// A slice through joints that do not exist or through the same joint twice.
    #[error(
        "slice through joints {first} and {second} is not possible on a {dof}-joint arm: {why}"
    )]
    BadSlice {
        /// First slice joint.
        first: usize,
        /// Second slice joint.
        second: usize,
        /// The arm's number of joints.
        dof: usize,
        /// Why not.
        why: &'static str,
    },
    /// A configuration (or the fixed values of a slice) of the wrong length or with a
    /// non-finite entry.
    #[error(transparent)]
    Arm(#[from] cspace_arm::ArmError),
    /// The method asked for cannot build this map.
    #[error("the {method} method cannot build this map: {why}")]
    MethodUnavailable {
        /// The method's name.
        method: &'static str,
        /// Why not.
        why: &'static str,
    },
    /// A task-space raster with a bad rectangle or width.
    #[error("bad task-space raster: {why}")]
    BadRaster {
        /// What is wrong.
        why: String,
    },
    /// An operation that needs a 2-D map got another.
    #[error("{what} needs a 2-D map, this one has {dims} dimensions")]
    NotTwoDimensional {
        /// The operation.
        what: &'static str,
        /// The map's dimensions.
        dims: usize,
    },
    /// The request's stop test ([`MapRequest::stop_when`](crate::MapRequest::stop_when)) fired
    /// before the map was finished.
    #[error("stopped before the map was finished")]
    Stopped,
}
