//! The variables of one hull (`seabase.*` or `tcraft.*`), declared by both the
//! ShipRampShip and the FinLqr FMUs so that they name the vessels with the same names,
//! units, ranges and defaults.

use crate::hull::HullParams;
use fmi2_export::{ModelBuilder, RealVar, Values};

/// The handles of one hull's variables.
pub struct HullVars {
    length: RealVar,
    radius: RealVar,
    freeboard: RealVar,
    zeta: [RealVar; 3],
    drift: RealVar,
}

/// Declares the hull variables of vessel `v` ("seabase" or "tcraft").
pub fn hull_vars(b: &mut ModelBuilder, v: &str, d: &HullParams, what: &str) -> HullVars {
    HullVars {
        length: b
            .real(&format!("{v}.length"))
            .parameter(d.length)
            .unit("m")
            .range(1.0, 1000.0)
            .desc(&format!("length of the {what}"))
            .add(),
        radius: b
            .real(&format!("{v}.radius"))
            .parameter(d.radius)
            .unit("m")
            .range(0.1, 100.0)
            .desc(&format!("radius of the {what}'s half-cylinder hull"))
            .add(),
        freeboard: b
            .real(&format!("{v}.freeboard"))
            .parameter(d.freeboard)
            .unit("m")
            .range(0.0, 50.0)
            .desc("deck height above the waterline (moves the joint point)")
            .add(),
        zeta: [
            b.real(&format!("{v}.zetaHeave"))
                .parameter(d.zeta_heave)
                .range(0.0, 10.0)
                .desc("heave damping ratio")
                .add(),
            b.real(&format!("{v}.zetaRoll"))
                .parameter(d.zeta_roll)
                .range(0.0, 10.0)
                .desc("roll damping ratio")
                .add(),
            b.real(&format!("{v}.zetaPitch"))
                .parameter(d.zeta_pitch)
                .range(0.0, 10.0)
                .desc("pitch damping ratio")
                .add(),
        ],
        drift: b
            .real(&format!("{v}.driftTime"))
            .parameter(d.drift_time)
            .unit("s")
            .range(1e-3, 1e9)
            .desc("surge, sway and yaw damping time: D = (M + A)/T_d")
            .add(),
    }
}

/// Reads a hull's parameters.
pub fn hull_params(v: &Values, h: &HullVars, density: f64) -> HullParams {
    HullParams {
        length: v.real(h.length),
        radius: v.real(h.radius),
        freeboard: v.real(h.freeboard),
        density,
        zeta_heave: v.real(h.zeta[0]),
        zeta_roll: v.real(h.zeta[1]),
        zeta_pitch: v.real(h.zeta[2]),
        drift_time: v.real(h.drift),
        ..HullParams::sea_base()
    }
}
