//! The step: stages of the time-dependent inputs (sea, actuators), the constrained
//! state derivative, and classical RK4 with a projection and the divergence checks after
//! every internal step.

use super::bodies::{advance, nu6, pack, rots, unpack, Body, Deriv, Vec18};
use super::{Divergence, Inputs, Plant, Stage, WaveLoads, SEA_BASE, T_CRAFT};
use super::{BODY, RAMP};
use crate::waves::Field;
use crate::waves::{Sea, MAX_COMPONENTS};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Relative slack of [`substeps`]: a step this much longer than a whole number of
/// internal steps still takes that number.
pub const SUBSTEP_SLACK: f64 = 1e-12;

/// Internal steps for a communication step `h` of at most `max` each. Masters pass
/// h = t(n+1) − t(n), which can exceed the nominal step by a few ULP; without the slack
/// such a step would be cut in two and the result would depend on the last bits of h.
pub fn substeps(h: f64, max: f64) -> u64 {
    (h / max * (1.0 - SUBSTEP_SLACK)).ceil().max(1.0) as u64
}

/// What one internal step costs, in internal steps of the cheapest plant (P joints,
/// regular waves, the paper's hydrodynamics): per wave component with expanded loads,
/// with every component at every right-hand side, and with a database's excitation; for a
/// database, its fixed cost and the cost per radiation state. Measured on one core by
/// `work-bench` (`cargo run --release -p ship-ramp-ship --bin work-bench`), which prints
/// the estimate beside the time.
pub const WORK_PER_COMPONENT_EXPANDED: f64 = 0.006;
pub const WORK_PER_COMPONENT_EXACT: f64 = 0.055;
pub const WORK_PER_COMPONENT_DATABASE: f64 = 0.022;
pub const WORK_DATABASE: f64 = 0.2;
pub const WORK_PER_RADIATION_STATE: f64 = 0.0007;

impl Plant {
    /// The cost of one internal step in units of the cheapest plant's (see
    /// [`WORK_PER_COMPONENT_EXACT`]): a step's work is this times its internal steps.
    pub fn work_per_substep(&self) -> f64 {
        let n = match &self.sea {
            Sea::Spectrum(sp) => sp.comps.len().min(MAX_COMPONENTS),
            _ => 1,
        } as f64;
        match &self.hydro {
            Some(db) => {
                let states = (db[0].states() + db[1].states()) as f64;
                1.0 + WORK_DATABASE
                    + WORK_PER_RADIATION_STATE * states
                    + WORK_PER_COMPONENT_DATABASE * n
            }
            // One regular or Saelid component is the reference's own.
            None if !matches!(self.sea, Sea::Spectrum(_)) => 1.0,
            None if self.params.wave_loads == WaveLoads::Expanded => {
                1.0 + WORK_PER_COMPONENT_EXPANDED * n
            }
            None => 1.0 + WORK_PER_COMPONENT_EXACT * n,
        }
    }

    pub(super) fn field(&self, t: f64, inp: &Inputs) -> Field {
        let scale = self.sea_scale(inp);
        self.sea.field(t, inp.amplitude, inp.omega, scale)
    }

    /// The sea, ramp length and heading `dt` after the start `t0` of an internal step;
    /// `expanded` is the stage's index in the step's expansion, if it has one.
    pub(super) fn stage(&self, t0: f64, dt: f64, inp: &Inputs, expanded: Option<usize>) -> Stage {
        let (length, length_rate, length_acc) =
            self.params.ramp_actuator.advance(self.length, inp.cmd_length, dt);
        let (heading, _, _) =
            self.params.heading_actuator.advance(self.heading, inp.cmd_heading, dt);
        let field = if expanded.is_some() { None } else { Some(self.field(t0 + dt, inp)) };
        Stage {
            t: t0 + dt,
            split_roll: false,
            field,
            expanded,
            length,
            length_rate,
            length_acc,
            heading,
        }
    }

