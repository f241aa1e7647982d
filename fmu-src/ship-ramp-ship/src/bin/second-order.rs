//! The second-order wave loads against each other (docs/model.md §3): PRY joints with the
//! minimum springs, the T-Craft on station keeping, regular waves of 0.714 rad/s at 45°
//! with `hydro.model = 2`; per `hydro.secondOrder` (0 the model's incidental terms, 1 the
//! potential-flow drift, 2 neither), the T-Craft's mean yaw, sway and surge over
//! 600–1800 s and, for 1, the drift loads the plant applies; each with the vessels' own
//! second-order rigid-body terms (gyroscopic, tilted hydrostatic moment) and without.
//!
//! `second-order [DIR]` reads the databases from DIR (the crate's `hydro/` by default).

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::{
    Inputs, Plant, PlantParams, SecondOrder, StationKeeping, SEA_BASE, T_CRAFT,
};
use ship_ramp_ship::waves::Sea;

const HEADING: f64 = std::f64::consts::FRAC_PI_4;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro"));
    let load = |f: &str| HydroDb::load(&dir.join(f)).unwrap_or_else(|e| panic!("{e}"));
    let dbs = [load("sea-base.json"), load("t-craft.json")];
    println!(
        "{:<6} {:<6} {:>6} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>12}",
        "order",
        "rigid",
        "a [m]",
        "yaw [deg]",
        "sway [m]",
        "surge [m]",
        "TC Mz [Nm]",
        "TC Fy [N]",
        "SB Mz [Nm]",
        "setup [s]"
    );
    for (a, rigid) in [(0.2, true), (0.386, true), (0.2, false)] {
        for (order, label) in [
            (SecondOrder::Incidental, "0"),
            (SecondOrder::Potential, "1"),
            (SecondOrder::FirstOrder, "2"),
        ] {
            let params = PlantParams {
                case: JointCase::PitchRollYaw,
                initial_heading: HEADING,
                station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
                second_order: order,
                rigid_second_order: rigid,
                ..PlantParams::default()
            };
            let inp = Inputs {
                amplitude: a,
                joints: MINIMUM_SPRINGS,
                cmd_heading: HEADING,
                ..Inputs::default()
            };
            let mut p = Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, Some(dbs.clone()))
                .expect("plant");
            let t0 = std::time::Instant::now();
            let mut setup = 0.0;
            let mut sums = [0.0; 6];
            let mut n = 0.0;
            for i in 0..18000 {
                if let Err(e) = p.step(0.1, &inp) {
                    println!("{label}: {e}");
                    break;
                }
                if i == 0 {
                    setup = t0.elapsed().as_secs_f64();
                }
                if i >= 6000 {
                    let r = p.report(&inp);
                    let x = [
                        r.vessel_attitude[T_CRAFT][2],
                        r.tc_sway,
                        r.tc_surge,
                        r.drift[T_CRAFT][2],
                        r.drift[T_CRAFT][1],
                        r.drift[SEA_BASE][2],
                    ];
                    for (s, v) in sums.iter_mut().zip(x) {
                        *s += v;
                    }
                    n += 1.0;
                }
            }
            let m = sums.map(|s| s / n);
            println!(
                "{label:<6} {:<6} {a:>6.3} {:>10.4} {:>10.4} {:>10.4} {:>12.4e} {:>12.4e} {:>12.4e} {setup:>12.2}",
                if rigid { "on" } else { "off" },
                m[0].to_degrees(),
                m[1],
                m[2],
                m[3],
                m[4],
                m[5]
            );
        }
    }
}
