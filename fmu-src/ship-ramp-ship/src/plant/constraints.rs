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

use super::bodies::{pack, rots, skew, unpack, Body, InvMass, Vec18};
use super::{Plant, RAMP, ROWS, SB, TC};
use crate::joints::JointCase;
use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};

type Jac = SMatrix<f64, ROWS, 18>;
type RowVec = SVector<f64, ROWS>;

/// The Cholesky factor L of the Schur complement, by columns (`l[j][i]` = L(i, j), i ≥ j).
///
/// The arithmetic is nalgebra's `Cholesky` (column by column, left-looking) and its
/// `solve`, operation for operation and in the same order, so that the results are the
/// same to the bit (a test holds it to that); written out on plain arrays of the fixed
/// size it runs in a fraction of the time.
pub(super) struct Factor {
    l: [[f64; ROWS]; ROWS],
}

impl Factor {
    /// Factorizes the symmetric `s`, of which only the lower triangle is read; `None`
    /// where a pivot is not positive (or not a number).
    #[cfg(test)]
    pub fn new(s: &SMatrix<f64, ROWS, ROWS>) -> Option<Factor> {
        let mut l = [[0.0; ROWS]; ROWS];
        for (j, col) in l.iter_mut().enumerate() {
            for i in j..ROWS {
                col[i] = s[(i, j)];
            }
        }
        Self::factorize(l)
    }

    /// [`Factor::new`] of the lower triangle held by columns (`l[j][i]`, i ≥ j).
    fn factorize(mut l: [[f64; ROWS]; ROWS]) -> Option<Factor> {
        for j in 0..ROWS {
            for k in 0..j {
                let f = -l[k][j];
                let (done, rest) = l.split_at_mut(j);
                let (ck, cj) = (&done[k], &mut rest[0]);
                for i in j..ROWS {
                    cj[i] += f * ck[i];
                }
            }
            let diag = l[j][j];
            if diag == 0.0 || !(diag >= 0.0) {
                return None;
            }
            let denom = diag.sqrt();
            l[j][j] = denom;
            for x in &mut l[j][j + 1..] {
                *x /= denom;
            }
        }
        Some(Factor { l })
    }

    /// Solves L Lᵀ x = b.
    pub fn solve(&self, b: &RowVec) -> RowVec {
        let l = &self.l;
        let mut x = *b;
        for i in 0..ROWS {
            let coeff = x[i] / l[i][i];
            x[i] = coeff;
            for k in i + 1..ROWS {
                x[k] += -coeff * l[i][k];
            }
        }
        for i in (0..ROWS).rev() {
            let dot = dot8(&l[i][i + 1..], &x.as_slice()[i + 1..]);
            x[i] = (x[i] - dot) / l[i][i];
        }
        x
    }
}

/// nalgebra's dot product of two dynamic-length views: eight partial sums over the first
/// whole eights, combined in pairs, then the rest one by one.
fn dot8(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    let mut acc = [0.0f64; 8];
    let mut i = 0;
    while n - i >= 8 {
        for (q, s) in acc.iter_mut().enumerate() {
            *s += a[i + q] * b[i + q];
        }
        i += 8;
    }
    let mut res = 0.0;
    res += acc[0] + acc[4];
    res += acc[1] + acc[5];
    res += acc[2] + acc[6];
    res += acc[3] + acc[7];
    for k in i..n {
        res += a[k] * b[k];
    }
    res
}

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
    /// Per row, bit b set where the row has a non-zero entry among body b's six columns:
    /// the products below skip the blocks that are zero, which leaves each sum's other
    /// terms, in their order, and so its value to the bit.
    pub bodies: [u8; ROWS],
}

/// Per row of `j`, the bodies whose columns hold a non-zero entry.
fn row_bodies(j: &Jac) -> [u8; ROWS] {
    let mut out = [0u8; ROWS];
    for (r, o) in out.iter_mut().enumerate() {
        for b in 0..3 {
            if (0..6).any(|k| j[(r, 6 * b + k)] != 0.0) {
                *o |= 1 << b;
            }
        }
    }
    out
}

