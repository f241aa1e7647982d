//! The plant's work estimate against its time: for plants of every kind of cost (joint
//! case, sea, wave-load evaluation, database hydrodynamics with the default and with
//! the largest radiation memory), the time per internal step, the estimate
//! (`Plant::work_per_substep`, in internal steps of the cheapest plant) and what one
//! unit of work costs in that plant. The units' cost should be about the same in every
//! row; `fmu::MAX_WORK` units then bound one `fmi2DoStep`'s time. Medians of three
//! runs, one core.

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, StationKeeping, WaveLoads};
use ship_ramp_ship::waves::{Saelid, Sea, Spectrum};
use std::time::Instant;

/// Microseconds per internal step over `span` seconds at h = 1 s (median of 3), and the
/// plant's work estimate per internal step.
fn time(
    case: JointCase,
    sea: &Sea,
    loads: WaveLoads,
    hydro: Option<&[HydroDb; 2]>,
    span: f64,
) -> (f64, f64) {
    let inp = Inputs { joints: MINIMUM_SPRINGS, ..Inputs::default() };
    let params = PlantParams {
        case,
        wave_loads: loads,
        station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
        ..PlantParams::default()
    };
    let mut runs = Vec::new();
    let mut work = 0.0;
    for _ in 0..3 {
        let mut plant =
            Plant::with_hydro(params, sea.clone(), 0.94, 0.0, hydro.cloned()).expect("the plant");
        work = plant.work_per_substep();
        let (mut sub, t0) = (0u64, Instant::now());
        while plant.t < span {
            sub += ship_ramp_ship::plant::substeps(1.0, plant.internal_step(&inp));
            if plant.step(1.0, &inp).is_err() {
                break;
            }
        }
        runs.push(t0.elapsed().as_secs_f64() * 1e6 / sub.max(1) as f64);
    }
    runs.sort_by(f64::total_cmp);
    (runs[1], work)
}

/// A benchmark row: its name and the plant's kind.
type Row<'a> = (&'static str, JointCase, Sea, WaveLoads, Option<&'a [HydroDb; 2]>);

fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    let read =
        |f: &str| std::fs::read_to_string(dir.join(f)).expect("a database of the default hulls");
    let dbs = [
        HydroDb::parse(&read("sea-base.json")).expect("sea-base.json"),
        HydroDb::parse(&read("t-craft.json")).expect("t-craft.json"),
    ];
    // The largest radiation memory a database may have: the default terms repeated (each
    // copy weakened so that the memory's total stays that of the original).
    let big = |f: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&read(f)).expect("JSON");
        let terms = v["radiation_terms"].as_array().expect("terms").clone();
        let copies = ship_ramp_ship::hydro::MAX_TERMS / terms.len();
        let mut out = Vec::new();
        for _ in 0..copies {
            for t in &terms {
                let mut t = t.clone();
                for d in t["direction"].as_array_mut().expect("direction") {
                    *d = serde_json::json!(d.as_f64().expect("number") / (copies as f64).sqrt());
                }
                out.push(t);
            }
        }
        v["radiation_terms"] = serde_json::Value::Array(out);
        HydroDb::parse(&v.to_string()).expect("the enlarged database")
    };
    let big_dbs = [big("sea-base.json"), big("t-craft.json")];
    let regular = Sea::Regular;
    let saelid = Sea::Saelid(Saelid::new(0.714, 0.257, 0.6655, 0.05, 1, 0.0));
    let spectrum = |n: usize| Sea::Spectrum(Spectrum::jonswap(1.88, 8.8, 3.3, n, 1));
    let (ex, xp) = (WaveLoads::Exact, WaveLoads::Expanded);
    let rows: Vec<Row> = vec![
        ("P regular", JointCase::Pitch, regular.clone(), xp, None),
        ("PRY regular", JointCase::PitchRollYaw, regular.clone(), xp, None),
        ("PRY saelid", JointCase::PitchRollYaw, saelid.clone(), xp, None),
        ("PRY 128 expanded", JointCase::PitchRollYaw, spectrum(128), xp, None),
        ("PRY 16 exact", JointCase::PitchRollYaw, spectrum(16), ex, None),
        ("PRY 128 exact", JointCase::PitchRollYaw, spectrum(128), ex, None),
        ("PRY db regular", JointCase::PitchRollYaw, regular.clone(), xp, Some(&dbs)),
        ("PRY db 128", JointCase::PitchRollYaw, spectrum(128), ex, Some(&dbs)),
        ("PRY big-db regular", JointCase::PitchRollYaw, regular, xp, Some(&big_dbs)),
        ("PRY big-db 128", JointCase::PitchRollYaw, spectrum(128), ex, Some(&big_dbs)),
    ];
    println!("{:<20} {:>14} {:>10} {:>14}", "plant", "us/substep", "work", "us per unit");
    let mut per_unit = Vec::new();
    for (name, case, sea, loads, hydro) in rows {
        let (us, work) = time(case, &sea, loads, hydro, 200.0);
        println!("{name:<20} {us:>14.2} {work:>10.3} {:>14.2}", us / work);
        per_unit.push(us / work);
    }
    let max = per_unit.iter().copied().fold(0.0, f64::max);
    let limit = ship_ramp_ship::fmu::MAX_WORK;
    println!(
        "most expensive unit: {max:.2} us; one fmi2DoStep at the limit ({limit:.0e} units) takes at most about {:.2} s here",
        max * limit * 1e-6
    );
}
