//! The safe trait a model implements, and the context it is given.

use crate::log::Logger;
use crate::vars::{ModelInfo, Values, Variable};
use serde::{de::DeserializeOwned, Serialize};
use std::path::Path;

/// An error from a model hook. `fatal` errors end the instance (fmi2Fatal); others put it
/// in the error state (fmi2Error).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    /// What went wrong, for the log.
    pub message: String,
    /// Whether the FMU cannot go on (fmi2Fatal rather than fmi2Error).
    pub fatal: bool,
}

impl ModelError {
    /// An error the instance reports with fmi2Error.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError { message: message.into(), fatal: false }
    }
    /// Whether the FMU cannot go on (fmi2Fatal rather than fmi2Error).
    pub fn fatal(message: impl Into<String>) -> Self {
        ModelError { message: message.into(), fatal: true }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// What a successful step tells the layer.
#[derive(Clone, Debug, PartialEq)]
pub enum StepOutcome {
    /// Carry on.
    Continue,
    /// The model ends the simulation itself (answered with fmi2Discard, fmi2Terminated).
    Terminate(String),
}

/// What a model hook may use besides the values: the resource folder and the logger.
pub struct Ctx<'a> {
    /// The unpacked FMU's resources folder, if the importer gave one.
    pub resources: Option<&'a Path>,
    pub(crate) logger: &'a Logger,
}

impl Ctx<'_> {
    /// A message in the `logEvents` category (shown when debug logging enables it).
    pub fn event(&self, msg: &str) {
        self.logger.event(msg);
    }
    /// A warning (category `logStatusWarning`).
    pub fn warning(&self, msg: &str) {
        self.logger.warning(msg);
    }
}

/// A co-simulation model. Everything FMI (states, pointers, value dispatch, FMU state,
/// logging, panics) is handled by the layer; the model only computes.
///
/// The model's own state must be plain data (`Serialize`), so that a serialized FMU state
/// restores in another process.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The variable table and model metadata, built once.
    fn info() -> &'static ModelInfo;

    /// A fresh model, as after fmi2Instantiate or fmi2Reset.
    fn new() -> Self;

    /// Builds the model's state from parameters and inputs. Called at
    /// fmi2ExitInitializationMode, and in initialization mode before outputs are read.
    fn initialize(&mut self, values: &Values, start_time: f64, ctx: &Ctx)
        -> Result<(), ModelError>;

    /// Writes every output (and calculated parameter) from the state and the current
    /// inputs. Must not fail and must not change the state.
    fn outputs(&self, values: &mut Values);

    /// Writes the outputs declared on demand (`Spec::on_demand`), after [`Model::outputs`]
    /// and only when a host reads one of them. Must not fail and must not change the
    /// state; the layer checks them for finiteness as it checks the others.
    fn on_demand_outputs(&self, _values: &mut Values) {}

    /// Advances the state from `t` to `t + h` with the inputs in `values`.
    fn step(
        &mut self,
        values: &Values,
        t: f64,
        h: f64,
        ctx: &Ctx,
    ) -> Result<StepOutcome, ModelError>;

    /// Checks a Real value the host sets (or a restored state carries) for a parameter or
    /// an input, after the layer's checks (finite, within the declared min and max): for
    /// values the declared range admits that the model's arithmetic cannot take, such as a
    /// divisor so small that a quotient overflows. `Err` is the reason, for the log line of
    /// the refusal; nothing of the call is applied then.
    fn check_real(_var: &Variable, _value: f64) -> Result<(), String> {
        Ok(())
    }

    /// Checks a state restored from bytes (untrusted) before it is applied: everything the
    /// model would otherwise trust, such as finite numbers and sizes within their bounds.
    /// `Err` names what is wrong.
    fn check_state(&self) -> Result<(), String> {
        Ok(())
    }
}
