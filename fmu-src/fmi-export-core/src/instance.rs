//! One FMU instance: the safe implementation behind every `fmi2*` entry point. The FFI
//! module converts pointers to slices and calls these methods; nothing here is unsafe.

use crate::log::Logger;
use crate::model::{Ctx, Model, ModelError, StepOutcome};
use crate::state::CallState;
use crate::vars::{Causality, ModelInfo, Values, VarType, Variable};
use fmi2_abi::fmi2Status;
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::path::PathBuf;

/// The status every call returns.
pub type Status = fmi2Status;
const OK: Status = fmi2Status::fmi2OK;
const ERR: Status = fmi2Status::fmi2Error;

/// Everything that is saved and restored as FMU state: plain data, no pointers.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Sim<M: Model> {
    /// Where the instance is in the FMI 2.0 state machine.
    pub state: CallState,
    /// The current value of every variable.
    pub values: Values,
    /// The model's own state.
    pub model: M,
    /// The current time in seconds.
    pub time: f64,
    /// The start time fmi2SetupExperiment gave.
    pub start_time: f64,
    /// The stop time fmi2SetupExperiment gave, if any.
    pub stop_time: Option<f64>,
    /// The time of the first step of the current run of equal steps, their size and count,
    /// so that the clock is `origin + n·h` and does not drift.
    step_origin: f64,
    step_size: f64,
    step_count: u64,
    outputs_dirty: bool,
    /// The outputs computed on demand are older than the others (set where the others
    /// are computed, cleared where these are).
    #[serde(skip)]
    on_demand_dirty: bool,
    terminated: bool,
    last_successful_time: f64,
}

impl<M: Model> Sim<M> {
    fn fresh(info: &ModelInfo) -> Self {
        Sim {
            state: CallState::Instantiated,
            values: info.defaults.clone(),
            model: M::new(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            step_origin: 0.0,
            step_size: 0.0,
            step_count: 0,
            outputs_dirty: true,
            on_demand_dirty: false,
            terminated: false,
            last_successful_time: 0.0,
        }
    }
}

/// A saved FMU state, as handed out by fmi2GetFMUstate.
pub struct Snapshot<M: Model> {
    /// The state that fmi2GetFMUstate saves.
    pub sim: Sim<M>,
}

const MAGIC: &[u8; 8] = b"RCFMUST2";

/// Relative difference within which a communication step is the previous one.
pub const STEP_SNAP: f64 = 1e-12;

/// An instance of model `M`: its state, its logger and where its resources are.
pub struct Instance<M: Model> {
    /// The model's variable table.
    pub info: &'static ModelInfo,
    /// The importer's logger, with the categories switched on.
    pub logger: Logger,
    /// The unpacked FMU's resources folder, if the importer gave one.
    pub resources: Option<PathBuf>,
    /// The state that fmi2GetFMUstate saves.
    pub sim: Sim<M>,
    /// Keeps strings returned by fmi2GetString alive until the next call.
    pub string_out: Vec<CString>,
}

/// A value for a typed set call.
pub trait SetValue: Copy {
    /// The variable type the value is for.
    const TYPE: VarType;
    /// Converts and checks the value for `var`; `Err` is the log message.
    fn check(self, var: &Variable) -> Result<(), String>;
    /// Writes the (checked) value into its slot.
    fn store(self, values: &mut Values, slot: usize);
    /// The value as a Real, for the model's own check ([`Model::check_real`]).
    fn real(self) -> Option<f64> {
        None
    }
}

impl SetValue for f64 {
    const TYPE: VarType = VarType::Real;
    fn check(self, var: &Variable) -> Result<(), String> {
        if !self.is_finite() {
            return Err(format!("{} = {} refused: the value is not finite", var.name, self));
        }
        var.check_range(self)
    }
    fn store(self, values: &mut Values, slot: usize) {
        values.reals[slot] = self;
    }
    fn real(self) -> Option<f64> {
        Some(self)
    }
}

impl SetValue for i32 {
    const TYPE: VarType = VarType::Integer;
    fn check(self, var: &Variable) -> Result<(), String> {
        var.check_range(self as f64)
    }
    fn store(self, values: &mut Values, slot: usize) {
        values.ints[slot] = self;
    }
}

impl SetValue for bool {
    const TYPE: VarType = VarType::Boolean;
    fn check(self, _var: &Variable) -> Result<(), String> {
        Ok(())
    }
    fn store(self, values: &mut Values, slot: usize) {
        values.bools[slot] = self;
    }
}

impl<M: Model> Instance<M> {
    /// A new instance at its start values.
    pub fn new(logger: Logger, resources: Option<PathBuf>) -> Self {
        let info = M::info();
        Instance { info, logger, resources, sim: Sim::fresh(info), string_out: Vec::new() }
    }

