//! External and gyroscopic forces on the three bodies at one stage: hydrostatics and wave
//! loads (docs/model.md §4), hydrodynamic damping, the Sea Base's yaw spring, the T-Craft's
//! station keeping, fin torque and thrust, the ramp's weight and the joint spring–dampers.
//! Forces and torques are in body axes [N, N m].

use super::bodies::Body;
use super::{Inputs, Plant, Stage, WavePose, BODY, RAMP, SB, SEA_BASE, TC, T_CRAFT};
use crate::hull::G;
use crate::joints::{joint, JointState};
use crate::loads::{excitation, Pose};
use nalgebra::{Matrix3, Vector3};

/// Per body, (force, torque) in body axes.
pub(super) type BodyForces = [[Vector3<f64>; 2]; 3];

impl Plant {
    /// Station-keeping (stiffness, damping) of the T-Craft: surge, sway, yaw.
    pub(super) fn station_keeping_coefficients(&self) -> [(f64, f64); 3] {
        let (m, i) = (self.tc.mass_total(), self.tc.inertia_total());
        self.params.station_keeping.coefficients([m[0], m[1], i[2]])
    }

    /// The T-Craft's offset in world x and y from its station: a ramp length behind the
    /// Sea Base's stern, on the Sea Base's centreline [m].
    pub(super) fn tc_offset(&self, bodies: &[Body; 3], length: f64) -> (f64, f64) {
        let x_station = bodies[SB].p.x - self.sb.p.length / 2.0 - length - self.tc.p.length / 2.0;
        (bodies[TC].p.x - x_station, bodies[TC].p.y - bodies[SB].p.y)
    }

    /// Where the wave loads on `vessel` (body `bd`, rotation `r`) are evaluated, as
    /// `params.wave_pose` asks: its current position and yaw, or its rest position (the
    /// Sea Base at the origin, the T-Craft a ramp of `length` astern of it) with yaw 0 or
    /// its current yaw. Where the second order is made consistent
    /// ([`super::SecondOrder::consistent`], with the databases), always the rest pose.
    pub(super) fn load_pose(
        &self,
        vessel: usize,
        bd: &Body,
        r: &Matrix3<f64>,
        length: f64,
        heading: f64,
    ) -> Pose {
        let yaw = r[(1, 0)].atan2(r[(0, 0)]);
        let rest_x = if vessel == T_CRAFT {
            -self.sb.p.length / 2.0 - length - self.tc.p.length / 2.0
        } else {
            0.0
        };
        let how = if self.hydro.is_some() && self.params.second_order.consistent() {
            WavePose::Rest
        } else {
            self.params.wave_pose
        };
        match how {
            WavePose::Current => Pose { x: bd.p.x, y: bd.p.y, yaw, heading },
            WavePose::Rest => Pose { x: rest_x, y: 0.0, yaw: 0.0, heading },
            WavePose::RestPosition => Pose { x: rest_x, y: 0.0, yaw, heading },
        }
    }

