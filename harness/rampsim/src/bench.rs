//! `rampsim test BENCH.toml`: a controller's requirements as a test suite. A bench names a
//! system, cases (start values, such as the sea and the heading, and a scenario of events
//! and faults) and criteria on recorded variables; every case runs (in parallel with
//! `--jobs`), a table gives each criterion's measured value against its limit, the exit
//! code is 1 when any fails, `--junit FILE` writes JUnit XML for CI servers, and
//! `--plots DIR` draws each failing criterion's signal with its limits and event times.

use anyhow::{bail, Context, Result};
use cosim::execution::Simulation;
use cosim::observer::Observer;
use cosim::plan::Plan;
use cosim::system::{load_fmus, load_system, Overrides};
use fmi_import::Fmu;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BenchFile {
    /// The bench's name (default: the file's stem).
    name: Option<String>,
    /// The system every case runs (relative to the bench file).
    system: PathBuf,
    start: Option<f64>,
    stop: Option<f64>,
    step: Option<f64>,
    #[serde(default)]
    case: Vec<CaseFile>,
    #[serde(default)]
    criterion: Vec<Criterion>,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    name: String,
    /// Start values, "instance.variable" = value (a number, a Boolean, or text with a
    /// unit such as "45deg").
    #[serde(default)]
    start: toml::Table,
    /// A scenario file (relative to the bench file).
    scenario: Option<PathBuf>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct Band {
    band: [f64; 2],
    at_least: f64,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct Settle {
    /// The event the signal settles after \[s\].
    after: f64,
    band: [f64; 2],
    /// The longest it may take \[s\].
    within: f64,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Criterion {
    /// "instance.variable", in the variable's own unit.
    variable: String,
    /// The window's start and end \[s\] (default: the whole run).
    from: Option<f64>,
    to: Option<f64>,
    /// The cases it applies to (default: every case).
    cases: Option<Vec<String>>,
    max_abs: Option<f64>,
    rms: Option<f64>,
    mean: Option<[f64; 2]>,
    within: Option<Band>,
    settle: Option<Settle>,
}

/// One measured check: what, the value, the limit as text, and whether it holds.
struct Check {
    case: String,
    label: String,
    measured: f64,
    limit: String,
    pass: bool,
    /// For the plot: the criterion's variable and its bounds.
    variable: String,
    bounds: Vec<f64>,
}

/// The outcome of one case: its checks, or the error that stopped its run.
struct CaseResult {
    name: String,
    seconds: f64,
    checks: Vec<Check>,
    error: Option<String>,
    series: Vec<(String, Vec<f64>, Vec<f64>)>,
    events: Vec<f64>,
}

/// The recorded columns in memory: time and one vector per column.
#[derive(Default)]
struct Series {
    time: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

impl Observer for Series {
    fn columns(&mut self, names: &[String]) -> cosim::Result<()> {
        self.columns = vec![Vec::new(); names.len()];
        Ok(())
    }
    fn sample(&mut self, _step: u64, time: f64, values: &[f64]) -> cosim::Result<()> {
        self.time.push(time);
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push(*v);
        }
        Ok(())
    }
}

fn number(v: &toml::Value) -> Option<String> {
    Some(match v {
        toml::Value::Float(x) => format!("{x:?}"),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.clone(),
        _ => return None,
    })
}

/// The checks of `criteria` on a case's recorded series.
fn evaluate(case: &str, criteria: &[Criterion], s: &Series) -> Vec<Check> {
    let mut out = Vec::new();
    for (k, c) in criteria.iter().enumerate() {
        if c.cases.as_ref().is_some_and(|l| !l.iter().any(|n| n == case)) {
            continue;
        }
        let (from, to) = (c.from.unwrap_or(f64::NEG_INFINITY), c.to.unwrap_or(f64::INFINITY));
        let col = &s.columns[k];
        let window: Vec<(f64, f64)> = s
            .time
            .iter()
            .zip(col)
            .filter(|(t, _)| **t >= from - 1e-9 && **t <= to + 1e-9)
            .map(|(t, x)| (*t, *x))
            .collect();
        let n = window.len().max(1) as f64;
        let mut check =
            |label: String, measured: f64, limit: String, pass: bool, bounds: Vec<f64>| {
                out.push(Check {
                    case: case.to_string(),
                    label: format!("{} {label}", c.variable),
                    measured,
                    limit,
                    pass: pass && measured.is_finite(),
                    variable: c.variable.clone(),
                    bounds,
                })
            };
        if let Some(l) = c.max_abs {
            let m = window.iter().map(|w| w.1.abs()).fold(0.0, f64::max);
            check("max |x|".into(), m, format!("<= {l}"), m <= l, vec![-l, l]);
        }
        if let Some(l) = c.rms {
            let m = (window.iter().map(|w| w.1 * w.1).sum::<f64>() / n).sqrt();
            check("rms".into(), m, format!("<= {l}"), m <= l, vec![]);
        }
        if let Some([lo, hi]) = c.mean {
            let m = window.iter().map(|w| w.1).sum::<f64>() / n;
            check("mean".into(), m, format!("in [{lo}, {hi}]"), lo <= m && m <= hi, vec![lo, hi]);
        }
        if let Some(b) = c.within {
            let [lo, hi] = b.band;
            let m = window.iter().filter(|w| lo <= w.1 && w.1 <= hi).count() as f64 / n;
            check(
                format!("fraction of time in [{lo}, {hi}]"),
                m,
                format!(">= {}", b.at_least),
                m >= b.at_least,
                vec![lo, hi],
            );
        }
        if let Some(st) = c.settle {
            let [lo, hi] = st.band;
            let after: Vec<&(f64, f64)> =
                window.iter().filter(|w| w.0 >= st.after - 1e-9).collect();
            // The time from the event to the first sample from which the signal stays
            // in the band (infinite if the last sample is outside it).
            let last_out = after.iter().rposition(|w| !(lo <= w.1 && w.1 <= hi));
            let m = match last_out {
                None => 0.0,
                Some(k) if k + 1 < after.len() => after[k + 1].0 - st.after,
                Some(_) => f64::INFINITY,
            };
            check(
                format!("settling time into [{lo}, {hi}] after t = {}", st.after),
                m,
                format!("<= {} s", st.within),
                m <= st.within,
                vec![lo, hi],
            );
        }
    }
    out
}

/// Runs one case: the system with its start values and scenario, recording the criteria's
/// variables.
fn run_case(base: &Path, bench: &BenchFile, case: &CaseFile) -> Result<(Series, Vec<f64>)> {
    let over = Overrides {
        start: bench.start,
        stop: bench.stop,
        step: bench.step,
        record: bench.criterion.iter().map(|c| c.variable.clone()).collect(),
    };
    let system = base.join(&bench.system);
    let mut loaded = load_system(&system, &over)?;
    let starts: Vec<String> = case
        .start
        .iter()
        .map(|(k, v)| {
            number(v).map(|v| format!("{k}={v}")).with_context(|| {
                format!("case \"{}\": start value {k} is not a number, Boolean or text", case.name)
            })
        })
        .collect::<Result<_>>()?;
    crate::run::override_starts(&mut loaded, &starts, "start value")
        .with_context(|| format!("case \"{}\"", case.name))?;
    let fmus = load_fmus(&mut loaded)?;
    let fmus: Vec<&Fmu> = fmus.iter().collect();
    let plan = Plan::new(&fmus, &loaded.spec)?;
    let scenario = case
        .scenario
        .as_ref()
        .map(|p| cosim::scenario::Scenario::read(&base.join(p)))
        .transpose()?;
    let mut sim = Simulation::new(&fmus, &plan, false)?;
    if let Some(sc) = &scenario {
        sim.attach_scenario(&fmus, sc)?;
    }
    let mut series = Series::default();
    sim.run(&mut [&mut series])?;
    let events = scenario.map(|s| s.events.iter().map(|e| e.time).collect()).unwrap_or_default();
    Ok((series, events))
}

/// Where `rampsim test` writes besides its table on stdout.
pub struct Outputs<'a> {
    /// JUnit XML.
    pub junit: Option<&'a Path>,
    /// A folder for the failing criteria's plots.
    pub plots: Option<&'a Path>,
    /// The table as CSV.
    pub table: Option<&'a Path>,
}

/// What `rampsim test` does; Ok(false) when a criterion fails or a case cannot run.
pub fn test(path: &Path, outputs: &Outputs, jobs: Option<usize>, quiet: bool) -> Result<bool> {
    let (junit, plots) = (outputs.junit, outputs.plots);
    let text = fmi_import::archive::read_text(path, 16 << 20, "bench file")
        .with_context(|| format!("reading {}", path.display()))?;
    let bench: BenchFile =
        toml::from_str(&text).with_context(|| format!("reading {}", path.display()))?;
    if bench.case.is_empty() {
        bail!("{}: the bench has no [[case]]", path.display());
    }
    if bench.criterion.is_empty() {
        bail!("{}: the bench has no [[criterion]]", path.display());
    }
    let mut seen = std::collections::HashSet::new();
    for c in &bench.case {
        if !seen.insert(c.name.as_str()) {
            bail!("{}: case \"{}\" is named twice", path.display(), c.name);
        }
    }
    for c in &bench.criterion {
        for n in c.cases.iter().flatten() {
            if !seen.contains(n.as_str()) {
                bail!(
                    "{}: criterion on {} names case \"{n}\", which the bench has not",
                    path.display(),
                    c.variable
                );
            }
        }
        if c.max_abs.is_none()
            && c.rms.is_none()
            && c.mean.is_none()
            && c.within.is_none()
            && c.settle.is_none()
        {
            bail!(
                "{}: criterion on {} sets no limit (max_abs, rms, mean, within, settle)",
                path.display(),
                c.variable
            );
        }
    }
    let name = bench.name.clone().unwrap_or_else(|| {
        path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
    });
    let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let jobs = jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, bench.case.len());
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<CaseResult>>> =
        Mutex::new((0..bench.case.len()).map(|_| None).collect());
    let t0 = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = bench.case.get(k) else { break };
                let started = Instant::now();
                let r = run_case(&base, &bench, case);
                let seconds = started.elapsed().as_secs_f64();
                let result = match r {
                    Ok((series, events)) => {
                        let checks = evaluate(&case.name, &bench.criterion, &series);
                        let named = bench
                            .criterion
                            .iter()
                            .zip(series.columns)
                            .map(|(c, col)| (c.variable.clone(), series.time.clone(), col))
                            .collect();
                        CaseResult {
                            name: case.name.clone(),
                            seconds,
                            checks,
                            error: None,
                            series: named,
                            events,
                        }
                    }
                    Err(e) => CaseResult {
                        name: case.name.clone(),
                        seconds,
                        checks: vec![],
                        error: Some(format!("{e:#}")),
                        series: vec![],
                        events: vec![],
                    },
                };
                if !quiet {
                    let failed = result.checks.iter().filter(|c| !c.pass).count();
                    let state = match (&result.error, failed) {
                        (Some(_), _) => "error".to_string(),
                        (None, 0) => "pass".to_string(),
                        (None, f) => format!("{f} failed"),
                    };
                    eprintln!("rampsim test: case {} ({:.1} s): {state}", case.name, seconds);
                }
                results.lock().unwrap_or_else(|p| p.into_inner())[k] = Some(result);
            });
        }
    });
    let results: Vec<CaseResult> =
        results.into_inner().unwrap_or_else(|p| p.into_inner()).into_iter().flatten().collect();
    // The table.
    println!("{:<24} {:<58} {:>14} {:<18} result", "case", "criterion", "measured", "limit");
    let (mut failures, mut errors, mut total) = (0, 0, 0);
    for r in &results {
        if let Some(e) = &r.error {
            errors += 1;
            total += 1;
            println!("{:<24} {:<58} {:>14} {:<18} ERROR: {e}", r.name, "(the run)", "-", "-");
            continue;
        }
        for c in &r.checks {
            total += 1;
            if !c.pass {
                failures += 1;
            }
            println!(
                "{:<24} {:<58} {:>14} {:<18} {}",
                c.case,
                c.label,
                format!("{:.6}", c.measured),
                c.limit,
                if c.pass { "pass" } else { "FAIL" }
            );
        }
    }
    println!(
        "{total} checks in {} cases: {} passed, {failures} failed, {errors} cases could not run ({:.1} s)",
        results.len(),
        total - failures - errors,
        t0.elapsed().as_secs_f64()
    );
    if let Some(p) = outputs.table {
        std::fs::write(p, table_csv(&results))
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(j) = junit {
        std::fs::write(j, junit_xml(&name, &results, t0.elapsed().as_secs_f64()))
            .with_context(|| format!("writing {}", j.display()))?;
    }
    if let Some(dir) = plots {
        failure_plots(dir, &results)?;
    }
    Ok(failures == 0 && errors == 0)
}