    /// Builds the wave-load expansion of an internal step of `dt` from `t0` where the sea
    /// is a spectrum and the parameters ask for it; true if it did.
    fn expand(&mut self, t0: f64, dt: f64, inp: &Inputs) -> bool {
        let Sea::Spectrum(sp) = &self.sea else { return false };
        // The expansion takes one heading for every component; a short-crested sea's
        // loads are evaluated exactly.
        if self.params.wave_loads != WaveLoads::Expanded
            || self.hydro.is_some()
            || !sp.dirs.is_empty()
        {
            return false;
        }
        let scale = self.sea_scale(inp);
        let pose = |vessel: usize| {
            let b = &self.bodies[BODY[vessel]];
            self.load_pose(vessel, b, &b.rot(), self.length, self.heading)
        };
        let comps = &sp.comps[..sp.comps.len().min(MAX_COMPONENTS)];
        self.expansion.0.build(
            comps,
            scale,
            t0,
            dt,
            [(&self.sb, pose(SEA_BASE)), (&self.tc, pose(T_CRAFT))],
        );
        true
    }

    /// The state derivative with the constraint forces from the Schur-complement solve
    /// (J M⁻¹ Jᵀ) λ = γ − J M⁻¹ f; the radiation states' rates go to `drad`.
    pub(super) fn derivative(
        &self,
        bodies: &[Body; 3],
        rad: &[f64],
        st: &Stage,
        inp: &Inputs,
        drad: &mut [f64],
    ) -> Result<[Deriv; 3], Divergence> {
        let rots = rots(bodies);
        let (f, _) = self.forces(bodies, rad, &rots, st, inp);
        for (vessel, range, db) in self.radiation() {
            let nu = nu6(&bodies[BODY[vessel]]);
            db.radiation_rates(&rad[range.clone()], &nu.into(), &mut drad[range]);
        }
        let minv = self.inv_mass(st.length);
        let cs = self.constraints(bodies, &rots, st.length, st.length_rate, st.length_acc);
        let fv = pack(|b| (f[b][0], f[b][1]));
        let a_free = minv.apply(&fv);
        let chol = cs.factor(&minv).ok_or(Divergence::Singular { t: self.t })?;
        let lambda = chol.solve(&(cs.gamma - cs.times(&a_free)));
        let acc = a_free + minv.apply(&cs.transpose_times(&lambda));
        let mut d = [Deriv {
            dp: Vector3::zeros(),
            dq: Quaternion::identity(),
            du: Vector3::zeros(),
            dw: Vector3::zeros(),
        }; 3];
        for (b, (db, bd)) in d.iter_mut().zip(bodies).enumerate() {
            db.dp = rots[b] * bd.u;
            db.dq = bd.q * Quaternion::new(0.0, bd.w.x, bd.w.y, bd.w.z) * 0.5;
            (db.du, db.dw) = unpack(&acc, b);
        }
        Ok(d)
    }

    /// The internal step: at most `max_step`, and short enough to resolve the joint
    /// spring–damper modes (ω h ≤ 0.25 and c h / I ≤ 0.5 on each free axis's inertia),
    /// which are the fastest of the system when the springs are stiff.
    pub fn internal_step(&self, inp: &Inputs) -> f64 {
        self.step_plan(inp).0
    }

    /// The internal step, and whether the roll springs are split off: when the roll axis
    /// alone would cut the step to less than half and `params.split_roll` allows, the step
    /// the other axes need, with the roll spring–dampers applied as kicks (see
    /// `Plant::roll_kick`).
    pub fn step_plan(&self, inp: &Inputs) -> (f64, bool) {
        let free = self.params.case.free_axes();
        let (others, roll) = self.axis_steps(inp);
        // The kicks are stable and accurate for the roll mode's quasi-static response
        // while ω h ≤ 1 and c h / I ≤ 0.5 on the ramp's own roll inertia; beyond that the
        // explicit rule's shorter step.
        let i_x = self.params.ramp.mass_inertia(self.length).1[0];
        let k: f64 = inp.joints.iter().map(|j| j.k[0]).sum();
        let c: f64 = inp.joints.iter().map(|j| j.c[0]).sum();
        let kick_ok = (k / i_x).sqrt() * others <= 1.0 && c * others / i_x <= 0.5;
        // Only where they at least halve the internal steps: a roll mode just above the
        // rule's limit keeps the explicit step (its response is the explicit one's).
        if self.params.split_roll && free[0] && roll < 0.5 * others && kick_ok {
            (others, true)
        } else {
            (others.min(roll), false)
        }
    }

