//! `cargo xtask <task>`: the project's build, test and study commands.
//!
//! - `fmus`: builds (release) and packages every FMU into `target/fmu/<id>.fmu`
//! - `model-descriptions`: rewrites `modelDescription/<id>.xml` from the variable tables
//! - `test`: every test of the project (Rust, C, Python with fmpy)
//! - `paper`: the main job, the paper's studies end to end
//! - `bench`: speed figures

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

mod fmus;
mod paper;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."))
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

fn run(cmd: &mut Command, what: &str) -> Result<()> {
    eprintln!("xtask: {what}");
    let st = cmd.status().with_context(|| format!("could not start: {what}"))?;
    if !st.success() {
        bail!("{what} failed ({st})");
    }
    Ok(())
}

fn usage() -> ! {
    eprintln!("usage: cargo xtask <fmus | model-descriptions | test | paper | bench>");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(task) = args.first() else { usage() };
    let rest = &args[1..];
    let r = match task.as_str() {
        "fmus" => fmus::build_all().map(|_| ()),
        "model-descriptions" => fmus::write_model_descriptions(),
        "test" => test(rest),
        "paper" => paper(rest),
        "bench" => bench(rest),
        _ => usage(),
    };
    if let Err(e) = r {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

/// The Python virtual environment with the pinned test packages, created when missing.
fn venv() -> Result<PathBuf> {
    let root = root();
    let venv = root.join(".venv");
    let py = venv.join("bin/python");
    let req = root.join("tests/requirements.txt");
    let stamp = venv.join(".requirements.txt");
    let want = std::fs::read_to_string(&req).context("reading tests/requirements.txt")?;
    if py.exists() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(want.as_str()) {
        return Ok(py);
    }
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    run(Command::new(&python).args(["-m", "venv"]).arg(&venv), "creating .venv")?;
    run(
        Command::new(&py).args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"]).arg(&req),
        "installing the pinned Python packages into .venv",
    )?;
    std::fs::write(&stamp, want)?;
    Ok(py)
}

fn test(args: &[String]) -> Result<()> {
    let t0 = Instant::now();
    let fmus = fmus::build_all()?;
    run(cargo().args(["test", "--release", "--workspace"]), "Rust tests (cargo test --release --workspace)")?;
    fmus::c_abi_test(&fmus)?;
    let py = venv()?;
    let mut cmd = Command::new(py);
    cmd.current_dir(root()).args(["-m", "pytest", "-q", "tests/python"]).args(args);
    run(&mut cmd, "Python tests with fmpy (pytest tests/python)")?;
    eprintln!("xtask: all tests passed in {:.0} s", t0.elapsed().as_secs_f64());
    Ok(())
}

fn paper(args: &[String]) -> Result<()> {
    let quick = args.iter().any(|a| a == "--quick");
    let t0 = Instant::now();
    fmus::build_all()?;
    let out = if quick { root().join("target/paper-quick") } else { root().join("results/paper") };
    let t1 = Instant::now();
    let o = paper::run(&root().join("target/fmu"), &out, paper::Scale { quick })?;
    for (s, ok) in &o.checks {
        eprintln!("paper: {} {s}", if *ok { "PASS" } else { "FAIL" });
    }
    eprintln!(
        "paper: wrote {} (report.md, summary.json, figures) in {:.0} s after a {:.0} s build",
        o.dir.display(),
        t1.elapsed().as_secs_f64(),
        (t1 - t0).as_secs_f64()
    );
    if !quick && o.checks.iter().any(|c| !c.1) {
        bail!("some checks of the studies failed (see {}/report.md)", o.dir.display());
    }
    Ok(())
}

fn bench(_args: &[String]) -> Result<()> {
    fmus::build_all()?;
    run(cargo().args(["run", "--release", "--quiet", "-p", "ship-ramp-ship", "--bin", "plant-bench"]), "plant benchmark (one hour of sea state 4 per case and sea)")?;
    let steps = "200000";
    let trivial = root().join("target/test-fmu/Trivial.fmu");
    let out = cargo()
        .args(["run", "--release", "--quiet", "-p", "harness", "--bin", "master-bench", "--"])
        .arg(&trivial)
        .arg(steps)
        .output()
        .context("running the master benchmark")?;
    let master = String::from_utf8_lossy(&out.stdout).into_owned();
    if !out.status.success() {
        bail!("master benchmark failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let py = venv()?;
    let out = Command::new(py).current_dir(root()).arg("tests/python/bench_fmpy.py").arg(&trivial).arg(steps).output().context("timing fmpy")?;
    let fmpy = String::from_utf8_lossy(&out.stdout).into_owned();
    if !out.status.success() {
        bail!("fmpy timing failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let grab = |text: &str, key: &str| -> Option<f64> { text.lines().find_map(|l| l.strip_prefix(key)).and_then(|v| v.trim().parse().ok()) };
    for l in master.lines().chain(fmpy.lines()).filter(|l| !l.contains('=')) {
        println!("{l}");
    }
    if let (Some(a), Some(b)) = (grab(&master, "RAMPSIM_SIMULATE_SECONDS="), grab(&fmpy, "FMPY_SECONDS=")) {
        println!("rampsim simulate is {:.0}x faster than fmpy's simulate_fmu on the same {steps} steps", b / a);
    }
    Ok(())
}
