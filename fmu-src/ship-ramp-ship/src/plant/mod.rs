//! The three-body system: Sea Base, ramp and T-Craft in maximal coordinates with the joint
//! constraints solved at every right-hand side (docs/model.md §6), split by phase as a step
//! runs:
//!
//! - `params`: parameters, station keeping, tolerances, inputs
//! - `bodies`: body state, masses, the packing of per-body pairs into 18-vectors
//! - `forces`: hydrostatics and wave loads, damping, springs, fins, gravity, joints
//! - `constraints`: the constraint Jacobian, the Schur solve, the projection
//! - `integrator`: stages, the constrained derivative, RK4
//! - `divergence`: what ends a step, and the checks after each internal step
//! - `analysis`: energy and the numerical linearisation
//!
//! Each body carries its world position, orientation (body → world), and its linear and
//! angular velocity (u, ω) in body axes. With the mass matrix diagonal in body axes
//! (added mass included), the free motion follows Kirchhoff's equations
//! M ν̇ = −(ω × M_t u, ω × I ω + u × M_t u) + f, which conserve kinetic energy. The
//! constraint forces come from a Schur-complement solve (J M⁻¹ Jᵀ) λ = γ − J M⁻¹ f;
//! after every RK4 step the positions and velocities are projected back onto the
//! constraint manifold in the mass metric.
//!
//! One vessel order everywhere: every per-vessel array (joints, reports, rest heights) is
//! indexed [`SEA_BASE`], [`T_CRAFT`]; [`BODY`] maps a vessel to its body index.

mod analysis;
mod bodies;
mod constraints;
mod divergence;
mod drift;
mod forces;
pub mod frequency;
mod integrator;
mod params;

pub use bodies::Body;
pub use divergence::Divergence;
pub use integrator::{
    substeps, SUBSTEP_SLACK, WORK_DATABASE, WORK_PER_COMPONENT_DATABASE, WORK_PER_COMPONENT_EXACT,
    WORK_PER_COMPONENT_EXPANDED, WORK_PER_RADIATION_STATE,
};
pub use params::{
    Fins, Inputs, PlantParams, SecondOrder, StationKeeping, Tolerances, WaveLoads, WavePose,
};

use crate::hull::{Hull, G};
use crate::hydro::HydroDb;
use crate::joints::{euler_rates, euler_zyx, JointState};
use crate::loads::Expansion;
use crate::waves::{Field, Sea};
use nalgebra::{Matrix6, Vector3};
use serde::{Deserialize, Serialize};

/// Body indices of the state: Sea Base, ramp, T-Craft.
pub const SB: usize = 0;
pub const RAMP: usize = 1;
pub const TC: usize = 2;
/// Vessel indices of every per-vessel array.
pub const SEA_BASE: usize = 0;
pub const T_CRAFT: usize = 1;
/// The body index of each vessel.
pub const BODY: [usize; 2] = [SB, TC];
/// Constraint rows (see `constraints`).
pub const ROWS: usize = 12;

/// Time-dependent quantities at one RK stage: the sea as a field (None where the
/// step's [`Expansion`] stands for it, with its stage index in `expanded`).
struct Stage {
    t: f64,
    /// The joints' roll spring–dampers are split off (applied by `Plant::roll_kick`):
    /// their torque about the ramp's own axis is left out here.
    split_roll: bool,
    field: Option<Field>,
    expanded: Option<usize>,
    length: f64,
    length_rate: f64,
    length_acc: f64,
    heading: f64,
}

/// What the plant reports after a step (docs/model.md, docs/interfaces.md). Per-vessel arrays
/// are indexed [`SEA_BASE`], [`T_CRAFT`]; angles in rad, heights in m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Report {
    pub ramp_attitude: [f64; 3],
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
    /// The joint points' vertical velocity and acceleration in the world \[m/s, m/s²\].
    pub attach_rate: [f64; 2],
    pub attach_acc: [f64; 2],
    pub length: f64,
    pub heading: f64,
    pub elevation: [f64; 2],
    /// The wave drift loads per vessel (surge, sway \[N\], yaw \[N m\]; body axes).
    pub drift: [[f64; 3]; 2],
    pub energy: f64,
    pub constraint_error: f64,
}

