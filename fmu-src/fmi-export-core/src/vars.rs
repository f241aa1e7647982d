//! The variable table: the one source of truth for an FMU's variables. The XML, the value
//! store and the set/get dispatch are all derived from it.

use serde::{Deserialize, Serialize};

pub use fmi_schema::{Causality, Initial, VarType, Variability};

/// A start value.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// A Real start value.
    Real(f64),
    /// An Integer start value.
    Integer(i32),
    /// A Boolean start value.
    Boolean(bool),
    /// A String start value.
    String(String),
}

impl From<f64> for Start {
    fn from(v: f64) -> Self {
        Start::Real(v)
    }
}
impl From<i32> for Start {
    fn from(v: i32) -> Self {
        Start::Integer(v)
    }
}
impl From<bool> for Start {
    fn from(v: bool) -> Self {
        Start::Boolean(v)
    }
}
impl From<&str> for Start {
    fn from(v: &str) -> Self {
        Start::String(v.to_string())
    }
}

/// One scalar variable of the model description.
#[derive(Clone, Debug)]
pub struct Variable {
    /// The name (unique in the model).
    pub name: String,
    /// Value reference: the variable's index in the table (unique across all types).
    pub vr: u32,
    /// The type.
    pub ty: VarType,
    /// Index into the value store of its type.
    pub slot: usize,
    /// The causality.
    pub causality: Causality,
    /// The variability.
    pub variability: Variability,
    /// The initial attribute, where one is written.
    pub initial: Option<Initial>,
    /// The start value, where there is one.
    pub start: Option<Start>,
    /// The unit.
    pub unit: Option<&'static str>,
    /// The display unit.
    pub display_unit: Option<&'static str>,
    /// The smallest value accepted.
    pub min: Option<f64>,
    /// The largest value accepted.
    pub max: Option<f64>,
    /// The simple type of `<TypeDefinitions>` the variable declares (`declaredType`);
    /// [`FILE_TYPE`] marks a String that names a file.
    pub declared_type: Option<&'static str>,
    /// The description.
    pub description: String,
    /// A computed Real the model writes only when it is read
    /// ([`crate::model::Model::on_demand_outputs`]), for an output that costs much and
    /// that few hosts read.
    pub on_demand: bool,
}

impl Variable {
    /// Whether a value may be written in the given phase.
    /// `before_exit_init` is true in the Instantiated and InitializationMode states.
    pub fn settable(&self, before_exit_init: bool, instantiated: bool) -> bool {
        match (self.causality, self.variability) {
            (_, Variability::Constant) => false,
            (Causality::Parameter, Variability::Fixed) => before_exit_init,
            (Causality::Parameter, Variability::Tunable) => true,
            (Causality::Input, _) => true,
            // FMI 2.0 §3.2.3: initial = exact may be set until fmi2ExitInitializationMode,
            // initial = approx only before fmi2EnterInitializationMode.
            (Causality::Local, _) | (Causality::Output, _) => match self.initial {
                Some(Initial::Exact) => before_exit_init,
                Some(Initial::Approx) => instantiated,
                _ => false,
            },
            _ => false,
        }
    }

    /// Range check for numeric values; `Err` carries the reason.
    pub fn check_range(&self, v: f64) -> Result<(), String> {
        if let Some(min) = self.min {
            if v < min {
                return Err(format!("{} = {} is below its minimum {}", self.name, v, min));
            }
        }
        if let Some(max) = self.max {
            if v > max {
                return Err(format!("{} = {} is above its maximum {}", self.name, v, max));
            }
        }
        Ok(())
    }
}

/// Handle to a Real variable's slot in [`Values`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealVar(pub usize);
/// Handle to an Integer variable's slot in [`Values`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntVar(pub usize);
/// Handle to a Boolean variable's slot in [`Values`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoolVar(pub usize);
/// Handle to a String variable's slot in [`Values`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StrVar(pub usize);

/// A typed handle of a variable (its slot in [`Values`]).
pub trait Handle {
    /// The variable type of the handle.
    const TYPE: VarType;
    /// The handle of a slot.
    fn from_slot(slot: usize) -> Self;
}
impl Handle for RealVar {
    const TYPE: VarType = VarType::Real;
    fn from_slot(slot: usize) -> Self {
        RealVar(slot)
    }
}
impl Handle for IntVar {
    const TYPE: VarType = VarType::Integer;
    fn from_slot(slot: usize) -> Self {
        IntVar(slot)
    }
}
impl Handle for BoolVar {
    const TYPE: VarType = VarType::Boolean;
    fn from_slot(slot: usize) -> Self {
        BoolVar(slot)
    }
}
impl Handle for StrVar {
    const TYPE: VarType = VarType::String;
    fn from_slot(slot: usize) -> Self {
        StrVar(slot)
    }
}

