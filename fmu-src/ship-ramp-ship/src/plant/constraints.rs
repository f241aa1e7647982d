//! The joint constraints: assembly of the Jacobian and its right-hand sides, the Schur
//! complement solve, and the projection back onto the constraint manifold after a step.
//!
//! Rows: Sea Base surge and sway (0–1), Sea Base joint position (2–4), T-Craft joint
//! position (5–7), Sea Base joint orientation (8–9), T-Craft joint orientation (10–11).
//! Rows a joint case does not use stay empty and are flagged inactive; the Schur
//! complement gets a unit diagonal there so it stays positive definite.
//!
//! Numerical caveat: the projection works in the mass metric (M⁻¹ weights), so the light
//! ramp takes up almost all of a correction; that is what keeps the vessels' energy
//! from drifting.

use super::bodies::{pack, rots, skew, unpack, Body, InvMass};
use super::{Plant, RAMP, ROWS, SB, TC};
use crate::joints::JointCase;
use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};

type Jac = SMatrix<f64, ROWS, 18>;
type RowVec = SVector<f64, ROWS>;
pub(super) type Factor = nalgebra::Cholesky<f64, nalgebra::Const<ROWS>>;

/// The constraint system at one state.
pub(super) struct Constraints {
    /// J: body-axis velocities (packed) → constraint rates.
    pub jacobian: Jac,
    /// Position residuals C (m for positions, dot products for orientations).
    pub residual: RowVec,
    /// Velocity targets: the rheonomic part of a changing ramp length, J ν = target.
    pub velocity_target: RowVec,
    /// Right-hand side γ of J ν̇ = γ.
    pub gamma: RowVec,
    /// Rows the joint case uses.
    pub active: [bool; ROWS],
}

impl Constraints {
    /// Schur complement J M⁻¹ Jᵀ with unit diagonal on unused rows, factorized; `None`
    /// when it is not positive definite (a singular configuration).
    pub fn factor(&self, minv: &InvMass) -> Option<Factor> {
        let j = &self.jacobian;
        let jm = minv.right_apply(j);
        let mut s = jm * j.transpose();
        for (r, a) in self.active.iter().enumerate() {
            if !a {
                s[(r, r)] = 1.0;
            }
        }
        s.cholesky()
    }
}

