//! `cspace study` end to end, as a user runs it: every file of the issue, written whole, read
//! back.

use crate::common::cspace;

const FILES: [&str; 15] = [
    "fig1-circles.png",
    "fig2-start.png",
    "fig3-obstacles.png",
    "fig5-detectors.png",
    "fig6-taskspace-sweep.png",
    "fig6-taskspace-exact.png",
    "fig7-cspace-sweep.png",
    "fig7-cspace-exact.png",
    "fig8-workspace.png",
    "fig9-taskspace.png",
    "fig10-cspace.png",
    "prm-vs-sweep.png",
    "sweep-cost.png",
    "study.md",
    "study.json",
];

#[test]
fn study_writes_every_figure_the_report_and_its_data() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out_dir = dir.path().join("study");
    let out = cspace(&["study", "--out", out_dir.to_str().expect("utf-8 path")]);
    assert!(
        out.status.success(),
        "exit {:?}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    for name in FILES {
        let bytes = std::fs::read(out_dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        if name.ends_with(".png") {
            assert_eq!(&bytes[1..4], b"PNG", "{name}");
        }
    }
    // Nothing half-written is left behind.
    for e in std::fs::read_dir(&out_dir).expect("dir").flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        assert!(!name.starts_with(".cspace-tmp-"), "left over: {name}");
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("study.json")).expect("json"))
            .expect("valid JSON");
    let figures: Vec<&str> = json["figures"]
        .as_array()
        .expect("figures")
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    for name in FILES.iter().filter(|n| n.ends_with(".png")) {
        assert!(figures.contains(name), "{name} not listed");
    }
    for r in ["25", "100", "512"] {
        assert!(
            json["sweep_ms"][r].as_f64().expect("sweep time") > 0.0,
            "{r}"
        );
    }
    let rows = json["cost_growth"].as_array().expect("cost_growth");
    let joints: Vec<u64> = rows.iter().filter_map(|r| r["joints"].as_u64()).collect();
    assert_eq!(joints, [2, 3, 4, 5, 6, 7]);
    let mut measured = 0;
    for row in rows {
        let n = row["joints"].as_u64().expect("n") as u32;
        let r = row["resolution"].as_u64().expect("r");
        assert_eq!(r, 25, "the study's resolution");
        assert_eq!(
            row["cells"].as_f64().expect("cells"),
            (r as f64).powi(n as i32)
        );
        assert!(row["sweep_ms"].as_f64().expect("sweep") > 0.0);
        if row["sweep_measured"].as_bool().expect("flag") {
            measured += 1;
        }
        // The query is one the shortest chain's sweep joins, so PRM solves it for every chain
        // and every one of at least 5 seeds; the median lies within the spread.
        let runs = row["prm_runs"].as_u64().expect("runs");
        assert!(runs >= 5, "{row}");
        assert_eq!(row["prm_solved"].as_u64(), Some(runs), "{row}");
        let (lo, m, hi) = (
            row["prm_ms_min"].as_f64().expect("min"),
            row["prm_ms_median"].as_f64().expect("median"),
            row["prm_ms_max"].as_f64().expect("max"),
        );
        assert!(0.0 < lo && lo <= m && m <= hi, "{row}");
        // The accuracy of sampled maps as their samples grow.
        let sampled = row["sampled"].as_array().expect("sampled maps");
        assert!(sampled.len() >= 3, "{row}");
        for s in sampled {
            assert!(
                s["free_fraction_error"].as_f64().expect("error") < 0.2,
                "{s}"
            );
            assert!(s["nearest_correct"].as_f64().expect("correct") > 0.5, "{s}");
        }
        if row["sweep_measured"] == true {
            assert_eq!(row["sweep_joins"], true, "{row}");
        }
        let turn = row["query_turn_rad"].as_f64().expect("turn");
        assert!(turn > 0.0 && turn < std::f64::consts::TAU, "{row}");
        assert_eq!(row["query_turn_rad"], rows[0]["query_turn_rad"]);
    }
    // 25² and 25³ configurations always sweep within 15 s; 25⁷ never does.
    assert!(measured >= 2, "{rows:?}");
    assert_eq!(rows[5]["sweep_measured"], false);
    let md = std::fs::read_to_string(out_dir.join("study.md")).expect("report");
    for name in FILES.iter().filter(|n| n.ends_with(".png")) {
        assert!(
            md.contains(&format!("]({name})")),
            "study.md does not show {name}"
        );
    }
}

#[test]
fn study_refuses_an_out_that_is_a_file() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("a-file");
    std::fs::write(&file, b"x").expect("write");
    let out = cspace(&["study", "--out", file.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a folder"));
}
