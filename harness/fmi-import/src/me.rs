//! FMI 2.0 Model Exchange: an FMU's equations integrated by the master, wrapped as a
//! co-simulation [`Slave`] so that it steps between communication points like any other
//! instance (inputs held over each step, as fmpy and OMSimulator hold them).
//!
//! The loop follows fmpy's `simulateME`, so that results agree with fmpy's to the solver's
//! tolerance:
//! - after `fmi2ExitInitializationMode`, the event iteration (`fmi2NewDiscreteStates` until
//!   no new discrete states are needed) and `fmi2EnterContinuousTimeMode`;
//! - within a step, the solver integrates to the step's end or to the next time event,
//!   whichever comes first, and stops early at a state event (a zero crossing of an event
//!   indicator, located by CVODE's root finding to its tolerance); then
//!   `fmi2CompletedIntegratorStep` (unless the FMU says it is not needed), and at a time,
//!   state or step event `fmi2EnterEventMode`, the event iteration,
//!   `fmi2EnterContinuousTimeMode` and a restart of the solver from the states the FMU
//!   then has;
//! - `terminateSimulation` ends the run as a co-simulation FMU's `fmi2Discard` with
//!   terminated does.
//!
//! Solvers: CVODE's BDF (stiff models; a dense Newton solver with a difference-quotient
//! Jacobian), relative tolerance from the experiment (the DefaultExperiment's, else 1e-5,
//! as fmpy), absolute tolerances the relative one times each state's nominal, a maximum step
//! of a fiftieth of the run, at most [`MAX_SOLVER_STEPS`] steps per communication step; or
//! the explicit Euler method with one step per communication step (fmpy's `solver="Euler"`),
//! state events then found at the end of the step where an indicator changed sign. A model
//! without continuous states integrates a dummy state, so that CVODE still finds its state
//! events in time.

use crate::error::{Error, Result};
use crate::fmi::{Instance, Library, Slave, StepResult};
use fmi2_abi::{fmi2Boolean, fmi2Component, fmi2Status, fmi2Type};
use std::os::raw::c_int;

type Status = c_int;

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Default)]
struct EventInfo {
    new_discrete_states_needed: fmi2Boolean,
    terminate_simulation: fmi2Boolean,
    nominals_changed: fmi2Boolean,
    values_changed: fmi2Boolean,
    next_event_time_defined: fmi2Boolean,
    next_event_time: f64,
}

/// The event functions, whose signatures differ between the versions.
#[derive(Clone, Copy)]
enum Events {
    Two {
        new_discrete_states: unsafe extern "C" fn(fmi2Component, *mut EventInfo) -> Status,
        completed_integrator_step: unsafe extern "C" fn(
            fmi2Component,
            fmi2Boolean,
            *mut fmi2Boolean,
            *mut fmi2Boolean,
        ) -> Status,
    },
    Three {
        update_discrete_states: unsafe extern "C" fn(
            fmi2Component,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut f64,
        ) -> Status,
        completed_integrator_step:
            unsafe extern "C" fn(fmi2Component, bool, *mut bool, *mut bool) -> Status,
    },
}

/// The Model Exchange functions of an FMI 2.0 or FMI 3.0 binary (the same signatures but
/// for the event iteration and the completed step).
#[derive(Clone, Copy)]
pub(crate) struct MeFunctions {
    enter_event_mode: unsafe extern "C" fn(fmi2Component) -> Status,
    enter_continuous_time_mode: unsafe extern "C" fn(fmi2Component) -> Status,
    set_time: unsafe extern "C" fn(fmi2Component, f64) -> Status,
    set_continuous_states: unsafe extern "C" fn(fmi2Component, *const f64, usize) -> Status,
    get_derivatives: unsafe extern "C" fn(fmi2Component, *mut f64, usize) -> Status,
    get_event_indicators: unsafe extern "C" fn(fmi2Component, *mut f64, usize) -> Status,
    get_continuous_states: unsafe extern "C" fn(fmi2Component, *mut f64, usize) -> Status,
    get_nominals: unsafe extern "C" fn(fmi2Component, *mut f64, usize) -> Status,
    events: Events,
}

macro_rules! me_sym {
    ($lib:expr, $name:literal) => {{
        // SAFETY: looked up by its FMI name and read as the standard's headers declare it.
        let s: libloading::Symbol<'_, _> =
            unsafe { $lib.get(concat!($name, "\0").as_bytes()) }.ok()?;
        *s
    }};
}