impl Constraints {
    /// Schur complement J M⁻¹ Jᵀ with unit diagonal on unused rows, factorized; `None`
    /// when it is not positive definite (a singular configuration).
    ///
    /// Only the lower triangle is formed, the part the factorization reads; each entry
    /// is the sum over the columns in ascending order that the dense product makes.
    pub fn factor(&self, minv: &InvMass) -> Option<Factor> {
        let jm = minv.right_apply(&self.jacobian);
        // Column-major storage: entry (r, k) at k·ROWS + r.
        let (j, jm) = (self.jacobian.as_slice(), jm.as_slice());
        let mut l = [[0.0; ROWS]; ROWS];
        for (c, col) in l.iter_mut().enumerate() {
            for (r, out) in col.iter_mut().enumerate().skip(c) {
                let common = self.bodies[r] & self.bodies[c];
                let mut acc = 0.0;
                for b in 0..3 {
                    if common & (1 << b) != 0 {
                        for k in 6 * b..6 * b + 6 {
                            acc += jm[k * ROWS + r] * j[k * ROWS + c];
                        }
                    }
                }
                *out = acc;
            }
        }
        for (r, a) in self.active.iter().enumerate() {
            if !a {
                l[r][r] = 1.0;
            }
        }
        Factor::factorize(l)
    }

    /// J v, the blocks that are zero left out.
    pub fn times(&self, v: &Vec18) -> RowVec {
        let j = &self.jacobian;
        RowVec::from_fn(|r, _| {
            let mut acc = 0.0;
            for b in (0..3).filter(|b| self.bodies[r] & (1 << b) != 0) {
                for k in 6 * b..6 * b + 6 {
                    acc += j[(r, k)] * v[k];
                }
            }
            acc
        })
    }

    /// Jᵀ λ, the blocks that are zero left out.
    pub fn transpose_times(&self, l: &RowVec) -> Vec18 {
        let j = &self.jacobian;
        let mut out = Vec18::zeros();
        for b in 0..3 {
            for r in (0..ROWS).filter(|&r| self.bodies[r] & (1 << b) != 0) {
                for k in 6 * b..6 * b + 6 {
                    out[k] += j[(r, k)] * l[r];
                }
            }
        }
        out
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
            let bodies = row_bodies(&j);
            return Constraints {
                jacobian: j,
                residual: c,
                velocity_target: vt,
                gamma: g,
                active,
                bodies,
            };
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
        let bodies = row_bodies(&j);
        Constraints { jacobian: j, residual: c, velocity_target: vt, gamma: g, active, bodies }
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
            let dx = -minv.apply(&cs.transpose_times(&chol.solve(&cs.residual)));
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
            let nu = pack(|b| (self.bodies[b].u, self.bodies[b].w));
            let dv = -minv
                .apply(&cs.transpose_times(&chol.solve(&(cs.times(&nu) - cs.velocity_target))));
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

#[cfg(test)]
mod tests {
    use super::{Factor, RowVec, ROWS};
    use nalgebra::SMatrix;

    /// A small deterministic generator (xorshift), values in [-1, 1).
    fn uniform(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn the_factor_and_its_solve_are_nalgebras_to_the_bit() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        for trial in 0..200 {
            // A J M Jᵀ-like matrix: random rows, some of them zero (unused rows with a unit
            // diagonal), scales spread over many decades as the bodies' masses are.
            let a = SMatrix::<f64, ROWS, 18>::from_fn(|r, c| {
                let x = uniform(&mut seed);
                if (r + trial) % 5 == 0 || (r * 18 + c) % 7 == 3 {
                    0.0
                } else {
                    x * 10f64.powi((c % 6) as i32 - 3)
                }
            });
            let mut s = a * a.transpose();
            for r in 0..ROWS {
                if s[(r, r)] == 0.0 {
                    s[(r, r)] = 1.0;
                }
            }
            let b = RowVec::from_fn(|_, _| uniform(&mut seed) * 1e3);
            let theirs = s.cholesky().expect("positive definite");
            let ours = Factor::new(&s).expect("positive definite");
            let l = theirs.l();
            for j in 0..ROWS {
                for i in j..ROWS {
                    assert_eq!(ours.l[j][i].to_bits(), l[(i, j)].to_bits(), "L({i}, {j})");
                }
            }
            let (x, y) = (ours.solve(&b), theirs.solve(&b));
            for i in 0..ROWS {
                assert_eq!(x[i].to_bits(), y[i].to_bits(), "x[{i}] of trial {trial}");
            }
        }
        // Not positive definite: refused, as nalgebra refuses it.
        let mut s = SMatrix::<f64, ROWS, ROWS>::identity();
        s[(3, 3)] = -1.0;
        assert!(Factor::new(&s).is_none() && s.cholesky().is_none());
        s[(3, 3)] = f64::NAN;
        assert!(Factor::new(&s).is_none() && s.cholesky().is_none());
    }
}