/// The current values of every variable, one vector per type. Plain data: it is part of
/// the serialized FMU state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Values {
    /// Real values by slot.
    pub reals: Vec<f64>,
    /// Integer values by slot.
    pub ints: Vec<i32>,
    /// Boolean values by slot.
    pub bools: Vec<bool>,
    /// String values by slot.
    pub strings: Vec<String>,
}

impl Values {
    #[inline]
    /// A Real value.
    pub fn real(&self, h: RealVar) -> f64 {
        self.reals[h.0]
    }
    #[inline]
    /// Sets a Real value.
    pub fn set_real(&mut self, h: RealVar, v: f64) {
        self.reals[h.0] = v;
    }
    #[inline]
    /// An Integer value.
    pub fn int(&self, h: IntVar) -> i32 {
        self.ints[h.0]
    }
    #[inline]
    /// Sets an Integer value.
    pub fn set_int(&mut self, h: IntVar, v: i32) {
        self.ints[h.0] = v;
    }
    #[inline]
    /// A Boolean value.
    pub fn boolean(&self, h: BoolVar) -> bool {
        self.bools[h.0]
    }
    #[inline]
    /// Sets a Boolean value.
    pub fn set_boolean(&mut self, h: BoolVar, v: bool) {
        self.bools[h.0] = v;
    }
    /// A String value.
    pub fn string(&self, h: StrVar) -> &str {
        &self.strings[h.0]
    }
    /// Sets a String value.
    pub fn set_string(&mut self, h: StrVar, v: &str) {
        if self.strings[h.0] != v {
            self.strings[h.0] = v.to_string();
        }
    }
}

/// The simple type of a String variable that names a file. A master that reads the
/// value from a file of its own (a system file, a study) resolves a relative path against
/// that file's folder and takes the file along when it packs the system; the FMU itself
/// reads the path as given (relative to the working folder).
pub const FILE_TYPE: &str = "File";

/// A log category declared in `<LogCategories>`.
#[derive(Clone, Copy, Debug)]
pub struct LogCategory {
    /// The category's name.
    pub name: &'static str,
    /// What the category logs.
    pub description: &'static str,
}

/// Categories every FMU of the layer declares. Error and fatal messages are always passed
/// to the logger; the others only when enabled through `fmi2SetDebugLogging`.
pub const LOG_CATEGORIES: [LogCategory; 5] = [
    LogCategory { name: "logStatusError", description: "Messages of calls that return fmi2Error" },
    LogCategory { name: "logStatusFatal", description: "Messages of calls that return fmi2Fatal" },
    LogCategory {
        name: "logStatusWarning",
        description: "Messages of calls that return fmi2Warning or fmi2Discard",
    },
    LogCategory {
        name: "logEvents",
        description: "Model events: initialization, termination requests",
    },
    LogCategory { name: "logCalls", description: "Every call into the FMU" },
];

/// Everything the layer needs to know about one model.
#[derive(Debug)]
pub struct ModelInfo {
    /// The modelIdentifier (a C identifier, the binary's name).
    pub model_identifier: &'static str,
    /// The model's description.
    pub description: &'static str,
    /// The generationDateAndTime written into modelDescription.xml.
    pub generation_date: &'static str,
    /// The default experiment, if any.
    pub default_experiment: Option<DefaultExperiment>,
    /// Every variable, in value-reference order.
    pub variables: Vec<Variable>,
    /// The start values, as the instance begins.
    pub defaults: Values,
    /// The GUID (a hash of the model description).
    pub guid: String,
    /// Indices into `variables` of the Reals the model computes (outputs, calculated
    /// parameters, locals): the ones checked for finiteness after each computation.
    /// Those computed on demand are not among them.
    pub computed_reals: Vec<usize>,
    /// Indices into `variables` of the Reals computed on demand.
    pub on_demand_reals: Vec<usize>,
}

#[derive(Clone, Copy, Debug)]
/// The default experiment of a model description.
pub struct DefaultExperiment {
    /// Start time in seconds.
    pub start: f64,
    /// Stop time in seconds.
    pub stop: f64,
    /// Communication step in seconds.
    pub step: f64,
}

impl ModelInfo {
    /// The variable of a value reference.
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }
    /// The variable of a name.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}