impl MeFunctions {
    /// FMI 2.0's functions, if the binary exports every one of them.
    pub(crate) fn load(lib: &libloading::Library) -> Option<Self> {
        Some(MeFunctions {
            enter_event_mode: me_sym!(lib, "fmi2EnterEventMode"),
            enter_continuous_time_mode: me_sym!(lib, "fmi2EnterContinuousTimeMode"),
            set_time: me_sym!(lib, "fmi2SetTime"),
            set_continuous_states: me_sym!(lib, "fmi2SetContinuousStates"),
            get_derivatives: me_sym!(lib, "fmi2GetDerivatives"),
            get_event_indicators: me_sym!(lib, "fmi2GetEventIndicators"),
            get_continuous_states: me_sym!(lib, "fmi2GetContinuousStates"),
            get_nominals: me_sym!(lib, "fmi2GetNominalsOfContinuousStates"),
            events: Events::Two {
                new_discrete_states: me_sym!(lib, "fmi2NewDiscreteStates"),
                completed_integrator_step: me_sym!(lib, "fmi2CompletedIntegratorStep"),
            },
        })
    }

    /// FMI 3.0's functions, if the binary exports every one of them.
    pub(crate) fn load3(lib: &libloading::Library) -> Option<Self> {
        Some(MeFunctions {
            enter_event_mode: me_sym!(lib, "fmi3EnterEventMode"),
            enter_continuous_time_mode: me_sym!(lib, "fmi3EnterContinuousTimeMode"),
            set_time: me_sym!(lib, "fmi3SetTime"),
            set_continuous_states: me_sym!(lib, "fmi3SetContinuousStates"),
            get_derivatives: me_sym!(lib, "fmi3GetContinuousStateDerivatives"),
            get_event_indicators: me_sym!(lib, "fmi3GetEventIndicators"),
            get_continuous_states: me_sym!(lib, "fmi3GetContinuousStates"),
            get_nominals: me_sym!(lib, "fmi3GetNominalsOfContinuousStates"),
            events: Events::Three {
                update_discrete_states: me_sym!(lib, "fmi3UpdateDiscreteStates"),
                completed_integrator_step: me_sym!(lib, "fmi3CompletedIntegratorStep"),
            },
        })
    }

    /// The function names of this version, for messages.
    fn name(&self, two: &'static str, three: &'static str) -> &'static str {
        match self.events {
            Events::Two { .. } => two,
            Events::Three { .. } => three,
        }
    }

    /// One pass of the event iteration: (status, discrete states need an update,
    /// terminate, the next event time).
    fn update(&self, c: fmi2Component) -> (Status, bool, bool, Option<f64>) {
        // SAFETY: a live component and valid pointers.
        unsafe {
            match self.events {
                Events::Two { new_discrete_states, .. } => {
                    let mut e = EventInfo::default();
                    let s = new_discrete_states(c, &mut e);
                    let next = (e.next_event_time_defined != 0).then_some(e.next_event_time);
                    (s, e.new_discrete_states_needed != 0, e.terminate_simulation != 0, next)
                }
                Events::Three { update_discrete_states, .. } => {
                    let (mut more, mut stop, mut nominals, mut values, mut defined) =
                        (false, false, false, false, false);
                    let mut next = 0.0;
                    let s = update_discrete_states(
                        c,
                        &mut more,
                        &mut stop,
                        &mut nominals,
                        &mut values,
                        &mut defined,
                        &mut next,
                    );
                    (s, more, stop, defined.then_some(next))
                }
            }
        }
    }

    /// `CompletedIntegratorStep`: (status, enter event mode, terminate).
    fn completed(&self, c: fmi2Component) -> (Status, bool, bool) {
        // SAFETY: a live component and valid pointers.
        unsafe {
            match self.events {
                Events::Two { completed_integrator_step, .. } => {
                    let (mut enter, mut stop) = (0, 0);
                    let s = completed_integrator_step(c, 1, &mut enter, &mut stop);
                    (s, enter != 0, stop != 0)
                }
                Events::Three { completed_integrator_step, .. } => {
                    let (mut enter, mut stop) = (false, false);
                    let s = completed_integrator_step(c, true, &mut enter, &mut stop);
                    (s, enter, stop)
                }
            }
        }
    }
}