    /// (the step the pitch and yaw axes and `max_step` allow, the step the roll axis
    /// allows).
    fn axis_steps(&self, inp: &Inputs) -> (f64, f64) {
        let (_, i) = self.params.ramp.mass_inertia(self.length);
        let free = self.params.case.free_axes();
        // The radiation states: ω h ≤ 0.5 on their fastest eigenvalue.
        let rate = self.radiation().map(|(_, _, db)| db.fastest_rate()).fold(0.0, f64::max);
        let mut h = [
            if rate > 0.0 { self.params.max_step.min(0.5 / rate) } else { self.params.max_step },
            f64::INFINITY,
        ];
        // The joint points lie on the ramp's x axis, so the ramp rolls alone, but it
        // cannot pitch or yaw without moving a joint point: pitch and yaw springs turn it
        // against the T-Craft's bow (the Sea Base, far heavier, is the pivot), whose
        // effective mass for a push at the bow along z or y is 1/(1/M + (L/2)²/I).
        let (m, inertia_tc) = (self.tc.mass_total(), self.tc.inertia_total());
        let bow_mass = |m: f64, i: f64| 1.0 / (1.0 / m + (self.tc.p.length / 2.0).powi(2) / i);
        let r2 = self.length * self.length;
        let pitch_inertia = i[1] + bow_mass(m[2], inertia_tc[1]) * r2;
        let yaw_inertia = i[2] + bow_mass(m[1], inertia_tc[2]) * r2;
        for (axis, inertia) in [(0usize, i[0]), (1usize, pitch_inertia), (2usize, yaw_inertia)] {
            if free[axis] {
                let k: f64 = inp.joints.iter().map(|j| j.k[axis]).sum();
                let c: f64 = inp.joints.iter().map(|j| j.c[axis]).sum();
                let slot = usize::from(axis == 0);
                if k > 0.0 {
                    h[slot] = h[slot].min(0.25 / (k / inertia).sqrt());
                }
                if c > 0.0 {
                    h[slot] = h[slot].min(0.5 * inertia / c);
                }
            }
        }
        (h[0], h[1])
    }

    /// A kick of the joints' roll spring–dampers over `tau`: their torque about the
    /// ramp's own x axis (which moves no joint point and no orientation constraint)
    /// changes its roll rate, and each vessel takes the reaction impulse. Kicks of half
    /// a step before and after an RK4 step without that torque make the impulse method
    /// (Verlet-I / r-RESPA; Tuckerman, Berne & Martyna 1992): consistent, second order,
    /// stable while the roll mode's ω h stays below 2.
    pub(super) fn roll_kick(&mut self, tau: f64, inp: &Inputs) {
        let rots = rots(&self.bodies);
        let loads = self.joint_loads(&self.bodies, &rots, inp);
        let minv = self.inv_mass(self.length);
        let mut impulses = Vec18::zeros();
        for (vessel, (s, _, _)) in loads.iter().enumerate() {
            let impulse = s.torque[0] * tau;
            impulses[6 * RAMP + 3] += impulse;
            let v = BODY[vessel];
            let j = -(rots[v].transpose() * rots[RAMP] * Vector3::new(impulse, 0.0, 0.0));
            for k in 0..3 {
                impulses[6 * v + 3 + k] += j[k];
            }
        }
        let dv = minv.apply(&impulses);
        for (b, bd) in self.bodies.iter_mut().enumerate() {
            let (du, dw) = unpack(&dv, b);
            bd.u += du;
            bd.w += dw;
        }
    }

