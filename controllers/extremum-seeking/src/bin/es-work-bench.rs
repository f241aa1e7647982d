//! The time of the largest fmi2DoStep ExtremumSeeking takes: `fmu::MAX_WORK` units of work
//! (`Seeker::work`) in one call, through the FMU's own step, for the kinds of update
//! that cost the most (the search in both modes, channels on a log scale, the z penalty,
//! far dither phases, signals whose filters would otherwise decay into subnormal numbers).
//! Prints the CPU seconds per call (the thread's own time, so that other processes on the
//! machine do not count; median of three) and the worst of them:
//! `cargo run --release -p extremum-seeking --bin es-work-bench`.

use extremum_seeking::fmu::{self, ExtremumSeeking};
use fmi2_export::instance::Instance;
use fmi2_export::log::Logger;
use fmi2_export::Model;
use std::time::Instant;

/// The CPU time this thread has used, in seconds (user and system, from
/// /proc/thread-self/stat, in its clock ticks of 1/100 s).
fn cpu_seconds() -> f64 {
    let stat =
        std::fs::read_to_string("/proc/thread-self/stat").expect("/proc/thread-self/stat (Linux)");
    // The fields after the command name, which is in parentheses and may hold spaces.
    let rest = &stat[stat.rfind(')').expect("a stat line") + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f[i].parse::<f64>().expect("a tick count");
    // utime and stime are the 14th and 15th fields, the 12th and 13th after the name.
    (ticks(11) + ticks(12)) / 100.0
}

/// A benchmark row: its name, the parameters and inputs set before initialization.
type Row = (&'static str, &'static [(&'static str, f64)]);

fn main() {
    let rows: &[Row] = &[
        ("mode 1, in the start delay", &[("start.delay", 1e12), ("y", 0.3)]),
        ("mode 1, searching", &[("start.delay", 0.0), ("y", 0.3)]),
        (
            "mode 1, log-scale channels, z penalty",
            &[("start.delay", 0.0), ("y", 0.3), ("z.reference", 1.0), ("z1", 0.2), ("z2", 0.1)],
        ),
        (
            "mode 2, searching",
            &[("start.delay", 0.0), ("y", 0.3), ("mode", 2.0), ("highpass.frequency", 0.0005)],
        ),
        (
            "mode 1, far dither phases (1e9 rad/s)",
            &[
                ("start.delay", 0.0),
                ("y", 0.3),
                ("p1.ditherFrequency", 1e9),
                ("p2.ditherFrequency", 2e9),
            ],
        ),
        (
            "mode 1, tiny signals (y = 1e-160)",
            &[("start.delay", 0.0), ("y", 1e-160), ("z.reference", 1.0), ("z1", 1e-160)],
        ),
    ];
    let max_dt = 0.1;
    let cpu = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|c| {
        c.lines()
            .find(|l| l.starts_with("model name"))
            .and_then(|l| l.split(':').nth(1))
            .map(|m| m.trim().to_string())
    });
    println!("CPU: {}", cpu.as_deref().unwrap_or("unknown"));
    println!("ExtremumSeeking: the largest fmi2DoStep, {:e} units of work, at solver.maxStep = {max_dt} s", fmu::MAX_WORK);
    println!("{:<45} {:>10} {:>12}", "kind", "updates", "CPU s/call");
    let mut worst: f64 = 0.0;
    for (name, sets) in rows {
        let mut runs = Vec::new();
        // The updates of the largest step: fewer where the dither phases pass FAST_PHASE.
        let far = name.contains("far");
        let updates = (fmu::MAX_WORK / if far { fmu::WORK_FAR_PHASE } else { 1.0 }).floor();
        let h = updates * max_dt;
        for _ in 0..3 {
            let mut inst =
                Instance::<ExtremumSeeking>::new(Logger::with_sink(None, false, false), None);
            for &(var, x) in sets.iter() {
                let v = ExtremumSeeking::info().by_name(var).expect("a variable of the FMU");
                let s = if var == "mode" {
                    inst.set(&[v.vr], &[x as i32], "fmi2SetInteger")
                } else {
                    inst.set(&[v.vr], &[x], "fmi2SetReal")
                };
                assert_eq!(s, fmi2_export::fmi2_abi::fmi2Status::fmi2OK, "{var} = {x}");
            }
            if name.contains("log-scale") {
                for (var, on) in [("p1.logScale", true), ("p2.logScale", true)] {
                    let v = ExtremumSeeking::info().by_name(var).expect("a variable of the FMU");
                    let _ = inst.set(&[v.vr], &[on], "fmi2SetBoolean");
                }
                for (var, x) in [
                    ("p1.initial", 1.0),
                    ("p1.min", 0.0),
                    ("p1.max", 2.0),
                    ("p2.initial", 1.0),
                    ("p2.min", 0.0),
                    ("p2.max", 2.0),
                ] {
                    let v = ExtremumSeeking::info().by_name(var).expect("a variable of the FMU");
                    let _ = inst.set(&[v.vr], &[x], "fmi2SetReal");
                }
            }
            inst.setup_experiment(None, 0.0, None);
            inst.enter_initialization_mode();
            assert_eq!(
                inst.exit_initialization_mode(),
                fmi2_export::fmi2_abi::fmi2Status::fmi2OK,
                "{name}"
            );
            let (t0, c0) = (Instant::now(), cpu_seconds());
            let s = inst.do_step(0.0, h);
            let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
            // The tick resolution limits short calls: then the wall time, which is at least it.
            runs.push(if cpu > 0.05 { cpu } else { wall.min(0.05) });
            assert_eq!(
                s,
                fmi2_export::fmi2_abi::fmi2Status::fmi2OK,
                "{name}: the largest step the bound allows"
            );
        }
        runs.sort_by(f64::total_cmp);
        println!("{name:<45} {updates:>10.0} {:>12.3}", runs[1]);
        worst = worst.max(runs[1]);
    }
    println!(
        "worst: {worst:.3} CPU s per fmi2DoStep (the bound: {:e} units of work)",
        fmu::MAX_WORK
    );
}
