//! Plant speed: real-time factor and wall time per communication step (0.1 s) for one
//! hour of sea state 4, per joint case and wave model, on one core, with the ratios that
//! carry from one machine to another (spectrum / regular, PR / P, PRY / P, the seakeeping
//! hydrodynamics against the paper's) and the CPU the figures come from. Run through
//! `cargo xtask bench`.

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, SpringDamper, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, StationKeeping};
use ship_ramp_ship::waves::{Saelid, Sea, Spectrum};
use std::time::Instant;

/// The processor's model name (Linux), or "unknown".
fn cpu() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// Wall time and real-time factor of `hour` seconds at a 0.1 s step (or up to a divergence),
/// the internal steps per step, and whether it ran to the end.
/// `station` holds the T-Craft on station keeping; `hydro` gives the seakeeping databases.
fn run_for(
    case: JointCase,
    joints: [SpringDamper; 2],
    sea: Sea,
    station: bool,
    hydro: Option<[HydroDb; 2]>,
    hour: f64,
) -> (f64, f64, u64, bool) {
    let h = 0.1;
    let inp = Inputs { joints, ..Inputs::default() };
    let station_keeping = StationKeeping { enabled: station, ..StationKeeping::default() };
    let mut plant = Plant::with_hydro(
        PlantParams { case, station_keeping, ..PlantParams::default() },
        sea,
        0.94,
        0.0,
        hydro,
    )
    .expect("the plant");
    let sub = ship_ramp_ship::plant::substeps(h, plant.internal_step(&inp));
    let n = (hour / h) as usize;
    let t0 = Instant::now();
    let mut ok = true;
    for _ in 0..n {
        if plant.step(h, &inp).is_err() {
            ok = false;
            break;
        }
        std::hint::black_box(plant.report(&inp));
    }
    let wall = t0.elapsed().as_secs_f64();
    // Real time over wall time of what ran (a diverged run counts up to its end).
    (wall, (plant.t - 0.0).min(hour) / wall, sub, ok)
}

