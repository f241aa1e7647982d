//! Plant speed: real-time factor and wall time per communication step (0.1 s) for one
//! hour of sea state 4, per joint case and wave model, on one core.
//! Run through `cargo xtask bench`.

use ship_ramp_ship::joints::{JointCase, SpringDamper};
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams};
use ship_ramp_ship::waves::{Saelid, Sea, Spectrum};
use std::time::Instant;

fn main() {
    let hour = 3600.0;
    let h = 0.1;
    println!("{:<5} {:<9} {:>12} {:>14} {:>12} {:>10}", "case", "waves", "wall [s/h]", "real-time x", "us/doStep", "substeps");
    for case in [JointCase::Pitch, JointCase::PitchRoll, JointCase::PitchRollYaw] {
        // The springs the free ramp axes need (see the plant's tests and README).
        let joints = match case {
            JointCase::Pitch => [SpringDamper::default(); 2],
            JointCase::PitchRoll => [SpringDamper { k: [1e6, 0.0, 0.0], c: [1e4, 0.0, 0.0] }; 2],
            JointCase::PitchRollYaw => [SpringDamper { k: [1e2, 0.0, 1e6], c: [0.0; 3] }, SpringDamper { k: [1e5, 0.0, 1e6], c: [0.0; 3] }],
        };
        let inp = Inputs { joints, ..Inputs::default() };
        for (name, sea) in [
            ("regular", Sea::Regular),
            ("saelid", Sea::Saelid(Saelid::new(0.714, 0.257, 0.6655, 0.05, 1, 0.0))),
            ("spectrum", Sea::Spectrum(Spectrum::jonswap(1.88, 8.8, 3.3, 64, 1))),
        ] {
            let p = PlantParams { case, ..PlantParams::default() };
            let mut plant = Plant::new(p, sea, 0.94, 0.0);
            let sub = ship_ramp_ship::plant::substeps(h, plant.internal_step(&inp)) as f64;
            let t0 = Instant::now();
            let n = (hour / h) as usize;
            let mut ok = true;
            for _ in 0..n {
                if plant.step(h, &inp).is_err() {
                    ok = false;
                    break;
                }
                std::hint::black_box(plant.report(&inp));
            }
            let wall = t0.elapsed().as_secs_f64();
            let note = if ok { "" } else { "  (diverged)" };
            println!("{:<5} {:<9} {:>12.3} {:>14.0} {:>12.1} {:>10}{note}", case.name(), name, wall, hour / wall, wall / n as f64 * 1e6, sub);
        }
    }
}
