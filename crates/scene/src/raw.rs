//! The file schema as plain serde structs, before validation.
//!
//! Every struct denies unknown fields. Fields whose absence deserves a better message than
//! serde's "missing field" are `Option`s and are checked in validation.

use cspace_arm::AngleConvention;
use serde::Deserialize;

/// The whole file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    pub name: Option<String>,
    pub arm: Option<RawArm>,
    pub workspace: Option<RawWorkspace>,
    #[serde(default)]
    pub obstacles: Vec<RawObstacle>,
    pub query: Option<RawQuery>,
}

/// `[arm]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawArm {
    pub base: Option<Vec<f64>>,
    pub links: Option<Vec<f64>>,
    pub link_radius: Option<f64>,
    pub angles: Option<AngleConvention>,
    pub limits: Option<Vec<Vec<f64>>>,
    pub self_collision: Option<bool>,
}

/// `[workspace]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWorkspace {
    pub min: Option<Vec<f64>>,
    pub max: Option<Vec<f64>>,
}

/// One `[[obstacles]]` entry: exactly one of `circle` and `polygon`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub circle: Option<RawCircle>,
    pub polygon: Option<Vec<Vec<f64>>>,
}

/// `circle = { center, radius }`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCircle {
    pub center: Option<Vec<f64>>,
    pub radius: Option<f64>,
}

/// `[query]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawQuery {
    pub start: Option<Vec<f64>>,
    pub goal: Option<Vec<f64>>,
    pub goal_point: Option<Vec<f64>>,
}