    /// Where the instance is in the FMI 2.0 state machine.
    pub fn state(&self) -> CallState {
        self.sim.state
    }

    /// Logs an error and returns fmi2Error; the caller moves the instance to Error.
    pub fn fail(&self, msg: &str) -> Status {
        self.logger.error(msg);
        ERR
    }

    fn model_error(&mut self, what: &str, e: ModelError) -> Status {
        if e.fatal {
            self.logger.fatal(&format!("{what}: {}", e.message));
            fmi2Status::fmi2Fatal
        } else {
            self.fail(&format!("{what}: {}", e.message))
        }
    }

    /// `fmi2SetupExperiment`: checks and keeps the start and stop time.
    pub fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if !start.is_finite() {
            return self.fail(&format!("fmi2SetupExperiment: startTime = {start} is not finite"));
        }
        if let Some(stop) = stop {
            if !(stop >= start) {
                return self.fail(&format!(
                    "fmi2SetupExperiment: stopTime = {stop} is before startTime = {start}"
                ));
            }
        }
        if let Some(t) = tol {
            if !(t > 0.0) {
                return self
                    .fail(&format!("fmi2SetupExperiment: tolerance = {t} must be positive"));
            }
        }
        self.sim.start_time = start;
        self.sim.time = start;
        self.sim.stop_time = stop;
        OK
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        self.sim.state = CallState::InitializationMode;
        self.sim.outputs_dirty = true;
        OK
    }

    /// `fmi2ExitInitializationMode`: initializes the model and computes its outputs.
    pub fn exit_initialization_mode(&mut self) -> Status {
        let start = self.sim.start_time;
        let r = {
            let ctx = Ctx { resources: self.resources.as_deref(), logger: &self.logger };
            self.sim.model.initialize(&self.sim.values, start, &ctx)
        };
        if let Err(e) = r {
            return self.model_error("initialization failed", e);
        }
        let s = self.compute_outputs(|| "initialization".into());
        if s != OK {
            return s;
        }
        self.sim.time = start;
        self.sim.step_origin = start;
        self.sim.step_count = 0;
        self.sim.step_size = 0.0;
        self.sim.last_successful_time = start;
        self.sim.state = CallState::StepComplete;
        self.logger.event(&format!("initialized at t = {start}"));
        OK
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        self.sim.state = CallState::Terminated;
        OK
    }

    /// `fmi2Reset`: back to the start values.
    pub fn reset(&mut self) -> Status {
        self.sim = Sim::fresh(self.info);
        OK
    }

    /// Brings outputs up to date before a get. Before initialization (a get FMI 3.0 allows
    /// there) the values are the start values, and after an error those the failed call
    /// left (for debugging); nothing is computed in either.
    fn refresh(&mut self) -> Status {
        if !self.sim.outputs_dirty
            || matches!(self.sim.state, CallState::Instantiated | CallState::Error)
        {
            return OK;
        }
        if self.sim.state == CallState::InitializationMode {
            let start = self.sim.start_time;
            let r = {
                let ctx = Ctx { resources: self.resources.as_deref(), logger: &self.logger };
                self.sim.model.initialize(&self.sim.values, start, &ctx)
            };
            if let Err(e) = r {
                return self.model_error("computing initial outputs failed", e);
            }
        }
        self.compute_outputs(|| "computing the outputs".into())
    }

    /// Computes the outputs and checks that every Real the model computes (outputs,
    /// calculated parameters, locals) is finite: a NaN or infinity never leaves the FMU
    /// with fmi2OK, the call fails instead and the log names the variable.
    fn compute_outputs(&mut self, when: impl FnOnce() -> String) -> Status {
        self.sim.model.outputs(&mut self.sim.values);
        self.sim.outputs_dirty = false;
        self.sim.on_demand_dirty = !self.info.on_demand_reals.is_empty();
        let info: &'static ModelInfo = self.info;
        let reals = &self.sim.values.reals;
        let bad = info
            .computed_reals
            .iter()
            .map(|&i| &info.variables[i])
            .find(|v| !reals[v.slot].is_finite());
        match bad {
            Some(v) => {
                let x = self.sim.values.reals[v.slot];
                self.fail(&format!(
                    "{} at t = {}: {} = {x} is not finite",
                    when(),
                    self.sim.time,
                    v.name
                ))
            }
            None => OK,
        }
    }

