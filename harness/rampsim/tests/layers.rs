//! rampsim knows FMUs only through their archives: the program links no model, and its
//! `replay` and `operability` are the plant's own tools beside it, run in its place.

#![allow(clippy::unwrap_used)]

mod common;
use common::{rampsim, stderr, tmp};

/// Whether the program at `path` holds code of the plant's crate (its source paths and
/// symbols, which any code of it that can panic leaves in the binary).
fn links_the_plant(path: &str) -> bool {
    let bytes = std::fs::read(path).unwrap();
    [&b"ship-ramp-ship/src"[..], b"ship_ramp_ship"]
        .iter()
        .any(|needle| bytes.windows(needle.len()).any(|w| w == *needle))
}

#[test]
fn the_rampsim_program_links_no_model_and_its_plant_tools_do() {
    assert!(!links_the_plant(env!("CARGO_BIN_EXE_rampsim")));
    // The check sees the plant where it is linked.
    assert!(links_the_plant(env!("CARGO_BIN_EXE_rampsim-replay")));
    assert!(links_the_plant(env!("CARGO_BIN_EXE_rampsim-operability")));
}

#[test]
fn a_plant_tool_runs_in_rampsim_s_place_with_the_arguments_after_its_name() {
    // The assessment's error (the tool's alone: rampsim has no such code), with rampsim's
    // exit code.
    let d = tmp("layers-missing-study");
    let out = d.join("out");
    let o = rampsim(&["operability", "no-such-study.toml", "--output-dir", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("assessing no-such-study.toml"), "{err}");
}

#[test]
fn a_rampsim_without_its_tools_beside_it_says_which_program_is_missing() {
    let d = tmp("layers-alone");
    let alone = d.join("rampsim");
    std::fs::copy(env!("CARGO_BIN_EXE_rampsim"), &alone).unwrap();
    let table = d.join("run.csv");
    std::fs::write(&table, "time\n0\n").unwrap();
    let o = std::process::Command::new(&alone)
        .args(["replay", table.to_str().unwrap(), "--output-file"])
        .arg(d.join("r.html"))
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("rampsim-replay") && err.contains(d.to_str().unwrap()), "{err}");
    assert!(!d.join("r.html").exists());
}
