//! The ShipRampShip FMU model: the variable table of docs/interfaces.md and the hooks that put
//! the plant behind the export layer. The cdylib is built by `ship-ramp-ship-fmu`.

use crate::hydro::HydroDb;
use crate::joints::{JointCase, SpringDamper, MINIMUM_SPRINGS};
use crate::plant::{
    Inputs, Plant, PlantParams, SecondOrder, StationKeeping, Tolerances, WaveLoads, WavePose,
    SEA_BASE, T_CRAFT,
};
use crate::ramp::{Actuator, RampParams};
use crate::vessel_vars::{hull_params, hull_vars, HullVars};
use crate::waves::{Saelid, Sea, Spectrum};
use fmi2_export::{
    BoolVar, Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, StrVar,
    Values,
};
use serde::{Deserialize, Serialize};

mod vars;

/// The most work one fmi2DoStep may take, in internal steps of the cheapest plant (P
/// joints, regular waves, the paper's hydrodynamics; `Plant::work_per_substep`): about a
/// second on one core (`work-bench` prints the figure).
pub const MAX_WORK: f64 = 5e4;
use vars::*;

fn build() -> (ModelInfo, Vars) {
    let mut b = ModelBuilder::new(
        "ShipRampShip",
        "Sea Base and T-Craft (half-cylinder hulls) joined by a ramp, in regular or irregular long-crested waves",
        "2026-12-12T00:00:00Z",
    );
    b.default_experiment(0.0, 600.0, 0.1);
    let v = Vars::declare(&mut b);
    (b.finish(), v)
}

fmi2_export::variable_table!(Vars, build);

fn inputs(v: &Values) -> Inputs {
    let x = vars();
    let mut joints = [SpringDamper::default(); 2];
    for (e, j) in joints.iter_mut().enumerate() {
        for a in 0..3 {
            j.k[a] = v.real(x.joint_springs.k[e][a]);
            j.c[a] = v.real(x.joint_springs.c[e][a]);
        }
    }
    Inputs {
        amplitude: v.real(x.amplitude),
        omega: v.real(x.frequency),
        cmd_length: v.real(x.cmd_length),
        cmd_heading: v.real(x.cmd_heading),
        joints,
        fin_torque: v.real(x.fin),
        thrust: x.thrust.map(|t| v.real(t)),
    }
}

/// A start value for [`ShipRampShip::plant_of`]: a number (an Integer's or a Boolean's as
/// a whole number) or a String's text.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantStart {
    Number(f64),
    Text(String),
}

/// The FMU's state: the plant, once initialized.
#[derive(Clone, Serialize, Deserialize)]
pub struct ShipRampShip {
    plant: Option<Plant>,
}

impl ShipRampShip {
    /// The databases of `hydro.model = 2`: the files the parameters name, or the FMU's
    /// own resources (`resources` is the unpacked FMU's resources folder); None for
    /// `hydro.model = 1`.
    pub fn databases(
        v: &Values,
        resources: Option<&std::path::Path>,
    ) -> Result<Option<[HydroDb; 2]>, String> {
        let x = vars();
        match v.int(x.hydro_model) {
            1 => return Ok(None),
            2 => {}
            m => return Err(format!("hydro.model = {m} must be 1 or 2")),
        }
        let load = |vessel: usize| -> Result<HydroDb, String> {
            let (name, file) = [
                ("hydro.seabase.database", "sea-base.json"),
                ("hydro.tcraft.database", "t-craft.json"),
            ][vessel];
            let given = v.string(x.databases[vessel]);
            let path = if given.is_empty() {
                let dir = resources.ok_or_else(|| {
                    format!("hydro.model = 2: {name} is empty and the FMU's resources folder is unknown (fmi2Instantiate got no resource location)")
                })?;
                dir.join(file)
            } else {
                std::path::PathBuf::from(given)
            };
            HydroDb::load(&path).map_err(|e| format!("{name}: {e}"))
        };
        Ok(Some([load(SEA_BASE)?, load(T_CRAFT)?]))
    }

    /// Builds the plant from a complete set of values (also used by tests and studies).
    pub fn plant_from(v: &Values, t0: f64) -> Result<Plant, String> {
        Self::plant_with(v, t0, None)
    }

