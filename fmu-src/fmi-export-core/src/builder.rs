//! The builder of a variable table: each call declares one variable and returns the
//! typed handle the model reads and writes it with; `finish` fixes value references in
//! declaration order and derives the GUID from the description.

use crate::vars::*;
use std::marker::PhantomData;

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
    pub fn new(
        model_identifier: &'static str,
        description: &'static str,
        generation_date: &'static str,
    ) -> Self {
        ModelBuilder {
            model_identifier,
            description,
            generation_date,
            default_experiment: None,
            variables: Vec::new(),
            counts: [0; 4],
        }
    }

    /// The default experiment: start and stop time and the step, in seconds.
    pub fn default_experiment(&mut self, start: f64, stop: f64, step: f64) -> &mut Self {
        self.default_experiment = Some(DefaultExperiment { start, stop, step });
        self
    }

    /// Starts declaring a Real variable of this name.
    pub fn real(&mut self, name: &str) -> Spec<'_, RealVar> {
        Spec::new(self, name)
    }
    /// Starts declaring an Integer variable of this name.
    pub fn int(&mut self, name: &str) -> Spec<'_, IntVar> {
        Spec::new(self, name)
    }
    /// Starts declaring a Boolean variable of this name.
    pub fn boolean(&mut self, name: &str) -> Spec<'_, BoolVar> {
        Spec::new(self, name)
    }
    /// Starts declaring a String variable of this name.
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
        let computed = |v: &Variable| {
            v.ty == VarType::Real
                && matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Local
                )
        };
        for v in &self.variables {
            assert!(
                !v.on_demand || computed(v),
                "{}: only a computed Real can be on demand",
                v.name
            );
        }
        let computed_reals = (self.variables.iter().enumerate())
            .filter(|(_, v)| computed(v) && !v.on_demand)
            .map(|(i, _)| i)
            .collect();
        let on_demand_reals = (self.variables.iter().enumerate())
            .filter(|(_, v)| v.on_demand)
            .map(|(i, _)| i)
            .collect();
        let mut info = ModelInfo {
            model_identifier: self.model_identifier,
            description: self.description,
            generation_date: self.generation_date,
            default_experiment: self.default_experiment,
            variables: self.variables,
            defaults,
            guid: String::new(),
            computed_reals,
            on_demand_reals,
        };
        info.guid = crate::fmi2_xml::guid_of(&info);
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

impl Spec<'_, StrVar> {
    /// The String names a file (declared type [`FILE_TYPE`]).
    pub fn file(mut self) -> Self {
        self.var.declared_type = Some(FILE_TYPE);
        self
    }
}

impl<'a, H: Handle> Spec<'a, H> {
    fn new(builder: &'a mut ModelBuilder, name: &str) -> Self {
        let var = Variable {
            name: name.to_string(),
            vr: 0,
            ty: H::TYPE,
            slot: 0,
            causality: Causality::Local,
            variability: if H::TYPE == VarType::Real {
                Variability::Continuous
            } else {
                Variability::Discrete
            },
            initial: Some(Initial::Calculated),
            start: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: String::new(),
            declared_type: None,
            on_demand: false,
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
    /// A parameter the model computes from others (causality calculatedParameter).
    pub fn calculated_parameter(mut self) -> Self {
        self.var.causality = Causality::CalculatedParameter;
        self.var.variability = Variability::Fixed;
        self.var.initial = Some(Initial::Calculated);
        self.var.start = None;
        self
    }
    /// An input with its start value.
    pub fn input(mut self, start: impl Into<Start>) -> Self {
        self.var.causality = Causality::Input;
        self.var.initial = None;
        self.var.start = Some(start.into());
        self
    }
    /// An output (computed by the model).
    pub fn output(mut self) -> Self {
        self.var.causality = Causality::Output;
        self.var.initial = Some(Initial::Calculated);
        self.var.start = None;
        self
    }
    /// Computed only when a host reads it, by [`crate::model::Model::on_demand_outputs`]
    /// (the model description is the same either way).
    pub fn on_demand(mut self) -> Self {
        self.var.on_demand = true;
        self
    }
    /// Changes only at communication points (variability discrete).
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
    /// The unit tools show the value in (a display unit of its unit).
    pub fn display_unit(mut self, unit: &'static str) -> Self {
        self.var.display_unit = Some(unit);
        self
    }
    /// The smallest value a setter accepts.
    pub fn min(mut self, min: f64) -> Self {
        self.var.min = Some(min);
        self
    }
    /// The largest value a setter accepts.
    pub fn max(mut self, max: f64) -> Self {
        self.var.max = Some(max);
        self
    }
    /// The smallest and largest values a setter accepts.
    pub fn range(self, min: f64, max: f64) -> Self {
        self.min(min).max(max)
    }
    /// The description written into modelDescription.xml.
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
