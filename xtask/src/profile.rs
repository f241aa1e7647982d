//! `cargo xtask bench --profile`: where a plant step's time goes.
//!
//! The plant benchmark's rows run alone (`plant-bench CASE SEA HOURS`) in the `profiling`
//! build (release with symbols) under `perf record` with DWARF call graphs. Each sample is
//! then given two names from its call stack: the kind of work (loads, constraints, ...)
//! and what the step was doing when it did it (an RK4 stage, the projection, the
//! end-of-step accelerations, the outputs): for each, the first entry of its list that a
//! frame of the stack names. Inlined frames count, so the names hold in the optimized code.

use anyhow::{bail, Context, Result};
use std::collections::BTreeMap;
use std::process::Command;

/// The kinds of work: a sample goes to the first whose pattern one of its frames holds
/// (so the narrower kinds come first).
const KINDS: &[(&str, &[&str])] = &[
    ("constraints: Schur complement and Cholesky", &["Constraints::factor", "Factor::new"]),
    (
        "constraints: solves and J products",
        &["Factor::solve", "transpose_times", "Constraints::times"],
    ),
    ("constraints: assembly (Jacobian, gamma)", &["Plant>::constraints", "row_bodies"]),
    ("rotation matrices", &["bodies::rots", "Body::rot"]),
    ("wave loads and elevations", &["wave_loads", "loads::", "waves::", "elevation", "expand"]),
    ("joint loads and angles", &["joint_loads", "joints::"]),
    ("radiation memory (hydro.model 2)", &["radiation_rates", "hydro::"]),
    ("mean and slow drift", &["drift::", "drift_loads"]),
    ("other forces (hydrostatics, damping, station keeping, gyroscopic)", &["Plant>::forces"]),
    ("divergence checks", &["divergence::"]),
    ("outputs (Euler angles, points, elevations)", &["Plant::report"]),
    ("integration (RK4 stages, state update)", &["Plant>::derivative", "Plant>::step", "advance"]),
];

/// What the step was doing: the first of these that a frame names (a right-hand side
/// called by the projection or for the end accelerations counts there, not as a stage).
const CALLERS: &[(&str, &str)] = &[
    // At the end of a step, or when the outputs ask for them (on demand).
    ("joint-point accelerations (a right-hand side)", "point_accelerations"),
    ("the other outputs (report)", "Plant::report"),
    ("projection onto the constraints", "Plant>::project"),
    ("roll-spring kicks", "roll_kick"),
    ("RK4 stages (right-hand sides)", "Plant>::derivative"),
    ("step bookkeeping", "Plant>::step"),
];

/// The rows profiled: (case, sea) as `plant-bench` names them.
const ROWS: &[(&str, &str)] = &[("P", "regular"), ("P", "spectrum"), ("PRY", "spectrum")];

/// Hours of simulated time per row: enough samples (over a thousand) for a percent.
const HOURS: &str = "1";

fn perf_available() -> bool {
    Command::new("perf").arg("--version").output().is_ok_and(|o| o.status.success())
}

/// Installs Debian's `linux-perf` where `perf` is missing.
fn ensure_perf() -> Result<()> {
    if perf_available() {
        return Ok(());
    }
    eprintln!(
        "xtask: perf is missing; installing Debian's linux-perf (apt-get install linux-perf)"
    );
    let install = |update: bool| -> bool {
        if update {
            let _ = Command::new("apt-get").args(["update", "-q"]).status();
        }
        Command::new("apt-get")
            .args(["install", "-y", "-q", "linux-perf"])
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .is_ok_and(|s| s.success())
    };
    if !(install(false) || install(true)) || !perf_available() {
        bail!("the profile needs perf (Debian's linux-perf), which could not be installed");
    }
    Ok(())
}