/// What the Model Exchange loop needs of the instance it wraps, beside the common calls:
/// its component, its status check (with what the FMU logged) and its clock.
pub(crate) trait MeCore: Slave + Send {
    /// The FMU's instance pointer.
    fn component(&self) -> fmi2Component;
    /// The result of a call that returned `status`.
    fn checked(&self, function: &'static str, status: Status) -> Result<()>;
    /// Sets the time messages name.
    fn set_clock(&mut self, t: f64);
}

impl MeCore for Instance<'_> {
    fn component(&self) -> fmi2Component {
        self.c
    }
    fn checked(&self, function: &'static str, status: Status) -> Result<()> {
        self.check(function, status).map(|_| ())
    }
    fn set_clock(&mut self, t: f64) {
        self.time = t;
    }
}

impl MeCore for crate::fmi3::Instance3<'_> {
    fn component(&self) -> fmi2Component {
        self.c
    }
    fn checked(&self, function: &'static str, status: Status) -> Result<()> {
        self.check(function, status).map(|_| ())
    }
    fn set_clock(&mut self, t: f64) {
        self.time = t;
    }
}

/// The solver of a Model Exchange instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// SUNDIALS' CVODE, BDF with root finding (where rampsim is built with it).
    Cvode,
    /// Explicit Euler, one step per communication step.
    Euler,
}

impl Solver {
    /// Reads `cvode` or `euler`.
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim().to_ascii_lowercase().as_str() {
            "cvode" => Some(Solver::Cvode),
            "euler" => Some(Solver::Euler),
            _ => None,
        }
    }

    /// Whether this build has CVODE.
    pub fn cvode_built() -> bool {
        cfg!(cvode)
    }

    /// CVODE where this build has it, else Euler.
    pub fn default_solver() -> Self {
        if Self::cvode_built() {
            Solver::Cvode
        } else {
            Solver::Euler
        }
    }
}

/// The most solver steps one communication step may take.
pub const MAX_SOLVER_STEPS: i64 = 100_000;
/// The most events one communication step may hold.
pub const MAX_EVENTS_PER_STEP: usize = 10_000;
/// The most passes of one event iteration.
pub const MAX_EVENT_ITERATIONS: usize = 1_000;
/// The relative tolerance without one from the experiment (fmpy's).
pub const DEFAULT_TOLERANCE: f64 = 1e-5;

/// Two times that are the same point (fmpy's `isclose`, to 1e-10 relative).
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-10 * (1.0 + a.abs().max(b.abs()))
}

/// What the solver's callbacks call: the FMU's component and functions, and the first
/// call that failed (reported when the solver returns).
struct Model {
    c: fmi2Component,
    f: MeFunctions,
    nx: usize,
    nz: usize,
    failed: Option<(&'static str, Status)>,
}

impl Model {
    fn ok(&mut self, function: &'static str, s: Status) -> bool {
        if s > fmi2Status::fmi2Warning as Status {
            self.failed.get_or_insert((function, s));
            false
        } else {
            true
        }
    }

    /// Sets t and x (none for a dummy state) and reads the derivatives into `dx`.
    fn derivatives(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> bool {
        // SAFETY: a live component; the slices hold nx values.
        unsafe {
            let s = (self.f.set_time)(self.c, t);
            if !self.ok("fmi2SetTime", s) {
                return false;
            }
            if self.nx == 0 {
                dx.iter_mut().for_each(|d| *d = 0.0);
                return true;
            }
            let s = (self.f.set_continuous_states)(self.c, x.as_ptr(), self.nx);
            if !self.ok("fmi2SetContinuousStates", s) {
                return false;
            }
            let s = (self.f.get_derivatives)(self.c, dx.as_mut_ptr(), self.nx);
            self.ok("fmi2GetDerivatives", s) && dx.iter().all(|d| d.is_finite())
        }
    }

    /// Sets t and x and reads the event indicators into `z`.
    fn indicators(&mut self, t: f64, x: &[f64], z: &mut [f64]) -> bool {
        // SAFETY: as for `derivatives`.
        unsafe {
            let s = (self.f.set_time)(self.c, t);
            if !self.ok("fmi2SetTime", s) {
                return false;
            }
            if self.nx > 0 {
                let s = (self.f.set_continuous_states)(self.c, x.as_ptr(), self.nx);
                if !self.ok("fmi2SetContinuousStates", s) {
                    return false;
                }
            }
            let s = (self.f.get_event_indicators)(self.c, z.as_mut_ptr(), self.nz);
            self.ok("fmi2GetEventIndicators", s)
        }
    }
}

#[cfg(cvode)]
mod integrator {
    use super::Model;
    use crate::cvode::*;
    use std::os::raw::{c_int, c_void};

