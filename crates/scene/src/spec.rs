//! Scenes from values, as a program (the Python constructor, a generator) builds them: the
//! file schema as plain data, validated by the same code and with the same messages as a file.

use crate::occupancy::OccupancyMap;
use crate::raw::{
    RawArm, RawCircle, RawObstacle, RawPoints, RawQuery, RawScene, RawWorkspace, Table,
};
use crate::{Goal, Scene, SceneError, validate, write};
use cspace_arm::AngleConvention;
use cspace_collision::Obstacle;

/// A scene as values: the file's tables, unvalidated. [`Scene::from_spec`] validates it as
/// [`Scene::from_toml_str`] validates a file (the same rules, fields and messages:
/// `arm.links[1]`, `obstacles[2].circle.radius`, `query.goal_point`), and [`Scene::to_spec`]
/// gives it back.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneSpec {
    /// The name; `None` takes the origin's file stem, as a file without `name` does.
    pub name: Option<String>,
    /// `[arm]`.
    pub arm: ArmSpec,
    /// `[workspace]`: `(min, max)`, each `[x, y]`; `None` is the unit square.
    pub workspace: Option<(Vec<f64>, Vec<f64>)>,
    /// `[[obstacles]]`, in order.
    pub obstacles: Vec<ObstacleSpec>,
    /// `[query]`.
    pub query: Option<QuerySpec>,
}

/// `[arm]` as values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArmSpec {
    /// `base = [x, y]`.
    pub base: Vec<f64>,
    /// `links = [length, ...]`, metres.
    pub links: Vec<f64>,
    /// `link_radius` (0: segments).
    pub link_radius: f64,
    /// `angles`.
    pub angles: AngleConvention,
    /// `limits = [[lo, hi], ...]`, one pair per joint, or `None` (every joint wraps).
    pub limits: Option<Vec<Vec<f64>>>,
    /// `self_collision`.
    pub self_collision: bool,
    /// `max_velocity = [rad/s, ...]`, one per joint, or `None` (the defaults).
    pub max_velocity: Option<Vec<f64>>,
    /// `max_acceleration = [rad/s², ...]`, one per joint, or `None` (the defaults).
    pub max_acceleration: Option<Vec<f64>>,
}

/// One `[[obstacles]]` entry as values.
#[derive(Clone, Debug, PartialEq)]
pub enum ObstacleSpec {
    /// `circle = { center = [x, y], radius = r }`.
    Circle {
        /// `[x, y]`.
        center: Vec<f64>,
        /// Metres.
        radius: f64,
    },
    /// `polygon = [[x, y], ...]`.
    Polygon(Vec<Vec<f64>>),
    /// `occupancy = "map.yaml"` with the map already read: the entry carries its data, so the
    /// scene can be rebuilt where the file cannot be read (another process, another host).
    Occupancy {
        /// The path the scene file gave (written back by [`Scene::to_toml`]).
        reference: String,
        /// `unknown = "free"`.
        unknown_free: bool,
        /// The map as read.
        map: OccupancyMap,
    },
    /// `points = [[x, y], ...]` with `point_radius`: a point set (a scan's returns, a cloud),
    /// each point a closed disc of `radius` metres.
    Points {
        /// The points, `[x, y]` each.
        points: Vec<Vec<f64>>,
        /// Metres, `≥ 0`.
        radius: f64,
    },
}

/// `[query]` as values: `start`, and exactly one of `goal` and `goal_point`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QuerySpec {
    /// `start = [angles...]` (required: `None` is refused as a file without it is).
    pub start: Option<Vec<f64>>,
    /// `goal = [angles...]`.
    pub goal: Option<Vec<f64>>,
    /// `goal_point = [x, y]`.
    pub goal_point: Option<Vec<f64>>,
}