/// The plant: parameters, derived hulls, sea and state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub params: PlantParams,
    pub sb: Hull,
    pub tc: Hull,
    pub sea: Sea,
    /// Amplitude input at which the stochastic seas have their design intensity \[m\].
    pub design_amplitude: f64,
    pub bodies: [Body; 3],
    pub t: f64,
    pub length: f64,
    pub heading: f64,
    pub length_rate: f64,
    /// Largest position-constraint residual after the last projection \[m\].
    pub constraint_error: f64,
    /// Largest residual before projection over the run \[m\] (the integrator's drift).
    pub max_drift: f64,
    c66: f64,
    /// Joint points in vessel body axes: SB stern, TC bow.
    s_sb: Vector3<f64>,
    s_tc: Vector3<f64>,
    /// Rest heights of the two centres of gravity (unloaded), per vessel \[m\].
    pub z_rest: [f64; 2],
    x_tc_rest: f64,
    /// Seakeeping databases per vessel (`hydro.model = 2`), or None (the paper's model).
    pub hydro: Option<Box<[HydroDb; 2]>>,
    /// Per vessel with a database: its 6 × 6 mass matrix (rigid body plus A∞) and inverse.
    mass6: Mass6,
    /// Radiation states: the Sea Base's, then the T-Craft's.
    pub rad: Vec<f64>,
    /// The joint points' vertical accelerations at the end of the last step, with its
    /// time (evaluated there with the step's own wave loads; see `Plant::report`).
    /// Where the last step had an expansion of the wave loads, which a serialized state
    /// does not keep; otherwise they are evaluated when asked for
    /// ([`Plant::attach_accelerations`]) from `end_length_acc`.
    #[serde(default)]
    pub point_acc: Option<(f64, [f64; 2])>,
    /// The end time of the last step and the ramp-length acceleration there, for the
    /// joint points' accelerations at that time where `point_acc` does not hold them.
    #[serde(default)]
    pub end_length_acc: Option<(f64, f64)>,
    /// Per vessel, the excitation of each spectral component at its frequency for every
    /// heading of the database (rebuilt when missing; the same numbers either way).
    #[serde(skip)]
    spectral: Scratch<[Vec<Vec<[f64; 12]>>; 2]>,
    /// The mean drift of the coupled motions per grid cell (`hydro.secondOrder = 1`).
    #[serde(default)]
    pub drift_cells: drift::DriftCells,
    /// The current internal step's wave-load expansion (rebuilt from the state at every
    /// internal step, so it carries nothing from one step to the next).
    #[serde(skip)]
    expansion: Scratch<Expansion>,
    /// A load per vessel (force, moment; body axes at its centre of gravity) added to the
    /// rest for the linear model's sensitivity to a load (`frequency`); None otherwise.
    #[serde(skip)]
    pub(crate) probe: Scratch<Option<[[f64; 6]; 2]>>,
}

/// Working memory that is rebuilt before it is read: every two are equal, and it is not
/// part of a serialized state.
#[derive(Clone, Debug, Default)]
pub struct Scratch<T>(pub T);

impl<T> PartialEq for Scratch<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// Per vessel with a database: its 6 × 6 mass matrix (rigid body plus A∞) and inverse.
type Mass6 = [Option<(Matrix6<f64>, Matrix6<f64>)>; 2];

/// The two hulls from their parameters, with the databases' added mass and damping where
/// there are databases, and the vessels' full mass matrices.
fn hulls(
    params: &PlantParams,
    hydro: Option<&[HydroDb; 2]>,
) -> Result<(Hull, Hull, Mass6), String> {
    let mut sb = Hull::new(params.sea_base);
    let mut tc = Hull::new(params.t_craft);
    let mut mass6 = [None; 2];
    if let Some(dbs) = hydro {
        for (vessel, (hull, db)) in
            [(&mut sb, &dbs[SEA_BASE]), (&mut tc, &dbs[T_CRAFT])].into_iter().enumerate()
        {
            mass6[vessel] = Some(
                hull.use_database(db)
                    .map_err(|e| format!("{}: {e}", ["Sea Base", "T-Craft"][vessel]))?,
            );
        }
    }
    Ok((sb, tc, mass6))
}

