//! Half-cylinder hulls: hydrostatics, added mass and damping (docs/model.md §3).
//!
//! Body frame: origin at the centre of gravity G (which coincides with the centre of
//! buoyancy B), x forward, y to port, z up. Units SI.

use serde::{Deserialize, Serialize};

pub const G: f64 = 9.81;

/// What defines a hull.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HullParams {
    /// Length L \[m\].
    pub length: f64,
    /// Radius r of the half cylinder \[m\]; the beam is 2r.
    pub radius: f64,
    /// Deck height above the waterline \[m\]; moves the joint points only.
    pub freeboard: f64,
    /// Water density ρ [kg/m³] (the hull's own density too: it floats at its deck).
    pub density: f64,
    pub zeta_heave: f64,
    pub zeta_roll: f64,
    pub zeta_pitch: f64,
    /// Surge, sway and yaw damping time T_d \[s\]: D = (M + A)/T_d.
    pub drift_time: f64,
    /// `hydro.model = 2`: linear viscous damping ratios of heave and pitch on top of the
    /// database's radiation damping (on M + A∞ and the hydrostatic stiffness; 0 leaves the
    /// radiation alone, as the database gives it). Roll's viscous part is `zeta_roll`.
    pub viscous_zeta_heave: f64,
    pub viscous_zeta_pitch: f64,
    /// Quadratic damping per mode (surge, sway, heave, roll, pitch, yaw) \[N s²/m²,
    /// N m s²/rad²\]: −q |v| v on the body-axis velocity, with either hydrodynamic model.
    pub quadratic: [f64; 6],
}

impl HullParams {
    pub fn sea_base() -> Self {
        HullParams {
            length: 200.0,
            radius: 16.0,
            freeboard: 0.0,
            density: 1025.0,
            zeta_heave: 0.2,
            zeta_roll: 0.1,
            zeta_pitch: 0.2,
            drift_time: 100.0,
            viscous_zeta_heave: 0.0,
            viscous_zeta_pitch: 0.0,
            quadratic: [0.0; 6],
        }
    }
    pub fn t_craft() -> Self {
        HullParams { length: 40.0, radius: 6.0, ..Self::sea_base() }
    }
}

/// Derived hull properties. Index order of 6-vectors: surge, sway, heave, roll, pitch, yaw.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hull {
    pub p: HullParams,
    /// Displaced volume ∇ = π r² L / 2 \[m³\].
    pub volume: f64,
    pub mass: f64,
    /// Waterplane area A_w = 2 r L \[m²\].
    pub waterplane: f64,
    /// Depth of B (and G) below the waterline, 4r/(3π) \[m\].
    pub kb: f64,
    pub bm_t: f64,
    pub bm_l: f64,
    /// Rigid-body inertia about G [kg m²]: (I_x, I_y, I_z) from the box radii of gyration.
    pub inertia: [f64; 3],
    /// Added mass, diagonal in the body frame [kg, kg m²].
    pub added: [f64; 6],
    /// Hydrostatic stiffness C33 [N/m], C44, C55 [N m/rad].
    pub c33: f64,
    pub c44: f64,
    pub c55: f64,
    /// Linear damping, diagonal [N s/m, N m s/rad].
    pub damping: [f64; 6],
}

impl Hull {
    pub fn new(p: HullParams) -> Self {
        let (l, r, rho) = (p.length, p.radius, p.density);
        let volume = std::f64::consts::PI * r * r * l / 2.0;
        let mass = rho * volume;
        let waterplane = 2.0 * r * l;
        let kb = 4.0 * r / (3.0 * std::f64::consts::PI);
        let bm_t = kb; // I_T/∇ = (2/3) r³ L / (π r² L / 2) = 4r/(3π)
        let bm_l = l * l / (3.0 * std::f64::consts::PI * r);
        let s12 = 12f64.sqrt();
        let (ix, iy, iz) = (2.0 * r / s12, l / s12, (l * l + 4.0 * r * r).sqrt() / s12);
        let inertia = [mass * ix * ix, mass * iy * iy, mass * iz * iz];
        let a33 = mass;
        let a55 = a33 * l * l / 12.0;
        let added = [0.05 * mass, mass, a33, 0.2 * inertia[0], a55, a55];
        let c33 = rho * G * waterplane;
        // G at B: GM = BM.
        let c44 = rho * G * volume * bm_t;
        let c55 = rho * G * volume * bm_l;
        let m6 = [mass, mass, mass, inertia[0], inertia[1], inertia[2]];
        let crit = |c: f64, i: usize, z: f64| 2.0 * z * (c * (m6[i] + added[i])).sqrt();
        let drift = |i: usize| (m6[i] + added[i]) / p.drift_time;
        let damping = [
            drift(0),
            drift(1),
            crit(c33, 2, p.zeta_heave),
            crit(c44, 3, p.zeta_roll),
            crit(c55, 4, p.zeta_pitch),
            drift(5),
        ];
        Hull { p, volume, mass, waterplane, kb, bm_t, bm_l, inertia, added, c33, c44, c55, damping }
    }