    /// The plant's modelDescription.xml, as its FMU carries it (for reading start values
    /// with units outside an FMU).
    pub fn model_description() -> String {
        built().0.model_description()
    }

    /// The plant and its inputs from start values by name, as a master would set them
    /// on a fresh instance (the rest at their start values): each must be a parameter or
    /// an input of the variable table, within its declared range, a whole number for an
    /// Integer and 0 or 1 for a Boolean. `resources` is the unpacked FMU's resources
    /// folder, for the databases of `hydro.model = 2`. For studies that take the plant
    /// outside an FMU (its linear model, say) with the FMU's own parameters.
    pub fn plant_of(
        starts: &[(&str, PlantStart)],
        resources: Option<&std::path::Path>,
    ) -> Result<(Plant, Inputs), String> {
        use fmi2_export::{Causality, VarType};
        let info = built();
        let mut v = info.0.defaults.clone();
        for (name, value) in starts {
            let var = info
                .0
                .by_name(name)
                .ok_or_else(|| format!("ShipRampShip has no variable {name}"))?;
            if !matches!(var.causality, Causality::Parameter | Causality::Input) {
                return Err(format!("{name} is not a parameter or an input"));
            }
            match (var.ty, value) {
                (VarType::String, PlantStart::Text(t)) => v.strings[var.slot] = t.to_string(),
                (VarType::String, PlantStart::Number(x)) => {
                    return Err(format!("{name} is a String, not {x}"))
                }
                (_, PlantStart::Text(t)) => {
                    return Err(format!("{name} needs a number, not \"{t}\""))
                }
                (ty, PlantStart::Number(x)) => {
                    var.check_range(*x)?;
                    match ty {
                        VarType::Real => v.reals[var.slot] = *x,
                        VarType::Integer if x.fract() == 0.0 && x.abs() <= i32::MAX as f64 => {
                            v.ints[var.slot] = *x as i32
                        }
                        VarType::Boolean if *x == 0.0 || *x == 1.0 => v.bools[var.slot] = *x == 1.0,
                        _ => return Err(format!("{name} = {x} is not a value of its type")),
                    }
                }
            }
        }
        let dbs = Self::databases(&v, resources)?;
        Ok((Self::plant_with(&v, 0.0, dbs)?, inputs(&v)))
    }