    /// Checks that each value reference exists and has type `ty`; `Err` is the log
    /// message. After it, [`Instance::vars`] yields one variable per reference.
    fn check_refs(&self, vrs: &[u32], ty: VarType, func: &str) -> Result<(), String> {
        let info: &'static ModelInfo = self.info;
        for &vr in vrs {
            match info.variable(vr) {
                None => return Err(format!("{func}: unknown value reference {vr}")),
                Some(v) if v.ty != ty => {
                    return Err(format!(
                        "{func}: value reference {vr} is {} \"{}\", not {}",
                        v.ty.name(),
                        v.name,
                        ty.name()
                    ))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// The variables of references checked by [`Instance::check_refs`] (without a heap
    /// allocation per call).
    fn vars<'a>(&self, vrs: &'a [u32]) -> impl Iterator<Item = &'static Variable> + 'a {
        let info: &'static ModelInfo = self.info;
        vrs.iter().filter_map(move |&vr| info.variable(vr))
    }

    /// Checks the references and collects their variables (for the rarer calls).
    fn lookup(
        &self,
        vrs: &[u32],
        ty: VarType,
        func: &str,
    ) -> Result<Vec<&'static Variable>, String> {
        self.check_refs(vrs, ty, func)?;
        Ok(self.vars(vrs).collect())
    }

    /// Reads values of one type by value reference, checking each reference first.
    pub fn get<T>(
        &mut self,
        vrs: &[u32],
        out: &mut [T],
        ty: VarType,
        func: &str,
        read: impl Fn(&Values, usize) -> T,
    ) -> Status {
        if let Err(m) = self.check_refs(vrs, ty, func) {
            return self.fail(&m);
        }
        let s = self.refresh();
        if s != OK {
            return s;
        }
        // As `refresh`: nothing is computed before initialization or after an error.
        let computes = !matches!(self.sim.state, CallState::Instantiated | CallState::Error);
        if ty == VarType::Real
            && computes
            && self.sim.on_demand_dirty
            && self.vars(vrs).any(|v| v.on_demand)
        {
            self.sim.model.on_demand_outputs(&mut self.sim.values);
            self.sim.on_demand_dirty = false;
        }
        // Nothing that is not finite leaves the FMU with fmi2OK, in any state: after an
        // error the values are those the failed call left (for debugging), which may be.
        if ty == VarType::Real {
            let reals = &self.sim.values.reals;
            if let Some(v) = self.vars(vrs).find(|v| !reals[v.slot].is_finite()) {
                let x = reals[v.slot];
                return self.fail(&format!(
                    "{func}: {} = {x} is not finite at t = {}: no value is returned",
                    v.name, self.sim.time
                ));
            }
        }
        for (o, v) in out.iter_mut().zip(self.vars(vrs)) {
            *o = read(&self.sim.values, v.slot);
        }
        OK
    }

    /// Reads String values; the pointers stay valid until the next call.
    pub fn get_strings(&mut self, vrs: &[u32]) -> Result<Vec<*const std::os::raw::c_char>, Status> {
        let vars = match self.lookup(vrs, VarType::String, "fmi2GetString") {
            Ok(v) => v,
            Err(m) => return Err(self.fail(&m)),
        };
        let s = self.refresh();
        if s != OK {
            return Err(s);
        }
        self.string_out = vars
            .iter()
            .map(|v| {
                CString::new(self.sim.values.strings[v.slot].replace('\0', "")).unwrap_or_default()
            })
            .collect();
        Ok(self.string_out.iter().map(|c| c.as_ptr()).collect())
    }

    /// Checks causality/variability against the state, then every value; stores nothing
    /// unless all pass.
    fn check_settable<'v>(
        &self,
        vars: impl IntoIterator<Item = &'v Variable>,
        func: &str,
    ) -> Result<(), String> {
        let before_exit =
            matches!(self.sim.state, CallState::Instantiated | CallState::InitializationMode);
        let instantiated = self.sim.state == CallState::Instantiated;
        for v in vars {
            if !v.settable(before_exit, instantiated) {
                let why = match v.causality {
                    Causality::Parameter => {
                        "a fixed parameter can only be set before fmi2ExitInitializationMode"
                    }
                    Causality::Output | Causality::Local => "it is computed by the model",
                    Causality::CalculatedParameter => "it is a calculated parameter",
                    Causality::Independent => "it is the independent variable",
                    Causality::Input => "it cannot be set now",
                };
                let why = if v.variability == crate::vars::Variability::Constant {
                    "it is a constant"
                } else {
                    why
                };
                return Err(format!("{func}: cannot set \"{}\": {why}", v.name));
            }
        }
        Ok(())
    }

    /// Sets values of one type: every reference, state and value is checked before any is stored.
    pub fn set<T: SetValue>(&mut self, vrs: &[u32], vals: &[T], func: &str) -> Status {
        if let Err(m) = self.check_refs(vrs, T::TYPE, func) {
            return self.fail(&m);
        }
        if let Err(m) = self.check_settable(self.vars(vrs), func) {
            return self.fail(&m);
        }
        for (v, x) in self.vars(vrs).zip(vals) {
            let r = x.check(v).and_then(|()| x.real().map_or(Ok(()), |r| M::check_real(v, r)));
            if let Err(m) = r {
                return self.fail(&format!("{func}: {m}"));
            }
        }
        let info: &'static ModelInfo = self.info;
        for (v, x) in vrs.iter().filter_map(|&vr| info.variable(vr)).zip(vals) {
            x.store(&mut self.sim.values, v.slot);
        }
        self.sim.outputs_dirty = true;
        OK
    }

    /// Sets String values, checked as [`Instance::set`] checks.
    pub fn set_strings(&mut self, vrs: &[u32], vals: &[String]) -> Status {
        let vars = match self.lookup(vrs, VarType::String, "fmi2SetString") {
            Ok(v) => v,
            Err(m) => return self.fail(&m),
        };
        if let Err(m) = self.check_settable(vars.iter().copied(), "fmi2SetString") {
            return self.fail(&m);
        }
        for (v, x) in vars.iter().zip(vals) {
            self.sim.values.strings[v.slot] = x.clone();
        }
        self.sim.outputs_dirty = true;
        OK
    }

    /// `fmi2DoStep`: one communication step of the model.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if !(h > 0.0) || !h.is_finite() {
            return self.fail(&format!(
                "fmi2DoStep: communicationStepSize = {h} must be positive and finite"
            ));
        }
        let now = self.sim.time;
        let tol = 1e-9 * now.abs().max(1.0) + 1e-6 * h;
        if !t.is_finite() || (t - now).abs() > tol {
            return self.fail(&format!(
                "fmi2DoStep: currentCommunicationPoint = {t} does not match the FMU's time {now}"
            ));
        }
        if let Some(stop) = self.sim.stop_time {
            if now + h > stop + 1e-9 * stop.abs().max(1.0) + 1e-6 * h {
                return self.fail(&format!(
                    "fmi2DoStep: a step of {h} from {now} passes the stop time {stop}"
                ));
            }
        }
        // Masters pass h = t(n+1) − t(n), which differs from the nominal step by a few ULP
        // of t from step to step: such a step is taken as the previous one, so the model
        // sees one step size and the run does not depend on the last bits of h.
        let snap = STEP_SNAP * self.sim.step_size + 8.0 * f64::EPSILON * now.abs();
        let h = if self.sim.step_size > 0.0 && (h - self.sim.step_size).abs() <= snap {
            self.sim.step_size
        } else {
            h
        };
        let r = {
            let ctx = Ctx { resources: self.resources.as_deref(), logger: &self.logger };
            self.sim.model.step(&self.sim.values, now, h, &ctx)
        };
        match r {
            Ok(outcome) => {
                if h == self.sim.step_size {
                    self.sim.step_count += 1;
                } else {
                    self.sim.step_origin = now;
                    self.sim.step_size = h;
                    self.sim.step_count = 1;
                }
                self.sim.time = self.sim.step_origin + self.sim.step_count as f64 * h;
                self.sim.last_successful_time = self.sim.time;
                let s = self.compute_outputs(|| format!("fmi2DoStep from t = {now} with h = {h}"));
                if s != OK {
                    return s;
                }
                match outcome {
                    StepOutcome::Continue => OK,
                    StepOutcome::Terminate(why) => {
                        self.sim.terminated = true;
                        self.sim.state = CallState::StepFailed;
                        self.logger.log(
                            fmi2Status::fmi2Discard,
                            crate::log::CAT_WARNING,
                            &format!(
                                "the model ends the simulation at t = {}: {why}",
                                self.sim.time
                            ),
                        );
                        fmi2Status::fmi2Discard
                    }
                }
            }
            Err(e) => {
                self.model_error(&format!("fmi2DoStep from t = {now} with h = {h} failed"), e)
            }
        }
    }

    /// The time the last step reached.
    pub fn last_successful_time(&self) -> f64 {
        self.sim.last_successful_time
    }
    /// Whether the model ended the run.
    pub fn terminated_by_model(&self) -> bool {
        self.sim.terminated
    }

    /// A copy of the saved state (fmi2GetFMUstate).
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot { sim: self.sim.clone() }
    }

    /// Restores a saved state (fmi2SetFMUstate).
    pub fn restore(&mut self, snap: &Snapshot<M>) {
        self.sim = snap.sim.clone();
        self.sim.outputs_dirty = true;
    }

    /// Layout: magic, GUID length and GUID, the postcard body, and the CRC-32 of all that
    /// (4 bytes, little endian).
    pub fn serialize(&self, snap: &Snapshot<M>) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        out.extend_from_slice(MAGIC);
        let guid = self.info.guid.as_bytes();
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid);
        let body = postcard::to_stdvec(&snap.sim)
            .map_err(|e| format!("serializing the FMU state failed: {e}"))?;
        out.extend_from_slice(&body);
        let sum = crc32fast::hash(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        Ok(out)
    }

    /// Every value of a restored state through the setters' checks (finite, within the
    /// declared range), the call state it carries, and the model's own check.
    fn check_restored(&self, sim: &Sim<M>) -> Result<(), String> {
        // A state taken after an error carries the error state (FMI 2.0 and 3.0 allow
        // taking one there, for debugging); after fmi2Fatal none can be taken.
        if sim.state == CallState::Fatal {
            return Err(format!(
                "the state carries the call state {:?}, which no state can be taken in",
                sim.state
            ));
        }
        let times = [
            ("time", sim.time),
            ("start time", sim.start_time),
            ("last successful time", sim.last_successful_time),
        ];
        for (what, t) in times {
            if !t.is_finite() {
                return Err(format!("its {what} {t} is not finite"));
            }
        }
        for v in &self.info.variables {
            let r = match v.ty {
                VarType::Real => sim.values.reals[v.slot]
                    .check(v)
                    .and_then(|()| M::check_real(v, sim.values.reals[v.slot])),
                VarType::Integer => sim.values.ints[v.slot].check(v),
                _ => Ok(()),
            };
            // Computed values are checked when the outputs are next computed.
            if matches!(v.causality, Causality::Parameter | Causality::Input) {
                r?;
            }
        }
        sim.model.check_state()
    }

    /// A saved state from bytes, checked (checksum, then every value as a setter checks it).
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let bad = || {
            "fmi2DeSerializeFMUstate: the bytes are not a serialized state of this FMU".to_string()
        };
        if bytes.len() < 16 || &bytes[..8] != MAGIC {
            return Err(bad());
        }
        let (bytes, sum) = bytes.split_at(bytes.len() - 4);
        let mut stored = [0u8; 4];
        stored.copy_from_slice(sum);
        if crc32fast::hash(bytes) != u32::from_le_bytes(stored) {
            return Err("fmi2DeSerializeFMUstate: the bytes are damaged (checksum mismatch)".into());
        }
        let mut len = [0u8; 4];
        len.copy_from_slice(&bytes[8..12]);
        let n = u32::from_le_bytes(len) as usize;
        let guid = bytes.get(12..12 + n).ok_or_else(bad)?;
        if guid != self.info.guid.as_bytes() {
            return Err(format!(
                "fmi2DeSerializeFMUstate: the state was saved by a model with GUID {}, this one is {}",
                String::from_utf8_lossy(guid),
                self.info.guid
            ));
        }
        let sim: Sim<M> = postcard::from_bytes(&bytes[12 + n..])
            .map_err(|e| format!("fmi2DeSerializeFMUstate: {e}"))?;
        if sim.values.reals.len() != self.info.defaults.reals.len()
            || sim.values.ints.len() != self.info.defaults.ints.len()
            || sim.values.bools.len() != self.info.defaults.bools.len()
            || sim.values.strings.len() != self.info.defaults.strings.len()
        {
            return Err(bad());
        }
        self.check_restored(&sim).map_err(|e| format!("fmi2DeSerializeFMUstate: refused: {e}"))?;
        Ok(Snapshot { sim })
    }
}