    /// CVODE's memory and vectors for one instance.
    pub(super) struct Cvode {
        ctx: SunContext,
        mem: *mut c_void,
        y: NVector,
        atol: NVector,
        a: SunMatrix,
        ls: SunLinearSolver,
        n: usize,
        pub(super) message: std::sync::Mutex<String>,
        /// Steps and evaluations before the last restart (a restart sets CVODE's to 0).
        before: (i64, i64),
    }

    unsafe extern "C" fn rhs(t: f64, y: NVector, ydot: NVector, data: *mut c_void) -> c_int {
        // SAFETY: data is the Model the caller passed for this call; the vectors hold
        // n values (n = nx, or 1 for the dummy state).
        let m = unsafe { &mut *(data as *mut Model) };
        let n = m.nx.max(1);
        let (x, dx) = unsafe {
            (
                std::slice::from_raw_parts(N_VGetArrayPointer(y), n),
                std::slice::from_raw_parts_mut(N_VGetArrayPointer(ydot), n),
            )
        };
        if m.derivatives(t, x, dx) {
            0
        } else {
            -1
        }
    }

    unsafe extern "C" fn roots(t: f64, y: NVector, g: *mut f64, data: *mut c_void) -> c_int {
        // SAFETY: as for `rhs`; g holds nz values.
        let m = unsafe { &mut *(data as *mut Model) };
        let n = m.nx.max(1);
        let (x, z) = unsafe {
            (
                std::slice::from_raw_parts(N_VGetArrayPointer(y), n),
                std::slice::from_raw_parts_mut(g, m.nz),
            )
        };
        if m.indicators(t, x, z) {
            0
        } else {
            -1
        }
    }

    unsafe extern "C" fn on_error(
        code: c_int,
        module: *const std::os::raw::c_char,
        function: *const std::os::raw::c_char,
        msg: *const std::os::raw::c_char,
        data: *mut c_void,
    ) {
        // SAFETY: data is the Cvode whose memory reports; the strings live for the call.
        let me = unsafe { &*(data as *const Cvode) };
        let text = |p| unsafe { crate::fmi::c_text(p) };
        if let Ok(mut m) = me.message.lock() {
            *m = format!("{} in {}.{} (code {code})", text(msg), text(module), text(function));
        }
    }

    fn check(what: &str, code: c_int) -> crate::Result<()> {
        if code < 0 {
            Err(crate::Error::Library(format!("CVODE: {what} failed (code {code})")))
        } else {
            Ok(())
        }
    }

    impl Cvode {
        /// A BDF integrator of `x` from `t0`, with `nz` root functions.
        pub(super) fn new(
            t0: f64,
            x: &[f64],
            atol: &[f64],
            rtol: f64,
            nz: usize,
            max_step: Option<f64>,
            max_steps: i64,
        ) -> crate::Result<Box<Self>> {
            let n = x.len();
            let mut ctx: SunContext = std::ptr::null_mut();
            // SAFETY: plain SUNDIALS calls; every object is freed in Drop.
            unsafe {
                check("SUNContext_Create", SUNContext_Create(std::ptr::null_mut(), &mut ctx))?;
                let y = N_VNew_Serial(n as i64, ctx);
                let av = N_VNew_Serial(n as i64, ctx);
                std::slice::from_raw_parts_mut(N_VGetArrayPointer(y), n).copy_from_slice(x);
                std::slice::from_raw_parts_mut(N_VGetArrayPointer(av), n).copy_from_slice(atol);
                let a = SUNDenseMatrix(n as i64, n as i64, ctx);
                let ls = SUNLinSol_Dense(y, a, ctx);
                let mem = CVodeCreate(CV_BDF, ctx);
                let me = Box::new(Cvode {
                    ctx,
                    mem,
                    y,
                    atol: av,
                    a,
                    ls,
                    n,
                    message: std::sync::Mutex::new(String::new()),
                    before: (0, 0),
                });
                if mem.is_null() || y.is_null() || a.is_null() || ls.is_null() {
                    return Err(crate::Error::Library("CVODE: out of memory".into()));
                }
                check("CVodeInit", CVodeInit(mem, rhs, t0, y))?;
                check("CVodeSVtolerances", CVodeSVtolerances(mem, rtol, av))?;
                check("CVodeSetLinearSolver", CVodeSetLinearSolver(mem, ls, a))?;
                if nz > 0 {
                    check("CVodeRootInit", CVodeRootInit(mem, nz as c_int, roots))?;
                    check("CVodeSetNoInactiveRootWarn", CVodeSetNoInactiveRootWarn(mem))?;
                }
                if let Some(h) = max_step.filter(|h| *h > 0.0 && h.is_finite()) {
                    check("CVodeSetMaxStep", CVodeSetMaxStep(mem, h))?;
                }
                check("CVodeSetMaxNumSteps", CVodeSetMaxNumSteps(mem, max_steps as _))?;
                let data = &*me as *const Cvode as *mut c_void;
                check("CVodeSetErrHandlerFn", CVodeSetErrHandlerFn(mem, on_error, data))?;
                Ok(me)
            }
        }

