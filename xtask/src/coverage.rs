//! `cargo xtask fuzz --coverage [--seconds S] [--merge] [TARGET...]`: the coverage-guided
//! fuzz targets of `fuzz/` (cargo-fuzz, libFuzzer, on the nightly toolchain), one after
//! the other, each for S seconds (600 by default) in one process. Each starts from its
//! committed corpus (`fuzz/corpus/<target>/`, read only) and its regressions, and writes
//! what it finds into `fuzz/target/corpus/<target>/`; `--merge` adds the inputs of new
//! coverage to the committed corpus afterwards (libFuzzer's `-merge=1`, by edges alone:
//! `-use_counters=0` keeps the committed corpus small). A crash, a
//! timeout or a leak stops that target's run with its input in `fuzz/artifacts/<target>/`.
//! Prints per target the executions, the coverage (libFuzzer's cov and ft), the corpus
//! and the crashes; fails if any target crashed.

use crate::{root, run};
use anyhow::{bail, Context, Result};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// The slowest single input allowed before libFuzzer counts it a timeout \[s\] (the FMU
/// targets' longest steps are bounded by the models' own limits, well below this).
const TIMEOUT: u64 = 60;
/// Memory a target may use before libFuzzer counts it a crash \[MB\].
const RSS_LIMIT_MB: u64 = 2048;

/// What libFuzzer reported of one run.
#[derive(Default)]
struct Stats {
    executions: u64,
    per_second: u64,
    cov: u64,
    ft: u64,
    corpus_units: u64,
    corpus_size: String,
    new_units: u64,
    peak_rss_mb: u64,
    /// What libFuzzer or the sanitizer last said was wrong, and what the panic said.
    last_error: String,
    /// Each crash, timeout or leak: what it was and where its input was written.
    crashes: Vec<String>,
}

fn nightly_cargo() -> Command {
    let mut c = Command::new("cargo");
    c.arg("+nightly");
    // The project's xtask runs under stable cargo: its variables must not pick the toolchain.
    c.env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("CARGO")
        .env_remove("RUSTC")
        .env_remove("CARGO_TARGET_DIR");
    c
}

/// cargo-fuzz, installed with cargo where it is missing.
fn cargo_fuzz() -> Result<()> {
    let have =
        nightly_cargo().args(["fuzz", "--version"]).output().is_ok_and(|o| o.status.success());
    if !have {
        run(
            nightly_cargo().args(["install", "cargo-fuzz"]),
            "installing cargo-fuzz (cargo install cargo-fuzz)",
        )?;
    }
    Ok(())
}

pub fn fuzz(args: &[String]) -> Result<()> {
    let mut seconds: u64 = 600;
    let mut merge = false;
    let mut targets = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--seconds" => {
                let v = it.next().context("--seconds needs a number")?;
                seconds = v.parse().with_context(|| {
                    format!("--seconds: \"{v}\" is not a whole number of seconds")
                })?;
            }
            "--merge" => merge = true,
            t if t.starts_with('-') => bail!("fuzz --coverage: unknown option {t}"),
            t => targets.push(t.to_string()),
        }
    }
    cargo_fuzz()?;
    let dir = root().join("fuzz");
    let listed = nightly_cargo()
        .current_dir(&dir)
        .args(["fuzz", "list"])
        .output()
        .context("cargo fuzz list")?;
    let all: Vec<String> = String::from_utf8_lossy(&listed.stdout)
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect();
    if all.is_empty() {
        bail!(
            "cargo fuzz list found no target in fuzz/: {}",
            String::from_utf8_lossy(&listed.stderr).trim()
        );
    }
    for t in &targets {
        if !all.contains(t) {
            bail!("no fuzz target {t}; the targets are {}", all.join(", "));
        }
    }
    if targets.is_empty() {
        targets = all;
    }
    run(
        nightly_cargo().current_dir(&dir).args(["fuzz", "build"]),
        "building the fuzz targets (cargo +nightly fuzz build)",
    )?;
    let logs = dir.join("target/logs");
    std::fs::create_dir_all(&logs)?;
    let mut rows = Vec::new();
    for t in &targets {
        let t0 = Instant::now();
        let stats = run_one(&dir, t, seconds, &logs.join(format!("{t}.log")))?;
        if merge {
            let mut cmd = nightly_cargo();
            cmd.current_dir(&dir)
                .args(["fuzz", "run", t])
                .arg(format!("corpus/{t}"))
                .arg(format!("target/corpus/{t}"))
                .args(["--", "-merge=1", "-use_counters=0"]);
            run(&mut cmd, &format!("{t}: adding the inputs of new coverage to fuzz/corpus/{t}"))?;
        }
        rows.push((t.clone(), t0.elapsed().as_secs(), stats));
    }
    println!(
        "{:<24} {:>6} {:>12} {:>8} {:>7} {:>7} {:>14} {:>6} {:>8} {:>8}",
        "target", "s", "executions", "exec/s", "cov", "ft", "corpus", "new", "rss MB", "crashes"
    );
    let mut crashed = Vec::new();
    for (t, s, st) in &rows {
        println!(
            "{t:<24} {s:>6} {:>12} {:>8} {:>7} {:>7} {:>14} {:>6} {:>8} {:>8}",
            st.executions,
            st.per_second,
            st.cov,
            st.ft,
            format!("{}/{}", st.corpus_units, st.corpus_size),
            st.new_units,
            st.peak_rss_mb,
            st.crashes.len()
        );
        for c in &st.crashes {
            println!("    {c}");
            crashed.push(format!("{t}: {c}"));
        }
    }
    if !crashed.is_empty() {
        bail!("the fuzzer found {} problem(s); keep each input under fuzz/regressions/<target>/ once fixed", crashed.len());
    }
    Ok(())
}