impl Plant {
    /// The plant at rest at time t0 (vessels sunk and trimmed statically by the ramp's
    /// weight, ramp between its joint points).
    pub fn new(params: PlantParams, sea: Sea, design_amplitude: f64, t0: f64) -> Self {
        Self::with_hydro(params, sea, design_amplitude, t0, None)
            .expect("the paper's hydrodynamics cannot fail")
    }

    /// The plant at rest with the seakeeping hydrodynamics of `hydro` (per vessel), or the
    /// paper's where None. Refuses a database that is not of the hull it is given for.
    pub fn with_hydro(
        params: PlantParams,
        sea: Sea,
        design_amplitude: f64,
        t0: f64,
        hydro: Option<[HydroDb; 2]>,
    ) -> Result<Self, String> {
        let (sb, tc, mass6) = hulls(&params, hydro.as_ref())?;
        if params.second_order != SecondOrder::Incidental {
            let Some(dbs) = &hydro else {
                return Err(
                    "hydro.secondOrder = 1 or 2 needs hydro.model = 2 (the databases)".into()
                );
            };
            if params.second_order == SecondOrder::Potential {
                if let Some(db) = dbs.iter().find(|d| d.drift.is_none()) {
                    return Err(format!(
                        "hydro.secondOrder = 1: the hydrodynamic database {} has no mean drift forms (mean_drift.quadratic); compute them with \
                         python -m rampcraft hydrodb --update-drift FILE",
                        db.name
                    ));
                }
            }
        }
        let states = hydro.iter().flatten().map(HydroDb::states).sum();
        let it = sb.inertia_total();
        let c66 = it[2] * (2.0 * std::f64::consts::PI / params.sb_yaw_period).powi(2);
        let s_sb = Vector3::new(-sb.p.length / 2.0, 0.0, sb.kb + sb.p.freeboard);
        let s_tc = Vector3::new(tc.p.length / 2.0, 0.0, tc.kb + tc.p.freeboard);
        let r = params.initial_length;
        let z_rest = [-sb.kb, -tc.kb];
        let x_tc_rest = -sb.p.length / 2.0 - r - tc.p.length / 2.0;
        let mut plant = Plant {
            params,
            sb,
            tc,
            sea,
            design_amplitude,
            bodies: [Body::at(Vector3::zeros(), 0.0); 3],
            t: t0,
            length: r,
            heading: params.initial_heading,
            length_rate: 0.0,
            constraint_error: 0.0,
            max_drift: 0.0,
            c66,
            s_sb,
            s_tc,
            z_rest,
            x_tc_rest,
            hydro: hydro.map(Box::new),
            mass6,
            rad: vec![0.0; states],
            point_acc: None,
            end_length_acc: None,
            spectral: Scratch::default(),
            drift_cells: Default::default(),
            expansion: Scratch::default(),
            probe: Scratch::default(),
        };
        plant.build_spectral();
        // Linear statics of half the ramp's weight on each joint point.
        let w = if params.ramp_gravity { params.ramp.mass_inertia(r).0 * G / 2.0 } else { 0.0 };
        let (dz_sb, th_sb) = (-w / sb.c33, -w * sb.p.length / 2.0 / sb.c55);
        let (dz_tc, th_tc) = (-w / tc.c33, w * tc.p.length / 2.0 / tc.c55);
        let body_sb = Body::at(Vector3::new(0.0, 0.0, z_rest[SEA_BASE] + dz_sb), th_sb);
        let body_tc = Body::at(Vector3::new(x_tc_rest, 0.0, z_rest[T_CRAFT] + dz_tc), th_tc);
        let a_sb = body_sb.p + body_sb.rot() * s_sb;
        let a_tc = body_tc.p + body_tc.rot() * s_tc;
        let d = a_sb - a_tc;
        let pitch = (-d.z).atan2(d.x);
        let body_ramp = Body::at((a_sb + a_tc) / 2.0, pitch);
        plant.bodies = [body_sb, body_ramp, body_tc];
        plant.project(r, 0.0);
        Ok(plant)
    }

