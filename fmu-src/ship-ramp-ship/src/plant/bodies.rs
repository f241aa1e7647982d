//! The three rigid bodies (Sea Base, ramp, T-Craft): their state, masses and the packing
//! of per-body (linear, angular) pairs into the 18-vectors of the constraint solve.
//!
//! Body frames are parallel to the world frame at rest (physics.md §2); velocities are in
//! body axes. The mass matrix is diagonal in body axes, added mass included.

use super::{Plant, RAMP, SB, TC};
use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3};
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
    /// World position of the centre of gravity [m].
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
    (Vector3::new(v[6 * b], v[6 * b + 1], v[6 * b + 2]), Vector3::new(v[6 * b + 3], v[6 * b + 4], v[6 * b + 5]))
}

/// The rotation matrices of the three bodies.
pub(super) fn rots(bodies: &[Body; 3]) -> [Matrix3<f64>; 3] {
    [bodies[0].rot(), bodies[1].rot(), bodies[2].rot()]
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

    /// The inverse of the diagonal mass matrix, packed.
    pub(super) fn inv_mass(&self, length: f64) -> Vec18 {
        let ms = self.masses(length);
        pack(|b| (Vector3::from(ms[b].0).map(|m| 1.0 / m), Vector3::from(ms[b].1).map(|i| 1.0 / i)))
    }

    /// Changes the state (for initial conditions), then puts it back on the constraints.
    pub fn perturb(&mut self, f: impl FnOnce(&mut [Body; 3])) {
        f(&mut self.bodies);
        let (l, r) = (self.length, self.length_rate);
        self.project(l, r);
    }
}
