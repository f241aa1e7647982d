//! The second-order wave loads against each other (docs/model.md §3): PRY joints with the
//! minimum springs, the T-Craft on station keeping, regular waves of 0.714 rad/s at 45°
//! with `hydro.model = 2`; per `hydro.secondOrder` (0 the model's incidental terms, 1 the
//! potential-flow drift, 2 neither), the T-Craft's mean yaw, sway and surge over
//! 600–1800 s and, for 1, the drift loads the plant applies; each with the vessels' own
//! second-order rigid-body terms (gyroscopic, tilted hydrostatic moment) and without.
//!
//! Then the design seas (JONSWAP Hs 1.88 m, Tp 8.8 s, and the Saelid spectrum; 128
//! components, seed 1; 3600 s, the first 300 s left out) for 0, 1 and 2, with the joints'
//! roll undamped (the default) and with 2 % of critical on the ramp's spin mode, and for 1
//! without the rigid bodies' second-order terms, and with the joints' pitch held by
//! springs of 5e8 N.m/rad, and 2 without them at half and a quarter of the sea's
//! height: σ and
//! largest |value| of both joints' yaw and the T-Craft's yaw, and the share of the
//! T-Craft's yaw variance below 0.3 rad/s (slow motion).
//!
//! `second-order [DIR]` reads the databases from DIR (the crate's `hydro/` by default).

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::frequency::band_variance;
use ship_ramp_ship::plant::{
    Inputs, Plant, PlantParams, SecondOrder, StationKeeping, SEA_BASE, T_CRAFT,
};
use ship_ramp_ship::waves::{Sea, Spectrum};

const HEADING: f64 = std::f64::consts::FRAC_PI_4;

/// PRY on station keeping at 45° with the given second order.
fn params(order: SecondOrder, rigid: bool) -> PlantParams {
    PlantParams {
        case: JointCase::PitchRollYaw,
        initial_heading: HEADING,
        station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
        second_order: order,
        rigid_second_order: rigid,
        ..PlantParams::default()
    }
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro"));
    let load = |f: &str| {
        HydroDb::load(&dir.join(f)).unwrap_or_else(|e| {
            eprintln!("second-order: {e}");
            std::process::exit(2)
        })
    };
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
            let params = params(order, rigid);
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
    design_seas(&dbs);
}

/// The ramp's spin on its roll springs: the ramp's roll inertia about its own axis
/// I = m (w² + t²)/12 for the default 5 m ramp against the two roll springs in parallel,
/// and the damper that gives it 2 % of critical, c = 2 ζ √(k I).
fn spin_damper() -> (f64, f64) {
    let r = PlantParams::default().ramp;
    let m = r.mass_per_length * 5.0;
    let i = m * (r.width * r.width + r.thickness * r.thickness) / 12.0;
    let k = MINIMUM_SPRINGS[0].k[0] + MINIMUM_SPRINGS[1].k[0];
    ((k / i).sqrt(), 2.0 * 0.02 * (k * i).sqrt())
}

fn design_seas(dbs: &[HydroDb; 2]) {
    let (w_spin, c) = spin_damper();
    println!(
        "\ndesign seas, 3600 s (300 s left out); spin mode {w_spin:.2} rad/s, 2 % damper {c:.3e} N.m.s/rad on the Sea Base's roll joint"
    );
    println!(
        "{:<8} {:<6} {:<6} {:<7} {:>16} {:>16} {:>16} {:>10}",
        "sea",
        "order",
        "rigid",
        "roll c",
        "joint.tc.yaw σ/max",
        "joint.sb.yaw σ/max",
        "tcraft.yaw σ/max",
        "slow share"
    );
    for (name, sp) in [
        ("jonswap", Spectrum::jonswap(1.88, 8.8, 3.3, 128, 1)),
        ("saelid", Spectrum::saelid(0.714, 0.257, 0.6655, 128, 1)),
    ] {
        for (order, damped, rigid, pitch_k, scale) in [
            (SecondOrder::Incidental, false, true, 0.0, 1.0),
            (SecondOrder::Incidental, true, true, 0.0, 1.0),
            (SecondOrder::Potential, false, true, 0.0, 1.0),
            (SecondOrder::Potential, true, true, 0.0, 1.0),
            (SecondOrder::Potential, false, false, 0.0, 1.0),
            (SecondOrder::Potential, false, true, 5e8, 1.0),
            (SecondOrder::FirstOrder, false, true, 0.0, 1.0),
            (SecondOrder::FirstOrder, false, false, 0.0, 1.0),
            (SecondOrder::FirstOrder, false, false, 0.0, 0.5),
            (SecondOrder::FirstOrder, false, false, 0.0, 0.25),
        ] {
            {
                let params = params(order, rigid);
                let mut joints = MINIMUM_SPRINGS;
                if damped {
                    joints[SEA_BASE].c[0] = c;
                }
                for j in &mut joints {
                    j.k[1] = pitch_k;
                }
                let inp = Inputs {
                    amplitude: 0.94 * scale,
                    joints,
                    cmd_heading: HEADING,
                    ..Inputs::default()
                };
                let mut p = Plant::with_hydro(
                    params,
                    Sea::Spectrum(sp.clone()),
                    0.94,
                    0.0,
                    Some(dbs.clone()),
                )
                .expect("plant");
                let mut xs: [Vec<f64>; 3] = Default::default();
                let mut end = String::new();
                for i in 0..36000 {
                    if let Err(e) = p.step(0.1, &inp) {
                        end = format!("  {e}");
                        break;
                    }
                    if i >= 3000 {
                        let r = p.report(&inp);
                        xs[0].push(r.joints[T_CRAFT].angles[2]);
                        xs[1].push(r.joints[SEA_BASE].angles[2]);
                        xs[2].push(r.vessel_attitude[T_CRAFT][2]);
                    }
                }
                let stat = |x: &[f64]| {
                    let n = x.len().max(1) as f64;
                    let m = x.iter().sum::<f64>() / n;
                    let s = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n).sqrt();
                    let top = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    format!("{:.2}/{:.2} deg", s.to_degrees(), top.to_degrees())
                };
                let slow = if xs[2].len() > 1000 {
                    let b = band_variance(&xs[2], 0.1, &[0.0, 0.3, 10.0]);
                    b[0] / (b[0] + b[1])
                } else {
                    f64::NAN
                };
                println!(
                    "{name:<8} {scale:<5} {:<6} {:<6} {:<7} {pitch_k:<8.0e} {:>16} {:>16} {:>16} {slow:>10.2}{end}",
                    match order {
                        SecondOrder::Incidental => "0",
                        SecondOrder::Potential => "1",
                        SecondOrder::FirstOrder => "2",
                    },
                    if rigid { "on" } else { "off" },
                    if damped { "2 %" } else { "0" },
                    stat(&xs[0]),
                    stat(&xs[1]),
                    stat(&xs[2])
                );
            }
        }
    }
}
