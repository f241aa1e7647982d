//! The variable table: the one source of truth for an FMU's variables. The XML, the value
//! store and the set/get dispatch are all derived from it.

use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// A start value.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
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
    pub name: String,
    /// Value reference: the variable's index in the table (unique across all types).
    pub vr: u32,
    pub ty: VarType,
    /// Index into the value store of its type.
    pub slot: usize,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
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
            // Variables with initial = exact or approx may be set before initialization.
            (Causality::Local, _) | (Causality::Output, _) => instantiated && matches!(self.initial, Some(Initial::Exact) | Some(Initial::Approx)),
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

pub trait Handle {
    const TYPE: VarType;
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
    pub reals: Vec<f64>,
    pub ints: Vec<i32>,
    pub bools: Vec<bool>,
    pub strings: Vec<String>,
}

impl Values {
    #[inline]
    pub fn real(&self, h: RealVar) -> f64 {
        self.reals[h.0]
    }
    #[inline]
    pub fn set_real(&mut self, h: RealVar, v: f64) {
        self.reals[h.0] = v;
    }
    #[inline]
    pub fn int(&self, h: IntVar) -> i32 {
        self.ints[h.0]
    }
    #[inline]
    pub fn set_int(&mut self, h: IntVar, v: i32) {
        self.ints[h.0] = v;
    }
    #[inline]
    pub fn boolean(&self, h: BoolVar) -> bool {
        self.bools[h.0]
    }
    #[inline]
    pub fn set_boolean(&mut self, h: BoolVar, v: bool) {
        self.bools[h.0] = v;
    }
    pub fn string(&self, h: StrVar) -> &str {
        &self.strings[h.0]
    }
}

/// A log category declared in `<LogCategories>`.
#[derive(Clone, Copy, Debug)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// Categories every FMU of the layer declares. Error and fatal messages are always passed
/// to the logger; the others only when enabled through `fmi2SetDebugLogging`.
pub const LOG_CATEGORIES: [LogCategory; 5] = [
    LogCategory { name: "logStatusError", description: "Messages of calls that return fmi2Error" },
    LogCategory { name: "logStatusFatal", description: "Messages of calls that return fmi2Fatal" },
    LogCategory { name: "logStatusWarning", description: "Messages of calls that return fmi2Warning or fmi2Discard" },
    LogCategory { name: "logEvents", description: "Model events: initialization, termination requests" },
    LogCategory { name: "logCalls", description: "Every call into the FMU" },
];

/// Everything the layer needs to know about one model.
#[derive(Debug)]
pub struct ModelInfo {
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub generation_date: &'static str,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<Variable>,
    pub defaults: Values,
    pub guid: String,
}

#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

impl ModelInfo {
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
    pub fn model_description(&self) -> String {
        crate::xml::model_description(self, &self.guid)
    }

    /// Compares `<dir>/<modelIdentifier>.xml` with the description the table gives;
    /// `Err` says it is stale and how to regenerate it.
    pub fn check_committed(&self, dir: &str) -> Result<(), String> {
        let path = std::path::Path::new(dir).join(format!("{}.xml", self.model_identifier));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed == self.model_description() {
            Ok(())
        } else {
            Err(format!("{} is stale: run `cargo xtask model-descriptions`", path.display()))
        }
    }
}

/// Builds a [`ModelInfo`] one variable at a time; each `add` returns the typed handle the
/// model uses to read and write that variable.
pub struct ModelBuilder {
    model_identifier: &'static str,
    description: &'static str,
    generation_date: &'static str,
    default_experiment: Option<DefaultExperiment>,
    variables: Vec<Variable>,
    counts: [usize; 4],
}

impl ModelBuilder {
    /// `generation_date` is an ISO 8601 date-time written into the XML.
    pub fn new(model_identifier: &'static str, description: &'static str, generation_date: &'static str) -> Self {
        ModelBuilder { model_identifier, description, generation_date, default_experiment: None, variables: Vec::new(), counts: [0; 4] }
    }

    pub fn default_experiment(&mut self, start: f64, stop: f64, step: f64) -> &mut Self {
        self.default_experiment = Some(DefaultExperiment { start, stop, step });
        self
    }