        /// Integrates to `tout` (not past it); returns the time reached, whether a root
        /// stopped it there, and the states in `x`. `model` is what the callbacks call.
        pub(super) fn step(
            &mut self,
            model: &mut Model,
            tout: f64,
            x: &mut [f64],
        ) -> Result<(f64, bool), String> {
            let mut t = 0.0;
            // SAFETY: the memory is live; the model outlives the call, and only the
            // callbacks touch it meanwhile.
            let code = unsafe {
                CVodeSetUserData(self.mem, model as *mut Model as *mut c_void);
                CVodeSetStopTime(self.mem, tout);
                CVode(self.mem, tout, self.y, &mut t, CV_NORMAL)
            };
            // SAFETY: y holds n values.
            x.copy_from_slice(unsafe {
                std::slice::from_raw_parts(N_VGetArrayPointer(self.y), self.n)
            });
            if code < 0 {
                let why = self.message.lock().map(|m| m.clone()).unwrap_or_default();
                return Err(format!("CVODE failed at t = {t} (code {code}): {why}"));
            }
            Ok((t, code == CV_ROOT_RETURN))
        }

        /// Restarts from `x` at `t` (after an event).
        pub(super) fn reset(&mut self, t: f64, x: &[f64], atol: &[f64]) -> crate::Result<()> {
            self.before = self.stats();
            // SAFETY: the vectors hold n values.
            unsafe {
                std::slice::from_raw_parts_mut(N_VGetArrayPointer(self.y), self.n)
                    .copy_from_slice(x);
                std::slice::from_raw_parts_mut(N_VGetArrayPointer(self.atol), self.n)
                    .copy_from_slice(atol);
                check("CVodeReInit", CVodeReInit(self.mem, t, self.y))
            }
        }

        /// Steps taken and right-hand-side evaluations so far.
        pub(super) fn stats(&self) -> (i64, i64) {
            let (mut s, mut f) = (0, 0);
            // SAFETY: the memory is live.
            unsafe {
                CVodeGetNumSteps(self.mem, &mut s);
                CVodeGetNumRhsEvals(self.mem, &mut f);
            }
            (self.before.0 + s, self.before.1 + f)
        }
    }

    impl Drop for Cvode {
        fn drop(&mut self) {
            // SAFETY: each object was made in `new` and is freed once.
            unsafe {
                CVodeFree(&mut self.mem);
                SUNLinSolFree(self.ls);
                SUNMatDestroy(self.a);
                N_VDestroy(self.y);
                N_VDestroy(self.atol);
                SUNContext_Free(&mut self.ctx);
            }
        }
    }
}

/// One Model Exchange instance behind the co-simulation interface.
pub struct MeInstance<'lib> {
    inst: Box<dyn MeCore + 'lib>,
    model: Model,
    solver: Solver,
    #[cfg(cvode)]
    cvode: Option<Box<integrator::Cvode>>,
    x: Vec<f64>,
    dx: Vec<f64>,
    z: Vec<f64>,
    /// The indicators at the start of an Euler step.
    z_before: Vec<f64>,
    atol: Vec<f64>,
    time: f64,
    start: f64,
    stop: Option<f64>,
    rtol: f64,
    next_event: Option<f64>,
    completed_needed: bool,
    events: u64,
    euler_steps: u64,
}

// SAFETY: as for the instance it wraps: calls are never concurrent (`&mut self`).
unsafe impl Send for MeInstance<'_> {}

impl<'lib> MeInstance<'lib> {
    /// The FMI 2.0 instance of `md`, `fmi2Instantiate(fmi2ModelExchange)`, integrated by
    /// `solver`.
    pub fn new(
        lib: &'lib Library,
        md: &crate::md::ModelDescription,
        name: &str,
        resource_uri: &str,
        echo_info: bool,
        solver: Solver,
    ) -> Result<Self> {
        let Some(f) = lib.me else {
            return Err(Error::Library(format!(
                "instance \"{name}\": the binary does not export the FMI 2.0 Model Exchange functions (fmi2GetDerivatives, fmi2NewDiscreteStates, ...)"
            )));
        };
        Self::check_solver(name, solver)?;
        let inst = Instance::of_type(
            lib,
            name,
            &md.guid,
            resource_uri,
            echo_info,
            fmi2Type::fmi2ModelExchange,
        )?;
        Self::around(Box::new(inst), f, md, solver)
    }