impl Scene {
    /// Validates a scene given as values, exactly as a file is validated; `origin` names it in
    /// errors (and gives the default name).
    ///
    /// # Example
    /// ```
    /// use cspace_scene::{ArmSpec, ObstacleSpec, Scene, SceneSpec};
    /// let spec = SceneSpec {
    ///     arm: ArmSpec { base: vec![0.5, 0.5], links: vec![0.25, 0.25], ..ArmSpec::default() },
    ///     obstacles: vec![ObstacleSpec::Circle { center: vec![0.2, 0.7], radius: -0.1 }],
    ///     ..SceneSpec::default()
    /// };
    /// let err = Scene::from_spec(&spec, "made.toml").unwrap_err();
    /// assert_eq!(err.field, "obstacles[0].circle.radius");
    /// let spec = SceneSpec { obstacles: vec![], ..spec };
    /// let scene = Scene::from_spec(&spec, "made.toml")?;
    /// assert_eq!((scene.name.as_str(), scene.arm.dof()), ("made", 2));
    /// assert_eq!(Scene::from_spec(&scene.to_spec(), "made.toml")?, scene);
    /// # Ok::<(), cspace_scene::SceneError>(())
    /// ```
    pub fn from_spec(spec: &SceneSpec, origin: &str) -> Result<Scene, SceneError> {
        if spec.obstacles.len() > crate::MAX_OBSTACLES {
            return Err(SceneError::invalid(
                origin,
                "obstacles",
                format!(
                    "{} obstacles given, more than the {} obstacles a scene may have",
                    spec.obstacles.len(),
                    crate::MAX_OBSTACLES
                ),
            ));
        }
        let arm = &spec.arm;
        let raw = RawScene {
            name: spec.name.clone(),
            arm: Some(Table(RawArm {
                base: Some(arm.base.clone()),
                links: Some(arm.links.clone()),
                link_radius: Some(arm.link_radius),
                angles: Some(arm.angles),
                limits: arm.limits.clone(),
                self_collision: Some(arm.self_collision),
                max_velocity: arm.max_velocity.clone(),
                max_acceleration: arm.max_acceleration.clone(),
            })),
            workspace: spec.workspace.as_ref().map(|(min, max)| {
                Table(RawWorkspace {
                    min: Some(min.clone()),
                    max: Some(max.clone()),
                })
            }),
            obstacles: spec
                .obstacles
                .iter()
                .map(|o| Table(raw_obstacle(o)))
                .collect(),
            query: spec.query.as_ref().map(|q| {
                Table(RawQuery {
                    start: q.start.clone(),
                    goal: q.goal.clone(),
                    goal_point: q.goal_point.clone(),
                })
            }),
        };
        validate::validate(raw, &validate::Ctx { file: origin })
    }

    /// The scene as values: [`Scene::from_spec`] with the same origin gives an equal scene.
    /// Occupancy entries carry their maps; obstacles edited since they were made from a map are
    /// given as polygons (as [`Scene::to_toml`] writes them). An arm limited on some joints only
    /// (built in code, not expressible in files) is given with its free joints as `[0, 2π]`.
    pub fn to_spec(&self) -> SceneSpec {
        let arm = &self.arm;
        let limits = arm.limits().iter().any(Option::is_some).then(|| {
            arm.limits()
                .iter()
                .map(|l| match l {
                    Some(l) => vec![l.lo, l.hi],
                    None => vec![0.0, std::f64::consts::TAU],
                })
                .collect()
        });
        let mut obstacles = Vec::with_capacity(self.obstacles.len());
        let mut skip_to = 0;
        for (i, o) in self.obstacles.iter().enumerate() {
            if i < skip_to {
                continue;
            }
            if let Some(grid) = self.occupancy.iter().find(|g| {
                g.obstacles.start == i
                    && !g.obstacles.is_empty()
                    && self
                        .obstacles
                        .get(g.obstacles.clone())
                        .is_some_and(|os| write::obstacles_digest(os) == g.digest)
            }) {
                obstacles.push(ObstacleSpec::Occupancy {
                    reference: grid.reference.clone(),
                    unknown_free: grid.unknown_free,
                    map: grid.map.clone(),
                });
                skip_to = grid.obstacles.end;
                continue;
            }
            obstacles.push(match o {
                Obstacle::Circle(c) => ObstacleSpec::Circle {
                    center: vec![c.center.x, c.center.y],
                    radius: c.radius,
                },
                Obstacle::Polygon(p) => {
                    ObstacleSpec::Polygon(p.vertices().iter().map(|v| vec![v.x, v.y]).collect())
                }
                // A scan or a point file is given as its points (the data, not the file).
                Obstacle::Points(p) => ObstacleSpec::Points {
                    points: p.points().iter().map(|v| vec![v.x, v.y]).collect(),
                    radius: p.radius(),
                },
            });
        }
        let w = &self.workspace;
        SceneSpec {
            name: Some(self.name.clone()),
            arm: ArmSpec {
                base: vec![arm.base().x, arm.base().y],
                links: arm.links().to_vec(),
                link_radius: arm.link_radius(),
                angles: arm.convention(),
                limits,
                self_collision: self.self_collision,
                max_velocity: self.max_velocity.clone(),
                max_acceleration: self.max_acceleration.clone(),
            },
            workspace: Some((vec![w.min.x, w.min.y], vec![w.max.x, w.max.y])),
            obstacles,
            query: self.query.as_ref().map(|q| QuerySpec {
                start: Some(q.start.clone()),
                goal: match &q.goal {
                    Goal::Config(g) => Some(g.clone()),
                    Goal::Point { .. } => None,
                },
                goal_point: match &q.goal {
                    Goal::Point { target, .. } => Some(vec![target.x, target.y]),
                    Goal::Config(_) => None,
                },
            }),
        }
    }
}