/// One sample's frames, leaf first.
fn samples(script: &str) -> Vec<Vec<&str>> {
    let mut out = Vec::new();
    let mut cur: Vec<&str> = Vec::new();
    for line in script.lines() {
        let t = line.trim();
        if t.is_empty() {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
        } else if line.starts_with(char::is_whitespace) {
            // "    addr symbol (dso)": the symbol is what follows the address.
            cur.push(t.split_once(' ').map_or(t, |(_, s)| s));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Percentages per kind and per caller of the samples inside the plant's step.
fn classify(
    stacks: &[Vec<&str>],
) -> (usize, BTreeMap<&'static str, usize>, BTreeMap<&'static str, usize>) {
    let (mut n, mut kinds, mut callers) = (0, BTreeMap::new(), BTreeMap::new());
    for frames in stacks {
        let in_plant =
            frames.iter().any(|f| f.contains("Plant>::step") || f.contains("Plant::report"));
        if !in_plant {
            continue;
        }
        n += 1;
        let kind = KINDS
            .iter()
            .find(|(_, pats)| frames.iter().any(|f| pats.iter().any(|p| f.contains(p))))
            .map_or("maths library and the rest", |(k, _)| k);
        let caller = CALLERS
            .iter()
            .find(|(_, p)| frames.iter().any(|f| f.contains(p)))
            .map_or("step bookkeeping", |(c, _)| c);
        *kinds.entry(kind).or_insert(0) += 1;
        *callers.entry(caller).or_insert(0) += 1;
    }
    (n, kinds, callers)
}

fn table(title: &str, n: usize, counts: &BTreeMap<&'static str, usize>) {
    println!("  {title}");
    let mut rows: Vec<_> = counts.iter().collect();
    rows.sort_by(|a, b| b.1.cmp(a.1));
    for (name, c) in rows {
        println!("    {:>5.1} %  {name}", 100.0 * *c as f64 / n as f64);
    }
}

/// Profiles the plant's rows and prints the two tables for each.
pub fn profile(root: &std::path::Path) -> Result<()> {
    ensure_perf()?;
    crate::run(
        crate::cargo().args([
            "build",
            "--profile",
            "profiling",
            "--quiet",
            "-p",
            "ship-ramp-ship",
            "--bin",
            "plant-bench",
        ]),
        "the plant benchmark with symbols (cargo build --profile profiling)",
    )?;
    let bin = root.join("target/profiling/plant-bench");
    let dir = root.join("target/profiling");
    println!("Where a plant step's time goes (perf, DWARF call graphs; samples inside Plant::step and Plant::report):");
    for (case, sea) in ROWS {
        let data = dir.join(format!("perf-{case}-{sea}.data"));
        let out = Command::new("perf")
            .args(["record", "-q", "-F", "2000", "--call-graph", "dwarf,32768", "-o"])
            .arg(&data)
            .arg(&bin)
            .args([case, sea, HOURS])
            .output()
            .context("running perf record")?;
        if !out.status.success() {
            bail!(
                "perf record failed (on some machines it needs kernel.perf_event_paranoid <= 1): {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let speed = String::from_utf8_lossy(&out.stdout).trim().to_string();
        let script = Command::new("perf")
            .args(["script", "-F", "ip,sym", "-i"])
            .arg(&data)
            .output()
            .context("running perf script")?;
        if !script.status.success() {
            bail!("perf script failed: {}", String::from_utf8_lossy(&script.stderr));
        }
        let text = String::from_utf8_lossy(&script.stdout);
        let stacks = samples(&text);
        let (n, kinds, callers) = classify(&stacks);
        if n == 0 {
            bail!("perf recorded no samples inside the plant's step for {case} {sea}");
        }
        println!("{speed} (under perf; {n} samples)");
        table("by kind of work:", n, &kinds);
        table("by what the step was doing:", n, &callers);
    }
    println!("perf data in target/profiling/perf-*.data (perf report -i FILE for the full tree)");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{classify, samples};

    #[test]
    fn samples_are_named_by_their_innermost_kind_and_outermost_caller() {
        let script = "\
plant-bench
\t 1 __sincos_fma
\t 2 ship_ramp_ship::loads::excitation
\t 3 ship_ramp_ship::plant::forces::<impl ship_ramp_ship::plant::Plant>::forces (inlined)
\t 4 ship_ramp_ship::plant::integrator::<impl ship_ramp_ship::plant::Plant>::derivative
\t 5 ship_ramp_ship::plant::Plant::point_accelerations
\t 6 ship_ramp_ship::plant::integrator::<impl ship_ramp_ship::plant::Plant>::step

plant-bench
\t 7 ship_ramp_ship::plant::constraints::Constraints::factor
\t 8 ship_ramp_ship::plant::integrator::<impl ship_ramp_ship::plant::Plant>::derivative
\t 9 ship_ramp_ship::plant::integrator::<impl ship_ramp_ship::plant::Plant>::step

plant-bench
\t a ship_ramp_ship::plant::Plant::build_spectral
";
        let stacks = samples(script);
        assert_eq!(stacks.len(), 3);
        let (n, kinds, callers) = classify(&stacks);
        assert_eq!(n, 2, "the set-up sample is outside the step");
        assert_eq!(kinds["wave loads and elevations"], 1);
        assert_eq!(kinds["constraints: Schur complement and Cholesky"], 1);
        assert_eq!(callers["joint-point accelerations (a right-hand side)"], 1);
        assert_eq!(callers["RK4 stages (right-hand sides)"], 1);
    }
}
