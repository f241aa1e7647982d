//! The operability over a scatter diagram, on a small diagram of the real study's
//! configurations and criteria: every cell screened, the sample and the second stage run
//! in the time domain, the summary's shape, and the screen holding against the time
//! domain where it is meant to (the plant alone, away from the fins' controller).

#![allow(clippy::unwrap_used)]

mod common;
use common::{rampsim, root, tmp};
use std::path::{Path, PathBuf};

/// The real study with its systems' paths made absolute, a small scatter table, four
/// headings and 600 s runs, written to a fresh folder.
fn small_study(name: &str, table: &str) -> PathBuf {
    let dir = tmp(&format!("scatter-{name}"));
    let s = std::fs::read_to_string(root().join("studies/operability-scatter.toml")).unwrap();
    let s = s
        .replace("system = \"../harness/", &format!("system = \"{}/harness/", root().display()))
        .replace("north-atlantic-scatter.csv", "small.csv")
        .replace("linspace = [-165.0, 180.0, 24]", "linspace = [-90.0, 180.0, 4]")
        .replace("stop = 1800.0", "stop = 600.0")
        .replace("usable_not_run = 0.0070", "usable_not_run = 0.5")
        .replace("unusable_not_run = 0.0005", "unusable_not_run = 0.0")
        .replace(
            "sample_every = 40, tolerance = 0.05, budget = 2000",
            "sample_every = 4, tolerance = 0.05, budget = 60",
        );
    assert!(
        s.contains("small.csv") && s.contains("budget = 60"),
        "the study file changed: update this test's edits"
    );
    std::fs::write(dir.join("study.toml"), s).unwrap();
    std::fs::write(dir.join("small.csv"), table).unwrap();
    dir
}

fn run(dir: &Path) -> std::process::Output {
    let (study, out) = (dir.join("study.toml"), dir.join("out"));
    rampsim(&["operability", study.to_str().unwrap(), "--output-dir", out.to_str().unwrap()])
}

#[test]
fn a_small_diagram_is_screened_run_and_summarised() {
    assert!(root().join("target/fmu/ShipRampShip.fmu").exists(), "run `cargo xtask fmus` first");
    let table =
        "sea_state,wave.Hs,wave.Tp,wave.amplitude,probability\n3,0.5,6.0,0.25,0.1\n4,1.5,8.0,0.75,0.2\n5,3.0,10.0,1.5,0.15\n6,5.0,12.0,2.5,0.05\n";
    let dir = small_study("small", table);
    let o = run(&dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let sm: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    // 4 seas × 4 headings × 4 configurations, each screened.
    assert_eq!(sm["screen"]["cells"], 64, "{sm:#}");
    let td = sm["screen"]["time_domain_cells"].as_u64().unwrap();
    assert!(td >= sm["screen"]["sample_cells"].as_u64().unwrap() && td < 64, "{sm:#}");
    for c in ["none", "absorbers", "fins", "none, seakeeping model"] {
        let x = &sm["configurations"][c];
        let op = x["operability"].as_f64().unwrap();
        // Half the year is calm (usable_not_run) and Hs 0.5 m is usable: between 0.5 and 1.
        assert!((0.5..=1.0).contains(&op), "{c}: {op}");
        assert!(x["ci95"].as_f64().unwrap() >= 0.0 && x["best_heading_deg"].is_number());
        let shares: f64 = x["limiting_criterion_share"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_f64().unwrap())
            .sum();
        assert!((shares - 1.0).abs() < 1e-9, "{c}: the limiting shares add up to {shares}");
        assert_eq!(x["by_heading"].as_array().unwrap().len(), 4);
    }
    assert_eq!(sm["configurations"]["fins"]["screened_by_the_plant_alone"], true);
    assert!(sm["diverged"]["by_configuration"].is_object() && sm["diverged"]["by_sea"].is_array());
    // The screen is the plant's linear model: without a controller, its sampled cells
    // agree with the time domain within 0.1 of the usable fraction on average.
    for c in ["none", "absorbers"] {
        for b in sm["screen"]["agreement"][c]["by_band"].as_array().unwrap() {
            if let Some(e) = b["sample"]["mean_abs_difference"].as_f64() {
                assert!(
                    e < 0.1 || b["sample"]["cells"] == 0,
                    "{c}: band {}: {e}",
                    b["screen_usable"]
                );
            }
        }
    }
    for f in [
        "report.md",
        "diagram.csv",
        "operability-polar.png",
        "limiting-none.png",
        "limiting-fins.png",
        "cells.csv",
    ] {
        assert!(dir.join("out").join(f).exists(), "{f}");
    }
    // Run again: every cell is resumed from the table, the summary is the same.
    let o2 = run(&dir);
    assert!(o2.status.success());
    let sm2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    for c in ["none", "absorbers", "fins", "none, seakeeping model"] {
        assert_eq!(sm["configurations"][c]["operability"], sm2["configurations"][c]["operability"]);
    }
    // A heading distribution of the user's: all the weight on 180 deg makes the
    // operability that heading's (the earlier table is kept aside, not resumed).
    let study = std::fs::read_to_string(dir.join("study.toml"))
        .unwrap()
        .replace("[tool.operability]\n", "[tool.operability]\nheadings = \"h.csv\"\n");
    std::fs::write(dir.join("study.toml"), study).unwrap();
    std::fs::write(dir.join("h.csv"), "heading_deg,probability\n-90,0\n0,0\n90,0\n180,1\n")
        .unwrap();
    let o3 = run(&dir);
    assert!(o3.status.success(), "{}", String::from_utf8_lossy(&o3.stderr));
    let sm3: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    for c in ["none", "absorbers"] {
        let x = &sm3["configurations"][c];
        let at180 =
            x["by_heading"].as_array().unwrap().iter().find(|h| h["heading_deg"] == 180.0).unwrap()
                ["operability"]
                .as_f64()
                .unwrap();
        assert!((x["operability"].as_f64().unwrap() - at180).abs() < 1e-12, "{c}");
    }
    assert!(std::fs::read_dir(dir.join("out")).unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with("cells-")));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scatter_table_whose_probabilities_do_not_add_up_is_refused_by_name() {
    let table = "sea_state,wave.Hs,wave.Tp,wave.amplitude,probability\n4,1.5,8.0,0.75,0.2\n";
    let dir = small_study("bad", table);
    let o = run(&dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("probabilities add up to") && err.contains("scatter table"), "{err}");
    assert!(!dir.join("out/summary.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
