//! The three-body system: Sea Base, ramp and T-Craft in maximal coordinates with the joint
//! constraints solved at every right-hand side (physics.md §6).
//!
//! Each body carries its world position p, orientation q (body→world), and its linear
//! and angular velocity (u, ω) in body axes. With the mass matrix diagonal in body axes
//! (added mass included), the free motion follows Kirchhoff's equations
//! M ν̇ = −(ω × M_t u, ω × I ω + u × M_t u) + f, which conserve kinetic energy. The
//! constraint forces come from a Schur-complement solve (J M⁻¹ Jᵀ) λ = γ − J M⁻¹ f;
//! after every RK4 step the positions and velocities are projected back onto the
//! constraint manifold in the mass metric.

use crate::hull::{Hull, HullParams, G};
use crate::joints::{euler_rates, euler_zyx, joint, JointCase, JointState, SpringDamper};
use crate::loads::excitation;
use crate::ramp::{Actuator, RampParams};
use crate::waves::{Field, Sea};
use nalgebra::{Matrix3, Quaternion, SMatrix, SVector, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

pub const SB: usize = 0;
pub const RAMP: usize = 1;
pub const TC: usize = 2;
/// Constraint rows: SB surge and sway (0–1), SB joint position (2–4), TC joint position
/// (5–7), SB joint orientation (8–9), TC joint orientation (10–11). Rows a joint case does
/// not use are left empty.
pub const ROWS: usize = 12;

type Jac = SMatrix<f64, ROWS, 18>;
type RowVec = SVector<f64, ROWS>;

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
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
    fn at(p: Vector3<f64>, pitch: f64) -> Self {
        let q = UnitQuaternion::from_euler_angles(0.0, pitch, 0.0).into_inner();
        Body { p, q, u: Vector3::zeros(), w: Vector3::zeros() }
    }
    pub fn rot(&self) -> Matrix3<f64> {
        UnitQuaternion::new_normalize(self.q).to_rotation_matrix().into_inner()
    }
}

#[derive(Clone, Copy, Debug)]
struct Deriv {
    dp: Vector3<f64>,
    dq: Quaternion<f64>,
    du: Vector3<f64>,
    dw: Vector3<f64>,
}

/// Station keeping of the T-Craft (physics.md §3): spring-dampers in surge, sway and yaw
/// that stand for a dynamic-positioning loop holding the craft at the ramp's length behind
/// the Sea Base. Each axis is set by its undamped natural period on the craft's own mass
/// (rigid body plus added mass) and a damping ratio: k = M ω², c = 2 ζ M ω with ω = 2π/T.
/// The hull's own drift damping (D = (M + A)/T_d) comes on top.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StationKeeping {
    pub enabled: bool,
    /// Undamped natural periods [s]: surge, sway, yaw.
    pub period: [f64; 3],
    /// Damping ratios: surge, sway, yaw.
    pub zeta: [f64; 3],
}

impl Default for StationKeeping {
    /// Off (the paper's free T-Craft); when on, 100 s periods and ζ = 0.7, the order of
    /// magnitude to which dynamic-positioning loops are tuned.
    fn default() -> Self {
        StationKeeping { enabled: false, period: [100.0; 3], zeta: [0.7; 3] }
    }
}

impl StationKeeping {
    /// (stiffness, damping) per axis for the masses (M + A) of surge, sway and yaw.
    pub fn coefficients(&self, mass: [f64; 3]) -> [(f64, f64); 3] {
        let mut out = [(0.0, 0.0); 3];
        if self.enabled {
            for a in 0..3 {
                let w = 2.0 * std::f64::consts::PI / self.period[a];
                out[a] = (mass[a] * w * w, 2.0 * self.zeta[a] * mass[a] * w);
            }
        }
        out
    }
}

