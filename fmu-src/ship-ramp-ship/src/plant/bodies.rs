//! The three rigid bodies (Sea Base, ramp, T-Craft): their state, masses and the packing
//! of per-body (linear, angular) pairs into the 18-vectors of the constraint solve.
//!
//! Body frames are parallel to the world frame at rest (docs/model.md §2); velocities are in
//! body axes. The mass matrix is diagonal in body axes, added mass included, except for a
//! vessel with a seakeeping database (`hydro.model = 2`), whose infinite-frequency added
//! mass makes its 6 × 6 block full.

use super::{Plant, BODY, RAMP, SB, TC};
use nalgebra::{Matrix3, Matrix6, Quaternion, SMatrix, SVector, UnitQuaternion, Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Per body, linear and angular parts: velocities, accelerations, forces.
pub type Vec18 = SVector<f64, 18>;

/// The cross-product matrix: skew(v) x = v × x.
pub(super) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// One rigid body's state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// World position of the centre of gravity \[m\].
    pub p: Vector3<f64>,
    /// Orientation, body → world (kept normalized after each step).
    pub q: Quaternion<f64>,
    /// Linear velocity in body axes [m/s].
    pub u: Vector3<f64>,
    /// Angular velocity in body axes [rad/s].
    pub w: Vector3<f64>,
}

impl Body {
    /// At rest at world position `p`, pitched by `pitch` [rad].
    pub(super) fn at(p: Vector3<f64>, pitch: f64) -> Self {
        let q = UnitQuaternion::from_euler_angles(0.0, pitch, 0.0).into_inner();
        Body { p, q, u: Vector3::zeros(), w: Vector3::zeros() }
    }
    /// Rotation matrix body → world.
    pub fn rot(&self) -> Matrix3<f64> {
        UnitQuaternion::new_normalize(self.q).to_rotation_matrix().into_inner()
    }
}

/// Time derivative of a body's state.
#[derive(Clone, Copy, Debug)]
pub(super) struct Deriv {
    pub dp: Vector3<f64>,
    pub dq: Quaternion<f64>,
    pub du: Vector3<f64>,
    pub dw: Vector3<f64>,
}

/// Packs per-body (linear, angular) pairs: entries 6b..6b+3 linear, 6b+3..6b+6 angular.
pub(super) fn pack(parts: impl Fn(usize) -> (Vector3<f64>, Vector3<f64>)) -> Vec18 {
    let mut v = Vec18::zeros();
    for b in 0..3 {
        let (lin, ang) = parts(b);
        for k in 0..3 {
            v[6 * b + k] = lin[k];
            v[6 * b + 3 + k] = ang[k];
        }
    }
    v
}

/// Body b's (linear, angular) pair of a packed 18-vector.
pub(super) fn unpack(v: &Vec18, b: usize) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(v[6 * b], v[6 * b + 1], v[6 * b + 2]),
        Vector3::new(v[6 * b + 3], v[6 * b + 4], v[6 * b + 5]),
    )
}

/// The rotation matrices of the three bodies.
pub(super) fn rots(bodies: &[Body; 3]) -> [Matrix3<f64>; 3] {
    [bodies[0].rot(), bodies[1].rot(), bodies[2].rot()]
}

/// The inverse of the mass matrix: diagonal, with full 6 × 6 blocks where a body has them.
pub(super) struct InvMass {
    pub diag: Vec18,
    pub full: [Option<Matrix6<f64>>; 3],
}

impl InvMass {
    /// M⁻¹ v.
    pub fn apply(&self, v: &Vec18) -> Vec18 {
        let mut out = self.diag.component_mul(v);
        for (b, m) in self.full.iter().enumerate() {
            if let Some(m) = m {
                let part = m * v.fixed_rows::<6>(6 * b);
                out.fixed_rows_mut::<6>(6 * b).copy_from(&part);
            }
        }
        out
    }