    /// The hulls and mass matrices computed again from the parameters and databases must
    /// be the ones held (a restored state is not trusted for them).
    pub(super) fn check_derived(&self) -> Result<(), String> {
        let (sb, tc, mass6) = hulls(&self.params, self.hydro.as_deref())?;
        if sb != self.sb || tc != self.tc || mass6 != self.mass6 {
            return Err(
                "the restored hulls or mass matrices do not follow from their parameters".into()
            );
        }
        Ok(())
    }

    /// Per vessel, the range of its radiation states in `rad` and its database.
    pub(super) fn radiation(
        &self,
    ) -> impl Iterator<Item = (usize, std::ops::Range<usize>, &HydroDb)> {
        let mut start = 0;
        self.hydro.iter().flat_map(|dbs| dbs.iter().enumerate()).map(move |(vessel, db)| {
            let r = start..start + db.states();
            start = r.end;
            (vessel, r, db)
        })
    }

    /// Tabulates the databases' excitation at each spectral component's frequency.
    pub(super) fn build_spectral(&mut self) {
        let (Some(dbs), Sea::Spectrum(sp)) = (&self.hydro, &self.sea) else { return };
        let comps = &sp.comps[..sp.comps.len().min(crate::waves::MAX_COMPONENTS)];
        self.spectral.0 = [0, 1].map(|v| comps.iter().map(|c| dbs[v].at_frequency(c.0)).collect());
    }

    /// Energy held by the radiation states \[J\] (0 with the paper's hydrodynamics).
    pub fn radiation_energy(&self) -> f64 {
        self.radiation().map(|(_, r, db)| db.stored_energy(&self.rad[r])).sum()
    }

    /// The T-Craft's rest position along x \[m\] (its `tcraft.surge` is measured from it).
    pub fn tc_rest_x(&self) -> f64 {
        self.x_tc_rest
    }

    /// The joint points in body axes: the Sea Base's stern and the T-Craft's bow \[m\].
    pub fn joint_points(&self) -> [[f64; 3]; 2] {
        [self.s_sb, self.s_tc].map(|s| [s.x, s.y, s.z])
    }

    /// What the wave input means: half the sea's wave height. For a regular sea it is the
    /// amplitude itself; for the irregular seas it is Hs/2, and the sea's intensity is
    /// scaled by its ratio to the design sea's Hs/2 (`design_amplitude`). The one place this
    /// ratio is formed.
    pub fn sea_scale(&self, inp: &Inputs) -> f64 {
        if self.design_amplitude > 0.0 {
            inp.amplitude / self.design_amplitude
        } else {
            0.0
        }
    }

    /// The joint points' vertical accelerations in the world at the current state and
    /// stage `st` (NaN, which no output passes, should the constraint solve fail).
    fn point_accelerations(&self, st: &Stage, inp: &Inputs) -> [f64; 2] {
        let mut drad = vec![0.0; self.rad.len()];
        let Ok(d) = self.derivative(&self.bodies, &self.rad, st, inp, &mut drad) else {
            return [f64::NAN; 2];
        };
        let rots = bodies::rots(&self.bodies);
        let points = [self.s_sb, self.s_tc];
        let mut out = [0.0; 2];
        for (i, v) in BODY.into_iter().enumerate() {
            let (b, s) = (&self.bodies[v], points[i]);
            // d/dt of R (u + ω × s): R (u̇ + ω̇ × s + ω × (u + ω × s)), u and ω in body axes.
            out[i] =
                (rots[v] * (d[v].du + d[v].dw.cross(&s) + b.w.cross(&(b.u + b.w.cross(&s))))).z;
        }
        out
    }