/// The joint cases of the table: the paper's minimum springs on the free roll and yaw axes
/// (docs/model.md §5), and a stiff roll absorber on PR, whose light ramp rolling alone is
/// the fastest mode there.
fn rows() -> [(&'static str, JointCase, [SpringDamper; 2]); 4] {
    let stiff_roll = [SpringDamper { k: [1e6, 0.0, 0.0], c: [1e4, 0.0, 0.0] }; 2];
    [
        ("P", JointCase::Pitch, MINIMUM_SPRINGS),
        ("PR", JointCase::PitchRoll, MINIMUM_SPRINGS),
        ("PRY", JointCase::PitchRollYaw, MINIMUM_SPRINGS),
        ("PR*", JointCase::PitchRoll, stiff_roll),
    ]
}

/// The seas of the table.
fn seas() -> [(&'static str, Sea); 3] {
    [
        ("regular", Sea::Regular),
        ("saelid", Sea::Saelid(Saelid::new(0.714, 0.257, 0.6655, 0.05, 1, 0.0))),
        ("spectrum", Sea::Spectrum(Spectrum::jonswap(1.88, 8.8, 3.3, 64, 1))),
    ]
}

/// One row of the table, `hours` long, for a profiler (`cargo xtask bench --profile`).
fn one(case: &str, sea: &str, hours: f64) {
    let Some((label, case, joints)) = rows().into_iter().find(|r| r.0 == case) else {
        eprintln!("plant-bench: no case {case:?}: P, PR, PRY or PR*");
        std::process::exit(2);
    };
    let Some((name, sea)) = seas().into_iter().find(|r| r.0 == sea) else {
        eprintln!("plant-bench: no sea {sea:?}: regular, saelid or spectrum");
        std::process::exit(2);
    };
    let (wall, x, sub, ok) = run_for(case, joints, sea, false, None, hours * 3600.0);
    let note = if ok { "" } else { "  (diverged)" };
    println!("{label} {name}: {wall:.3} s wall, {x:.0}x real time, {sub} substeps{note}");
}

fn main() {
    // `plant-bench CASE SEA [HOURS]` runs that row alone, for a profiler.
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [case, sea, rest @ ..] = args.as_slice() {
        let hours =
            rest.first().and_then(|h| h.parse().ok()).filter(|h: &f64| *h > 0.0 && *h <= 100.0);
        return one(case, sea, hours.unwrap_or(1.0));
    }
    println!("CPU: {}", cpu());
    println!(
        "{:<5} {:<9} {:>12} {:>14} {:>12} {:>10}",
        "case", "waves", "wall [s/h]", "real-time x", "us/doStep", "substeps"
    );
    let rows = rows();
    // A warm-up hour, not shown: the first row would otherwise pay for the processor's
    // clock rising and the caches filling (P regular came out 10-40 % slow as the first).
    let _ = run_for(JointCase::Pitch, MINIMUM_SPRINGS, Sea::Regular, false, None, 3600.0);
    let mut speed = std::collections::BTreeMap::new();
    for (label, case, joints) in rows {
        for (name, sea) in seas() {
            let (wall, x, sub, ok) = run_for(case, joints, sea, false, None, 3600.0);
            let note = if ok { "" } else { "  (diverged)" };
            println!(
                "{label:<5} {name:<9} {wall:>12.3} {x:>14.0} {:>12.1} {sub:>10}{note}",
                wall / 36000.0 * 1e6
            );
            speed.insert((label, name), x);
        }
    }
    // hydro.model = 2: the databases of the default hulls.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    let dbs = [
        HydroDb::load(&dir.join("sea-base.json")).expect("sea-base.json"),
        HydroDb::load(&dir.join("t-craft.json")).expect("t-craft.json"),
    ];
    let mut hydro_ratio = Vec::new();
    for (label, case) in
        [("P", JointCase::Pitch), ("PR", JointCase::PitchRoll), ("PRY", JointCase::PitchRollYaw)]
    {
        let mut joints = MINIMUM_SPRINGS;
        if case == JointCase::PitchRoll {
            // The user guide's PR runs (docs/guide.md): roll springs of 1e5 N m/rad.
            joints = [SpringDamper { k: [1e5, 0.0, 1e6], c: [0.0; 3] }; 2];
        }
        for (name, sea) in seas() {
            let (_, x1, _, ok1) = run_for(case, joints, sea.clone(), true, None, 3600.0);
            let (wall, x2, sub, ok2) = run_for(case, joints, sea, true, Some(dbs.clone()), 3600.0);
            let note = if ok1 && ok2 {
                String::new()
            } else {
                format!("  (diverged: paper {}, database {})", !ok1, !ok2)
            };
            println!(
                "{:<5} {name:<9} {wall:>12.3} {x2:>14.0} {:>12.1} {sub:>10}{note}",
                format!("{label}h2"),
                wall / 36000.0 * 1e6
            );
            hydro_ratio.push((label, name, x2 / x1));
        }
    }
    println!("PR* = PR with roll absorbers k = 1e6 N m/rad, c = 1e4 N m s/rad; the others carry the paper's minimum springs");
    println!("ratios (real-time factors; they carry from one machine to another):");
    for label in ["P", "PR", "PRY", "PR*"] {
        println!(
            "  {label:<4} spectrum / regular = {:.2}",
            speed[&(label, "spectrum")] / speed[&(label, "regular")]
        );
    }
    for label in ["PR", "PRY", "PR*"] {
        println!(
            "  {label:<4} / P in regular waves = {:.2}",
            speed[&(label, "regular")] / speed[&("P", "regular")]
        );
    }
    println!("Ph2, PRh2, PRYh2 = hydro.model = 2 (database hydrodynamics), T-Craft on station keeping (PR roll springs 1e5)");
    for (label, name, r) in hydro_ratio {
        println!("  {label:<4} {name:<9} hydro.model 2 / 1 (both on station keeping) = {r:.2}");
    }
}
