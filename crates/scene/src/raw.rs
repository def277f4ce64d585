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
    #[serde(default, deserialize_with = "bounded_obstacles")]
    pub obstacles: Vec<Table<RawObstacle>>,
    pub query: Option<Table<RawQuery>>,
}

/// The obstacle list, refused as soon as it holds more than [`crate::MAX_OBSTACLES`] entries,
/// before the rest is read.
fn bounded_obstacles<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Vec<Table<RawObstacle>>, D::Error> {
    struct Bounded;
    impl<'de> Visitor<'de> for Bounded {
        type Value = Vec<Table<RawObstacle>>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a sequence of obstacles")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> Result<Self::Value, A::Error> {
            let mut out = Vec::new();
            while let Some(o) = seq.next_element()? {
                if out.len() == crate::MAX_OBSTACLES {
                    return Err(serde::de::Error::custom(format!(
                        "more than the {} obstacles a scene may have",
                        crate::MAX_OBSTACLES
                    )));
                }
                out.push(o);
            }
            Ok(out)
        }
    }
    deserializer.deserialize_seq(Bounded)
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
    pub max_velocity: Option<Vec<f64>>,
    pub max_acceleration: Option<Vec<f64>>,
}

/// `[workspace]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawWorkspace {
    pub min: Option<Vec<f64>>,
    pub max: Option<Vec<f64>>,
}

/// One `[[obstacles]]` entry: exactly one of `circle`, `polygon`, `occupancy`, `scan` and
/// `points` (with `unknown` beside an `occupancy` only, `pose` beside a `scan` only, and
/// `point_radius` and `thin` beside `scan` or `points`).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub circle: Option<Table<RawCircle>>,
    pub polygon: Option<Vec<Vec<f64>>>,
    pub occupancy: Option<String>,
    pub unknown: Option<String>,
    /// The occupancy map already read (a scene given as values carries it): then
    /// `occupancy` is not read from disk.
    #[serde(skip)]
    pub map: Option<crate::OccupancyMap>,
    pub scan: Option<String>,
    pub pose: Option<Vec<f64>>,
    pub points: Option<RawPoints>,
    pub point_radius: Option<f64>,
    /// `thin = cell`: merge the points of each `cell`-metre grid cell (conservatively).
    pub thin: Option<f64>,
}

/// `points = "cloud.npy"` (a file) or `points = [[x, y], ...]` (inline).
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum RawPoints {
    File(String),
    Inline(Vec<Vec<f64>>),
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
