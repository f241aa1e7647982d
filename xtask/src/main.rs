//! `cargo xtask <task>`: the project's build, test and study commands.
//!
//! - `fmus`: builds (release) and packages every FMU into `target/fmu/<id>.fmu`
//! - `model-descriptions`: rewrites `modelDescription/<id>.xml` from the variable tables
//! - `test`: every test of the project (Rust, C, Python with fmpy)
//! - `paper`: the main job, the paper's studies end to end
//! - `bench`: speed figures
//! - `fuzz [N] [SEED]`: the C call-sequence fuzzer and the parser fuzzer; `fuzz --coverage`:
//!   the coverage-guided cargo-fuzz targets of `fuzz/` (see `coverage.rs`)

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

mod coverage;
mod exporters;
mod fmus;
mod profile;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

/// `cargo run` of one of the plant crate's programs, built for release.
/// `cargo run` of a workspace binary by its name alone: without `-p`, cargo resolves the
/// features of the whole workspace, as the builds and tests before it did, and reuses
/// their artifacts (with `-p`, a crate that another workspace member gives more features,
/// such as num-traits and so nalgebra, the plant and the master, is built a second time).
fn workspace_bin(bin: &str) -> Command {
    let mut c = cargo();
    c.args(["run", "--release", "--quiet", "--bin", bin]);
    c
}

/// The phases of a second or more this process ran through [`run`], with their wall
/// times in seconds.
static PHASES: std::sync::Mutex<Vec<(String, f64)>> = std::sync::Mutex::new(Vec::new());

fn run(cmd: &mut Command, what: &str) -> Result<()> {
    eprintln!("xtask: {what}");
    let t0 = Instant::now();
    let st = cmd.status().with_context(|| format!("could not start: {what}"))?;
    if !st.success() {
        bail!("{what} failed ({st})");
    }
    // Each phase's wall time, so that a slow test command says where its time goes.
    let secs = t0.elapsed().as_secs_f64();
    if secs >= 1.0 {
        eprintln!("xtask: ({secs:.0} s: {what})");
        if let Ok(mut p) = PHASES.lock() {
            p.push((what.to_string(), secs));
        }
    }
    Ok(())
}

/// Where `task`'s last complete run keeps its times (read by `cargo xtask bench`).
fn timings_file(task: &str) -> PathBuf {
    root().join("target/timings").join(format!("{task}.txt"))
}

/// Writes the total and the phases of this run of `task`: its first line the total
/// and the commit, then one phase a line (its seconds, a tab, what it was).
fn save_timings(task: &str, total: f64) {
    let commit = Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    let mut text = format!("{total:.0}\tthe whole task, at commit {commit}\n");
    for (what, secs) in PHASES.lock().map(|p| p.clone()).unwrap_or_default() {
        text.push_str(&format!("{secs:.0}\t{what}\n"));
    }
    let path = timings_file(task);
    let written = path
        .parent()
        .map(std::fs::create_dir_all)
        .transpose()
        .and_then(|_| std::fs::write(&path, text));
    if let Err(e) = written {
        eprintln!("xtask: warning: could not keep the times in {} ({e})", path.display());
    }
}

/// The lines `cargo xtask bench` prints of `task`'s kept times, if it has any.
fn timings_lines(task: &str, name: &str) -> Vec<String> {
    let Ok(text) = std::fs::read_to_string(timings_file(task)) else {
        return vec![format!("{name}: no complete run in this tree yet (run it to measure it)")];
    };
    let mut lines = text.lines();
    let head = lines.next().unwrap_or_default().replacen('\t', " s, ", 1);
    let mut out = vec![format!("{name}, its last complete run here: {head}")];
    out.extend(lines.map(|l| format!("  {}", l.replacen('\t', " s  ", 1))));
    out
}