    /// The FMI 3.0 instance of `md`, `fmi3InstantiateModelExchange`, integrated by `solver`.
    pub fn new3(
        lib: &'lib crate::fmi3::Library3,
        types: &'lib crate::fmi3::TypeMap,
        md: &crate::md::ModelDescription,
        name: &str,
        resource_dir: &std::path::Path,
        echo_info: bool,
        solver: Solver,
    ) -> Result<Self> {
        let Some((_, f)) = lib.me else {
            return Err(Error::Library(format!(
                "instance \"{name}\": the binary does not export the FMI 3.0 Model Exchange functions (fmi3InstantiateModelExchange, fmi3GetContinuousStateDerivatives, ...)"
            )));
        };
        Self::check_solver(name, solver)?;
        let inst =
            crate::fmi3::Instance3::new_me(lib, types, name, &md.guid, resource_dir, echo_info)?;
        Self::around(Box::new(inst), f, md, solver)
    }

    fn check_solver(name: &str, solver: Solver) -> Result<()> {
        if solver == Solver::Cvode && !Solver::cvode_built() {
            return Err(Error::Library(format!(
                "instance \"{name}\": this rampsim was built without CVODE (install libsundials-dev and rebuild), or choose the Euler solver"
            )));
        }
        Ok(())
    }

    /// The loop around an instance of `md` with `nx` continuous states (its derivatives)
    /// and `nz` event indicators.
    fn around(
        inst: Box<dyn MeCore + 'lib>,
        f: MeFunctions,
        md: &crate::md::ModelDescription,
        solver: Solver,
    ) -> Result<Self> {
        let me = md.model_exchange.as_ref();
        let nx = md.model_structure.derivatives.as_ref().map_or(0, |d| d.unknowns.len());
        let nz = md.number_of_event_indicators.unwrap_or(0) as usize;
        const MAX: usize = 1 << 20;
        if nx > MAX || nz > MAX {
            return Err(Error::Library(format!(
                "instance \"{}\": {nx} states and {nz} event indicators: more than {MAX}",
                inst.name()
            )));
        }
        let c = inst.component();
        Ok(MeInstance {
            inst,
            model: Model { c, f, nx, nz, failed: None },
            solver,
            #[cfg(cvode)]
            cvode: None,
            x: vec![0.0; nx.max(1)],
            dx: vec![0.0; nx.max(1)],
            z: vec![0.0; nz],
            z_before: vec![0.0; nz],
            atol: vec![1.0; nx.max(1)],
            time: 0.0,
            start: 0.0,
            stop: None,
            rtol: DEFAULT_TOLERANCE,
            next_event: None,
            completed_needed: !me.is_some_and(|m| m.completed_integrator_step_not_needed),
            events: 0,
            euler_steps: 0,
        })
    }

    /// The error of the callback call that failed, with what the FMU logged.
    fn model_error(&mut self, otherwise: String) -> Error {
        match self.model.failed.take() {
            Some((function, status)) => match self.inst.checked(function, status) {
                Err(e) => e,
                Ok(_) => Error::Library(otherwise),
            },
            None => Error::Library(format!("instance \"{}\": {otherwise}", self.inst.name())),
        }
    }

    fn call(&mut self, function: &'static str, s: Status) -> Result<()> {
        self.inst.checked(function, s)
    }

    /// The event iteration: `fmi2NewDiscreteStates` until no new discrete states are
    /// needed; returns whether the FMU asks to terminate.
    fn event_iteration(&mut self) -> Result<bool> {
        for _ in 0..MAX_EVENT_ITERATIONS {
            let (s, more, terminate, next) = self.model.f.update(self.model.c);
            self.call(self.model.f.name("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"), s)?;
            self.next_event = next;
            if terminate {
                return Ok(true);
            }
            if !more {
                return Ok(false);
            }
        }
        Err(Error::Library(format!(
            "instance \"{}\": the event iteration at t = {} did not settle in {MAX_EVENT_ITERATIONS} passes",
            self.inst.name(), self.time
        )))
    }