/// Runs one target for `seconds`, its output kept in `log`, and reads its statistics.
fn run_one(dir: &Path, target: &str, seconds: u64, log: &Path) -> Result<Stats> {
    let scratch = dir.join("target/corpus").join(target);
    std::fs::create_dir_all(&scratch)?;
    let mut cmd = nightly_cargo();
    cmd.current_dir(dir)
        .args(["fuzz", "run", target])
        .arg(&scratch)
        .arg(format!("corpus/{target}"));
    let regressions = dir.join("regressions").join(target);
    if regressions.is_dir() {
        cmd.arg(&regressions);
    }
    cmd.arg("--")
        .arg(format!("-max_total_time={seconds}"))
        .arg(format!("-timeout={TIMEOUT}"))
        .arg(format!("-rss_limit_mb={RSS_LIMIT_MB}"))
        .arg("-print_final_stats=1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    eprintln!("xtask: fuzzing {target} for {seconds} s (log: {})", log.display());
    let mut child = cmd.spawn().with_context(|| format!("starting cargo fuzz run {target}"))?;
    let mut out = std::fs::File::create(log)?;
    let mut st = Stats::default();
    let mut last_status = String::new();
    if let Some(err) = child.stderr.take() {
        for line in BufReader::new(err).lines() {
            let line = line?;
            writeln!(out, "{line}")?;
            read_line(&line, &mut st, &mut last_status);
        }
    }
    let status = child.wait()?;
    if let Some(l) = last_status.strip_prefix('#') {
        read_status(l, &mut st);
    }
    if !status.success() && st.crashes.is_empty() {
        st.crashes.push(format!("the run ended with {status} (see {})", log.display()));
    }
    Ok(st)
}

/// One line of libFuzzer's output: its final statistics, its status lines and what it
/// says of a crash.
fn read_line(line: &str, st: &mut Stats, last_status: &mut String) {
    let num =
        |l: &str| l.rsplit(':').next().and_then(|v| v.trim().parse::<u64>().ok()).unwrap_or(0);
    if line.starts_with("stat::number_of_executed_units:") {
        st.executions = num(line);
    } else if line.starts_with("stat::average_exec_per_sec:") {
        st.per_second = num(line);
    } else if line.starts_with("stat::new_units_added:") {
        st.new_units = num(line);
    } else if line.starts_with("stat::peak_rss_mb:") {
        st.peak_rss_mb = num(line);
    } else if line.starts_with('#') && line.contains(" cov: ") {
        *last_status = line.to_string();
    } else if let Some(p) = line.split("Test unit written to ").nth(1) {
        let what = if st.last_error.is_empty() { "crash" } else { st.last_error.as_str() };
        st.crashes.push(format!("{what}: {}", p.trim()));
        st.last_error.clear();
    } else if let Some(e) = line.split("ERROR: ").nth(1).filter(|_| line.starts_with("==")) {
        // A panic's own message, read first, says more than "deadly signal".
        if !st.last_error.starts_with("panicked") {
            st.last_error = e.trim().to_string();
        }
    } else if let Some(at) = line.split("panicked at ").nth(1) {
        st.last_error = format!("panicked at {}", at.trim());
    }
}

/// A status line ("12345 DONE cov: 1234 ft: 5678 corp: 90/31Kb ..."): coverage and corpus.
fn read_status(l: &str, st: &mut Stats) {
    let words: Vec<&str> = l.split_whitespace().collect();
    let after =
        |key: &str| words.iter().position(|w| *w == key).and_then(|i| words.get(i + 1)).copied();
    if let Some(n) = words.first().and_then(|w| w.parse().ok()) {
        st.executions = st.executions.max(n);
    }
    st.cov = after("cov:").and_then(|v| v.parse().ok()).unwrap_or(0);
    st.ft = after("ft:").and_then(|v| v.parse().ok()).unwrap_or(0);
    if let Some(c) = after("corp:") {
        let (units, size) = c.split_once('/').unwrap_or((c, ""));
        st.corpus_units = units.parse().unwrap_or(0);
        st.corpus_size = size.to_string();
    }
}
