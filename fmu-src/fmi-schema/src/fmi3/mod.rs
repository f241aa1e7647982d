//! The FMI 3.0 model description as one Rust type, read and written by the same module:
//! the exporter fills a [`ModelDescription`] and writes it with
//! [`ModelDescription::to_xml`], the importer reads one with [`ModelDescription::parse`]
//! (or [`ModelDescription::from_document`] on a tree it has parsed already).
//!
//! What the reader refuses, with the element, attribute and line: another version than
//! 3.0 or 3.0.x, an element the schema does not define where it stands, a variable name or
//! value reference used twice, more than one independent variable (or one that is not a
//! Float32 or Float64 without a start), a min above a max, a min, max or start outside the
//! range of its type (a Float32 value the type would make infinite or zero included), a
//! start outside its min and max.
//! Annotations and the model structure's derivatives, clocked states and event indicators
//! are skipped; an array's `<Dimension>` elements are counted; aliases are read (a name
//! used by a variable and an alias, or by two aliases, is refused too).
//!
//! ```
//! use fmi_schema::fmi3::{ModelDescription, Values, Variable};
//! use fmi_schema::{Causality3, Element3};
//! let mut md = ModelDescription::new("Gain", "{00000000-0000-0000-0000-000000000000}");
//! md.model_variables.push(Variable {
//!     causality: Some(Causality3::Output),
//!     values: Values::Float { min: None, max: None, unit: Some("m".into()), display_unit: None, start: vec![] },
//!     ..Variable::new(Element3::Float64, "y", 0)
//! });
//! let text = md.to_xml();
//! assert_eq!(ModelDescription::parse(&text).unwrap(), md);
//! ```

mod read;
mod write;

pub use read::float32_misfit;

use crate::{Category, DefaultExperiment, Element3, Initial, UnitDefinitions, Variability};

pub use crate::Causality3 as Causality;

/// `<fmiModelDescription>` of FMI 3.0 (`fmi3ModelDescription.xsd`): the root and what
/// this module models of it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelDescription {
    /// The 3.0 or 3.0.x of `fmiVersion`.
    pub fmi_version: String,
    /// The model's name (`modelName`).
    pub model_name: String,
    /// `instantiationToken`, which an importer hands back to `fmi3Instantiate*` (the
    /// role of FMI 2.0's GUID).
    pub instantiation_token: String,
    /// The root's `description`, if given.
    pub description: Option<String>,
    /// The tool that wrote the file (`generationTool`).
    pub generation_tool: Option<String>,
    /// When it was written (`generationDateAndTime`), as written.
    pub generation_date_and_time: Option<String>,
    /// How names are built (`variableNamingConvention`: flat or structured).
    pub variable_naming_convention: Option<String>,
    /// The Co-Simulation interface, if the model offers one.
    pub co_simulation: Option<CoSimulation>,
    /// The Model Exchange interface, if the model offers one.
    pub model_exchange: Option<ModelExchange>,
    /// The units, in the same elements as FMI 2.0's.
    pub unit_definitions: Option<UnitDefinitions>,
    /// The types variables declare (None when the element is absent).
    pub type_definitions: Option<Vec<SimpleType>>,
    /// The categories a logger may be asked for.
    pub log_categories: Option<Vec<Category>>,
    /// The experiment the model suggests.
    pub default_experiment: Option<DefaultExperiment>,
    /// Every variable, in the file's order.
    pub model_variables: Vec<Variable>,
    /// The outputs and initial unknowns, by value reference.
    pub model_structure: ModelStructure,
}

/// `<ModelExchange>` of FMI 3.0: the model identifier and the flags a master of the
/// model's equations needs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelExchange {
    /// `modelIdentifier`: names the binary.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `needsCompletedIntegratorStep` (FMI 3.0's default: false).
    pub needs_completed_integrator_step: bool,
}

/// `<CoSimulation>` of FMI 3.0: the model identifier and the capability flags.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    /// `modelIdentifier`: names the binary.
    pub model_identifier: String,
    /// `needsExecutionTool` (written only when true; the reader refuses it).
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canGetAndSetFMUState`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUState`.
    pub can_serialize_fmu_state: bool,
    /// `canBeInstantiatedOnlyOncePerProcess` (written only when true).
    pub can_be_instantiated_only_once_per_process: bool,
    /// `hasEventMode`.
    pub has_event_mode: bool,
    /// `providesIntermediateUpdate`.
    pub provides_intermediate_update: bool,
    /// `canReturnEarlyAfterIntermediateUpdate`.
    pub can_return_early_after_intermediate_update: bool,
}

/// A type of `<TypeDefinitions>` (`Float64Type`, `StringType`, ...): its name and the
/// bounds variables of the type inherit.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleType {
    /// The element's name (`Float64Type`, `EnumerationType`, ...).
    pub element: String,
    /// `name`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
    /// `min` and `max`, checked against the type.
    pub bounds: Bounds,
}

/// The `min` and `max` of a type or a variable, as declared.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Bounds {
    /// Of a Float32 or Float64.
    Float(Option<f64>, Option<f64>),
    /// Of an integer type, exactly.
    Int(Option<i128>, Option<i128>),
    /// Of a type without bounds (Boolean, String, Binary, Clock, Enumeration).
    #[default]
    None,
}