    /// The stage at the end of the last step: its wave loads (its expansion at its end,
    /// where it had one), ramp length and heading.
    fn end_stage(&self, expanded: bool, length_acc: f64, inp: &Inputs) -> Stage {
        Stage {
            t: self.t,
            split_roll: false,
            field: if expanded { None } else { Some(self.field(self.t, inp)) },
            expanded: expanded.then_some(2),
            length: self.length,
            length_rate: self.length_rate,
            length_acc,
            heading: self.heading,
        }
    }

    /// The joint points' vertical accelerations in the world \[m/s²\] (Sea Base, T-Craft):
    /// those the last step left for this time, or evaluated at the end of the last step,
    /// or (at the start, after a restored state without them) at the current stage. Each
    /// costs a right-hand side, which is why the FMU computes them only when they are read.
    pub fn attach_accelerations(&self, inp: &Inputs) -> [f64; 2] {
        match (self.point_acc, self.end_length_acc) {
            (Some((t, a)), _) if t == self.t => a,
            (_, Some((t, acc))) if t == self.t => {
                self.point_accelerations(&self.end_stage(false, acc, inp), inp)
            }
            _ => self.point_accelerations(&self.stage(self.t, 0.0, inp, None), inp),
        }
    }

    /// The outputs at the current state.
    pub fn report(&self, inp: &Inputs) -> Report {
        self.report_with(inp, true)
    }

    /// The outputs at the current state, the joint points' accelerations (`attach_acc`)
    /// left at zero unless `accelerations`.
    pub fn report_with(&self, inp: &Inputs, accelerations: bool) -> Report {
        let rots = bodies::rots(&self.bodies);
        let elevation = match &self.sea {
            Sea::Spectrum(sp) => {
                let scale = self.sea_scale(inp);
                let at = |v: usize| (self.bodies[v].p.x, self.bodies[v].p.y);
                sp.elevations(self.t, scale, BODY.map(at), self.heading)
            }
            _ => {
                let field = self.field(self.t, inp);
                BODY.map(|v| field.elevation(self.bodies[v].p.x, self.bodies[v].p.y, self.heading))
            }
        };
        let js = self.joint_loads(&self.bodies, &rots, inp).map(|j| j.0);
        let mut r = Report {
            ramp_attitude: euler_zyx(&rots[RAMP]),
            joints: js,
            length: self.length,
            heading: self.heading,
            ..Report::default()
        };
        let points = [self.s_sb, self.s_tc];
        let mut dz_rate = 0.0;
        let acc = if accelerations { self.attach_accelerations(inp) } else { [0.0; 2] };
        for (i, v) in BODY.into_iter().enumerate() {
            let b = &self.bodies[v];
            let e = euler_zyx(&rots[v]);
            r.vessel_attitude[i] = e;
            r.vessel_rates[i] = euler_rates(&e, &b.w);
            r.vessel_z[i] = b.p.z;
            r.vessel_heave[i] = b.p.z - self.z_rest[i];
            r.vessel_heave_rate[i] = (rots[v] * b.u).z;
            r.attach_z[i] = (b.p + rots[v] * points[i]).z;
            let vz = (rots[v] * (b.u + b.w.cross(&points[i]))).z;
            dz_rate += if i == SEA_BASE { -vz } else { vz };
            r.attach_rate[i] = vz;
            r.attach_acc[i] = acc[i];
        }
        r.attach_dz_rate = dz_rate;
        r.elevation = elevation;
        r.tc_surge = self.bodies[TC].p.x - self.x_tc_rest;
        r.tc_sway = self.bodies[TC].p.y;
        if self.params.second_order == SecondOrder::Potential {
            let st = self.stage(self.t, 0.0, inp, None);
            for (vessel, _, db) in self.radiation() {
                let v = BODY[vessel];
                let pose = self.load_pose(vessel, &self.bodies[v], &rots[v], st.length, st.heading);
                let yaw = rots[v][(1, 0)].atan2(rots[v][(0, 0)]);
                r.drift[vessel] = self.database_loads(vessel, db, &st, inp, pose, yaw).1;
            }
        }
        r.energy = self.energy(inp);
        r.constraint_error = self.constraint_error;
        r
    }
}
