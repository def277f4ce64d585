//! `cspace study`: the original study reproduced, figure by figure, with its report
//! (`cspace_study::run_study` does the work; this writes its files and a summary).

use super::error::{CliResult, failed};
use super::output::OutDir;
use clap::Args;
use cspace_scene::Scene;
use cspace_study::{FIGURES, StudyOptions, StudySetup, run_study};
use std::path::PathBuf;
use std::time::Instant;

/// The cluttered scene the cost growth runs in (its 30 discs and base; the chains are built
/// from `n` equal links of its total length).
const CLUTTER_TOML: &str = include_str!("../../scenes/clutter7.toml");

/// Arguments of `cspace study`.
#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
}

/// Every file `cspace study` writes.
pub fn outputs() -> Vec<&'static str> {
    FIGURES
        .iter()
        .copied()
        .chain(["study.md", "study.json"])
        .collect()
}

/// Runs `cspace study`.
pub fn run(args: StudyArgs) -> CliResult {
    let total = Instant::now();
    let out = OutDir::new(&args.out, &[], &outputs())?;
    let clutter = Scene::from_toml_str(CLUTTER_TOML, "scenes/clutter7.toml (embedded)")
        .map_err(|e| failed(format!("the embedded clutter scene is broken: {e}")))?;
    let setup = StudySetup::from_scenes(&Scene::seed(), &clutter).map_err(failed)?;
    let result = run_study(&setup, &StudyOptions::default(), &mut |step| {
        eprintln!("{step}");
    })
    .map_err(failed)?;
    for (name, bytes) in &result.files {
        out.write(name, bytes)?;
    }
    out.flush()?;
    println!(
        "cspace study: {} files in {} ({:.1} s); start with {}",
        result.files.len(),
        args.out.display(),
        total.elapsed().as_secs_f64(),
        args.out.join("study.md").display()
    );
    for row in &result.data.cost_growth {
        let prm = match row.prm_ms_median {
            Some(t) => format!(
                "median {t:.1} ms over {} seeds ({} solved)",
                row.prm_runs, row.prm_solved
            ),
            None => "not run (an end of the query collides)".to_string(),
        };
        println!(
            "  {} joints: sweep {:>14.1} ms ({}), PRM {prm}",
            row.joints,
            row.sweep_ms,
            if row.sweep_measured {
                "measured"
            } else {
                "extrapolated"
            },
        );
    }
    Ok(())
}