    /// External and gyroscopic forces per body, and the joints' states (per vessel).
    pub(super) fn forces(
        &self,
        bodies: &[Body; 3],
        rad: &[f64],
        rots: &[Matrix3<f64>; 3],
        st: &Stage,
        inp: &Inputs,
    ) -> (BodyForces, [JointState; 2]) {
        let params = &self.params;
        let ms = self.masses(st.length);
        let mut f = [[Vector3::zeros(); 2]; 3];
        for b in 0..3 {
            if b != RAMP && !params.rigid_second_order {
                continue;
            }
            let (u, w) = (bodies[b].u, bodies[b].w);
            let (pu, pw) = self.gyroscopic_momentum(b, &bodies[b], &ms);
            f[b][0] = -w.cross(&pu);
            f[b][1] = -w.cross(&pw) - u.cross(&pu);
        }
        let ex = Vector3::new(1.0, 0.0, 0.0);
        let ey = Vector3::new(0.0, 1.0, 0.0);
        let mut dbs = self.radiation();
        for (vessel, hull) in [(SEA_BASE, &self.sb), (T_CRAFT, &self.tc)] {
            let v = BODY[vessel];
            let (r, bd) = (&rots[v], &bodies[v]);
            let rt = r.transpose();
            let pose = self.load_pose(vessel, bd, r, st.length, st.heading);
            let mut fz = -hull.c33 * (bd.p.z - self.z_rest[vessel]);
            // Restoring from V = ½C55 R31² + ½C44 R32² (≈ ½C55 θ² + ½C44 φ²).
            let r3 = Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
            if params.rigid_second_order {
                f[v][1] +=
                    -hull.c55 * r[(2, 0)] * ex.cross(&r3) - hull.c44 * r[(2, 1)] * ey.cross(&r3);
            } else {
                // The restoring moment of the small-angle theory, about the body's x and y.
                let e = crate::joints::euler_zyx(r);
                f[v][1] += Vector3::new(-hull.c44 * e[0], -hull.c55 * e[1], 0.0);
            }
            if let Some((_, range, db)) = dbs.next() {
                // The database's loads are in body axes: excitation and radiation.
                let yaw = r[(1, 0)].atan2(r[(0, 0)]);
                let (mut exc, drift) = self.database_loads(vessel, db, st, inp, pose, yaw);
                if params.second_order.consistent() {
                    // The first-order loads of the rest pose, in axes that do not turn
                    // with the hull (its rest axes, the world's).
                    let fw = rt * Vector3::new(exc[0], exc[1], exc[2]);
                    let mw = rt * Vector3::new(exc[3], exc[4], exc[5]);
                    exc = [fw.x, fw.y, fw.z, mw.x, mw.y, mw.z];
                }
                let rad = db.radiation_force(&rad[range]);
                f[v][0] += rt * Vector3::new(0.0, 0.0, fz)
                    + Vector3::new(exc[0] + rad[0], exc[1] + rad[1], exc[2] + rad[2]);
                f[v][0].x += drift[0];
                f[v][0].y += drift[1];
                f[v][1].z += drift[2];
                if params.damping {
                    // Viscous heave on top of radiation (body axes, as the database's loads).
                    f[v][0].z -= hull.damping[2] * bd.u.z;
                }
                f[v][1] += Vector3::new(exc[3] + rad[3], exc[4] + rad[4], exc[5] + rad[5]);
            } else {
                let exc = self.wave_loads(vessel, hull, st, inp, pose);
                fz += exc[0];
                if params.damping {
                    fz -= hull.damping[2] * (r * bd.u).z;
                }
                f[v][0] += rt * Vector3::new(0.0, 0.0, fz);
                f[v][1].x += exc[1];
                f[v][1].y += exc[2];
            }
            if params.damping {
                let d = &hull.damping;
                f[v][0].x -= d[0] * bd.u.x;
                f[v][0].y -= d[1] * bd.u.y;
                f[v][1] -= Vector3::new(d[3] * bd.w.x, d[4] * bd.w.y, d[5] * bd.w.z);
                let q = &hull.p.quadratic;
                if q.iter().any(|&x| x != 0.0) {
                    f[v][0] -= Vector3::new(
                        q[0] * bd.u.x.abs() * bd.u.x,
                        q[1] * bd.u.y.abs() * bd.u.y,
                        q[2] * bd.u.z.abs() * bd.u.z,
                    );
                    f[v][1] -= Vector3::new(
                        q[3] * bd.w.x.abs() * bd.w.x,
                        q[4] * bd.w.y.abs() * bd.w.y,
                        q[5] * bd.w.z.abs() * bd.w.z,
                    );
                }
            }
        }
        // The Sea Base's weak yaw spring, V = ½ C66 R21².
        let r = &rots[SB];
        let r2 = Vector3::new(r[(1, 0)], r[(1, 1)], r[(1, 2)]);
        f[SB][1] += -self.c66 * r[(1, 0)] * ex.cross(&r2);
        // The fins make the commanded torque only as far as their lift allows.
        f[TC][1].y += self.params.fins.apply(inp.fin_torque, self.tc.p.density).0;
        // The thrusters' loads at the T-Craft's centre of gravity, in its body axes.
        f[TC][0].x += inp.thrust[0];
        f[TC][0].y += inp.thrust[1];
        f[TC][1].z += inp.thrust[2];
        if let Some(probe) = &self.probe.0 {
            for (vessel, l) in probe.iter().enumerate() {
                let v = BODY[vessel];
                f[v][0] += Vector3::new(l[0], l[1], l[2]);
                f[v][1] += Vector3::new(l[3], l[4], l[5]);
            }
        }
        let [(kx, cx), (ky, cy), (kz, cz)] = self.station_keeping_coefficients();
        if kx > 0.0 || ky > 0.0 || kz > 0.0 {
            let (r, bd) = (&rots[TC], &bodies[TC]);
            let (dx, dy) = self.tc_offset(bodies, st.length);
            let v = r * bd.u;
            let fw = Vector3::new(-kx * dx - cx * (v.x + st.length_rate), -ky * dy - cy * v.y, 0.0);
            f[TC][0] += r.transpose() * fw;
            // Yaw: V = ½ k R21², as the Sea Base's yaw spring, and a damper on the world yaw rate.
            let r2 = Vector3::new(r[(1, 0)], r[(1, 1)], r[(1, 2)]);
            f[TC][1] += -kz * r[(1, 0)] * ex.cross(&r2)
                - r.transpose() * Vector3::new(0.0, 0.0, cz * (r * bd.w).z);
        }
        if params.ramp_gravity {
            let m = ms[RAMP].0[0];
            f[RAMP][0] += rots[RAMP].transpose() * Vector3::new(0.0, 0.0, -m * G);
        }
        let loads = self.joint_loads(bodies, rots, inp);
        // The T-Craft's joint first: the ramp's torque is summed in this order.
        for vessel in [T_CRAFT, SEA_BASE] {
            let (s, mut tr, mut tv) = loads[vessel];
            if st.split_roll {
                // The roll spring–damper's torque about the ramp's own x axis, and its
                // reaction on the vessel, are the split-off part.
                let x = Vector3::new(s.torque[0], 0.0, 0.0);
                tr -= x;
                tv += rots[BODY[vessel]].transpose() * rots[RAMP] * x;
            }
            f[RAMP][1] += tr;
            f[BODY[vessel]][1] += tv;
        }
        (f, loads.map(|l| l.0))
    }