    /// Takes the infinite-frequency added mass of a seakeeping database (its diagonal
    /// stands for the added mass wherever a diagonal is used) and leaves the hull only
    /// the damping the database does not give: viscous roll (ζ_roll on the database's
    /// inertia), viscous heave and pitch (`viscous_zeta_*`, 0 by default) and the drift
    /// damping of surge, sway and yaw. Returns the 6 × 6 mass
    /// matrix (rigid body plus A∞, about G, body axes) and its inverse.
    pub fn use_database(
        &mut self,
        db: &crate::hydro::HydroDb,
    ) -> Result<(nalgebra::Matrix6<f64>, nalgebra::Matrix6<f64>), String> {
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
        if let Some((l, r)) = db.cylinder {
            if !same(l, self.p.length) || !same(r, self.p.radius) {
                return Err(format!(
                    "the hydrodynamic database {} is of a half cylinder {l} m long of radius {r} m, not of this hull ({} m, {} m): compute one for \
                        it with python -m rampcraft hydrodb",
                    db.name, self.p.length, self.p.radius
                ));
            }
        }
        if !same(db.rho, self.p.density) || !same(db.g, G) {
            return Err(format!(
                "the hydrodynamic database {} is for water of {} kg/m³ and g = {}, not {} kg/m³ and g = {G}",
                db.name, db.rho, db.g, self.p.density
            ));
        }
        let m6 =
            [self.mass, self.mass, self.mass, self.inertia[0], self.inertia[1], self.inertia[2]];
        let m =
            nalgebra::Matrix6::from_fn(|i, j| db.a_inf[i][j] + if i == j { m6[i] } else { 0.0 });
        let m = (m + m.transpose()) * 0.5;
        let inv = m
            .cholesky()
            .ok_or_else(|| {
                format!(
                    "the mass matrix with the added mass of {} is not positive definite",
                    db.name
                )
            })?
            .inverse();
        for i in 0..6 {
            self.added[i] = db.a_inf[i][i];
        }
        let crit = |c: f64, i: usize, z: f64| 2.0 * z * (c * (m6[i] + self.added[i])).sqrt();
        let drift = |i: usize| (m6[i] + self.added[i]) / self.p.drift_time;
        self.damping = [
            drift(0),
            drift(1),
            crit(self.c33, 2, self.p.viscous_zeta_heave),
            crit(self.c44, 3, self.p.zeta_roll),
            crit(self.c55, 4, self.p.viscous_zeta_pitch),
            drift(5),
        ];
        Ok((m, inv))
    }

    /// Beam B = 2r \[m\].
    pub fn beam(&self) -> f64 {
        2.0 * self.p.radius
    }

    /// Mass plus added mass, translational (body axes) \[kg\].
    pub fn mass_total(&self) -> [f64; 3] {
        [self.mass + self.added[0], self.mass + self.added[1], self.mass + self.added[2]]
    }

    /// Inertia plus added inertia (body axes) [kg m²].
    pub fn inertia_total(&self) -> [f64; 3] {
        [
            self.inertia[0] + self.added[3],
            self.inertia[1] + self.added[4],
            self.inertia[2] + self.added[5],
        ]
    }

    /// Undamped natural frequencies of heave, roll, pitch, with or without added mass [rad/s].
    pub fn natural_frequencies(&self, with_added_mass: bool) -> [f64; 3] {
        let a = if with_added_mass { 1.0 } else { 0.0 };
        [
            (self.c33 / (self.mass + a * self.added[2])).sqrt(),
            (self.c44 / (self.inertia[0] + a * self.added[3])).sqrt(),
            (self.c55 / (self.inertia[1] + a * self.added[4])).sqrt(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/model.md §3 quotes each check to a number of decimals; the value must round to it.
    fn rounds_to(x: f64, want: f64, decimals: i32) -> bool {
        (x - want).abs() <= 0.5 * 10f64.powi(-decimals)
    }

    #[test]
    fn hydrostatic_numbers_of_the_model_document() {
        let sb = Hull::new(HullParams::sea_base());
        let tc = Hull::new(HullParams::t_craft());
        // docs/model.md §3 checks.
        for (x, want, d) in [
            (sb.volume, 80_425.0, 0),
            (sb.bm_t, 6.791, 3),
            (sb.bm_l, 265.26, 2),
            (tc.volume, 2_262.0, 0),
            (tc.bm_t, 2.546, 3),
            (tc.bm_l, 28.29, 2),
            (sb.kb - tc.kb, 4.24, 2),
        ] {
            assert!(rounds_to(x, want, d), "{x} vs {want}");
        }
    }

    #[test]
    fn natural_frequencies_and_heave_periods() {
        let sb = Hull::new(HullParams::sea_base());
        let tc = Hull::new(HullParams::t_craft());
        // √(4g/(πr)): 0.8835 rad/s (SB) and 1.4428 rad/s (TC), docs/model.md §3.
        for w in sb.natural_frequencies(false) {
            assert!((w - 0.8835).abs() < 5e-5, "{w}");
        }
        for w in tc.natural_frequencies(false) {
            assert!((w - 1.4428).abs() < 5e-5, "{w}");
        }
        // With A33 = m: heave periods 10.06 s and 6.16 s.
        let t = |h: &Hull| 2.0 * std::f64::consts::PI / h.natural_frequencies(true)[0];
        assert!((t(&sb) - 10.06).abs() < 0.005, "{}", t(&sb));
        assert!((t(&tc) - 6.16).abs() < 0.005, "{}", t(&tc));
    }
}