/// The table as CSV (RFC 4180 quoting for the texts).
fn table_csv(results: &[CaseResult]) -> String {
    let q = |s: &str| format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "));
    let mut o = String::from("case,criterion,measured,limit,result,error\n");
    for r in results {
        if let Some(e) = &r.error {
            o.push_str(&format!("{},{},,,error,{}\n", q(&r.name), q("the run"), q(e)));
        }
        for c in &r.checks {
            o.push_str(&format!(
                "{},{},{},{},{},\n",
                q(&c.case),
                q(&c.label),
                c.measured,
                q(&c.limit),
                if c.pass { "pass" } else { "fail" }
            ));
        }
    }
    o
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// JUnit XML (the schema CI servers read): one test suite, a test case per case and
/// criterion, a failure with the measured value and the limit, an error for a case whose
/// run failed.
fn junit_xml(name: &str, results: &[CaseResult], seconds: f64) -> String {
    let tests: usize =
        results.iter().map(|r| r.checks.len().max(usize::from(r.error.is_some()))).sum();
    let failures: usize = results.iter().flat_map(|r| &r.checks).filter(|c| !c.pass).count();
    let errors = results.iter().filter(|r| r.error.is_some()).count();
    let mut o = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(&format!(
        "<testsuites name=\"rampsim test\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{seconds:.3}\">\n"
    ));
    o.push_str(&format!(
        "  <testsuite name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"0\" time=\"{seconds:.3}\">\n",
        esc(name)
    ));
    for r in results {
        let class = esc(&format!("{name}.{}", r.name));
        if let Some(e) = &r.error {
            o.push_str(&format!(
                "    <testcase classname=\"{class}\" name=\"the run\" time=\"{:.3}\">\n      <error message=\"{}\" type=\"run\"/>\n    </testcase>\n",
                r.seconds,
                esc(e)
            ));
            continue;
        }
        for c in &r.checks {
            o.push_str(&format!(
                "    <testcase classname=\"{class}\" name=\"{}\" time=\"{:.3}\">\n",
                esc(&c.label),
                r.seconds
            ));
            if !c.pass {
                o.push_str(&format!(
                    "      <failure message=\"{}\" type=\"criterion\">measured {} against {}</failure>\n",
                    esc(&format!("{}: measured {} is not {}", c.label, c.measured, c.limit)),
                    c.measured,
                    esc(&c.limit)
                ));
            }
            o.push_str("    </testcase>\n");
        }
    }
    o.push_str("  </testsuite>\n</testsuites>\n");
    o
}

/// A PNG per failing criterion: its signal, its bounds and the scenario's event times.
fn failure_plots(dir: &Path, results: &[CaseResult]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    plots::init_font();
    for r in results {
        for (k, c) in r.checks.iter().filter(|c| !c.pass).enumerate() {
            let Some((_, t, y)) = r.series.iter().find(|s| s.0 == c.variable) else { continue };
            let (t0, t1) = (t.first().copied().unwrap_or(0.0), t.last().copied().unwrap_or(1.0));
            let bounds: Vec<(Vec<f64>, Vec<f64>)> =
                c.bounds.iter().map(|b| (vec![t0, t1], vec![*b, *b])).collect();
            let (lo, hi) = y
                .iter()
                .chain(&c.bounds)
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
            let events: Vec<(Vec<f64>, Vec<f64>)> =
                r.events.iter().map(|e| (vec![*e, *e], vec![lo, hi])).collect();
            let mut lines: Vec<(&str, &[f64], &[f64])> = vec![(c.variable.as_str(), t, y)];
            for (x, yb) in &bounds {
                lines.push(("limit", x, yb));
            }
            for (x, ye) in &events {
                lines.push(("event", x, ye));
            }
            let title =
                format!("{}: {} (measured {:.4}, {})", r.name, c.label, c.measured, c.limit);
            let file: String =
                format!("{}-{k}.png", r.name)
                    .chars()
                    .map(|ch| {
                        if ch.is_ascii_alphanumeric() || ch == '-' || ch == '.' {
                            ch
                        } else {
                            '_'
                        }
                    })
                    .collect();
            plots::lines(
                &dir.join(file),
                "time [s]",
                &[plots::Panel { title: &title, y_label: &c.variable, lines }],
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn criterion(toml_text: &str) -> Criterion {
        toml::from_str(&format!("variable = \"x\"\n{toml_text}")).unwrap()
    }

    #[test]
    fn each_criterion_measures_what_it_says() {
        // x = 2 before t = 5, then 0.5 until t = 7, then 0: settles into [-0.6, 0.6] at 5.
        let time: Vec<f64> = (0..=10).map(f64::from).collect();
        let x: Vec<f64> = time
            .iter()
            .map(|&t| {
                if t < 5.0 {
                    2.0
                } else if t < 7.0 {
                    0.5
                } else {
                    0.0
                }
            })
            .collect();
        let s = Series { time, columns: vec![x] };
        let m = |c: &str| {
            let checks = evaluate("case", &[criterion(c)], &s);
            assert_eq!(checks.len(), 1);
            (checks[0].measured, checks[0].pass)
        };
        assert_eq!(m("max_abs = 2.0"), (2.0, true));
        assert_eq!(m("max_abs = 1.9"), (2.0, false));
        assert_eq!(m("from = 5.0\nmax_abs = 1.0"), (0.5, true));
        let (rms, _) = m("rms = 1.0");
        assert!((rms - ((5.0 * 4.0 + 2.0 * 0.25) / 11.0f64).sqrt()).abs() < 1e-12);
        assert!(m("mean = [0.9, 1.0]").1);
        assert_eq!(m("within = { band = [-0.6, 0.6], at_least = 0.5 }"), (6.0 / 11.0, true));
        assert_eq!(m("settle = { after = 3.0, band = [-0.6, 0.6], within = 2.0 }"), (2.0, true));
        assert_eq!(m("settle = { after = 3.0, band = [-0.1, 0.1], within = 2.0 }"), (4.0, false));
        // Never inside the band by the end: an infinite settling time fails.
        assert!(!m("settle = { after = 0.0, band = [5.0, 6.0], within = 100.0 }").1);
        // A criterion for other cases only is not checked here.
        assert!(evaluate("case", &[criterion("cases = [\"other\"]\nmax_abs = 1.0")], &s).is_empty());
    }
}