    /// Per vessel, the joint's state and its spring–damper torques on the ramp and on the
    /// vessel (body axes).
    pub(super) fn joint_loads(
        &self,
        bodies: &[Body; 3],
        rots: &[Matrix3<f64>; 3],
        inp: &Inputs,
    ) -> [(JointState, Vector3<f64>, Vector3<f64>); 2] {
        [SEA_BASE, T_CRAFT].map(|vessel| {
            let v = BODY[vessel];
            joint(
                self.params.case,
                &inp.joints[vessel],
                &rots[v],
                &bodies[v].w,
                &rots[RAMP],
                &bodies[RAMP].w,
            )
        })
    }

    /// A database's wave excitation on its hull (force, moment in the axes of the pose):
    /// per component, Re(X(ω, β − ψ) Z) with Z the component's complex elevation at the
    /// hull's centre (see `hydro`); and its wave drift (surge, sway, yaw; zero unless
    /// `hydro.secondOrder = 1`) for the hull's current yaw `yaw`: a slowly turning hull
    /// meets the waves at another relative heading, and its drift changes with it.
    pub(super) fn database_loads(
        &self,
        vessel: usize,
        db: &crate::hydro::HydroDb,
        st: &Stage,
        inp: &Inputs,
        pose: Pose,
        yaw: f64,
    ) -> ([f64; 6], [f64; 3]) {
        let with_drift = self.params.second_order == super::SecondOrder::Potential;
        let eval = |field: &crate::waves::Field| {
            let (sb, cb) = pose.heading.sin_cos();
            let beta = pose.heading - pose.yaw;
            let comps = field.components();
            let mut phase = [0.0; crate::waves::MAX_COMPONENTS];
            let (mut sp, mut cp) =
                ([0.0; crate::waves::MAX_COMPONENTS], [0.0; crate::waves::MAX_COMPONENTS]);
            let n = comps.len();
            for (p, q) in phase.iter_mut().zip(comps) {
                *p = if q.dir == 0.0 {
                    q.k * (pose.x * cb + pose.y * sb)
                } else {
                    let (sb, cb) = (pose.heading + q.dir).sin_cos();
                    q.k * (pose.x * cb + pose.y * sb)
                };
            }
            crate::trig::sin_cos_into(&phase[..n], &mut sp[..n], &mut cp[..n]);
            // A spectrum's components have fixed frequencies: their tables are built once.
            let table = &self.spectral.0[vessel];
            let cached = table.len() == n;
            let mut out = [0.0; 6];
            for (j, q) in comps.iter().enumerate() {
                let (zr, zi) = (q.c * cp[j] + q.s * sp[j], q.s * cp[j] - q.c * sp[j]);
                let x = if cached {
                    db.at_heading(&table[j], beta + q.dir)
                } else {
                    db.at((G * q.k).sqrt(), beta + q.dir)
                };
                for m in 0..6 {
                    out[m] += x[m] * zr - x[6 + m] * zi;
                }
            }
            let drift = if with_drift {
                self.drift_loads(vessel, db, comps, (&cp[..n], &sp[..n]), pose.heading - yaw)
            } else {
                [0.0; 3]
            };
            (out, drift)
        };
        match &st.field {
            Some(field) => eval(field),
            None => eval(&self.field(st.t, inp)),
        }
    }

