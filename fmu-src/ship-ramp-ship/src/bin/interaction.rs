//! The headline responses with and without the two hulls' hydrodynamic interaction, in the
//! linear model (docs/model.md §11): PRY with the minimum springs, the T-Craft on station
//! keeping, `hydro.model = 2`, for each ramp length of the pair database and the headings
//! 0, 45, 90, 135 and 180° in the design seas (JONSWAP Hs 1.88 m Tp 8.8 s, and the Saelid
//! spectrum; 128 components, seed 1): σ of `attach.dz`, the ramp's pitch and roll and the
//! T-Craft's heave and pitch, each hull alone and together.
//!
//! `interaction [PAIR.json]` (the crate's `hydro/pair-medium.json` by default).

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::pair::Interaction;
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, StationKeeping};
use ship_ramp_ship::waves::{Sea, Spectrum};

/// [`ship_ramp_ship::plant::frequency::OUTPUTS`] indices shown, with their names and
/// whether they are angles.
const SHOWN: [(usize, &str, bool); 5] = [
    (13, "attach.dz [m]", false),
    (11, "ramp.pitch [deg]", true),
    (10, "ramp.roll [deg]", true),
    (5, "tcraft.heave [m]", false),
    (7, "tcraft.pitch [deg]", true),
];

fn main() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    let file = std::env::args().nth(1).map_or_else(|| dir.join("pair-medium.json"), Into::into);
    let load = |f: &str| HydroDb::load(&dir.join(f)).unwrap_or_else(|e| panic!("{e}"));
    let dbs = [load("sea-base.json"), load("t-craft.json")];
    print!("{:<8} {:>6} {:>8}", "sea", "ramp", "heading");
    for (_, name, _) in SHOWN {
        print!(" {:>26}", format!("{name} alone / with"));
    }
    println!();
    for (sea, sp) in [
        ("jonswap", Spectrum::jonswap(1.88, 8.8, 3.3, 128, 1)),
        ("saelid", Spectrum::saelid(0.714, 0.257, 0.6655, 128, 1)),
    ] {
        for length in [5.0, 8.0, 12.0] {
            let pair = Interaction::load(&file, length).unwrap_or_else(|e| panic!("{e}"));
            for deg in [0.0f64, 45.0, 90.0, 135.0, 180.0] {
                let h = deg.to_radians();
                let params = PlantParams {
                    case: JointCase::PitchRollYaw,
                    initial_heading: h,
                    initial_length: length,
                    station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
                    ..PlantParams::default()
                };
                let inp = Inputs {
                    joints: MINIMUM_SPRINGS,
                    cmd_heading: h,
                    cmd_length: length,
                    ..Inputs::default()
                };
                let p = Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, Some(dbs.clone()))
                    .expect("plant");
                let lin = p.frequency_model(&inp).expect("linear model");
                let mut var = [[0.0; 2]; SHOWN.len()];
                for &(w, a, _) in &sp.comps {
                    let cp = pair.coupling(w, &[h]).unwrap_or_else(|e| panic!("{e}"));
                    let alone = lin.outputs_of(&lin.body_responses(w, &[0.0]).expect("solve")[0]).0;
                    let with = lin
                        .outputs_of(&lin.coupled_responses(w, &[0.0], Some(&cp)).expect("solve")[0])
                        .0;
                    for (k, (i, _, _)) in SHOWN.iter().enumerate() {
                        var[k][0] += alone[*i].norm_sqr() * a * a / 2.0;
                        var[k][1] += with[*i].norm_sqr() * a * a / 2.0;
                    }
                }
                print!("{sea:<8} {length:>6.0} {deg:>8.0}");
                for (k, (_, _, angle)) in SHOWN.iter().enumerate() {
                    let f = |v: f64| if *angle { v.sqrt().to_degrees() } else { v.sqrt() };
                    print!(" {:>26}", format!("{:.3} / {:.3}", f(var[k][0]), f(var[k][1])));
                }
                println!();
            }
        }
    }
}
