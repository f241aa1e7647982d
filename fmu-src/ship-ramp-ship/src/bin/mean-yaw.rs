//! The steady T-Craft yaw in oblique regular seas (docs/model.md §9): PRY joints with the
//! minimum springs, waves of 0.714 rad/s at 45°, the T-Craft on station keeping; for
//! each hydrodynamic model and amplitude, the mean yaw and sway over 600–1800 s and the
//! exponent of a fitted through them; then the free T-Craft's yaw at 600 s and whether it
//! folds within 3600 s, at three amplitudes.

use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, StationKeeping, T_CRAFT};
use ship_ramp_ship::waves::Sea;

/// The wave heading \[rad\].
const HEADING: f64 = std::f64::consts::FRAC_PI_4;

/// PRY with the minimum springs in regular waves of amplitude `a` at 45°, with the strip
/// model (`hydro` 1) or the seakeeping databases (2), on station keeping or free.
fn plant(a: f64, hydro: u8, station_keeping: bool) -> (Plant, Inputs) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    let dbs = (hydro == 2).then(|| {
        [
            HydroDb::load(&dir.join("sea-base.json")).expect("sea-base.json"),
            HydroDb::load(&dir.join("t-craft.json")).expect("t-craft.json"),
        ]
    });
    let params = PlantParams {
        case: JointCase::PitchRollYaw,
        initial_heading: HEADING,
        station_keeping: StationKeeping { enabled: station_keeping, ..StationKeeping::default() },
        ..PlantParams::default()
    };
    let inp =
        Inputs { amplitude: a, joints: MINIMUM_SPRINGS, cmd_heading: HEADING, ..Inputs::default() };
    let p = Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, dbs).expect("plant");
    (p, inp)
}

fn main() {
    let amplitudes = [0.05, 0.1, 0.2, 0.4];
    println!(
        "{:<7} {:>6} {:>14} {:>14} {:>14}",
        "model", "a [m]", "mean yaw [deg]", "mean sway [m]", "yaw / a^2"
    );
    for hydro in [1, 2] {
        let mut pts = Vec::new();
        for &a in &amplitudes {
            let (mut p, inp) = plant(a, hydro, true);
            let (mut yaw, mut sway, mut n) = (0.0, 0.0, 0.0);
            let mut ok = true;
            for i in 0..18000 {
                if p.step(0.1, &inp).is_err() {
                    ok = false;
                    break;
                }
                if i >= 6000 {
                    let r = p.report(&inp);
                    yaw += r.vessel_attitude[T_CRAFT][2];
                    sway += r.tc_sway;
                    n += 1.0;
                }
            }
            let (yaw, sway) = (yaw / n, sway / n);
            let note = if ok { "" } else { "  (diverged)" };
            println!(
                "{:<7} {a:>6.2} {:>14.5} {sway:>14.5} {:>14.4}{note}",
                hydro,
                yaw.to_degrees(),
                yaw.to_degrees() / (a * a)
            );
            pts.push((a, yaw.abs()));
        }
        let (n, sx, sy, sxx, sxy) =
            pts.iter().fold((0.0, 0.0, 0.0, 0.0, 0.0), |(n, sx, sy, sxx, sxy), &(a, y)| {
                let (x, y) = (a.ln(), y.ln());
                (n + 1.0, sx + x, sy + y, sxx + x * x, sxy + x * y)
            });
        println!(
            "hydro.model {hydro}: mean yaw ∝ a^{:.2}",
            (n * sxy - sx * sy) / (n * sxx - sx * sx)
        );
    }
    println!("\nthe free T-Craft (no station keeping), same waves: time to fold");
    for hydro in [1, 2] {
        for &a in &[0.2, 0.386, 0.94] {
            let (mut p, inp) = plant(a, hydro, false);
            let mut end = String::from("runs 3600 s");
            let mut yaw_600 = f64::NAN;
            for i in 0..36000 {
                if let Err(e) = p.step(0.1, &inp) {
                    end = format!("stops at t = {:.0} s: {e}", p.t);
                    break;
                }
                if i == 5999 {
                    yaw_600 = p.report(&inp).vessel_attitude[T_CRAFT][2].to_degrees();
                }
            }
            println!(
                "hydro.model {hydro}, a = {a:.3} m: T-Craft yaw {yaw_600:.1} deg at 600 s; {end}"
            );
        }
    }
}
