//! The FMI 2.0 model description (`modelDescription.xml`) as one Rust type, read and
//! written by the same module: the exporter fills a [`ModelDescription`] and writes it with
//! [`ModelDescription::to_xml`], the importer reads one with [`ModelDescription::parse`].
//! A file this crate writes reads back to the value it was written from, and a file it
//! reads writes back to the same text when it was written here (checked by the tests on
//! the project's own model descriptions).
//!
//! Reading parses the text once (with `roxmltree`) and walks the tree; every error names
//! the line and, where there is one, the variable. What the reader checks beyond the
//! XML: required attributes, the schema's spellings of causality, variability and
//! initial, unique variable names, value references that are unsigned 32-bit numbers,
//! start values of their type, exactly one type element per variable. Elements and
//! attributes it does not model are skipped, as the standard lets a tool do.
//!
//! ```
//! use fmi_schema::{ModelDescription, ScalarVariable, RealAttrs, Causality};
//! let mut md = ModelDescription::new("Gain", "{00000000-0000-0000-0000-000000000000}");
//! md.model_variables.variables.push(ScalarVariable {
//!     causality: Some(Causality::Output),
//!     real: Some(RealAttrs { unit: Some("m".into()), ..Default::default() }),
//!     ..ScalarVariable::new("y", 0)
//! });
//! let text = md.to_xml();
//! let back = ModelDescription::parse(&text).unwrap();
//! assert_eq!(back, md);
//! assert_eq!(back.variable("y").unwrap().unit(), Some("m"));
//! ```

pub(crate) mod read;
pub(crate) mod write;

pub use read::{document, fmi_version, line_of, unit_definitions};
pub use write::{escape, number};

use crate::{Causality, Error, Initial, Result, VarType, Variability};

/// `<fmiModelDescription>`: the root and everything this crate models of it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelDescription {
    /// `fmiVersion` ("2.0"; an FMI 3.0 description read by an importer keeps its own).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid` (FMI 3.0: `instantiationToken`).
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime` (xs:dateTime, kept as text).
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` ("flat" or "structured").
    pub variable_naming_convention: Option<String>,
    /// `numberOfEventIndicators`.
    pub number_of_event_indicators: Option<u32>,
    /// `<CoSimulation>`, if the model offers it.
    pub co_simulation: Option<CoSimulation>,
    /// `<ModelExchange>`, if the model offers it.
    pub model_exchange: Option<ModelExchange>,
    /// `<UnitDefinitions>`.
    pub unit_definitions: Option<UnitDefinitions>,
    /// `<TypeDefinitions>`.
    pub type_definitions: Option<TypeDefinitions>,
    /// `<LogCategories>`.
    pub log_categories: Option<Vec<Category>>,
    /// `<DefaultExperiment>`.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`.
    pub model_variables: ModelVariables,
    /// `<ModelStructure>`.
    pub model_structure: ModelStructure,
}

/// `<CoSimulation>`: the model identifier and the capability flags.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    /// `modelIdentifier`: names the binary; see [`ModelDescription::model_identifier`].
    pub model_identifier: String,
    /// `needsExecutionTool` (written only when true).
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (the standard's spelling).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
}

/// `<ModelExchange>`: the model identifier and the capability flags a master of the
/// model's equations needs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelExchange {
    /// `modelIdentifier`: names the binary.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `completedIntegratorStepNotNeeded`.
    pub completed_integrator_step_not_needed: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
}

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct UnitDefinitions {
    /// The `<Unit>` elements.
    pub units: Vec<Unit>,
}

/// `<Unit>`: a unit's name, its SI base units and its display units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unit {
    /// `name`.
    pub name: String,
    /// `<BaseUnit>`, if given.
    pub base_unit: Option<BaseUnit>,
    /// The `<DisplayUnit>` elements.
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: the exponents of the SI base units (and rad), a factor and an offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    /// Exponents of kg, m, s, A, K, mol, cd and rad, in that order.
    pub exponents: [i32; 8],
    /// `factor` (default 1).
    pub factor: f64,
    /// `offset` (default 0).
    pub offset: f64,
}

