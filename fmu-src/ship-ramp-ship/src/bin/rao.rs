//! Transfer functions of the whole plant from its linear frequency-domain model
//! (docs/model.md §9): per frequency, the amplitude and phase of every output per metre
//! of wave amplitude, as CSV; with `--sea`, σ of every output in that design sea (scaled
//! by `--amplitude`, a = Hs/2 of the design sea by default).
//!
//! usage: `rao [--case 1|2|3] [--hydro 1|2] [--heading DEG] [--free] [--from W] [--to W]
//!        [--points N] [--sea jonswap|saelid --amplitude A]`
//! (defaults: PRY, hydro.model 1, 45°, the T-Craft on station keeping, 0.2–2.0 rad/s in
//! 91 points; `--free` takes station keeping off)

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::frequency::OUTPUTS;
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, StationKeeping};
use ship_ramp_ship::waves::{Sea, Spectrum};

fn fail(msg: &str) -> ! {
    eprintln!("rao: {msg}");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |name: &str| args.windows(2).find(|w| w[0] == name).map(|w| w[1].clone());
    let number = |name: &str, default: f64| match value(name) {
        Some(v) => v
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .unwrap_or_else(|| fail(&format!("{name} {v}: not a finite number"))),
        None => default,
    };
    let case = match number("--case", 3.0) as i64 {
        1 => JointCase::Pitch,
        2 => JointCase::PitchRoll,
        3 => JointCase::PitchRollYaw,
        c => fail(&format!("--case {c}: 1 (P), 2 (PR) or 3 (PRY)")),
    };
    let hydro = number("--hydro", 1.0) as i64;
    if hydro != 1 && hydro != 2 {
        fail(&format!("--hydro {hydro}: 1 or 2"));
    }
    let heading = number("--heading", 45.0).to_radians();
    let (from, to, points) = (number("--from", 0.2), number("--to", 2.0), number("--points", 91.0));
    if !(from > 0.0 && to > from && (2.0..=10_000.0).contains(&points)) {
        fail("--from and --to must be 0 < from < to, and --points 2 to 10000");
    }
    let free = args.iter().any(|a| a == "--free");
    let dbs = (hydro == 2).then(|| {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
        [
            HydroDb::load(&dir.join("sea-base.json")).unwrap_or_else(|e| fail(&e)),
            HydroDb::load(&dir.join("t-craft.json")).unwrap_or_else(|e| fail(&e)),
        ]
    });
    let params = PlantParams {
        case,
        initial_heading: heading,
        station_keeping: StationKeeping { enabled: !free, ..StationKeeping::default() },
        ..PlantParams::default()
    };
    let inp = Inputs { joints: MINIMUM_SPRINGS, cmd_heading: heading, ..Inputs::default() };
    let plant =
        Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, dbs).unwrap_or_else(|e| fail(&e));
    let lin = plant.frequency_model(&inp).unwrap_or_else(|e| fail(&e.to_string()));
    if let Some(sea) = value("--sea") {
        let a = number("--amplitude", 0.94);
        let sp = match sea.as_str() {
            "jonswap" => Spectrum::jonswap(1.88, 8.8, 3.3, 128, 1),
            "saelid" => Spectrum::saelid(0.714, 0.257, 0.6655, 128, 1),
            s => fail(&format!("--sea {s}: jonswap or saelid")),
        };
        let comps: Vec<(f64, f64)> = sp.comps.iter().map(|c| (c.0, c.1 * a / 0.94)).collect();
        let sigma = lin.sigma(&comps).unwrap_or_else(|e| fail(&e.to_string()));
        println!("output,sigma");
        for (n, s) in OUTPUTS.iter().zip(sigma) {
            println!("{n},{s:.6e}");
        }
        return;
    }
    let head: Vec<String> =
        OUTPUTS.iter().flat_map(|n| [format!("{n}.amplitude"), format!("{n}.phase")]).collect();
    println!("omega,{}", head.join(","));
    for i in 0..points as usize {
        let w = from + (to - from) * i as f64 / (points - 1.0);
        let h = lin.transfer(w).unwrap_or_else(|e| fail(&e.to_string()));
        let row: Vec<String> = h
            .iter()
            .flat_map(|z| [format!("{:.6e}", z.norm()), format!("{:.6}", z.arg())])
            .collect();
        println!("{w:.6},{}", row.join(","));
    }
}