    /// Reads the states (and their nominals, for the absolute tolerances) after
    /// initialization or an event.
    fn read_states(&mut self) -> Result<()> {
        let nx = self.model.nx;
        if nx == 0 {
            self.x[0] = 1.0;
            self.atol[0] = self.rtol;
            return Ok(());
        }
        // SAFETY: the vectors hold nx values.
        let s =
            unsafe { (self.model.f.get_continuous_states)(self.model.c, self.x.as_mut_ptr(), nx) };
        self.call("fmi2GetContinuousStates", s)?;
        let s = unsafe { (self.model.f.get_nominals)(self.model.c, self.atol.as_mut_ptr(), nx) };
        self.call("fmi2GetNominalsOfContinuousStates", s)?;
        for a in &mut self.atol {
            *a = if a.is_finite() && *a > 0.0 { *a * self.rtol } else { self.rtol };
        }
        if let Some(k) = self.x.iter().position(|v| !v.is_finite()) {
            return Err(Error::Library(format!(
                "instance \"{}\": continuous state {k} is {} at t = {}",
                self.inst.name(),
                self.x[k],
                self.time
            )));
        }
        Ok(())
    }

    /// Starts (or restarts) the solver from the current states.
    fn restart(&mut self) -> Result<()> {
        self.read_states()?;
        #[cfg(cvode)]
        if self.solver == Solver::Cvode {
            match self.cvode.as_mut() {
                Some(c) => c.reset(self.time, &self.x, &self.atol)?,
                None => {
                    let max_step = self.stop.map(|s| (s - self.start) / 50.0);
                    self.cvode = Some(integrator::Cvode::new(
                        self.time,
                        &self.x,
                        &self.atol,
                        self.rtol,
                        self.model.nz,
                        max_step,
                        MAX_SOLVER_STEPS,
                    )?);
                }
            }
        }
        Ok(())
    }

    /// Integrates from the current time to `tout`: the time reached and whether a state
    /// event stopped it there. The states are set in the FMU at that time.
    fn integrate(&mut self, tout: f64) -> Result<(f64, bool)> {
        let (t, root) = match self.solver {
            #[cfg(cvode)]
            Solver::Cvode => {
                let c = self.cvode.as_mut().expect("started at initialization");
                match c.step(&mut self.model, tout, &mut self.x) {
                    Ok(r) => r,
                    Err(why) => return Err(self.model_error(why)),
                }
            }
            #[cfg(not(cvode))]
            Solver::Cvode => unreachable!("refused when instantiated"),
            Solver::Euler => {
                // One explicit step; a state event where an indicator changed sign.
                // The indicators at the step's start become the reference for sign changes.
                std::mem::swap(&mut self.z, &mut self.z_before);
                let t0 = self.time;
                let n = self.model.nx;
                if !self.model.derivatives(t0, &self.x[..n.max(1)], &mut self.dx) {
                    return Err(self.model_error("fmi2GetDerivatives failed".into()));
                }
                for (x, d) in self.x.iter_mut().zip(&self.dx).take(n) {
                    *x += (tout - t0) * d;
                }
                if !self.model.indicators(tout, &self.x[..n.max(1)], &mut self.z) {
                    return Err(self.model_error("fmi2GetEventIndicators failed".into()));
                }
                self.euler_steps += 1;
                let crossed =
                    self.z_before.iter().zip(&self.z).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
                (tout, crossed)
            }
        };
        // The FMU at the point reached.
        let c = self.model.c;
        // SAFETY: a live component; x holds nx values.
        let s = unsafe { (self.model.f.set_time)(c, t) };
        self.call("fmi2SetTime", s)?;
        if self.model.nx > 0 {
            let s =
                unsafe { (self.model.f.set_continuous_states)(c, self.x.as_ptr(), self.model.nx) };
            self.call("fmi2SetContinuousStates", s)?;
        }
        Ok((t, root))
    }

    /// The event indicators now: the Euler solver's reference for sign changes (CVODE
    /// evaluates them itself).
    fn read_indicators(&mut self) -> Result<()> {
        if self.model.nz == 0 || self.solver != Solver::Euler {
            return Ok(());
        }
        // SAFETY: z holds nz values.
        let s = unsafe {
            (self.model.f.get_event_indicators)(self.model.c, self.z.as_mut_ptr(), self.model.nz)
        };
        self.call("fmi2GetEventIndicators", s)
    }

    /// Solver statistics: steps, right-hand-side evaluations, events.
    pub fn statistics(&self) -> String {
        match self.solver {
            #[cfg(cvode)]
            Solver::Cvode => {
                let (s, f) = self.cvode.as_ref().map_or((0, 0), |c| c.stats());
                format!(
                    "CVODE (BDF, rtol {}): {s} steps, {f} right-hand-side evaluations, {} events",
                    self.rtol, self.events
                )
            }
            _ => format!("Euler: {} steps, {} events", self.euler_steps, self.events),
        }
    }

