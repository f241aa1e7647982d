//! SUNDIALS' CVODE (6.x, as Debian ships it), declared by hand for the few functions the
//! Model Exchange solver calls: BDF with a dense direct linear solver (a difference-quotient
//! Jacobian), scalar relative and vector absolute tolerances, root finding on the event
//! indicators, a maximum step and a bound on the steps per call.

use std::os::raw::{c_int, c_long, c_void};

pub type Realtype = f64;
pub type NVector = *mut c_void;
pub type SunContext = *mut c_void;
pub type SunMatrix = *mut c_void;
pub type SunLinearSolver = *mut c_void;

/// `CVRhsFn`: y' = f(t, y).
pub type RhsFn = unsafe extern "C" fn(Realtype, NVector, NVector, *mut c_void) -> c_int;
/// `CVRootFn`: the root functions g(t, y).
pub type RootFn = unsafe extern "C" fn(Realtype, NVector, *mut Realtype, *mut c_void) -> c_int;
/// `CVErrHandlerFn`.
pub type ErrHandlerFn = unsafe extern "C" fn(
    c_int,
    *const std::os::raw::c_char,
    *const std::os::raw::c_char,
    *const std::os::raw::c_char,
    *mut c_void,
);

pub const CV_BDF: c_int = 2;
pub const CV_NORMAL: c_int = 1;
pub const CV_ROOT_RETURN: c_int = 2;

extern "C" {
    pub fn SUNContext_Create(comm: *mut c_void, ctx: *mut SunContext) -> c_int;
    pub fn SUNContext_Free(ctx: *mut SunContext) -> c_int;
    pub fn N_VNew_Serial(n: i64, ctx: SunContext) -> NVector;
    pub fn N_VDestroy(v: NVector);
    pub fn N_VGetArrayPointer(v: NVector) -> *mut Realtype;
    pub fn SUNDenseMatrix(m: i64, n: i64, ctx: SunContext) -> SunMatrix;
    pub fn SUNMatDestroy(a: SunMatrix);
    pub fn SUNLinSol_Dense(y: NVector, a: SunMatrix, ctx: SunContext) -> SunLinearSolver;
    pub fn SUNLinSolFree(s: SunLinearSolver) -> c_int;
    pub fn CVodeCreate(lmm: c_int, ctx: SunContext) -> *mut c_void;
    pub fn CVodeInit(mem: *mut c_void, f: RhsFn, t0: Realtype, y0: NVector) -> c_int;
    pub fn CVodeReInit(mem: *mut c_void, t0: Realtype, y0: NVector) -> c_int;
    pub fn CVodeSVtolerances(mem: *mut c_void, rtol: Realtype, atol: NVector) -> c_int;
    pub fn CVodeSetUserData(mem: *mut c_void, data: *mut c_void) -> c_int;
    pub fn CVodeSetLinearSolver(mem: *mut c_void, ls: SunLinearSolver, a: SunMatrix) -> c_int;
    pub fn CVodeRootInit(mem: *mut c_void, n: c_int, g: RootFn) -> c_int;
    pub fn CVodeSetNoInactiveRootWarn(mem: *mut c_void) -> c_int;
    pub fn CVodeSetMaxStep(mem: *mut c_void, h: Realtype) -> c_int;
    pub fn CVodeSetMaxNumSteps(mem: *mut c_void, n: c_long) -> c_int;
    pub fn CVodeSetErrHandlerFn(mem: *mut c_void, f: ErrHandlerFn, data: *mut c_void) -> c_int;
    pub fn CVode(
        mem: *mut c_void,
        tout: Realtype,
        y: NVector,
        tret: *mut Realtype,
        task: c_int,
    ) -> c_int;
    pub fn CVodeSetStopTime(mem: *mut c_void, t: Realtype) -> c_int;
    pub fn CVodeGetNumSteps(mem: *mut c_void, n: *mut c_long) -> c_int;
    pub fn CVodeGetNumRhsEvals(mem: *mut c_void, n: *mut c_long) -> c_int;
    pub fn CVodeFree(mem: *mut *mut c_void);
}