    /// As `plant_from`, with databases for `hydro.model = 2`.
    pub fn plant_with(v: &Values, t0: f64, hydro: Option<[HydroDb; 2]>) -> Result<Plant, String> {
        let x = vars();
        let case = JointCase::from_index(v.int(x.case)).ok_or("jointCase must be 1, 2 or 3")?;
        let density = v.real(x.density);
        let (rmin, rmax) = (v.real(x.ramp_min), v.real(x.ramp_max));
        if !(rmin < rmax) {
            return Err(format!("ramp.minLength = {rmin} must be below ramp.maxLength = {rmax}"));
        }
        let params = PlantParams {
            case,
            roll_pin_in_vessel: match v.int(x.roll_axis) {
                1 => false,
                2 => true,
                m => return Err(format!("joint.rollAxis = {m} must be 1 or 2")),
            },
            t_craft: with_viscous(
                hull_params(v, &x.hulls[T_CRAFT], density),
                v,
                &x.viscous[T_CRAFT],
            ),
            sea_base: with_viscous(
                hull_params(v, &x.hulls[SEA_BASE], density),
                v,
                &x.viscous[SEA_BASE],
            ),
            ramp: RampParams {
                width: v.real(x.ramp_width),
                mass_per_length: v.real(x.ramp_mpl),
                thickness: v.real(x.ramp_thickness),
            },
            ramp_actuator: Actuator {
                tau: v.real(x.ramp_tau),
                max_rate: v.real(x.ramp_rate),
                min: rmin,
                max: rmax,
            },
            heading_actuator: Actuator {
                tau: v.real(x.heading_tau),
                max_rate: v.real(x.heading_rate),
                min: -std::f64::consts::PI,
                max: std::f64::consts::PI,
            },
            initial_length: v.real(x.ramp_initial).clamp(rmin, rmax),
            initial_heading: v.real(x.heading_initial),
            sb_yaw_period: v.real(x.sb_yaw_period),
            damping: v.boolean(x.damping),
            ramp_gravity: !v.boolean(x.detached),
            max_step: v.real(x.max_step),
            detached: v.boolean(x.detached),
            max_angle: v.real(x.max_angle),
            station_keeping: StationKeeping {
                enabled: v.boolean(x.sk_enabled),
                period: [v.real(x.sk[0][0]), v.real(x.sk[1][0]), v.real(x.sk[2][0])],
                zeta: [v.real(x.sk[0][1]), v.real(x.sk[1][1]), v.real(x.sk[2][1])],
            },
            wave_loads: match v.int(x.wave_loads) {
                1 => WaveLoads::Exact,
                2 => WaveLoads::Expanded,
                m => return Err(format!("solver.waveLoads = {m} must be 1 or 2")),
            },
            wave_pose: match v.int(x.wave_pose) {
                1 => WavePose::Current,
                2 => WavePose::Rest,
                3 => WavePose::RestPosition,
                m => return Err(format!("hydro.wavePose = {m} must be 1, 2 or 3")),
            },
            second_order: match v.int(x.second_order) {
                0 => SecondOrder::Incidental,
                1 => SecondOrder::Potential,
                2 => SecondOrder::FirstOrder,
                m => return Err(format!("hydro.secondOrder = {m} must be 0, 1 or 2")),
            },
            rigid_second_order: true,
            split_roll: v.boolean(x.split_roll),
            tolerances: Tolerances::default(),
            fins: crate::plant::Fins {
                flow_speed: v.real(x.fin_params[0]),
                area: v.real(x.fin_params[1]),
                lever: v.real(x.fin_params[2]),
                lift_slope: v.real(x.fin_params[3]),
                stall_angle: v.real(x.fin_params[4]),
            },
        };
        let hs = v.real(x.hs);
        let seed = v.int(x.seed) as u64;
        let sea = match v.int(x.wave_model) {
            1 => Sea::Regular,
            2 => match v.int(x.saelid_realisation) {
                1 => Sea::Spectrum(Spectrum::saelid(
                    v.real(x.frequency),
                    v.real(x.lambda),
                    v.real(x.sigma),
                    v.int(x.components) as usize,
                    seed,
                )),
                2 => Sea::Saelid(Saelid::new(
                    v.real(x.frequency),
                    v.real(x.lambda),
                    v.real(x.sigma),
                    v.real(x.noise_dt),
                    seed,
                    t0,
                )),
                m => return Err(format!("wave.saelid.realisation = {m} must be 1 or 2")),
            },
            3 => Sea::Spectrum(Spectrum::jonswap(
                hs,
                v.real(x.tp),
                v.real(x.gamma),
                v.int(x.components) as usize,
                seed,
            )),
            m => return Err(format!("wave.model = {m} must be 1, 2 or 3")),
        };
        let spreading = v.real(x.spreading);
        let sea = match sea {
            Sea::Spectrum(sp) => Sea::Spectrum(sp.spread(spreading, seed)),
            _ if spreading > 0.0 => {
                return Err(format!(
                    "wave.spreading = {spreading} spreads a spectral sea only (wave.model = 3, or 2 with wave.saelid.realisation = 1)"
                ))
            }
            other => other,
        };
        if hydro.is_none() && v.int(x.hydro_model) == 2 {
            return Err("hydro.model = 2 needs its databases".into());
        }
        Plant::with_hydro(params, sea, hs / 2.0, t0, hydro)
    }
}

/// A hull's parameters with its viscous damping.
fn with_viscous(
    h: crate::hull::HullParams,
    v: &Values,
    x: &ViscousVars,
) -> crate::hull::HullParams {
    crate::hull::HullParams {
        viscous_zeta_heave: v.real(x.zeta_heave),
        viscous_zeta_pitch: v.real(x.zeta_pitch),
        quadratic: x.quadratic.map(|q| v.real(q)),
        ..h
    }
}

