//! `rampsim replay`: a run's CSV as a 3-D replay in one HTML file (the hulls as half
//! cylinders at their recorded poses, the ramp at its recorded attitude between the joint
//! points, the joints, the sea), with three.js bundled in: it opens offline, from a file.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// What a run must record for its replay (with or without an `instance.` prefix).
pub const NEEDED: [&str; 18] = [
    "ramp.pitch",
    "ramp.roll",
    "ramp.yaw",
    "ramp.length",
    "seabase.heave",
    "seabase.roll",
    "seabase.pitch",
    "seabase.yaw",
    "tcraft.heave",
    "tcraft.roll",
    "tcraft.pitch",
    "tcraft.yaw",
    "tcraft.surge",
    "tcraft.sway",
    "heading",
    "wave.elevation.sb",
    "wave.elevation.tc",
    "joint.tc.pitch",
];

/// Joint angles shown in the readout where the run has them.
const JOINTS: [&str; 6] = ["joint.tc.pitch", "joint.tc.roll", "joint.tc.yaw", "joint.sb.pitch", "joint.sb.roll", "joint.sb.yaw"];

/// The bundled three.js: found beside the replay template (`npm ci` in harness/replay).
fn three_js() -> Result<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../replay");
    let path = dir.join("node_modules/three/build/three.min.js");
    std::fs::read_to_string(&path).with_context(|| {
        format!("the 3-D library is not installed at {}: run `npm ci --prefix {}` (cargo xtask test does)", path.display(), dir.display())
    })
}

/// Writes the replay of `table` (a run's CSV) to `out`. `folded_at`: the time the run
/// ended in a fold-over, if it did (marked on the last frame).
pub fn replay(table: &Path, out: &Path, folded_at: Option<f64>) -> Result<()> {
    let t = cosim::csv::TextTable::read(table)?;
    // A system run names its columns instance.variable: take the plant's.
    let find = |name: &str| -> Option<usize> {
        t.names.iter().position(|c| c == name).or_else(|| t.names.iter().position(|c| c.split_once('.').is_some_and(|(_, v)| v == name)))
    };
    let missing: Vec<&str> = std::iter::once("time").chain(NEEDED).filter(|n| find(n).is_none()).collect();
    if !missing.is_empty() {
        bail!(
            "{}: a replay needs the column(s) {} (record them: rampsim simulate records every output by default; a system needs them in its record list)",
            table.display(),
            missing.join(", ")
        );
    }
    let number = |s: &str| s.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let mut columns = serde_json::Map::new();
    let joints: Vec<&str> = JOINTS.iter().copied().filter(|j| find(j).is_some()).collect();
    for name in std::iter::once("time").chain(NEEDED).chain(joints.iter().copied()) {
        let c = find(name).unwrap_or(0);
        let mut v = Vec::with_capacity(t.rows.len());
        for (i, row) in t.rows.iter().enumerate() {
            let x =
                row.get(c).and_then(|s| number(s)).with_context(|| format!("{}: row {}: {name} is not a finite number", table.display(), i + 2))?;
            v.push(x);
        }
        columns.insert(name.to_string(), serde_json::json!(v));
    }
    if t.rows.is_empty() {
        bail!("{}: no rows to replay", table.display());
    }
    let data = serde_json::json!({
        "columns": columns,
        "joints": joints,
        "folded_at": folded_at,
        // The plant's default hulls and ramp (docs/model.md §3, §5).
        "geometry": {"seabase_radius": 16.0, "seabase_length": 200.0, "tcraft_radius": 6.0, "tcraft_length": 40.0, "ramp_width": 6.0, "ramp_thickness": 0.5},
    });
    let template = include_str!("../../replay/replay.html");
    let title = table.file_name().map(|n| n.to_string_lossy().replace(['<', '>', '&'], "")).unwrap_or_default();
    // The data is JSON inside a script: a "</" in it must not end the script.
    let json = serde_json::to_string(&data)?.replace("</", "<\\/");
    let html = template.replacen("__TITLE__", &title, 1).replacen("__THREE__", &three_js()?, 1).replacen("__DATA__", &json, 1);
    std::fs::write(out, html).with_context(|| format!("writing {}", out.display()))?;
    Ok(())
}