    /// J M⁻¹ for a matrix of `R` rows over the packed velocities.
    pub fn right_apply<const R: usize>(&self, j: &SMatrix<f64, R, 18>) -> SMatrix<f64, R, 18> {
        let mut out = SMatrix::<f64, R, 18>::from_fn(|r, col| j[(r, col)] * self.diag[col]);
        for (b, m) in self.full.iter().enumerate() {
            if let Some(m) = m {
                let part = j.fixed_columns::<6>(6 * b) * m;
                out.fixed_columns_mut::<6>(6 * b).copy_from(&part);
            }
        }
        out
    }
}

/// A body's velocity as one 6-vector (u, ω).
pub(super) fn nu6(b: &Body) -> Vector6<f64> {
    Vector6::new(b.u.x, b.u.y, b.u.z, b.w.x, b.w.y, b.w.z)
}

/// Euler step of every body by `h` along `d` (the RK4 stages).
pub(super) fn advance(bodies: &[Body; 3], d: &[Deriv; 3], h: f64) -> [Body; 3] {
    let mut out = *bodies;
    for (o, db) in out.iter_mut().zip(d) {
        o.p += db.dp * h;
        o.q += db.dq * h;
        o.u += db.du * h;
        o.w += db.dw * h;
    }
    out
}

impl Plant {
    /// Per body (translational masses, rotational inertias) in body axes, added mass
    /// included; the ramp's follow its current length [kg, kg m²].
    pub(super) fn masses(&self, length: f64) -> [([f64; 3], [f64; 3]); 3] {
        let (m, i) = self.params.ramp.mass_inertia(length);
        let mut out = [([0.0; 3], [0.0; 3]); 3];
        out[SB] = (self.sb.mass_total(), self.sb.inertia_total());
        out[RAMP] = ([m; 3], i);
        out[TC] = (self.tc.mass_total(), self.tc.inertia_total());
        out
    }

    /// The inverse of the mass matrix.
    pub(super) fn inv_mass(&self, length: f64) -> InvMass {
        let ms = self.masses(length);
        let diag = pack(|b| {
            (Vector3::from(ms[b].0).map(|m| 1.0 / m), Vector3::from(ms[b].1).map(|i| 1.0 / i))
        });
        let mut full = [None; 3];
        for (vessel, v) in BODY.into_iter().enumerate() {
            full[v] = self.mass6[vessel].map(|(_, inv)| inv);
        }
        InvMass { diag, full }
    }

    /// A body's momentum (linear, angular) M ν in body axes.
    pub(super) fn momentum(
        &self,
        b: usize,
        bd: &Body,
        ms: &[([f64; 3], [f64; 3]); 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        if let Some(vessel) = BODY.iter().position(|&v| v == b) {
            if let Some((m, _)) = &self.mass6[vessel] {
                let p = m * nu6(bd);
                return (Vector3::new(p[0], p[1], p[2]), Vector3::new(p[3], p[4], p[5]));
            }
        }
        (Vector3::from(ms[b].0).component_mul(&bd.u), Vector3::from(ms[b].1).component_mul(&bd.w))
    }

    /// The momentum whose turning makes the gyroscopic terms −ω × p: [`Plant::momentum`],
    /// or the rigid body's alone for a vessel with a database where the second order is
    /// made consistent (the added mass's Kirchhoff terms are then left to the drift).
    pub(super) fn gyroscopic_momentum(
        &self,
        b: usize,
        bd: &Body,
        ms: &[([f64; 3], [f64; 3]); 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        if self.params.second_order.consistent() {
            if let Some(vessel) = BODY.iter().position(|&v| v == b) {
                if self.mass6[vessel].is_some() {
                    let hull = if vessel == super::SEA_BASE { &self.sb } else { &self.tc };
                    return (bd.u * hull.mass, Vector3::from(hull.inertia).component_mul(&bd.w));
                }
            }
        }
        self.momentum(b, bd, ms)
    }

    /// Changes the state (for initial conditions), then puts it back on the constraints.
    pub fn perturb(&mut self, f: impl FnOnce(&mut [Body; 3])) {
        f(&mut self.bodies);
        let (l, r) = (self.length, self.length_rate);
        self.project(l, r);
    }
}