/// The times `cargo xtask test` and `cargo xtask paper` kept of their last complete runs.
fn print_timings() {
    for (task, name) in [
        ("test", "the test command (cargo xtask test)"),
        ("paper", "the main job (cargo xtask paper)"),
    ] {
        for l in timings_lines(task, name) {
            println!("{l}");
        }
    }
}

fn usage() -> ! {
    eprintln!("usage: cargo xtask <fmus | model-descriptions | test | paper | bench [--profile] | venv | operability [STUDY] | fuzz [SEQUENCES] [SEED] | fuzz --coverage [--seconds S] [--merge] [TARGET...]>");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(task) = args.first() else { usage() };
    let rest = &args[1..];
    // Every build embeds the replay's 3-D library in rampsim (harness/replay/build.rs):
    // installed from the lock file before cargo builds anything.
    // Where it cannot be installed (no npm, no registry) the build goes on without it and
    // the tasks that need replays say so themselves.
    if let Err(e) = replay_library() {
        eprintln!("xtask: warning: the replay's 3-D library could not be installed ({e:#}); rampsim is built without replays");
    }
    let r = match task.as_str() {
        "fmus" => fmus::build_all().map(|_| ()),
        "model-descriptions" => fmus::write_model_descriptions(),
        "test" => test(rest),
        "paper" => paper(rest),
        "bench" => bench(rest),
        "venv" => venv().map(|py| println!("{}", py.display())),
        "fuzz" => fuzz(rest),
        "operability" => operability(rest),
        _ => usage(),
    };
    if let Err(e) = r {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

/// The Python virtual environment of the tests, as `.venv` in the clone: the pinned
/// packages of tests/requirements.txt, installed once per lock (its text) and Python and
/// kept in the user's cache (`$XDG_CACHE_HOME/rampcraft`, else `~/.cache/rampcraft`,
/// `venv-` and a hash of the two), to which `.venv` links; each clone installs its own
/// rampcraft (python/) into it, editable, when it is not already the one there. A `.venv`
/// folder of the clone's own with the same pins serves as it is.
fn venv() -> Result<PathBuf> {
    let root = root();
    let link = root.join(".venv");
    let req = root.join("tests/requirements.txt");
    let want = std::fs::read_to_string(&req).context("reading tests/requirements.txt")?;
    let own = std::fs::symlink_metadata(&link).is_ok_and(|m| m.is_dir());
    if own {
        if std::fs::read_to_string(link.join(".requirements.txt")).ok().as_deref() == Some(&want) {
            return Ok(link.join("bin/python"));
        }
        std::fs::remove_dir_all(&link).context("removing the outdated .venv")?;
    }
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let version = Command::new(&python)
        .arg("--version")
        .output()
        .with_context(|| format!("running {python} --version"))?;
    let key = fnv1a(&[want.as_bytes(), &version.stdout, python.as_bytes()]);
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .context("neither XDG_CACHE_HOME nor HOME is set: no cache for the Python environment")?
        .join("rampcraft");
    let venv = cache.join(format!("venv-{key:016x}"));
    let py = venv.join("bin/python");
    let stamp = venv.join(".requirements.txt");
    if !(py.exists() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(&want)) {
        // Unfinished (no stamp): made again from the start.
        if venv.exists() {
            std::fs::remove_dir_all(&venv)?;
        }
        std::fs::create_dir_all(&cache)?;
        let what = format!("creating the Python environment {}", venv.display());
        run(Command::new(&python).args(["-m", "venv"]).arg(&venv), &what)?;
        run(
            Command::new(&py)
                .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"])
                .arg(&req),
            "installing the pinned Python packages",
        )?;
        std::fs::write(&stamp, &want)?;
    }
    if std::fs::read_link(&link).ok().as_deref() != Some(venv.as_path()) {
        if std::fs::symlink_metadata(&link).is_ok() {
            std::fs::remove_file(&link).context("replacing the .venv link")?;
        }
        std::os::unix::fs::symlink(&venv, &link).context("linking .venv")?;
    }
    // The rampcraft package of this clone (python/), editable, with the pinned build backend.
    let source = venv.join(".rampcraft-source");
    let here = root.join("python");
    if std::fs::read_to_string(&source).ok().as_deref() != here.to_str() {
        run(
            Command::new(&py)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    "--disable-pip-version-check",
                    "--no-build-isolation",
                    "--no-deps",
                    "-e",
                ])
                .arg(&here),
            "installing rampcraft (python/) into .venv",
        )?;
        std::fs::write(&source, here.to_string_lossy().as_bytes())?;
    }
    Ok(link.join("bin/python"))
}