impl Plant {
    /// The constraint system at `bodies` for a ramp of `length` [m] changing at `rate`
    /// [m/s] with acceleration `acc` [m/s²].
    pub(super) fn constraints(
        &self,
        bodies: &[Body; 3],
        rots: &[Matrix3<f64>; 3],
        length: f64,
        rate: f64,
        acc: f64,
    ) -> Constraints {
        let mut j = Jac::zeros();
        let mut c = RowVec::zeros();
        let mut vt = RowVec::zeros();
        let mut g = RowVec::zeros();
        let mut active = [false; ROWS];
        // Sea Base held in surge and sway.
        let (rs, bs) = (&rots[SB], &bodies[SB]);
        let wxu = rs * bs.w.cross(&bs.u);
        for k in 0..2 {
            for col in 0..3 {
                j[(k, col)] = rs[(k, col)];
            }
            c[k] = bs.p[k];
            g[k] = -wxu[k];
            active[k] = true;
        }
        if self.params.detached {
            return Constraints { jacobian: j, residual: c, velocity_target: vt, gamma: g, active };
        }
        // Joint positions: vessel point = ramp end.
        let ends = [(SB, self.s_sb, 1.0, 2usize), (TC, self.s_tc, -1.0, 5usize)];
        let (rr, br) = (&rots[RAMP], &bodies[RAMP]);
        for &(v, s_v, side, row) in &ends {
            let (rv, bv) = (&rots[v], &bodies[v]);
            let s_r = Vector3::new(side * length / 2.0, 0.0, 0.0);
            let sd_r = Vector3::new(side * rate / 2.0, 0.0, 0.0);
            let sdd_r = Vector3::new(side * acc / 2.0, 0.0, 0.0);
            let res = bv.p + rv * s_v - br.p - rr * s_r;
            let jv_ang = -(rv * skew(&s_v));
            let jr_ang = rr * skew(&s_r);
            let vp_v = rv * bv.w.cross(&(bv.u + bv.w.cross(&s_v)));
            let vp_r = rr * br.w.cross(&(br.u + br.w.cross(&s_r)));
            let gamma = -vp_v + vp_r + 2.0 * (rr * br.w.cross(&sd_r)) + rr * sdd_r;
            let target = rr * sd_r;
            for k in 0..3 {
                for col in 0..3 {
                    j[(row + k, 6 * v + col)] = rv[(k, col)];
                    j[(row + k, 6 * v + 3 + col)] = jv_ang[(k, col)];
                    j[(row + k, 6 * RAMP + col)] = -rr[(k, col)];
                    j[(row + k, 6 * RAMP + 3 + col)] = jr_ang[(k, col)];
                }
                c[row + k] = res[k];
                g[row + k] = gamma[k];
                vt[row + k] = target[k];
                active[row + k] = true;
            }
        }
        // Joint orientations: the vessel's y axis stays normal to the ramp's x (and z). A
        // pitch-roll joint is a Hooke joint: a pin fixed in each body, the two kept normal;
        // with the cross turned, the vessel's x (roll pin) normal to the ramp's y.
        let pairs: &[(Vector3<f64>, Vector3<f64>)] = match self.params.case {
            JointCase::Pitch => &[
                (Vector3::new(0.0, 1.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),
                (Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 1.0)),
            ],
            JointCase::PitchRoll if self.params.roll_pin_in_vessel => {
                &[(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0))]
            }
            JointCase::PitchRoll => &[(Vector3::new(0.0, 1.0, 0.0), Vector3::new(1.0, 0.0, 0.0))],
            JointCase::PitchRollYaw => &[],
        };
        for (jn, &v) in [SB, TC].iter().enumerate() {
            let (rv, bv) = (&rots[v], &bodies[v]);
            for (i, (ea, eb)) in pairs.iter().enumerate() {
                let row = 8 + 2 * jn + i;
                let a = rv * ea;
                let b = rr * eb;
                let ja = ea.cross(&(rv.transpose() * b));
                let jb = eb.cross(&(rr.transpose() * a));
                for col in 0..3 {
                    j[(row, 6 * v + 3 + col)] = ja[col];
                    j[(row, 6 * RAMP + 3 + col)] = jb[col];
                }
                let ad = rv * bv.w.cross(ea);
                let bd = rr * br.w.cross(eb);
                let add = rv * bv.w.cross(&bv.w.cross(ea));
                let bdd = rr * br.w.cross(&br.w.cross(eb));
                c[row] = a.dot(&b);
                g[row] = -(add.dot(&b) + 2.0 * ad.dot(&bd) + a.dot(&bdd));
                active[row] = true;
            }
        }
        Constraints { jacobian: j, residual: c, velocity_target: vt, gamma: g, active }
    }

    /// Projects positions, then velocities, onto the constraints in the mass metric.
    /// Returns the residual before projection [m].
    pub(super) fn project(&mut self, length: f64, rate: f64) -> f64 {
        let tol = self.params.tolerances;
        let minv = self.inv_mass(length);
        let mut before = 0.0;
        // Newton corrections; the system built at the final positions is kept for the
        // velocity projection rather than built again.
        let mut it = 0;
        let cs = loop {
            let rots = rots(&self.bodies);
            let cs = self.constraints(&self.bodies, &rots, length, rate, 0.0);
            let err = cs.residual.amax();
            if it == 0 {
                before = err;
            }
            if err < tol.projection_residual || it == tol.projection_iterations {
                break cs;
            }
            let Some(chol) = cs.factor(&minv) else { break cs };
            let dx = -minv.apply(&(cs.jacobian.transpose() * chol.solve(&cs.residual)));
            for (b, bd) in self.bodies.iter_mut().enumerate() {
                let (dp, dr) = unpack(&dx, b);
                bd.p += rots[b] * dp;
                let dq = UnitQuaternion::from_scaled_axis(dr);
                bd.q = (UnitQuaternion::new_normalize(bd.q) * dq).into_inner();
            }
            it += 1;
        };
        self.constraint_error = cs.residual.amax();
        if let Some(chol) = cs.factor(&minv) {
            let j = &cs.jacobian;
            let nu = pack(|b| (self.bodies[b].u, self.bodies[b].w));
            let dv = -minv.apply(&(j.transpose() * chol.solve(&(j * nu - cs.velocity_target))));
            for (b, bd) in self.bodies.iter_mut().enumerate() {
                let (du, dw) = unpack(&dv, b);
                bd.u += du;
                bd.w += dw;
            }
        }
        before
    }

    /// Rank of the constraint Jacobian at the current state (for the DOF count).
    pub fn constraint_rank(&self) -> usize {
        let rots = rots(&self.bodies);
        let cs = self.constraints(&self.bodies, &rots, self.length, 0.0, 0.0);
        let svd = cs.jacobian.svd(false, false);
        let smax = svd.singular_values.max();
        svd.singular_values.iter().filter(|s| **s > 1e-9 * smax).count()
    }
}