/// Everything that defines the plant apart from its inputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub case: JointCase,
    pub sea_base: HullParams,
    pub t_craft: HullParams,
    pub ramp: RampParams,
    pub ramp_actuator: Actuator,
    pub heading_actuator: Actuator,
    pub initial_length: f64,
    /// Initial wave heading β [rad].
    pub initial_heading: f64,
    /// Period of the Sea Base's weak yaw spring [s].
    pub sb_yaw_period: f64,
    /// Hydrodynamic damping on (false for the energy checks).
    pub damping: bool,
    /// Gravity on the ramp on.
    pub ramp_gravity: bool,
    /// Largest internal step [s].
    pub max_step: f64,
    /// Drop the joint constraints (each vessel floats alone; for free-decay checks).
    pub detached: bool,
    /// Vessel roll or pitch, or a joint angle, beyond this is divergence [rad].
    pub max_angle: f64,
    /// Station keeping of the T-Craft (off by default).
    pub station_keeping: StationKeeping,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            case: JointCase::Pitch,
            sea_base: HullParams::sea_base(),
            t_craft: HullParams::t_craft(),
            ramp: RampParams::default(),
            ramp_actuator: Actuator { tau: 5.0, max_rate: 0.5, min: 2.0, max: 30.0 },
            heading_actuator: Actuator { tau: 20.0, max_rate: 0.5f64.to_radians(), min: -std::f64::consts::PI, max: std::f64::consts::PI },
            initial_length: 5.0,
            initial_heading: 45f64.to_radians(),
            sb_yaw_period: 300.0,
            damping: true,
            ramp_gravity: true,
            max_step: 0.1,
            detached: false,
            max_angle: 60f64.to_radians(),
            station_keeping: StationKeeping::default(),
        }
    }
}

/// The plant's inputs, held over a communication step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Regular-wave amplitude [m] (for the other sea models, Hs/2 of the design sea
    /// scales their intensity).
    pub amplitude: f64,
    /// Regular-wave frequency [rad/s].
    pub omega: f64,
    pub cmd_length: f64,
    pub cmd_heading: f64,
    /// Joint spring–dampers: [T-Craft, Sea Base].
    pub joints: [SpringDamper; 2],
    /// Torque about the T-Craft's y axis [N m].
    pub fin_torque: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            amplitude: 0.94,
            omega: 0.714,
            cmd_length: 5.0,
            cmd_heading: 45f64.to_radians(),
            joints: [SpringDamper::default(); 2],
            fin_torque: 0.0,
        }
    }
}

/// Time-dependent quantities at one RK stage.
struct Stage {
    field: Field,
    length: f64,
    length_rate: f64,
    length_acc: f64,
    heading: f64,
}

/// What the plant reports after a step (physics.md, interfaces.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    pub ramp_attitude: [f64; 3],
    /// [T-Craft, Sea Base].
    pub joints: [JointState; 2],
    pub vessel_attitude: [[f64; 3]; 2],
    pub vessel_rates: [[f64; 3]; 2],
    pub vessel_z: [f64; 2],
    pub vessel_heave: [f64; 2],
    pub vessel_heave_rate: [f64; 2],
    pub tc_surge: f64,
    pub tc_sway: f64,
    pub attach_z: [f64; 2],
    pub attach_dz_rate: f64,
    pub length: f64,
    pub heading: f64,
    pub elevation: [f64; 2],
    pub energy: f64,
    pub constraint_error: f64,
}

/// The plant: parameters, derived hulls, sea and state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub p: PlantParams,
    pub sb: Hull,
    pub tc: Hull,
    pub sea: Sea,
    /// Amplitude input at which the stochastic seas have their design intensity [m].
    pub design_amplitude: f64,
    pub bodies: [Body; 3],
    pub t: f64,
    pub length: f64,
    pub heading: f64,
    pub length_rate: f64,
    /// Largest position-constraint residual after the last projection [m].
    pub constraint_error: f64,
    /// Largest residual before projection over the run [m] (the integrator's drift).
    pub max_drift: f64,
    c66: f64,
    /// Joint points in vessel body axes: SB stern, TC bow.
    s_sb: Vector3<f64>,
    s_tc: Vector3<f64>,
    /// Rest heights of the two centres of gravity (unloaded) [m].
    pub z_rest: [f64; 2],
    x_tc_rest: f64,
}