    /// The wave loads on one hull: from the step's expansion where the stage has one and
    /// the pose is within its bounds, otherwise evaluated exactly.
    fn wave_loads(
        &self,
        vessel: usize,
        hull: &crate::hull::Hull,
        st: &Stage,
        inp: &Inputs,
        pose: Pose,
    ) -> [f64; 3] {
        if let Some(loads) = st.expanded.and_then(|i| self.expansion.0.loads(vessel, i, pose)) {
            return loads;
        }
        let exact = |field: &crate::waves::Field| {
            excitation(hull, field, pose.x, pose.y, pose.yaw, pose.heading)
        };
        match &st.field {
            Some(field) => exact(field),
            None => exact(&self.field(st.t, inp)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::bodies::rots;
    use super::super::{Plant, PlantParams, Stage, BODY, T_CRAFT};
    use crate::hydro::HydroDb;
    use crate::plant::Inputs;
    use crate::waves::{Field, Sea};

    /// The T-Craft's body-axis force and moment with `hydro.model = 2` while it heaves at
    /// 0.3 m/s and pitches at 0.02 rad/s, with the given hull parameters.
    fn loads(edit: impl Fn(&mut crate::hull::HullParams)) -> (Plant, [f64; 2]) {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
        let dbs = [
            HydroDb::load(&dir.join("sea-base.json")).unwrap(),
            HydroDb::load(&dir.join("t-craft.json")).unwrap(),
        ];
        let mut params = PlantParams::default();
        edit(&mut params.t_craft);
        let mut p = Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, Some(dbs)).unwrap();
        let tc = BODY[T_CRAFT];
        p.bodies[tc].u.z = 0.3;
        p.bodies[tc].w.y = 0.02;
        let st = Stage {
            t: 0.0,
            split_roll: false,
            field: Some(Field::default()),
            expanded: None,
            length: p.length,
            length_rate: 0.0,
            length_acc: 0.0,
            heading: 0.0,
        };
        let inp = Inputs { amplitude: 0.0, ..Inputs::default() };
        let (f, _) = p.forces(&p.bodies, &p.rad, &rots(&p.bodies), &st, &inp);
        (p, [f[tc][0].z, f[tc][1].y])
    }

    #[test]
    fn the_wave_pose_switch_evaluates_the_loads_at_the_rest_pose_and_only_there() {
        use super::super::WavePose;
        let tc = BODY[T_CRAFT];
        let at = |pose: WavePose, dx: f64, yaw: f64| {
            let params = PlantParams { wave_pose: pose, ..PlantParams::default() };
            let mut p = Plant::new(params, Sea::Regular, 0.714, 0.0);
            // The rest pose: a ramp length astern of the Sea Base, on its centreline.
            p.bodies[tc].p.x = -p.sb.p.length / 2.0 - p.length - p.tc.p.length / 2.0 + dx;
            p.bodies[tc].p.y = 0.5 * dx;
            p.bodies[tc].q = *nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
            let st = Stage {
                t: 3.0,
                split_roll: false,
                field: None,
                expanded: None,
                length: p.length,
                length_rate: 0.0,
                length_acc: 0.0,
                heading: 0.7,
            };
            let inp = Inputs { amplitude: 1.0, ..Inputs::default() };
            let r = rots(&p.bodies)[tc];
            let pose = p.load_pose(T_CRAFT, &p.bodies[tc], &r, st.length, st.heading);
            p.wave_loads(T_CRAFT, &p.tc, &st, &inp, pose)
        };
        let bits = |x: [f64; 3]| x.map(f64::to_bits);
        let rest = at(WavePose::Current, 0.0, 0.0);
        // The model's loads follow the hull: a displaced, yawed T-Craft meets another sea.
        assert_ne!(bits(at(WavePose::Current, 20.0, 0.3)), bits(rest));
        // At the rest pose they do not, whatever the hull's position and yaw.
        assert_eq!(bits(at(WavePose::Rest, 20.0, 0.3)), bits(rest));
        // The rest position keeps the hull's yaw, and only that.
        assert_eq!(
            bits(at(WavePose::RestPosition, 20.0, 0.3)),
            bits(at(WavePose::Current, 0.0, 0.3))
        );
        assert_ne!(bits(at(WavePose::RestPosition, 20.0, 0.3)), bits(rest));
    }

    #[test]
    fn viscous_damping_adds_its_linear_and_quadratic_parts_and_zero_adds_nothing() {
        let (p, base) = loads(|_| {});
        let (_, same) = loads(|h| {
            h.viscous_zeta_heave = 0.0;
            h.quadratic = [0.0; 6];
        });
        assert_eq!(base.map(f64::to_bits), same.map(f64::to_bits));
        let (_, damped) = loads(|h| {
            h.viscous_zeta_heave = 0.2;
            h.viscous_zeta_pitch = 0.1;
            h.quadratic[2] = 1e5;
            h.quadratic[4] = 1e9;
        });
        let tc = &p.tc;
        // c = 2 ζ √(C (M + A∞)) per mode, on the database's A∞.
        let c33 = 2.0 * 0.2 * (tc.c33 * (tc.mass + tc.added[2])).sqrt();
        let c55 = 2.0 * 0.1 * (tc.c55 * (tc.inertia[1] + tc.added[4])).sqrt();
        let want = [-(c33 * 0.3 + 1e5 * 0.3 * 0.3), -(c55 * 0.02 + 1e9 * 0.02 * 0.02)];
        for k in 0..2 {
            let got = damped[k] - base[k];
            assert!((got / want[k] - 1.0).abs() < 1e-9, "mode {k}: {got} against {}", want[k]);
        }
    }
}