/// FNV-1a (64 bits) of the parts in order: the cache key of the Python environment.
fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in parts.iter().flat_map(|p| p.iter()) {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Removes cargo's extracted copies of this workspace's own packaged crates. `cargo package`
/// verifies one crate against the others' packages through a local registry whose sources
/// cargo caches by name and version only: a second run from the same folder would build
/// against the first run's sources, not the ones just packaged.
fn forget_packaged_sources(crates: &[&str]) -> Result<()> {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
    let Some(src) = home.map(|h| h.join("registry/src")) else { return Ok(()) };
    let Ok(registries) = std::fs::read_dir(&src) else { return Ok(()) };
    for reg in registries.flatten() {
        // The local registries of `cargo package` (crates.io's is index.crates.io-…).
        if !reg.file_name().to_string_lossy().starts_with('-') {
            continue;
        }
        for krate in std::fs::read_dir(reg.path())?.flatten() {
            let name = krate.file_name().to_string_lossy().into_owned();
            if crates.iter().any(|c| name.strip_prefix(c).is_some_and(|v| v.starts_with('-'))) {
                std::fs::remove_dir_all(krate.path())?;
            }
        }
    }
    Ok(())
}

/// The toolchain's rustfmt and clippy, added with rustup where a minimal toolchain lacks them.
fn lint_tools() -> Result<()> {
    let have = |sub: &str| {
        cargo().args([sub, "--version"]).output().map(|o| o.status.success()).unwrap_or(false)
    };
    if !(have("fmt") && have("clippy")) {
        run(
            Command::new("rustup").args(["component", "add", "rustfmt", "clippy"]),
            "adding rustfmt and clippy to the toolchain",
        )?;
    }
    Ok(())
}

/// SUNDIALS' CVODE for Model Exchange FMUs (Debian's libsundials-dev, linked statically
/// into rampsim), installed with apt where its header is missing. Without it rampsim still
/// builds, with the Euler solver only; the tests need it.
fn cvode_library() -> Result<()> {
    if std::path::Path::new("/usr/include/cvode/cvode.h").exists() {
        return Ok(());
    }
    let mut apt = Command::new("apt-get");
    apt.args(["install", "-y", "-q", "libsundials-dev"]).env("DEBIAN_FRONTEND", "noninteractive");
    let what = "SUNDIALS CVODE for Model Exchange (apt-get install libsundials-dev)";
    if run(&mut apt, what).is_err() {
        run(Command::new("apt-get").args(["update", "-q"]), "the package lists (apt-get update)")?;
        run(&mut apt, what)?;
    }
    Ok(())
}

fn test(args: &[String]) -> Result<()> {
    let t0 = Instant::now();
    cvode_library()?;
    lint_tools()?;
    run(cargo().args(["fmt", "--all", "--check"]), "formatting (cargo fmt --check)")?;
    run(
        cargo().args([
            "clippy",
            "--release",
            "--workspace",
            "--all-targets",
            "--quiet",
            "--",
            "-D",
            "warnings",
        ]),
        "lints (cargo clippy, warnings denied)",
    )?;
    let mut doc = cargo();
    // In release, as clippy before it: the dependencies' metadata is clippy's.
    doc.args(["doc", "--release", "--workspace", "--no-deps", "--quiet"])
        .env("RUSTDOCFLAGS", "-D warnings");
    run(&mut doc, "API documentation without warnings (cargo doc --no-deps)")?;
    // The export layers stand alone: packaged (with the ABI and schema crates they need) and built from
    // the package, as crates others can use to export FMUs of either version from Rust.
    forget_packaged_sources(&[
        "fmi2-abi",
        "fmi-schema",
        "fmi-export-core",
        "fmi2-export",
        "fmi3-export",
    ])?;
    run(
        cargo().args([
            "package",
            "--quiet",
            "--allow-dirty",
            "-p",
            "fmi2-abi",
            "-p",
            "fmi-schema",
            "-p",
            "fmi-export-core",
            "-p",
            "fmi2-export",
            "-p",
            "fmi3-export",
        ]),
        "the export core, fmi2-export and fmi3-export as packages of their own (cargo package)",
    )?;
    let fmus = fmus::build_all()?;
    run(
        cargo().args(["test", "--release", "--workspace"]),
        "Rust tests (cargo test --release --workspace)",
    )?;
    fmus::c_abi_test(&fmus)?;
    // A bounded batch of the call-sequence fuzzer (`cargo xtask fuzz N` for more).
    fmus::fuzz(&fmus, FUZZ_IN_TESTS, 1)?;
    parser_fuzz(PARSER_FUZZ_IN_TESTS, 1, 60.0)?;
    replay_tools(true)?;
    paper_quick_check()?;
    let py = venv()?;
    let mut cmd = Command::new(py);
    cmd.current_dir(root())
        // Two workers (pytest-xdist), one per core: most tests wait on one process.
        .args(["-m", "pytest", "-q", "-n", "2", "--durations=15", "tests/python"])
        .args(args);
    run(&mut cmd, "Python tests with fmpy (pytest tests/python)")?;
    eprintln!("xtask: all tests passed in {:.0} s", t0.elapsed().as_secs_f64());
    save_timings("test", t0.elapsed().as_secs_f64());
    Ok(())
}

/// What `rampsim replay` and its browser test need on a fresh machine: three.js from the
/// npm registry at the lock file's version (`npm ci` in harness/replay), and Debian's
/// Chromium (installed with apt where it is missing). Without `browser_required`, a
/// Chromium that cannot be installed is said and left out (the report's replays are
/// then written without their stills).
fn replay_tools(browser_required: bool) -> Result<()> {
    replay_library()?;
    let have = Command::new("sh")
        .args(["-c", "command -v chromium"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        let install = || -> Result<()> {
            let mut apt = Command::new("apt-get");
            apt.args(["install", "-y", "-q", "chromium"]).env("DEBIAN_FRONTEND", "noninteractive");
            if run(&mut apt, "Chromium for the replays' browser (apt-get install chromium)")
                .is_err()
            {
                run(
                    Command::new("apt-get").args(["update", "-q"]),
                    "the package lists (apt-get update)",
                )?;
                run(&mut apt, "Chromium for the replays' browser (apt-get install chromium)")?;
            }
            Ok(())
        };
        match install() {
            Err(e) if !browser_required => eprintln!("xtask: Chromium could not be installed ({e:#}); the replays are written without stills"),
            r => r?,
        }
    }
    Ok(())
}

/// three.js at the lock file's version (`npm ci` in harness/replay), where it is missing.
fn replay_library() -> Result<()> {
    let dir = root().join("harness/replay");
    if !dir.join("node_modules/three/build/three.min.js").exists() {
        run(
            Command::new("npm").current_dir(&dir).args(["ci", "--no-audit", "--no-fund"]),
            "the replay's 3-D library (npm ci in harness/replay)",
        )?;
    }
    Ok(())
}

/// A reduced main job (coarse grid, short runs), checked for its outputs.
fn paper_quick_check() -> Result<()> {
    eprintln!("xtask: reduced main job (cargo xtask paper --quick)");
    let out = root().join("target/paper-quick");
    let _ = std::fs::remove_dir_all(&out);
    run(paper_cmd().arg("--quick").arg("--out").arg(&out), "the reduced main job (paper --quick)")?;
    let mut passed = 0;
    let mut failed = Vec::new();
    let mut check = |ok: bool, what: String| {
        if ok {
            passed += 1;
        } else {
            failed.push(what);
        }
    };
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap_or_default();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap_or(serde_json::Value::Null);
    for key in [
        "/es/costmap_min/ramp_length",
        "/es/costmap_min/heading_deg",
        "/es/costmap_min/cost",
        "/es/final/ramp_length",
        "/es/final/heading_deg",
        "/es/pitch_amplitude_deg/initial",
        "/es/pitch_amplitude_deg/final",
        "/fins/max_dz_open",
        "/fins/max_dz_closed",
        "/fins/peak_torque",
        "/fins/fin_force",
        "/fins/fin_area",
        "/passive/0/max_joint_deg/tc/pitch",
        "/passive/11/max_ramp_deg/yaw",
        "/passive/5/delta_heave_amplitude",
        "/sea/regular_amplitude",
        "/es/paper_loop/final/ramp_length",
        "/es/paper_loop/final/heading_deg",
        "/es/pitch_amplitude_deg/initial_station_keeping",
        "/es_half_hs/costmap_min/ramp_length",
        "/fins/seeds",
        "/fins/sigma_dz_open",
        "/fins/sigma_dz_closed",
        "/fins/max_dz_open_unity_power",
        "/absorber_es/final_k_tc",
        "/absorber_es/final_k_sb",
        "/absorber_es/grid_best_k_tc",
        "/absorber_es/grid_best_k_sb",
        "/absorber_es/final_cost",
        "/absorber_es/grid_best_cost",
    ] {
        check(
            v.pointer(key).and_then(|x| x.as_f64()).is_some_and(f64::is_finite),
            format!("summary.json has a number at {key}"),
        );
    }
    let rows = v.pointer("/passive").and_then(|p| p.as_array()).map(|a| a.len()).unwrap_or(0);
    check(rows == 12, format!("summary.json has 12 passive rows, not {rows}"));
    let rule = v.pointer("/sea/amplitude_rule").and_then(|x| x.as_str()).unwrap_or("");
    check(rule.contains("calibrated"), "summary.json states the amplitude rule".into());
    let cmp = v.pointer("/comparison").and_then(|p| p.as_array()).cloned().unwrap_or_default();
    // docs/model.md §8 has 44 numbers and statements to compare (with the mode-2 end point).
    check(
        cmp.len() >= 44,
        format!(
            "the comparison has a row for each number of docs/model.md §8 ({} rows)",
            cmp.len()
        ),
    );
    for c in &cmp {
        let q = c.get("quantity").and_then(|x| x.as_str()).unwrap_or("?");
        let fields = ["paper", "verdict", "cause"]
            .iter()
            .all(|k| c.get(k).and_then(|x| x.as_str()).is_some())
            && c.get("model").and_then(|x| x.as_f64()).is_some();
        check(fields, format!("comparison row '{q}' has paper, model, verdict and cause"));
        let verdict = c.get("verdict").and_then(|x| x.as_str()).unwrap_or("");
        let cause = c.get("cause").and_then(|x| x.as_str()).unwrap_or("");
        check(
            verdict != "differs" || cause.contains('`'),
            format!("comparison row '{q}' differs and names the run that shows its cause"),
        );
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap_or_default();
    for fig in [
        "es_costmap",
        "es_costmap_hs2",
        "es_trajectory",
        "es_pitch",
        "passive_joint_pitch",
        "passive_joint_roll_yaw",
        "passive_delta_heave",
        "passive_ramp_angles",
        "fins_dz",
        "fins_torque",
        "fins_seeds",
        "absorber_es_costmap",
        "absorber_es_trajectory",
    ] {
        let bytes = std::fs::read(out.join(format!("{fig}.png"))).unwrap_or_default();
        check(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000,
            format!("{fig}.png is a PNG with content"),
        );
        check(report.contains(&format!("({fig}.png)")), format!("report.md shows {fig}.png"));
    }
    // The replays of the runs the report discusses, each with its still (the test command
    // installs Chromium first), linked from the report.
    for slug in ["es-start", "es-end", "pr-large-roll", "fold-over"] {
        let html =
            v.pointer(&format!("/replays/{slug}/html")).and_then(|x| x.as_str()).unwrap_or("");
        let still =
            v.pointer(&format!("/replays/{slug}/still")).and_then(|x| x.as_str()).unwrap_or("");
        let page = std::fs::read_to_string(out.join(html)).unwrap_or_default();
        check(
            !html.is_empty() && page.contains("const RUN = "),
            format!("the replay {slug} is written"),
        );
        check(
            report.contains(&format!("({html}#t=")),
            format!("report.md links the replay {slug}"),
        );
        let bytes = std::fs::read(out.join(still)).unwrap_or_default();
        check(
            !still.is_empty() && bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000,
            format!("the replay {slug} has a still"),
        );
        check(
            report.contains(&format!("({still})")),
            format!("report.md shows the still of {slug}"),
        );
    }
    println!("paper-quick: {passed} passed, {} failed", failed.len());
    if !failed.is_empty() {
        bail!("the reduced main job is incomplete: {}", failed.join("; "));
    }
    Ok(())
}

/// The paper binary (harness/paper), built in release.
fn paper_cmd() -> Command {
    let mut c = workspace_bin("paper");
    c.arg("--");
    c
}

fn paper(args: &[String]) -> Result<()> {
    let quick = args.iter().any(|a| a == "--quick");
    let t0 = Instant::now();
    // Not needed by the paper's own FMUs; installed so that the rampsim it builds runs
    // users' Model Exchange FMUs with CVODE.
    if let Err(e) = cvode_library() {
        eprintln!("xtask: CVODE could not be installed ({e:#}); Model Exchange FMUs run with the Euler solver");
    }
    fmus::build_all()?;
    // The report's replays need three.js, and their stills Chromium.
    replay_tools(false)?;
    let mut cmd = paper_cmd();
    if quick {
        cmd.arg("--quick");
    }
    run(&mut cmd, "the paper's studies (harness/paper)")?;
    eprintln!("xtask: paper done in {:.0} s with the build", t0.elapsed().as_secs_f64());
    if !quick {
        save_timings("paper", t0.elapsed().as_secs_f64());
    }
    Ok(())
}

/// Inputs per file reader that `cargo xtask test` gives the parser fuzzer.
const PARSER_FUZZ_IN_TESTS: u64 = 1500;

/// The bounded in-process fuzzer of the file readers (harness/rampsim/src/bin/parser-fuzz.rs):
/// `inputs` mutated inputs per reader, at most `seconds` each.
fn parser_fuzz(inputs: u64, seed: u64, seconds: f64) -> Result<()> {
    let mut cmd = cargo();
    cmd.args(["run", "--release", "--quiet", "--bin", "parser-fuzz", "--"])
        .arg(inputs.to_string())
        .arg(seed.to_string())
        .arg(seconds.to_string());
    run(&mut cmd, &format!("fuzzing the file readers ({inputs} inputs each)"))
}

/// Call sequences per FMU that `cargo xtask test` runs (well under a minute in all).
const FUZZ_IN_TESTS: u64 = 3000;

/// The North Atlantic operability assessment (or the study `args[0]`) into
/// results/operability, by `rampsim operability`.
fn operability(args: &[String]) -> Result<()> {
    fmus::build_all()?;
    let study = args.first().map_or("studies/operability-scatter.toml", String::as_str);
    let mut cmd = cargo();
    cmd.args([
        "run",
        "--release",
        "--quiet",
        "-p",
        "rampsim",
        "--bin",
        "rampsim",
        "--",
        "operability",
        study,
    ])
    .args(["--output-dir", "results/operability"]);
    run(&mut cmd, "the operability assessment (rampsim operability)")
}

fn fuzz(args: &[String]) -> Result<()> {
    // The coverage-guided targets of fuzz/ (cargo-fuzz, nightly): xtask/src/coverage.rs.
    if args.first().map(String::as_str) == Some("--coverage") {
        return coverage::fuzz(&args[1..]);
    }
    let sequences = match args.first() {
        Some(a) => {
            a.parse().with_context(|| format!("fuzz: \"{a}\" is not a number of sequences"))?
        }
        None => 100_000,
    };
    let seed = match args.get(1) {
        Some(a) => a.parse().with_context(|| format!("fuzz: \"{a}\" is not a seed"))?,
        None => 1,
    };
    let fmus = fmus::build_all()?;
    fmus::fuzz(&fmus, sequences, seed)?;
    // The file readers: as many inputs per reader, at most 10 minutes each.
    parser_fuzz(sequences, seed, 600.0)
}

fn bench(args: &[String]) -> Result<()> {
    if args.first().map(String::as_str) == Some("--profile") {
        return profile::profile(&root());
    }
    fmus::build_all()?;
    run(
        &mut workspace_bin("plant-bench"),
        "plant benchmark (one hour of sea state 4 per case and sea)",
    )?;
    run(
        &mut workspace_bin("work-bench"),
        "plant work benchmark (the per-call bound's estimate against time)",
    )?;
    let steps = "200000";
    let trivial = root().join("target/test-fmu/Trivial.fmu");
    let es = root().join("target/fmu/ExtremumSeeking.fmu");
    let out = cargo()
        .args(["run", "--release", "--quiet", "--bin", "master-bench", "--"])
        .arg(&trivial)
        .arg(steps)
        .arg(&es)
        .output()
        .context("running the master benchmark")?;
    let master = String::from_utf8_lossy(&out.stdout).into_owned();
    if !out.status.success() {
        bail!("master benchmark failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let py = venv()?;
    let out = Command::new(py)
        .current_dir(root())
        .arg("tests/python/bench_fmpy.py")
        .arg(&trivial)
        .arg(steps)
        .arg(&es)
        .output()
        .context("timing fmpy")?;
    let fmpy = String::from_utf8_lossy(&out.stdout).into_owned();
    if !out.status.success() {
        bail!("fmpy timing failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let grab = |text: &str, key: &str| -> Option<f64> {
        text.lines().find_map(|l| l.strip_prefix(key)).and_then(|v| v.trim().parse().ok())
    };
    for l in master.lines().chain(fmpy.lines()).filter(|l| !l.contains('=')) {
        println!("{l}");
    }
    if let (Some(a), Some(b)) =
        (grab(&master, "RAMPSIM_SIMULATE_SECONDS="), grab(&fmpy, "FMPY_SECONDS="))
    {
        println!("rampsim simulate is {:.0}x faster than fmpy's simulate_fmu on the same {steps} steps (trivial FMU)", b / a);
    }
    if let (Some(a), Some(b)) =
        (grab(&master, "RAMPSIM_ES_SECONDS="), grab(&fmpy, "FMPY_ES_SECONDS="))
    {
        println!(
            "rampsim simulate is {:.0}x faster than fmpy's simulate_fmu on the same {steps} steps (ExtremumSeeking, every output recorded)",
            b / a
        );
    }
    // As a user runs them: whole processes writing their CSV, medians of five.
    let rampsim = root().join("target/release/rampsim");
    run(cargo().args(["build", "--release", "--quiet", "-p", "rampsim"]), "building rampsim")?;
    let out = Command::new(venv()?)
        .current_dir(root())
        .arg("tests/python/bench_processes.py")
        .arg(&rampsim)
        .arg(steps)
        .arg(&trivial)
        .arg(&es)
        .output()
        .context("timing whole processes")?;
    if !out.status.success() {
        bail!("the whole-process timing failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    for l in String::from_utf8_lossy(&out.stdout).lines().filter(|l| !l.contains('=')) {
        println!("{l}");
    }
    // Model Exchange, rampsim's CVODE against fmpy's, the same way.
    let out = Command::new(venv()?)
        .current_dir(root())
        .arg("tests/python/bench_me.py")
        .arg(&rampsim)
        .arg(root().join("target/test-fmu"))
        .output()
        .context("timing Model Exchange")?;
    if !out.status.success() {
        bail!("the Model Exchange timing failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    print!("{}", String::from_utf8_lossy(&out.stdout));
    // Real-time pacing: a 60 s run of the plant with the fin controller at 1x, timed as
    // a whole process, with rampsim's own count of late communication points.
    let csv = root().join("target/bench-real-time.csv");
    let t0 = Instant::now();
    let out = Command::new(&rampsim)
        .arg("run")
        .arg(root().join("harness/systems/plant-fins.toml"))
        .args(["--stop-time", "60", "--real-time", "1", "--quiet", "--output-file"])
        .arg(&csv)
        .output()
        .context("timing a paced run")?;
    let wall = t0.elapsed().as_secs_f64();
    if !out.status.success() {
        bail!("the paced run failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let report = String::from_utf8_lossy(&out.stderr);
    println!(
        "real time (--real-time 1): 60 s simulated in {wall:.3} s of wall-clock time ({:+.2} %); {}",
        (wall / 60.0 - 1.0) * 100.0,
        report.trim().trim_start_matches("rampsim: ")
    );
    // An FMU in a process of its own: the trivial FMU's 200 000 steps in rampsim's process
    // and in a host process, whole processes writing their CSV, medians of five.
    let csv = root().join("target/bench-process.csv");
    let median = |separate: bool| -> Result<f64> {
        let mut times = Vec::new();
        for _ in 0..5 {
            let mut cmd = Command::new(&rampsim);
            cmd.arg("simulate").arg(&trivial).args([
                "--stop-time",
                "20000",
                "--output-interval",
                "0.1",
            ]);
            cmd.args(["--quiet", "--output-file"]).arg(&csv);
            if separate {
                cmd.arg("--separate-process");
            }
            let t0 = Instant::now();
            let st = cmd.status().context("timing a run")?;
            if !st.success() {
                bail!("the timed run failed ({st})");
            }
            times.push(t0.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        Ok(times[2])
    };
    let (inside, outside) = (median(false)?, median(true)?);
    println!(
        "FMU in its own process (--separate-process), trivial FMU, 200000 steps, median of 5 whole processes: {inside:.3} s in rampsim's process, {outside:.3} s in its own: {:.2} us more per step",
        (outside - inside) / 200000.0 * 1e6
    );
    // The two long tasks are not run again here: their last runs' own times.
    print_timings();
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod timing_tests {
    use super::{save_timings, timings_file, timings_lines, PHASES};

    #[test]
    fn a_runs_kept_times_read_back_as_bench_prints_them() {
        let task = "xtask-unit-test";
        let _ = std::fs::remove_file(timings_file(task));
        assert!(timings_lines(task, "T")[0].contains("no complete run"));
        PHASES.lock().unwrap().push(("building".into(), 12.4));
        save_timings(task, 30.0);
        let lines = timings_lines(task, "T");
        let head = "T, its last complete run here: 30 s, the whole task, at commit ";
        assert!(lines[0].starts_with(head), "{lines:?}");
        assert!(lines.contains(&"  12 s  building".to_string()), "{lines:?}");
        std::fs::remove_file(timings_file(task)).unwrap();
    }
}