    /// Advances from `self.t` by `h` in internal RK4 steps (see [`Plant::internal_step`]),
    /// with the roll springs split off around each where [`Plant::step_plan`] says so.
    pub fn step(&mut self, h: f64, inp: &Inputs) -> Result<(), Divergence> {
        if self.hydro.is_some() && self.spectral.0[0].is_empty() {
            self.build_spectral();
        }
        self.ensure_drift(inp)?;
        let (max, split) = self.step_plan(inp);
        let n = substeps(h, max);
        let dt = h / n as f64;
        let t_start = self.t;
        let (mut expanded_last, mut length_acc) = (false, 0.0);
        for i in 0..n {
            let t0 = t_start + i as f64 * dt;
            self.t = t0;
            self.sea.advance(t0);
            if split {
                self.roll_kick(dt / 2.0, inp);
            }
            let expanded = self.expand(t0, dt, inp);
            let index = |i: usize| if expanded { Some(i) } else { None };
            let stage = |tau: f64, i: usize| Stage {
                split_roll: split,
                ..self.stage(t0, tau, inp, index(i))
            };
            let (s0, s1, s2) = (stage(0.0, 0), stage(dt / 2.0, 1), stage(dt, 2));
            let y = self.bodies;
            // The radiation states ride along (empty with the paper's hydrodynamics).
            let yr = self.rad.clone();
            let mut kr = [(); 4].map(|_| vec![0.0; yr.len()]);
            let at =
                |k: &[f64], h: f64| yr.iter().zip(k).map(|(a, b)| a + h * b).collect::<Vec<f64>>();
            let k1 = self.derivative(&y, &yr, &s0, inp, &mut kr[0])?;
            let r1 = at(&kr[0], dt / 2.0);
            let k2 = self.derivative(&advance(&y, &k1, dt / 2.0), &r1, &s1, inp, &mut kr[1])?;
            let r2 = at(&kr[1], dt / 2.0);
            let k3 = self.derivative(&advance(&y, &k2, dt / 2.0), &r2, &s1, inp, &mut kr[2])?;
            let r3 = at(&kr[2], dt);
            let k4 = self.derivative(&advance(&y, &k3, dt), &r3, &s2, inp, &mut kr[3])?;
            for (i, x) in self.rad.iter_mut().enumerate() {
                *x += (kr[0][i] + 2.0 * (kr[1][i] + kr[2][i]) + kr[3][i]) * (dt / 6.0);
            }
            for (b, bd) in self.bodies.iter_mut().enumerate() {
                let (a, bb, c, d) = (&k1[b], &k2[b], &k3[b], &k4[b]);
                bd.p += (a.dp + (bb.dp + c.dp) * 2.0 + d.dp) * (dt / 6.0);
                bd.q += (a.dq + (bb.dq + c.dq) * 2.0 + d.dq) * (dt / 6.0);
                bd.u += (a.du + (bb.du + c.du) * 2.0 + d.du) * (dt / 6.0);
                bd.w += (a.dw + (bb.dw + c.dw) * 2.0 + d.dw) * (dt / 6.0);
                bd.q = UnitQuaternion::new_normalize(bd.q).into_inner();
            }
            self.length = s2.length;
            self.length_rate = s2.length_rate;
            (expanded_last, length_acc) = (expanded, s2.length_acc);
            self.heading = s2.heading;
            self.t = t_start + (i + 1) as f64 * dt;
            if split {
                self.roll_kick(dt / 2.0, inp);
            }
            let drift = self.project(s2.length, s2.length_rate);
            self.max_drift = self.max_drift.max(drift);
            self.check()?;
        }
        // The joint points' accelerations at the end, with the last internal step's wave
        // loads (its expansion at its end, where it had one): a right-hand side of its own
        // would cost as much as the step. With an expansion, which a serialized state does
        // not keep, now; otherwise when they are asked for.
        if expanded_last {
            let st = self.end_stage(true, length_acc, inp);
            self.point_acc = Some((self.t, self.point_accelerations(&st, inp)));
            self.end_length_acc = None;
        } else {
            self.point_acc = None;
            self.end_length_acc = Some((self.t, length_acc));
        }
        Ok(())
    }
}
