//! What several subcommands share: loading the scene, reading a configuration.

use super::error::{CliResult, OrBadInput, bad_input};
use cspace_scene::Scene;
use std::path::{Path, PathBuf};

/// A scene and where it came from.
#[derive(Clone)]
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// The file it came from; `None` for the embedded seed scene.
    pub path: Option<PathBuf>,
    /// The scan and point files its `scan =` and `points = "file"` obstacles were read from,
    /// resolved as the loader resolved them.
    pub point_files: Vec<PathBuf>,
}

impl LoadedScene {
    /// Every file the scene was read from: the scene file, each occupancy map's YAML and
    /// image, and each scan or point file. No command writes over any of them.
    pub fn files(&self) -> Vec<Option<&Path>> {
        let mut files = vec![self.path.as_deref()];
        for o in &self.scene.occupancy {
            files.push(Some(o.map.yaml.as_path()));
            files.push(Some(o.map.image.as_path()));
        }
        files.extend(self.point_files.iter().map(|p| Some(p.as_path())));
        files
    }

    /// A label for messages: the file name, or `embedded seed scene`.
    pub fn label(&self) -> String {
        match &self.path {
            Some(p) => p.display().to_string(),
            None => "embedded seed scene".into(),
        }
    }
}

/// `scene`'s folder joined with `reference` (kept as is when absolute), as the scene loader
/// resolves the files a scene names.
fn resolve_reference(scene: &Path, reference: &str) -> PathBuf {
    let r = Path::new(reference);
    if r.is_absolute() {
        r.to_path_buf()
    } else {
        scene.parent().unwrap_or(Path::new("")).join(r)
    }
}

/// Loads the scene file, or the embedded seed scene when no path is given.
pub fn load_scene(path: Option<&Path>) -> CliResult<LoadedScene> {
    match path {
        None => Ok(LoadedScene {
            scene: Scene::seed(),
            path: None,
            point_files: Vec::new(),
        }),
        Some(p) => {
            let scene = Scene::load(p).or_bad_input()?;
            let point_files = scene
                .clouds
                .iter()
                .filter_map(|c| match &c.source {
                    cspace_scene::CloudSource::Scan { reference, .. }
                    | cspace_scene::CloudSource::File { reference } => {
                        Some(resolve_reference(p, reference))
                    }
                    cspace_scene::CloudSource::Inline => None,
                })
                .collect();
            Ok(LoadedScene {
                scene,
                path: Some(p.to_path_buf()),
                point_files,
            })
        }
    }
}

/// The configuration given by `--theta`, or else the scene's query start; checked against the
/// arm's number of joints.
pub fn configuration(
    loaded: &LoadedScene,
    theta: Option<&[f64]>,
    flag: &str,
) -> CliResult<Vec<f64>> {
    let q = match theta {
        Some(q) => q.to_vec(),
        None => match &loaded.scene.query {
            Some(query) => query.start.clone(),
            None => {
                return Err(bad_input(format!(
                    "{}: no configuration: give {flag} (one angle per joint, e.g. {flag} pi/2,0) \
                     or a [query] start in the scene",
                    loaded.label()
                )));
            }
        },
    };
    let dof = loaded.scene.arm.dof();
    if q.len() != dof {
        return Err(bad_input(format!(
            "{flag}: got {} angle(s), but the arm ({}) has {dof} joints: give one angle per joint",
            q.len(),
            loaded.label()
        )));
    }
    loaded.scene.check_configuration(flag, &q).or_bad_input()?;
    Ok(q)
}

/// Formats angles for people: `[1.5708, 0.3000]`.
pub fn fmt_angles(q: &[f64]) -> String {
    let parts: Vec<String> = q.iter().map(|a| format!("{a:.4}")).collect();
    format!("[{}]", parts.join(", "))
}