/// Why a step failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence(pub String);

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl Plant {
    /// The plant at rest at time t0 (vessels sunk and trimmed statically by the ramp's
    /// weight, ramp between its joint points).
    pub fn new(p: PlantParams, sea: Sea, design_amplitude: f64, t0: f64) -> Self {
        let sb = Hull::new(p.sea_base);
        let tc = Hull::new(p.t_craft);
        let it = sb.inertia_total();
        let c66 = it[2] * (2.0 * std::f64::consts::PI / p.sb_yaw_period).powi(2);
        let s_sb = Vector3::new(-sb.p.length / 2.0, 0.0, sb.kb + sb.p.freeboard);
        let s_tc = Vector3::new(tc.p.length / 2.0, 0.0, tc.kb + tc.p.freeboard);
        let r = p.initial_length;
        let z_rest = [-sb.kb, -tc.kb];
        let x_tc_rest = -sb.p.length / 2.0 - r - tc.p.length / 2.0;
        let mut plant = Plant {
            p,
            sb,
            tc,
            sea,
            design_amplitude,
            bodies: [Body::at(Vector3::zeros(), 0.0); 3],
            t: t0,
            length: r,
            heading: p.initial_heading,
            length_rate: 0.0,
            constraint_error: 0.0,
            max_drift: 0.0,
            c66,
            s_sb,
            s_tc,
            z_rest,
            x_tc_rest,
        };
        // Linear statics of half the ramp's weight on each joint point.
        let w = if p.ramp_gravity { p.ramp.mass_inertia(r).0 * G / 2.0 } else { 0.0 };
        let (dz_sb, th_sb) = (-w / sb.c33, -w * sb.p.length / 2.0 / sb.c55);
        let (dz_tc, th_tc) = (-w / tc.c33, w * tc.p.length / 2.0 / tc.c55);
        let body_sb = Body::at(Vector3::new(0.0, 0.0, z_rest[0] + dz_sb), th_sb);
        let body_tc = Body::at(Vector3::new(x_tc_rest, 0.0, z_rest[1] + dz_tc), th_tc);
        let a_sb = body_sb.p + body_sb.rot() * s_sb;
        let a_tc = body_tc.p + body_tc.rot() * s_tc;
        let d = a_sb - a_tc;
        let pitch = (-d.z).atan2(d.x);
        let body_ramp = Body::at((a_sb + a_tc) / 2.0, pitch);
        plant.bodies = [body_sb, body_ramp, body_tc];
        plant.project(r, 0.0);
        plant
    }

    fn masses(&self, length: f64) -> [([f64; 3], [f64; 3]); 3] {
        let (m, i) = self.p.ramp.mass_inertia(length);
        [(self.sb.mass_total(), self.sb.inertia_total()), ([m; 3], i), (self.tc.mass_total(), self.tc.inertia_total())]
    }

    /// Station-keeping (stiffness, damping) of the T-Craft: surge, sway, yaw.
    fn station_keeping_coefficients(&self) -> [(f64, f64); 3] {
        let (m, i) = (self.tc.mass_total(), self.tc.inertia_total());
        self.p.station_keeping.coefficients([m[0], m[1], i[2]])
    }

    /// The T-Craft's offset in world x and y from its station: a ramp length behind the
    /// Sea Base's stern, on the Sea Base's centreline [m].
    fn tc_offset(&self, bodies: &[Body; 3], length: f64) -> (f64, f64) {
        let x_station = bodies[SB].p.x - self.sb.p.length / 2.0 - length - self.tc.p.length / 2.0;
        (bodies[TC].p.x - x_station, bodies[TC].p.y - bodies[SB].p.y)
    }

    fn inv_mass(&self, length: f64) -> SVector<f64, 18> {
        let ms = self.masses(length);
        let mut v = SVector::<f64, 18>::zeros();
        for (b, (mt, it)) in ms.iter().enumerate() {
            for k in 0..3 {
                v[6 * b + k] = 1.0 / mt[k];
                v[6 * b + 3 + k] = 1.0 / it[k];
            }
        }
        v
    }

    /// Constraint Jacobian (body-axis velocities → constraint rates), position residuals,
    /// velocity targets (rheonomic part of a changing ramp length) and the right-hand side
    /// of J ν̇ = γ. Unused rows are zero and flagged false in `active`.
    fn constraints(
        &self,
        bodies: &[Body; 3],
        rots: &[Matrix3<f64>; 3],
        length: f64,
        rate: f64,
        acc: f64,
    ) -> (Jac, RowVec, RowVec, RowVec, [bool; ROWS]) {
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
        if self.p.detached {
            return (j, c, vt, g, active);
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
        // Joint orientations: the vessel's y axis stays normal to the ramp's x (and z).
        let pairs: &[(Vector3<f64>, Vector3<f64>)] = match self.p.case {
            JointCase::Pitch => {
                &[(Vector3::new(0.0, 1.0, 0.0), Vector3::new(1.0, 0.0, 0.0)), (Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 1.0))]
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
        (j, c, vt, g, active)
    }

    /// Schur complement J M⁻¹ Jᵀ with unit diagonal on unused rows, factorized.
    fn schur(j: &Jac, minv: &SVector<f64, 18>, active: &[bool; ROWS]) -> Option<nalgebra::Cholesky<f64, nalgebra::Const<ROWS>>> {
        let jm = SMatrix::<f64, ROWS, 18>::from_fn(|r, col| j[(r, col)] * minv[col]);
        let mut s = jm * j.transpose();
        for (r, a) in active.iter().enumerate() {
            if !a {
                s[(r, r)] = 1.0;
            }
        }
        s.cholesky()
    }

    /// External and gyroscopic forces in body axes, per body: (force, torque).
    fn forces(&self, bodies: &[Body; 3], rots: &[Matrix3<f64>; 3], st: &Stage, inp: &Inputs) -> ([[Vector3<f64>; 2]; 3], [JointState; 2]) {
        let ms = self.masses(st.length);
        let mut f = [[Vector3::zeros(); 2]; 3];
        for b in 0..3 {
            let (mt, it) = (Vector3::from(ms[b].0), Vector3::from(ms[b].1));
            let (u, w) = (bodies[b].u, bodies[b].w);
            let pu = mt.component_mul(&u);
            f[b][0] = -w.cross(&pu);
            f[b][1] = -w.cross(&it.component_mul(&w)) - u.cross(&pu);
        }
        let ex = Vector3::new(1.0, 0.0, 0.0);
        let ey = Vector3::new(0.0, 1.0, 0.0);
        for (v, hull, zi) in [(SB, &self.sb, 0usize), (TC, &self.tc, 1usize)] {
            let (r, bd) = (&rots[v], &bodies[v]);
            let rt = r.transpose();
            let yaw = r[(1, 0)].atan2(r[(0, 0)]);
            let exc = excitation(hull, &st.field, bd.p.x, bd.p.y, yaw, st.heading);
            let mut fz = -hull.c33 * (bd.p.z - self.z_rest[zi]) + exc[0];
            if self.p.damping {
                fz -= hull.damping[2] * (r * bd.u).z;
            }
            f[v][0] += rt * Vector3::new(0.0, 0.0, fz);
            // Restoring from V = ½C55 R31² + ½C44 R32² (≈ ½C55 θ² + ½C44 φ²).
            let r3 = Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
            f[v][1] += -hull.c55 * r[(2, 0)] * ex.cross(&r3) - hull.c44 * r[(2, 1)] * ey.cross(&r3);
            f[v][1].x += exc[1];
            f[v][1].y += exc[2];
            if self.p.damping {
                let d = &hull.damping;
                f[v][0].x -= d[0] * bd.u.x;
                f[v][0].y -= d[1] * bd.u.y;
                f[v][1] -= Vector3::new(d[3] * bd.w.x, d[4] * bd.w.y, d[5] * bd.w.z);
            }
        }
        // The Sea Base's weak yaw spring, V = ½ C66 R21².
        let r = &rots[SB];
        let r2 = Vector3::new(r[(1, 0)], r[(1, 1)], r[(1, 2)]);
        f[SB][1] += -self.c66 * r[(1, 0)] * ex.cross(&r2);
        f[TC][1].y += inp.fin_torque;
        let [(kx, cx), (ky, cy), (kz, cz)] = self.station_keeping_coefficients();
        if kx > 0.0 || ky > 0.0 || kz > 0.0 {
            let (r, bd) = (&rots[TC], &bodies[TC]);
            let (dx, dy) = self.tc_offset(bodies, st.length);
            let v = r * bd.u;
            let fw = Vector3::new(-kx * dx - cx * (v.x + st.length_rate), -ky * dy - cy * v.y, 0.0);
            f[TC][0] += r.transpose() * fw;
            // Yaw: V = ½ k R21², as the Sea Base's yaw spring, and a damper on the world yaw rate.
            let r2 = Vector3::new(r[(1, 0)], r[(1, 1)], r[(1, 2)]);
            f[TC][1] += -kz * r[(1, 0)] * ex.cross(&r2) - r.transpose() * Vector3::new(0.0, 0.0, cz * (r * bd.w).z);
        }
        if self.p.ramp_gravity {
            let m = ms[RAMP].0[0];
            f[RAMP][0] += rots[RAMP].transpose() * Vector3::new(0.0, 0.0, -m * G);
        }
        let mut js = [JointState::default(); 2];
        for (jn, v) in [(0usize, TC), (1usize, SB)] {
            let (s, tr, tv) = joint(self.p.case, &inp.joints[jn], &rots[v], &bodies[v].w, &rots[RAMP], &bodies[RAMP].w);
            f[RAMP][1] += tr;
            f[v][1] += tv;
            js[jn] = s;
        }
        (f, js)
    }

    fn rots(bodies: &[Body; 3]) -> [Matrix3<f64>; 3] {
        [bodies[0].rot(), bodies[1].rot(), bodies[2].rot()]
    }

    fn derivative(&self, bodies: &[Body; 3], st: &Stage, inp: &Inputs) -> Result<[Deriv; 3], Divergence> {
        let rots = Self::rots(bodies);
        let (f, _) = self.forces(bodies, &rots, st, inp);
        let minv = self.inv_mass(st.length);
        let (j, _, _, gamma, active) = self.constraints(bodies, &rots, st.length, st.length_rate, st.length_acc);
        let mut fv = SVector::<f64, 18>::zeros();
        for b in 0..3 {
            for k in 0..3 {
                fv[6 * b + k] = f[b][0][k];
                fv[6 * b + 3 + k] = f[b][1][k];
            }
        }
        let a_free = minv.component_mul(&fv);
        let chol =
            Self::schur(&j, &minv, &active).ok_or_else(|| Divergence(format!("the constraint system became singular at t = {:.3} s", self.t)))?;
        let lambda = chol.solve(&(gamma - j * a_free));
        let acc = a_free + minv.component_mul(&(j.transpose() * lambda));
        let mut d = [Deriv { dp: Vector3::zeros(), dq: Quaternion::identity(), du: Vector3::zeros(), dw: Vector3::zeros() }; 3];
        for b in 0..3 {
            let bd = &bodies[b];
            d[b].dp = rots[b] * bd.u;
            d[b].dq = bd.q * Quaternion::new(0.0, bd.w.x, bd.w.y, bd.w.z) * 0.5;
            d[b].du = Vector3::new(acc[6 * b], acc[6 * b + 1], acc[6 * b + 2]);
            d[b].dw = Vector3::new(acc[6 * b + 3], acc[6 * b + 4], acc[6 * b + 5]);
        }
        Ok(d)
    }

    fn advance(bodies: &[Body; 3], d: &[Deriv; 3], h: f64) -> [Body; 3] {
        let mut out = *bodies;
        for b in 0..3 {
            out[b].p += d[b].dp * h;
            out[b].q += d[b].dq * h;
            out[b].u += d[b].du * h;
            out[b].w += d[b].dw * h;
        }
        out
    }

    /// Changes the state (for initial conditions), then puts it back on the constraints.
    pub fn perturb(&mut self, f: impl FnOnce(&mut [Body; 3])) {
        f(&mut self.bodies);
        let (l, r) = (self.length, self.length_rate);
        self.project(l, r);
    }

    /// Projects positions, then velocities, onto the constraints in the mass metric.
    /// Returns the residual before projection.
    fn project(&mut self, length: f64, rate: f64) -> f64 {
        let minv = self.inv_mass(length);
        let mut before = 0.0;
        // Up to five Newton corrections; the system built at the final positions is kept
        // for the velocity projection rather than built again.
        let mut it = 0;
        let (j, c, vt, active) = loop {
            let rots = Self::rots(&self.bodies);
            let (j, c, vt, _, active) = self.constraints(&self.bodies, &rots, length, rate, 0.0);
            let err = c.amax();
            if it == 0 {
                before = err;
            }
            if err < 1e-13 || it == 5 {
                break (j, c, vt, active);
            }
            let Some(chol) = Self::schur(&j, &minv, &active) else { break (j, c, vt, active) };
            let dx = -minv.component_mul(&(j.transpose() * chol.solve(&c)));
            for b in 0..3 {
                let bd = &mut self.bodies[b];
                let r = rots[b];
                bd.p += r * Vector3::new(dx[6 * b], dx[6 * b + 1], dx[6 * b + 2]);
                let dq = UnitQuaternion::from_scaled_axis(Vector3::new(dx[6 * b + 3], dx[6 * b + 4], dx[6 * b + 5]));
                bd.q = (UnitQuaternion::new_normalize(bd.q) * dq).into_inner();
            }
            it += 1;
        };
        self.constraint_error = c.amax();
        if let Some(chol) = Self::schur(&j, &minv, &active) {
            let mut nu = SVector::<f64, 18>::zeros();
            for b in 0..3 {
                for k in 0..3 {
                    nu[6 * b + k] = self.bodies[b].u[k];
                    nu[6 * b + 3 + k] = self.bodies[b].w[k];
                }
            }
            let dv = -minv.component_mul(&(j.transpose() * chol.solve(&(j * nu - vt))));
            for b in 0..3 {
                self.bodies[b].u += Vector3::new(dv[6 * b], dv[6 * b + 1], dv[6 * b + 2]);
                self.bodies[b].w += Vector3::new(dv[6 * b + 3], dv[6 * b + 4], dv[6 * b + 5]);
            }
        }
        before
    }

    fn field(&self, t: f64, inp: &Inputs) -> Field {
        let scale = if self.design_amplitude > 0.0 { inp.amplitude / self.design_amplitude } else { 0.0 };
        self.sea.field(t, inp.amplitude, inp.omega, scale)
    }

    fn stage(&self, t0: f64, dt: f64, inp: &Inputs) -> Stage {
        let (length, length_rate, length_acc) = self.p.ramp_actuator.advance(self.length, inp.cmd_length, dt);
        let (heading, _, _) = self.p.heading_actuator.advance(self.heading, inp.cmd_heading, dt);
        Stage { field: self.field(t0 + dt, inp), length, length_rate, length_acc, heading }
    }

    /// The internal step: at most `max_step`, and short enough to resolve the joint
    /// spring–damper modes of the light ramp about its own axes (ω h ≤ 0.25 and
    /// c h / I ≤ 0.5), which are the fastest of the system when the springs are stiff.
    pub fn internal_step(&self, inp: &Inputs) -> f64 {
        let (_, i) = self.p.ramp.mass_inertia(self.length);
        let free = self.p.case.free_axes();
        let mut h = self.p.max_step;
        // Pitch springs turn the ramp against the T-Craft's bow, whose effective mass
        // for a vertical push at the bow is 1/(1/M33 + (L/2)²/I55).
        let (m, iy) = (self.tc.mass_total()[2], self.tc.inertia_total()[1]);
        let bow_mass = 1.0 / (1.0 / m + (self.tc.p.length / 2.0).powi(2) / iy);
        let pitch_inertia = i[1] + bow_mass * self.length * self.length;
        for (axis, inertia) in [(0usize, i[0]), (1usize, pitch_inertia), (2usize, i[2])] {
            if free[axis] {
                let k: f64 = inp.joints.iter().map(|j| j.k[axis]).sum();
                let c: f64 = inp.joints.iter().map(|j| j.c[axis]).sum();
                if k > 0.0 {
                    h = h.min(0.25 / (k / inertia).sqrt());
                }
                if c > 0.0 {
                    h = h.min(0.5 * inertia / c);
                }
            }
        }
        h
    }

    /// Advances from `self.t` by `h` in internal RK4 steps (see [`Plant::internal_step`]).
    pub fn step(&mut self, h: f64, inp: &Inputs) -> Result<(), Divergence> {
        let n = (h / self.internal_step(inp)).ceil().max(1.0) as u64;
        let dt = h / n as f64;
        let t_start = self.t;
        for i in 0..n {
            let t0 = t_start + i as f64 * dt;
            self.t = t0;
            self.sea.advance(t0);
            let s0 = self.stage(t0, 0.0, inp);
            let s1 = self.stage(t0, dt / 2.0, inp);
            let s2 = self.stage(t0, dt, inp);
            let y = self.bodies;
            let k1 = self.derivative(&y, &s0, inp)?;
            let k2 = self.derivative(&Self::advance(&y, &k1, dt / 2.0), &s1, inp)?;
            let k3 = self.derivative(&Self::advance(&y, &k2, dt / 2.0), &s1, inp)?;
            let k4 = self.derivative(&Self::advance(&y, &k3, dt), &s2, inp)?;
            for b in 0..3 {
                let bd = &mut self.bodies[b];
                let (a, bb, c, d) = (&k1[b], &k2[b], &k3[b], &k4[b]);
                bd.p += (a.dp + (bb.dp + c.dp) * 2.0 + d.dp) * (dt / 6.0);
                bd.q += (a.dq + (bb.dq + c.dq) * 2.0 + d.dq) * (dt / 6.0);
                bd.u += (a.du + (bb.du + c.du) * 2.0 + d.du) * (dt / 6.0);
                bd.w += (a.dw + (bb.dw + c.dw) * 2.0 + d.dw) * (dt / 6.0);
                bd.q = UnitQuaternion::new_normalize(bd.q).into_inner();
            }
            self.length = s2.length;
            self.length_rate = s2.length_rate;
            self.heading = s2.heading;
            self.t = t_start + (i + 1) as f64 * dt;
            let drift = self.project(s2.length, s2.length_rate);
            self.max_drift = self.max_drift.max(drift);
            self.check()?;
        }
        Ok(())
    }

    fn check(&self) -> Result<(), Divergence> {
        let t = self.t;
        for (name, b) in ["Sea Base", "ramp", "T-Craft"].iter().zip(&self.bodies) {
            let ok = b.p.iter().chain(b.u.iter()).chain(b.w.iter()).all(|x| x.is_finite()) && b.q.coords.iter().all(|x| x.is_finite());
            if !ok {
                return Err(Divergence(format!("the state of the {name} is no longer finite at t = {t:.3} s")));
            }
        }
        if !(self.constraint_error < 1e-6) {
            return Err(Divergence(format!("the joint constraints fail by {:.3e} m at t = {t:.3} s", self.constraint_error)));
        }
        let lim = self.p.max_angle;
        for (name, v) in [("Sea Base", SB), ("T-Craft", TC)] {
            let e = euler_zyx(&self.bodies[v].rot());
            if e[0].abs() > lim || e[1].abs() > lim {
                return Err(Divergence(format!(
                    "the {name} capsizes at t = {t:.3} s (roll {:.1} deg, pitch {:.1} deg, limit {:.0} deg)",
                    e[0].to_degrees(),
                    e[1].to_degrees(),
                    lim.to_degrees()
                )));
            }
        }
        let rots = Self::rots(&self.bodies);
        for (name, v) in [("T-Craft", TC), ("Sea Base", SB)] {
            let e = euler_zyx(&(rots[v].transpose() * rots[RAMP]));
            if e.iter().any(|a| a.abs() > lim.max(80f64.to_radians())) {
                return Err(Divergence(format!(
                    "the ramp folds over at the {name} joint at t = {t:.3} s (relative roll {:.1}, pitch {:.1}, yaw {:.1} deg)",
                    e[0].to_degrees(),
                    e[1].to_degrees(),
                    e[2].to_degrees()
                )));
            }
        }
        if self.p.detached {
            return Ok(());
        }
        // The T-Craft must stay astern of the Sea Base.
        let gap = (self.bodies[SB].p.x - self.sb.p.length / 2.0) - (self.bodies[TC].p.x + self.tc.p.length / 2.0);
        if gap < 0.5 {
            return Err(Divergence(format!("the ships crash at t = {t:.3} s (gap {gap:.2} m)")));
        }
        Ok(())
    }

    /// Total mechanical energy: kinetic (with added mass), hydrostatic, springs, ramp
    /// gravity [J].
    pub fn energy(&self, inp: &Inputs) -> f64 {
        let ms = self.masses(self.length);
        let rots = Self::rots(&self.bodies);
        let mut e = 0.0;
        for (bd, m) in self.bodies.iter().zip(&ms) {
            let (mt, it) = (Vector3::from(m.0), Vector3::from(m.1));
            e += 0.5 * bd.u.dot(&mt.component_mul(&bd.u)) + 0.5 * bd.w.dot(&it.component_mul(&bd.w));
        }
        for (v, h, zi) in [(SB, &self.sb, 0usize), (TC, &self.tc, 1usize)] {
            let r = &rots[v];
            let z = self.bodies[v].p.z - self.z_rest[zi];
            e += 0.5 * h.c33 * z * z + 0.5 * h.c55 * r[(2, 0)].powi(2) + 0.5 * h.c44 * r[(2, 1)].powi(2);
        }
        e += 0.5 * self.c66 * rots[SB][(1, 0)].powi(2);
        let [(kx, _), (ky, _), (kz, _)] = self.station_keeping_coefficients();
        let (dx, dy) = self.tc_offset(&self.bodies, self.length);
        e += 0.5 * kx * dx * dx + 0.5 * ky * dy * dy + 0.5 * kz * rots[TC][(1, 0)].powi(2);
        if self.p.ramp_gravity {
            e += ms[RAMP].0[0] * G * self.bodies[RAMP].p.z;
        }
        for (jn, v) in [(0usize, TC), (1usize, SB)] {
            let (s, _, _) = joint(self.p.case, &inp.joints[jn], &rots[v], &self.bodies[v].w, &rots[RAMP], &self.bodies[RAMP].w);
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
        let st = Stage { field: self.field(self.t, &still), length: self.length, length_rate: 0.0, length_acc: 0.0, heading: self.heading };
        let pack = |d: &[Deriv; 3], bodies: &[Body; 3]| {
            let mut v = nalgebra::DVector::<f64>::zeros(36);
            for b in 0..3 {
                for k in 0..3 {
                    v[12 * b + k] = d[b].dp[k];
                    v[12 * b + 3 + k] = bodies[b].w[k];
                    v[12 * b + 6 + k] = d[b].du[k];
                    v[12 * b + 9 + k] = d[b].dw[k];
                }
            }
            v
        };
        let mut jac = nalgebra::DMatrix::<f64>::zeros(36, 36);
        for col in 0..36 {
            let (b, k) = (col / 12, col % 12);
            let eps = 1e-6;
            let mut out = [nalgebra::DVector::<f64>::zeros(36), nalgebra::DVector::<f64>::zeros(36)];
            for (si, sign) in [1.0, -1.0].iter().enumerate() {
                let mut y = self.bodies;
                let h = sign * eps;
                match k / 3 {
                    0 => y[b].p[k % 3] += h,
                    1 => {
                        let mut r = Vector3::zeros();
                        r[k % 3] = h;
                        y[b].q = (UnitQuaternion::new_normalize(y[b].q) * UnitQuaternion::from_scaled_axis(r)).into_inner();
                    }
                    2 => y[b].u[k % 3] += h,
                    _ => y[b].w[k % 3] += h,
                }
                let d = self.derivative(&y, &st, &still)?;
                out[si] = pack(&d, &y);
            }
            jac.set_column(col, &((&out[0] - &out[1]) / (2.0 * eps)));
        }
        Ok(jac)
    }

    /// Rank of the constraint Jacobian at the current state (for the DOF count).
    pub fn constraint_rank(&self) -> usize {
        let rots = Self::rots(&self.bodies);
        let (j, _, _, _, _) = self.constraints(&self.bodies, &rots, self.length, 0.0, 0.0);
        let svd = j.svd(false, false);
        let smax = svd.singular_values.max();
        svd.singular_values.iter().filter(|s| **s > 1e-9 * smax).count()
    }

    /// The outputs at the current state.
    pub fn report(&self, inp: &Inputs) -> Report {
        let rots = Self::rots(&self.bodies);
        let st = Stage { field: self.field(self.t, inp), length: self.length, length_rate: self.length_rate, length_acc: 0.0, heading: self.heading };
        let (_, js) = self.forces(&self.bodies, &rots, &st, inp);
        let mut r = Report { ramp_attitude: euler_zyx(&rots[RAMP]), joints: js, length: self.length, heading: self.heading, ..Report::default() };
        let points = [self.s_sb, self.s_tc];
        let mut dz_rate = 0.0;
        for (i, v) in [SB, TC].into_iter().enumerate() {
            let b = &self.bodies[v];
            let e = euler_zyx(&rots[v]);
            r.vessel_attitude[i] = e;
            r.vessel_rates[i] = euler_rates(&e, &b.w);
            r.vessel_z[i] = b.p.z;
            r.vessel_heave[i] = b.p.z - self.z_rest[i];
            r.vessel_heave_rate[i] = (rots[v] * b.u).z;
            r.attach_z[i] = (b.p + rots[v] * points[i]).z;
            let vz = (rots[v] * (b.u + b.w.cross(&points[i]))).z;
            dz_rate += if i == 0 { -vz } else { vz };
            r.elevation[i] = st.field.elevation(b.p.x, b.p.y, self.heading);
        }
        r.attach_dz_rate = dz_rate;
        r.tc_surge = self.bodies[TC].p.x - self.x_tc_rest;
        r.tc_sway = self.bodies[TC].p.y;
        r.energy = self.energy(inp);
        r.constraint_error = self.constraint_error;
        r
    }
}
