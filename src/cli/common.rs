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
}

impl LoadedScene {
    /// Every file the scene was read from: the scene file and each occupancy map's YAML and
    /// image. No command writes over any of them.
    pub fn files(&self) -> Vec<Option<&Path>> {
        let mut files = vec![self.path.as_deref()];
        for o in &self.scene.occupancy {
            files.push(Some(o.map.yaml.as_path()));
            files.push(Some(o.map.image.as_path()));
        }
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

/// Loads the scene file, or the embedded seed scene when no path is given.
pub fn load_scene(path: Option<&Path>) -> CliResult<LoadedScene> {
    match path {
        None => Ok(LoadedScene {
            scene: Scene::seed(),
            path: None,
        }),
        Some(p) => Ok(LoadedScene {
            scene: Scene::load(p).or_bad_input()?,
            path: Some(p.to_path_buf()),
        }),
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