fn raw_obstacle(o: &ObstacleSpec) -> RawObstacle {
    match o {
        ObstacleSpec::Circle { center, radius } => RawObstacle {
            circle: Some(Table(RawCircle {
                center: Some(center.clone()),
                radius: Some(*radius),
            })),
            ..RawObstacle::default()
        },
        ObstacleSpec::Polygon(vertices) => RawObstacle {
            polygon: Some(vertices.clone()),
            ..RawObstacle::default()
        },
        ObstacleSpec::Occupancy {
            reference,
            unknown_free,
            map,
        } => RawObstacle {
            occupancy: Some(reference.clone()),
            unknown: unknown_free.then(|| "free".to_owned()),
            map: Some(map.clone()),
            ..RawObstacle::default()
        },
        ObstacleSpec::Points { points, radius } => RawObstacle {
            points: Some(RawPoints::Inline(points.clone())),
            point_radius: Some(*radius),
            ..RawObstacle::default()
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every rule the file validation checks, given as values, fails with the file's field and
    /// message (the texts are compared with those of the same scene as TOML).
    #[test]
    fn values_fail_as_the_file_fails() {
        let base = || SceneSpec {
            arm: ArmSpec {
                base: vec![0.5, 0.5],
                links: vec![0.25, 0.25],
                ..ArmSpec::default()
            },
            ..SceneSpec::default()
        };
        let arm = "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, 0.25]\n";
        let mut cases: Vec<(SceneSpec, String)> = Vec::new();
        let mut s = base();
        s.arm.links = vec![0.25, -1.0];
        cases.push((s, "[arm]\nbase = [0.5, 0.5]\nlinks = [0.25, -1.0]\n".into()));
        let mut s = base();
        s.arm.base = vec![0.5];
        cases.push((s, "[arm]\nbase = [0.5]\nlinks = [0.25, 0.25]\n".into()));
        let mut s = base();
        s.obstacles = vec![ObstacleSpec::Polygon(vec![
            vec![0.0, 0.0],
            vec![1.0, 1.0],
            vec![1.0, 0.0],
            vec![0.0, 1.0],
        ])];
        cases.push((
            s,
            format!(
                "{arm}[[obstacles]]\npolygon = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]\n"
            ),
        ));
        let mut s = base();
        s.query = Some(QuerySpec {
            start: Some(vec![0.0, 0.0]),
            goal_point: Some(vec![5.0, 5.0]),
            goal: None,
        });
        cases.push((
            s,
            format!("{arm}[query]\nstart = [0.0, 0.0]\ngoal_point = [5.0, 5.0]\n"),
        ));
        let mut s = base();
        s.workspace = Some((vec![1.0, 0.0], vec![0.0, 1.0]));
        cases.push((
            s,
            format!("{arm}[workspace]\nmin = [1.0, 0.0]\nmax = [0.0, 1.0]\n"),
        ));
        for (spec, toml) in cases {
            let from_values = Scene::from_spec(&spec, "x.toml").expect_err("refused");
            let from_file = Scene::from_toml_str(&toml, "x.toml").expect_err("refused");
            assert_eq!(from_values, from_file, "{toml}");
        }
    }

    #[test]
    fn every_repository_scene_round_trips_through_values() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let mut seen = 0;
        for entry in std::fs::read_dir(root).expect("scenes/") {
            let path = entry.expect("entry").path();
            if !matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("toml" | "json")
            ) {
                continue;
            }
            let scene = Scene::load(&path).expect("loads");
            let again = Scene::from_spec(&scene.to_spec(), &scene.origin).expect("valid");
            if scene
                .obstacles
                .iter()
                .any(|o| matches!(o, Obstacle::Points(_)))
            {
                // A point set's tree keeps its points in its own order, and a rebuilt tree
                // orders them again: the same points, as sets.
                let sorted = |s: &Scene| {
                    let mut v: Vec<(u64, u64)> = s
                        .obstacles
                        .iter()
                        .filter_map(|o| match o {
                            Obstacle::Points(p) => Some(p.points().to_vec()),
                            _ => None,
                        })
                        .flatten()
                        .map(|p| (p.x.to_bits(), p.y.to_bits()))
                        .collect();
                    v.sort_unstable();
                    v
                };
                assert_eq!(sorted(&again), sorted(&scene), "{}", path.display());
                assert_eq!(again.obstacles.len(), scene.obstacles.len());
                assert_eq!((&again.arm, &again.query), (&scene.arm, &scene.query));
            } else {
                assert_eq!(again, scene, "{}", path.display());
            }
            seen += 1;
        }
        assert!(seen >= 3);
    }
}
