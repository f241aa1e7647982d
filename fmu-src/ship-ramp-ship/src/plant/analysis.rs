//! Quantities computed from the state for checks and design, not needed to step: the
//! mechanical energy and the numerical linearisation.

use super::bodies::rots;
use super::{Divergence, Inputs, Plant, BODY, RAMP, SB, SEA_BASE, TC, T_CRAFT};
use crate::hull::G;
use crate::joints::joint;

impl Plant {
    /// Total mechanical energy: kinetic (with added mass), hydrostatic, springs, ramp
    /// gravity \[J\].
    pub fn energy(&self, inp: &Inputs) -> f64 {
        let ms = self.masses(self.length);
        let rots = rots(&self.bodies);
        let mut e = 0.0;
        for (b, bd) in self.bodies.iter().enumerate() {
            let (pu, pw) = self.momentum(b, bd, &ms);
            e += 0.5 * bd.u.dot(&pu) + 0.5 * bd.w.dot(&pw);
        }
        for (vessel, h) in [(SEA_BASE, &self.sb), (T_CRAFT, &self.tc)] {
            let v = BODY[vessel];
            let r = &rots[v];
            let z = self.bodies[v].p.z - self.z_rest[vessel];
            e += 0.5 * h.c33 * z * z
                + 0.5 * h.c55 * r[(2, 0)].powi(2)
                + 0.5 * h.c44 * r[(2, 1)].powi(2);
        }
        e += 0.5 * self.c66 * rots[SB][(1, 0)].powi(2);
        let [(kx, _), (ky, _), (kz, _)] = self.station_keeping_coefficients();
        let (dx, dy) = self.tc_offset(&self.bodies, self.length);
        e += 0.5 * kx * dx * dx + 0.5 * ky * dy * dy + 0.5 * kz * rots[TC][(1, 0)].powi(2);
        if self.params.ramp_gravity {
            e += ms[RAMP].0[0] * G * self.bodies[RAMP].p.z;
        }
        for vessel in [T_CRAFT, SEA_BASE] {
            let v = BODY[vessel];
            let (s, _, _) = joint(
                self.params.case,
                &inp.joints[vessel],
                &rots[v],
                &self.bodies[v].w,
                &rots[RAMP],
                &self.bodies[RAMP].w,
            );
            e += s.energy;
        }
        e
    }

    /// Jacobian of the state derivative by central differences about the current state,
    /// without waves: 36 × 36, per body (position, rotation vector in body axes, u, ω).
    /// Directions that break the constraints show as zero eigenvalues (C̈ = 0 is
    /// enforced); the others are the physical modes.
    pub fn linearize(&self, inp: &Inputs) -> Result<nalgebra::DMatrix<f64>, Divergence> {
        let still = Inputs { amplitude: 0.0, ..*inp };
        let field = self.field(self.t, &still);
        // The body block of the whole-system Jacobian (`frequency`), taken the same way.
        let eps = 1e-6;
        let mut jac = nalgebra::DMatrix::<f64>::zeros(36, 36);
        for col in 0..36 {
            let rate = |h: f64| -> Result<nalgebra::DVector<f64>, Divergence> {
                let (y, rad) = self.perturbed(col, h);
                Ok(self.rates(&y, &rad, &field, &still)?.rows(0, 36).into_owned())
            };
            jac.set_column(col, &((rate(eps)? - rate(-eps)?) / (2.0 * eps)));
        }
        Ok(jac)
    }
}