/// A variable of `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The element: the variable's exact type.
    pub element: Element3,
    /// `name`, unique in the model.
    pub name: String,
    /// `valueReference`, unique in the model.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default local).
    pub causality: Option<Causality>,
    /// `variability` (the default depends on the type).
    pub variability: Option<Variability>,
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `initial`.
    pub initial: Option<Initial>,
    /// The number of `<Dimension>` elements: 0 for a scalar (counted by the reader; the
    /// writer writes scalars).
    pub dimensions: usize,
    /// The values the element's type carries.
    pub values: Values,
    /// The `<Alias>` elements: other names of the same variable, in order.
    pub aliases: Vec<Alias>,
}

/// `<Alias>`: another name of a variable (FMI 3.0 §2.4.7.5), with its own description and,
/// for a Float, its own display unit.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Alias {
    /// `name`, unique among the model's variables and aliases.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
    /// `displayUnit` (Float32 and Float64 only).
    pub display_unit: Option<String>,
}

/// The attributes of a variable that depend on its type.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Float32 and Float64.
    Float {
        /// `min`.
        min: Option<f64>,
        /// `max`.
        max: Option<f64>,
        /// `unit`.
        unit: Option<String>,
        /// `displayUnit`.
        display_unit: Option<String>,
        /// `start` (an array's several values).
        start: Vec<f64>,
    },
    /// The integer types, exactly, and Enumeration.
    Int {
        /// `min`.
        min: Option<i128>,
        /// `max`.
        max: Option<i128>,
        /// `start` (an array's several values).
        start: Vec<i128>,
    },
    /// Boolean: `start` as written.
    Boolean {
        /// `start` ("true", "false", "1" or "0"; an array's values as one text).
        start: Option<String>,
    },
    /// String: the `value` of each `<Start>` element.
    String {
        /// The start values.
        start: Vec<String>,
    },
    /// Binary and Clock, whose values are not modelled.
    Other,
}

/// `<ModelStructure>`: the value references of its outputs and initial unknowns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure {
    /// `<Output>` elements.
    pub outputs: Vec<u32>,
    /// `<InitialUnknown>` elements.
    pub initial_unknowns: Vec<u32>,
    /// The `dependencies` of the `<Output>` elements that give them (the value references
    /// of the variables an output depends on directly), by the output's value reference.
    pub output_dependencies: std::collections::BTreeMap<u32, Vec<u32>>,
    /// `<ContinuousStateDerivative>` elements (Model Exchange's states, one each).
    pub continuous_state_derivatives: Vec<u32>,
    /// `<EventIndicator>` elements.
    pub event_indicators: Vec<u32>,
}

impl Element3 {
    /// The range of an integer type (None for the others, Enumeration included), from its
    /// width in bits and its sign.
    pub fn range(self) -> Option<(i128, i128)> {
        let (bits, signed) = match self {
            Self::Int8 | Self::UInt8 => (8, self == Self::Int8),
            Self::Int16 | Self::UInt16 => (16, self == Self::Int16),
            Self::Int32 | Self::UInt32 => (32, self == Self::Int32),
            Self::Int64 | Self::UInt64 => (64, self == Self::Int64),
            _ => return None,
        };
        let span: i128 = 1 << bits;
        Some(if signed { (-span / 2, span / 2 - 1) } else { (0, span - 1) })
    }

    /// Whether the element is Float32 or Float64.
    pub fn is_float(self) -> bool {
        matches!(self, Self::Float32 | Self::Float64)
    }
}

impl Variable {
    /// A scalar variable of an element, a name and a value reference, with no start,
    /// bounds or other attribute.
    pub fn new(element: Element3, name: &str, value_reference: u32) -> Self {
        let values = if element.is_float() {
            Values::Float { min: None, max: None, unit: None, display_unit: None, start: vec![] }
        } else if element.range().is_some() || element == Element3::Enumeration {
            Values::Int { min: None, max: None, start: vec![] }
        } else {
            match element {
                Element3::Boolean => Values::Boolean { start: None },
                Element3::String => Values::String { start: vec![] },
                _ => Values::Other,
            }
        };
        Variable {
            element,
            name: name.to_string(),
            value_reference,
            description: None,
            causality: None,
            variability: None,
            declared_type: None,
            initial: None,
            dimensions: 0,
            values,
            aliases: Vec::new(),
        }
    }
}

impl ModelDescription {
    /// An FMI 3.0 Co-Simulation description with a model name (also its model identifier)
    /// and an instantiation token, and nothing else.
    pub fn new(model_name: &str, instantiation_token: &str) -> Self {
        ModelDescription {
            fmi_version: "3.0".into(),
            model_name: model_name.into(),
            instantiation_token: instantiation_token.into(),
            co_simulation: Some(CoSimulation {
                model_identifier: model_name.into(),
                ..Default::default()
            }),
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Element3;

    #[test]
    fn the_integer_types_have_the_ranges_of_their_rust_types() {
        let want = [
            (Element3::Int8, i8::MIN as i128, i8::MAX as i128),
            (Element3::UInt8, 0, u8::MAX as i128),
            (Element3::Int16, i16::MIN as i128, i16::MAX as i128),
            (Element3::UInt16, 0, u16::MAX as i128),
            (Element3::Int32, i32::MIN as i128, i32::MAX as i128),
            (Element3::UInt32, 0, u32::MAX as i128),
            (Element3::Int64, i64::MIN as i128, i64::MAX as i128),
            (Element3::UInt64, 0, u64::MAX as i128),
        ];
        for (e, lo, hi) in want {
            assert_eq!(e.range(), Some((lo, hi)), "{e}");
        }
        assert_eq!(Element3::Enumeration.range(), None);
        assert_eq!(Element3::Float32.range(), None);
    }
}