impl Default for BaseUnit {
    fn default() -> Self {
        BaseUnit { exponents: [0; 8], factor: 1.0, offset: 0.0 }
    }
}

impl BaseUnit {
    /// The attribute names of [`BaseUnit::exponents`], in order.
    pub const NAMES: [&'static str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
}

/// `<DisplayUnit>`: value in display unit = factor × value + offset.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DisplayUnit {
    /// `name`.
    pub name: String,
    /// `factor`.
    pub factor: Option<f64>,
    /// `offset`.
    pub offset: Option<f64>,
}

/// `<TypeDefinitions>`: the simple types variables refer to by `declaredType`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TypeDefinitions {
    /// The `<SimpleType>` elements.
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: a named type; for an Enumeration, its items.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleType {
    /// `name`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
    /// The type element when it is Real, Integer, Boolean or String (None for an
    /// Enumeration, whose items are in [`SimpleType::enumeration`]).
    pub base: Option<VarType>,
    /// `<Enumeration>` and its items.
    pub enumeration: Option<EnumerationType>,
}

/// `<Enumeration>` of a simple type.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EnumerationType {
    /// The `<Item>` elements.
    pub items: Vec<EnumItem>,
}

/// `<Item>` of an Enumeration type.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumItem {
    /// `name`.
    pub name: String,
    /// `value`.
    pub value: i64,
    /// `description`.
    pub description: Option<String>,
}