    /// The event mode at `self.time`: returns whether the FMU asks to terminate.
    fn handle_event(&mut self) -> Result<bool> {
        // SAFETY: a live component.
        let s = unsafe { (self.model.f.enter_event_mode)(self.model.c) };
        self.call("fmi2EnterEventMode", s)?;
        if self.event_iteration()? {
            return Ok(true);
        }
        let s = unsafe { (self.model.f.enter_continuous_time_mode)(self.model.c) };
        self.call("fmi2EnterContinuousTimeMode", s)?;
        self.events += 1;
        self.restart()?;
        self.read_indicators()?;
        Ok(false)
    }
}

impl Slave for MeInstance<'_> {
    fn name(&self) -> &str {
        self.inst.name()
    }
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.start = start;
        self.time = start;
        self.stop = stop;
        if let Some(t) = tolerance {
            self.rtol = t;
        }
        // As fmpy: the tolerance is the master's solver's, not passed to the FMU.
        self.inst.setup_experiment(None, start, stop)
    }
    fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        self.inst.set_debug_logging(on)
    }
    fn enter_initialization_mode(&mut self) -> Result<()> {
        self.inst.enter_initialization_mode()
    }
    fn exit_initialization_mode(&mut self) -> Result<()> {
        self.inst.exit_initialization_mode()?;
        if self.event_iteration()? {
            return Err(Error::Library(format!(
                "instance \"{}\": the FMU asked to terminate in its initial event iteration",
                self.inst.name()
            )));
        }
        // SAFETY: a live component.
        let s = unsafe { (self.model.f.enter_continuous_time_mode)(self.model.c) };
        self.call("fmi2EnterContinuousTimeMode", s)?;
        self.restart()?;
        self.read_indicators()
    }
    fn terminate(&mut self) -> Result<()> {
        self.inst.terminate()
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        self.inst.get_real(vr, out)
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<()> {
        self.inst.set_real(vr, v)
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i128]) -> Result<()> {
        self.inst.get_integer(vr, out)
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i128]) -> Result<()> {
        self.inst.set_integer(vr, v)
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()> {
        self.inst.get_boolean(vr, out)
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()> {
        self.inst.set_boolean(vr, v)
    }
    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>> {
        self.inst.get_string(vr)
    }
    fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<()> {
        self.inst.set_string(vr, v)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult> {
        if !same(t, self.time) {
            return Err(Error::Library(format!(
                "instance \"{}\": a step from t = {t}, where the instance is at t = {}",
                self.inst.name(),
                self.time
            )));
        }
        let end = t + h;
        let mut events = 0;
        while !(self.time > end || same(self.time, end)) {
            let mut tout = end;
            if let Some(te) = self.next_event.filter(|te| *te < end && !same(*te, end)) {
                tout = te.max(self.time);
            }
            let (reached, state_event) = self.integrate(tout)?;
            self.time = if same(reached, end) { end } else { reached };
            let time_event =
                self.next_event.is_some_and(|te| same(te, self.time) || te < self.time);
            let mut step_event = false;
            if self.completed_needed {
                let (s, enter, terminate) = self.model.f.completed(self.model.c);
                let f =
                    self.model.f.name("fmi2CompletedIntegratorStep", "fmi3CompletedIntegratorStep");
                self.call(f, s)?;
                if terminate {
                    return Ok(StepResult::Discarded {
                        terminated: true,
                        last_successful_time: self.time,
                    });
                }
                step_event = enter;
            }
            if time_event || state_event || step_event {
                if self.handle_event()? {
                    return Ok(StepResult::Discarded {
                        terminated: true,
                        last_successful_time: self.time,
                    });
                }
                events += 1;
                if events > MAX_EVENTS_PER_STEP {
                    return Err(Error::Library(format!(
                        "instance \"{}\": more than {MAX_EVENTS_PER_STEP} events in the step from t = {t} (the FMU chatters)",
                        self.inst.name()
                    )));
                }
            }
        }
        self.inst.set_clock(self.time);
        Ok(StepResult::Completed)
    }
    fn save_state(&mut self) -> Result<Vec<u8>> {
        Err(Error::Library(format!(
            "instance \"{}\": the state of a Model Exchange instance (FMU and solver) is not saved",
            self.inst.name()
        )))
    }
    fn restore_state(&mut self, _bytes: &[u8], _time: f64) -> Result<()> {
        self.save_state().map(|_| ())
    }
    fn statistics(&self) -> Option<String> {
        Some(MeInstance::statistics(self))
    }
}