    pub fn real(&mut self, name: &str) -> Spec<'_, RealVar> {
        Spec::new(self, name)
    }
    pub fn int(&mut self, name: &str) -> Spec<'_, IntVar> {
        Spec::new(self, name)
    }
    pub fn boolean(&mut self, name: &str) -> Spec<'_, BoolVar> {
        Spec::new(self, name)
    }
    pub fn string(&mut self, name: &str) -> Spec<'_, StrVar> {
        Spec::new(self, name)
    }

    /// Finishes the table and derives the GUID from the model description itself, so that
    /// any change of the variables changes it.
    pub fn finish(self) -> ModelInfo {
        let mut defaults = Values {
            reals: vec![0.0; self.counts[0]],
            ints: vec![0; self.counts[1]],
            bools: vec![false; self.counts[2]],
            strings: vec![String::new(); self.counts[3]],
        };
        for v in &self.variables {
            match &v.start {
                Some(Start::Real(x)) => defaults.reals[v.slot] = *x,
                Some(Start::Integer(x)) => defaults.ints[v.slot] = *x,
                Some(Start::Boolean(x)) => defaults.bools[v.slot] = *x,
                Some(Start::String(x)) => defaults.strings[v.slot] = x.clone(),
                None => {}
            }
        }
        let mut info = ModelInfo {
            model_identifier: self.model_identifier,
            description: self.description,
            generation_date: self.generation_date,
            default_experiment: self.default_experiment,
            variables: self.variables,
            defaults,
            guid: String::new(),
        };
        info.guid = crate::xml::guid_of(&info);
        info
    }
}

/// One variable being declared. Causality setters set the matching default variability
/// and initial; the rest are optional attributes.
pub struct Spec<'a, H: Handle> {
    builder: &'a mut ModelBuilder,
    var: Variable,
    _h: PhantomData<H>,
}

impl<'a, H: Handle> Spec<'a, H> {
    fn new(builder: &'a mut ModelBuilder, name: &str) -> Self {
        let var = Variable {
            name: name.to_string(),
            vr: 0,
            ty: H::TYPE,
            slot: 0,
            causality: Causality::Local,
            variability: if H::TYPE == VarType::Real { Variability::Continuous } else { Variability::Discrete },
            initial: Some(Initial::Calculated),
            start: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: String::new(),
        };
        Spec { builder, var, _h: PhantomData }
    }

    /// A fixed parameter with `initial="exact"`.
    pub fn parameter(mut self, start: impl Into<Start>) -> Self {
        self.var.causality = Causality::Parameter;
        self.var.variability = Variability::Fixed;
        self.var.initial = Some(Initial::Exact);
        self.var.start = Some(start.into());
        self
    }
    /// Makes a parameter tunable (settable between steps).
    pub fn tunable(mut self) -> Self {
        self.var.variability = Variability::Tunable;
        self
    }
    pub fn calculated_parameter(mut self) -> Self {
        self.var.causality = Causality::CalculatedParameter;
        self.var.variability = Variability::Fixed;
        self.var.initial = Some(Initial::Calculated);
        self.var.start = None;
        self
    }
    pub fn input(mut self, start: impl Into<Start>) -> Self {
        self.var.causality = Causality::Input;
        self.var.initial = None;
        self.var.start = Some(start.into());
        self
    }
    pub fn output(mut self) -> Self {
        self.var.causality = Causality::Output;
        self.var.initial = Some(Initial::Calculated);
        self.var.start = None;
        self
    }
    pub fn discrete(mut self) -> Self {
        self.var.variability = Variability::Discrete;
        self
    }
    /// Sets the unit; angles (`rad`) are shown in degrees.
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.var.unit = Some(unit);
        if unit == "rad" {
            self.var.display_unit = Some("deg");
        }
        self
    }
    /// An angle in rad shown in degrees.
    pub fn angle(mut self) -> Self {
        self.var.unit = Some("rad");
        self.var.display_unit = Some("deg");
        self
    }
    pub fn display_unit(mut self, unit: &'static str) -> Self {
        self.var.display_unit = Some(unit);
        self
    }
    pub fn min(mut self, min: f64) -> Self {
        self.var.min = Some(min);
        self
    }
    pub fn max(mut self, max: f64) -> Self {
        self.var.max = Some(max);
        self
    }
    pub fn range(self, min: f64, max: f64) -> Self {
        self.min(min).max(max)
    }
    pub fn desc(mut self, description: &str) -> Self {
        self.var.description = description.to_string();
        self
    }
    /// Adds the variable to the table and returns its handle.
    pub fn add(mut self) -> H {
        let type_index = self.var.ty as usize;
        let slot = self.builder.counts[type_index];
        self.builder.counts[type_index] += 1;
        self.var.slot = slot;
        self.var.vr = self.builder.variables.len() as u32;
        self.builder.variables.push(self.var);
        H::from_slot(slot)
    }
}