impl Model for ShipRampShip {
    fn info() -> &'static ModelInfo {
        &built().0
    }

    fn new() -> Self {
        ShipRampShip { plant: None }
    }

    fn on_demand_outputs(&self, v: &mut Values) {
        let Some(pl) = &self.plant else { return };
        let acc = pl.attach_accelerations(&inputs(v));
        let x = vars();
        for i in [SEA_BASE, T_CRAFT] {
            v.set_real(x.attach_acc[i], acc[i]);
        }
        v.set_real(x.attach_dz_acc, acc[T_CRAFT] - acc[SEA_BASE]);
    }

    fn initialize(&mut self, v: &Values, t0: f64, ctx: &Ctx) -> Result<(), ModelError> {
        let hydro = Self::databases(v, ctx.resources).map_err(ModelError::error)?;
        self.plant = Some(Self::plant_with(v, t0, hydro).map_err(ModelError::error)?);
        Ok(())
    }

    fn outputs(&self, v: &mut Values) {
        let Some(pl) = &self.plant else { return };
        let inp = inputs(v);
        // The joint points' accelerations cost a right-hand side: `on_demand_outputs`.
        let r = pl.report_with(&inp, false);
        let x = vars();
        let (applied, angle) = pl.params.fins.apply(inp.fin_torque, pl.tc.p.density);
        v.set_real(x.fin_applied, applied);
        v.set_real(x.fin_angle, angle);
        for a in 0..3 {
            v.set_real(x.ramp_att[a], r.ramp_attitude[a]);
            for e in 0..2 {
                v.set_real(x.joint_angle[e][a], r.joints[e].angles[a]);
                v.set_real(x.joint_torque[e][a], r.joints[e].torque[a]);
            }
        }
        // Both are per vessel: [Sea Base, T-Craft].
        for i in [SEA_BASE, T_CRAFT] {
            let o = &x.vessels[i];
            v.set_real(o.heave, r.vessel_heave[i]);
            v.set_real(o.z, r.vessel_z[i]);
            for a in 0..3 {
                v.set_real(o.attitude[a], r.vessel_attitude[i][a]);
            }
            v.set_real(o.heave_rate, r.vessel_heave_rate[i]);
            v.set_real(o.roll_rate, r.vessel_rates[i][0]);
            v.set_real(o.pitch_rate, r.vessel_rates[i][1]);
            v.set_real(x.attach_z[i], r.attach_z[i]);
            v.set_real(x.attach_rate[i], r.attach_rate[i]);
            v.set_real(x.elevation[i], r.elevation[i]);
        }
        v.set_real(x.tc_surge, r.tc_surge);
        for (vessel, loads) in x.drift.iter().enumerate() {
            for (var, value) in loads.iter().zip(r.drift[vessel]) {
                v.set_real(*var, value);
            }
        }
        v.set_real(x.tc_sway, r.tc_sway);
        v.set_real(x.delta_heave, r.vessel_z[T_CRAFT] - r.vessel_z[SEA_BASE]);
        v.set_real(x.attach_dz, r.attach_z[T_CRAFT] - r.attach_z[SEA_BASE]);
        v.set_real(x.attach_dz_rate, r.attach_dz_rate);
        v.set_real(x.length, r.length);
        v.set_real(x.heading, r.heading);
        v.set_real(x.energy, r.energy);
        v.set_real(x.constraint_error, r.constraint_error);
    }

    fn check_state(&self) -> Result<(), String> {
        self.plant.as_ref().map_or(Ok(()), Plant::check_restored)
    }

    fn step(&mut self, v: &Values, _t: f64, h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
        let pl = self.plant.as_mut().ok_or_else(|| ModelError::error("not initialized"))?;
        let inp = inputs(v);
        // Bounded work: a step that would take more than MAX_WORK is refused (a huge h;
        // joint springs and dampers so stiff that the step shrinks to nothing; many wave
        // components, exact loads or a large radiation memory, which cost more per step).
        let internal = pl.internal_step(&inp);
        let n = h / internal;
        let per = pl.work_per_substep();
        if !(n * per <= MAX_WORK) {
            return Err(ModelError::error(format!(
                "a step of {h} s needs {n:.3e} internal steps of {internal:.3e} s at {per:.2} units of work each, more than the {MAX_WORK:.0e} \
                    one call may take: take communication steps of at most {:.3e} s, or make each internal step longer or cheaper (softer joint \
                    springs and dampers joint.*.k and joint.*.c, fewer wave.components, solver.waveLoads = 2)",
                MAX_WORK / per * internal
            )));
        }
        pl.step(h, &inp).map_err(|e| ModelError::error(format!("the plant diverged: {e}")))?;
        Ok(StepOutcome::Continue)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `cargo xtask model-descriptions` regenerates the committed file.
    #[test]
    fn committed_model_description_is_current() {
        fmi3_export::check_committed(
            ShipRampShip::info(),
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../modelDescription"),
        )
        .unwrap();
    }

    #[test]
    fn a_thrust_that_is_not_finite_or_out_of_range_is_refused_by_name() {
        use fmi2_export::fmi2_abi::fmi2Status;
        use fmi2_export::instance::Instance;
        use fmi2_export::log::{Logger, Sink};
        use std::sync::{Arc, Mutex};
        for name in ["tcraft.thrust.surge", "tcraft.thrust.sway", "tcraft.thrust.yaw"] {
            let vr = ShipRampShip::info().by_name(name).expect("a thrust input").vr;
            for (bad, why) in
                [(f64::NAN, "refused"), (f64::INFINITY, "refused"), (-1e12, "below its minimum")]
            {
                let lines = Arc::new(Mutex::new(Vec::new()));
                let to = Arc::clone(&lines);
                let sink: Sink = Box::new(move |_, _, m: &str| {
                    to.lock().expect("the log's lock").push(m.to_string())
                });
                let mut inst: Instance<ShipRampShip> =
                    Instance::new(Logger::with_sink(Some(sink), false, true), None);
                let before = inst.sim.values.clone();
                assert_eq!(inst.set(&[vr], &[bad], "fmi2SetReal"), fmi2Status::fmi2Error);
                let log = lines.lock().expect("the log's lock").clone();
                assert!(
                    log.iter().any(|l| l.contains(&format!("{name} = {bad}")) && l.contains(why)),
                    "{name} = {bad}: {log:?}"
                );
                assert!(inst.sim.values == before, "nothing of a refused call is applied");
            }
        }
    }

    #[test]
    fn interface_names_are_present() {
        let info = ShipRampShip::info();
        let mut names = vec![
            "jointCase",
            "wave.model",
            "wave.seed",
            "wave.Hs",
            "wave.Tp",
            "wave.gamma",
            "wave.components",
            "wave.saelid.realisation",
            "joint.rollAxis",
            "tcraft.viscous.zetaHeave",
            "seabase.viscous.quadratic.pitch",
            "seabase.length",
            "seabase.radius",
            "tcraft.length",
            "tcraft.radius",
            "ramp.width",
            "ramp.massPerLength",
            "ramp.initialLength",
            "heading.initial",
            "wave.amplitude",
            "wave.frequency",
            "cmd.rampLength",
            "cmd.heading",
            "fin.torque",
            "ramp.pitch",
            "ramp.roll",
            "ramp.yaw",
            "deltaHeave",
            "attach.sb.z",
            "attach.tc.z",
            "attach.dz",
            "attach.dzRate",
            "ramp.length",
            "heading",
            "wave.elevation.sb",
            "wave.elevation.tc",
            "energy",
            "constraintError",
            "tcraft.surge",
            "tcraft.sway",
            "tcraft.thrust.surge",
            "tcraft.thrust.sway",
            "tcraft.thrust.yaw",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        for (_, end) in ENDS {
            for axis in AXES {
                for s in ["", ".k", ".c", ".torque"] {
                    names.push(format!("joint.{end}.{axis}{s}"));
                }
            }
        }
        for v in ["seabase", "tcraft"] {
            for s in ["heave", "z", "roll", "pitch", "yaw", "heaveRate", "rollRate", "pitchRate"] {
                names.push(format!("{v}.{s}"));
            }
        }
        for n in names {
            assert!(info.by_name(&n).is_some(), "missing variable {n}");
        }
    }
}