/// `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Category {
    /// `name`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    /// `startTime` \[s\].
    pub start_time: Option<f64>,
    /// `stopTime` \[s\].
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize` \[s\].
    pub step_size: Option<f64>,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelVariables {
    /// The `<ScalarVariable>` elements, in order (index i + 1 in ModelStructure).
    pub variables: Vec<ScalarVariable>,
}

/// `<Real>` of a variable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RealAttrs {
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `unit`.
    pub unit: Option<String>,
    /// `displayUnit`.
    pub display_unit: Option<String>,
    /// `min`.
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// `start`.
    pub start: Option<f64>,
}

/// `<Integer>` or `<Enumeration>` of a variable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntAttrs {
    /// The simple type (for an Enumeration, the one that names its items).
    pub declared_type: Option<String>,
    /// `min`.
    pub min: Option<i64>,
    /// `max`.
    pub max: Option<i64>,
    /// `start` (an FMI 2.0 Integer is 32 bits; the reader checks it).
    pub start: Option<i64>,
}

/// `<Boolean>` of a variable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BoolAttrs {
    /// `start` as written ("true", "false", "1" or "0").
    pub start: Option<String>,
}

/// `<String>` of a variable.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StrAttrs {
    /// The simple type; `File` marks a String that names a file.
    pub declared_type: Option<String>,
    /// `start`.
    pub start: Option<String>,
}

/// `<ScalarVariable>`: its attributes and its one type element.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScalarVariable {
    /// `name`, unique in the model.
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default local).
    pub causality: Option<Causality>,
    /// `variability` (default continuous).
    pub variability: Option<Variability>,
    /// `initial`.
    pub initial: Option<Initial>,
    /// `<Real>`.
    pub real: Option<RealAttrs>,
    /// `<Integer>`.
    pub integer: Option<IntAttrs>,
    /// `<Boolean>`.
    pub boolean: Option<BoolAttrs>,
    /// `<String>`.
    pub string: Option<StrAttrs>,
    /// `<Enumeration>`.
    pub enumeration: Option<IntAttrs>,
    /// Why a master cannot exchange the variable (an FMI 3.0 array, Binary or Clock), if
    /// so; set by FMI 3.0 readers, never read or written as XML.
    pub unsupported: Option<String>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelStructure {
    /// `<Outputs>`.
    pub outputs: Option<Unknowns>,
    /// `<InitialUnknowns>`.
    pub initial_unknowns: Option<Unknowns>,
    /// `<Derivatives>`: the state derivatives, one per continuous state (Model Exchange).
    pub derivatives: Option<Unknowns>,
}

/// A list of `<Unknown>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unknowns {
    /// The `<Unknown>` elements.
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown>`: a variable by its 1-based index in ModelVariables.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// `index`.
    pub index: usize,
    /// `dependencies`: the 1-based indices of the variables it depends on directly (an
    /// output's inputs); None where the attribute is absent, which FMI 2.0 reads as
    /// "depends on every known".
    pub dependencies: Option<Vec<usize>>,
}

impl ScalarVariable {
    /// A variable with a name and a value reference and nothing else set (a String type
    /// element until one is given).
    pub fn new(name: &str, value_reference: u32) -> Self {
        ScalarVariable { name: name.to_string(), value_reference, ..Default::default() }
    }

    /// The exchange type (an Enumeration is an Integer).
    pub fn var_type(&self) -> VarType {
        if self.real.is_some() {
            VarType::Real
        } else if self.integer.is_some() || self.enumeration.is_some() {
            VarType::Integer
        } else if self.boolean.is_some() {
            VarType::Boolean
        } else {
            VarType::String
        }
    }

    /// Whether the variable is a String that names a file (its declared type is
    /// `File`): a master resolves a relative value against the folder of the file that
    /// gives it and packs the file with the system.
    pub fn names_file(&self) -> bool {
        self.string.as_ref().and_then(|s| s.declared_type.as_deref()) == Some("File")
    }

    /// The causality, with the standard's default (local).
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or(Causality::Local)
    }

    /// The variability, with the standard's default (continuous).
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or(Variability::Continuous)
    }

    /// Whether FMI 2.0 allows setting the variable in initialization mode (§3.2.3 of the
    /// standard, the state machine's table): an input, or a variable that is not a
    /// constant and whose initial (given, or the default for its causality) is "exact".
    pub fn settable_in_initialization(&self) -> bool {
        let c = self.causality();
        if c == Causality::Input {
            return true;
        }
        if self.variability() == Variability::Constant {
            return false;
        }
        match self.initial {
            Some(i) => i == Initial::Exact,
            None => c == Causality::Parameter,
        }
    }

    /// The unit of a Real variable.
    pub fn unit(&self) -> Option<&str> {
        self.real.as_ref().and_then(|r| r.unit.as_deref())
    }

    /// The range \[min, max\] of a Real, Integer or Enumeration variable, as declared
    /// (None on a side without a bound).
    pub fn range(&self) -> (Option<f64>, Option<f64>) {
        if let Some(r) = &self.real {
            return (r.min, r.max);
        }
        match self.integer.as_ref().or(self.enumeration.as_ref()) {
            Some(i) => (i.min.map(|x| x as f64), i.max.map(|x| x as f64)),
            None => (None, None),
        }
    }

    /// The start value as text, if any.
    pub fn start_text(&self) -> Option<String> {
        if let Some(r) = &self.real {
            return r.start.map(|v| zmij::Buffer::new().format(v).to_string());
        }
        if let Some(i) = self.integer.as_ref().or(self.enumeration.as_ref()) {
            return i.start.map(|v| format!("{v}"));
        }
        if let Some(b) = &self.boolean {
            return b.start.clone();
        }
        self.string.as_ref().and_then(|s| s.start.clone())
    }
}

impl ModelDescription {
    /// An FMI 2.0 description with a model name (also its Co-Simulation identifier) and a
    /// GUID, and nothing else.
    pub fn new(model_name: &str, guid: &str) -> Self {
        ModelDescription {
            fmi_version: "2.0".into(),
            model_name: model_name.into(),
            guid: guid.into(),
            co_simulation: Some(CoSimulation {
                model_identifier: model_name.into(),
                ..Default::default()
            }),
            ..Default::default()
        }
    }

    /// The items of an Enumeration variable's type as "1 = linear, 2 = square" (None for
    /// other variables or an undeclared type).
    pub fn enumeration_items(&self, v: &ScalarVariable) -> Option<String> {
        let items: Vec<String> =
            self.enumeration_item_values(v).iter().map(|(n, i)| format!("{i} = {n}")).collect();
        (!items.is_empty()).then(|| items.join(", "))
    }

    /// The (name, value) items of an Enumeration variable's type (empty for other
    /// variables or an undeclared type).
    pub fn enumeration_item_values(&self, v: &ScalarVariable) -> Vec<(String, i64)> {
        let Some(ty) = v.enumeration.as_ref().and_then(|e| e.declared_type.as_deref()) else {
            return Vec::new();
        };
        let st = self.type_definitions.iter().flat_map(|t| &t.simple_types).find(|t| t.name == ty);
        st.and_then(|t| t.enumeration.as_ref())
            .map(|e| e.items.iter().map(|i| (i.name.clone(), i.value)).collect())
            .unwrap_or_default()
    }

    /// The variable of a name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables.variables.iter().find(|v| v.name == name)
    }

    /// The outputs a master can exchange, each once: an alias (a later variable of the
    /// same value reference and type) and an FMI 3.0 array output are left out.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        let mut seen = std::collections::HashSet::new();
        self.model_variables.variables.iter().filter(move |v| {
            v.causality() == Causality::Output
                && v.unsupported.is_none()
                && seen.insert((v.value_reference, v.var_type().name()))
        })
    }

    /// The Co-Simulation model identifier (the Model Exchange one where the FMU has no
    /// Co-Simulation), checked to be what FMI 2.0 allows (a C
    /// identifier, §2.2.1): it names the binary's file, so anything else (`../x`, `/lib/x`)
    /// could point a master at a library outside the archive.
    pub fn model_identifier(&self) -> Result<&str> {
        let id = self
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.as_str())
            .or(self.model_exchange.as_ref().map(|m| m.model_identifier.as_str()))
            .ok_or_else(|| Error {
                line: None,
                msg: "the FMU has no <CoSimulation> element: this master runs Co-Simulation FMUs (and FMI 2.0 Model Exchange FMUs)"
                    .into(),
            })?;
        let mut chars = id.chars();
        let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            return Err(Error {
                line: None,
                msg: format!(
                    "modelIdentifier \"{id}\" is not a C identifier (letters, digits and _, not starting with a digit), as FMI 2.0 and 3.0 require"
                ),
            });
        }
        Ok(id)
    }
}

/// A valid FMI 2.0 model description of `n` Real parameters (and an output), for
/// benchmarks and the test that reading is linear in the file's size.
pub fn synthetic_description(n: usize) -> String {
    let mut s = String::with_capacity(n * 160 + 1000);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"big\" guid=\"{big}\">\n");
    s.push_str("  <CoSimulation modelIdentifier=\"big\"/>\n  <ModelVariables>\n");
    for i in 0..n {
        s.push_str(&format!(
            "    <ScalarVariable name=\"p{i}\" valueReference=\"{i}\" causality=\"parameter\" variability=\"fixed\" \
                initial=\"exact\"><Real start=\"1\"/></ScalarVariable>\n"
        ));
    }
    s.push_str(&format!("    <ScalarVariable name=\"y\" valueReference=\"{n}\" causality=\"output\"><Real/></ScalarVariable>\n"));
    s.push_str(&format!(
        "  </ModelVariables>\n  <ModelStructure><Outputs><Unknown index=\"{}\"/></Outputs></ModelStructure>\n</fmiModelDescription>\n",
        n + 1
    ));
    s
}
