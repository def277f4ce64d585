//! The file schema as plain serde structs, before validation.
//!
//! Every struct denies unknown fields. Fields whose absence deserves a better message than
//! serde's "missing field" are `Option`s and are checked in validation.

use cspace_arm::AngleConvention;
use serde::Deserialize;
use serde::de::{Deserializer, MapAccess, Visitor, value::MapAccessDeserializer};
use std::fmt;
use std::marker::PhantomData;

/// A table read only from a TOML table / JSON object. serde's derived structs also accept an
/// array of the fields in order (`circle = [[0, 0], 1]`), an undocumented form this refuses.
#[derive(Clone, Debug, Default)]
pub(crate) struct Table<T>(pub T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Table<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct TableVisitor<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for TableVisitor<T> {
            type Value = Table<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table (TOML `{ key = value, ... }` or `[name]`, JSON object)")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                T::deserialize(MapAccessDeserializer::new(map)).map(Table)
            }
        }
        deserializer.deserialize_map(TableVisitor(PhantomData))
    }
}

/// The whole file.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScene {
    pub name: Option<String>,
    pub arm: Option<Table<RawArm>>,
    pub workspace: Option<Table<RawWorkspace>>,
    #[serde(default)]
    pub obstacles: Vec<Table<RawObstacle>>,
    pub query: Option<Table<RawQuery>>,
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

/// One `[[obstacles]]` entry: exactly one of `circle`, `polygon` and `occupancy` (with
/// `unknown` beside an `occupancy` only).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub circle: Option<Table<RawCircle>>,
    pub polygon: Option<Vec<Vec<f64>>>,
    pub occupancy: Option<String>,
    pub unknown: Option<String>,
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
