//! modelDescription.xml as typed structs (FMI 2.0), read with serde.

use crate::error::{Error, Result};
use serde::Deserialize;

#[derive(Debug, Clone, Deserialize)]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "@generationTool", default)]
    pub generation_tool: Option<String>,
    #[serde(rename = "@variableNamingConvention", default)]
    pub variable_naming_convention: Option<String>,
    #[serde(rename = "CoSimulation", default)]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "UnitDefinitions", default)]
    pub unit_definitions: Option<UnitDefinitions>,
    #[serde(rename = "TypeDefinitions", default)]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "DefaultExperiment", default)]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

#[derive(Debug, Clone, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor", default)]
    pub factor: Option<f64>,
    #[serde(rename = "@offset", default)]
    pub offset: Option<f64>,
}

/// `<TypeDefinitions>`: the simple types variables refer to by `declaredType`; rampsim
/// reads the items of Enumeration types (to name their values).
#[derive(Debug, Clone, Default, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<EnumerationType>,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "Item", default)]
    pub items: Vec<EnumItem>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct EnumItem {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime", default)]
    pub start_time: Option<f64>,
    #[serde(rename = "@stopTime", default)]
    pub stop_time: Option<f64>,
    #[serde(rename = "@tolerance", default)]
    pub tolerance: Option<f64>,
    #[serde(rename = "@stepSize", default)]
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

pub use fmi2_abi::schema::{Causality, Initial, VarType, Variability};

/// Reads an optional schema attribute by its standard spelling; an unknown spelling is an
/// error that names it and the allowed ones.
fn schema_attr<'de, D, T: Copy + std::fmt::Display>(
    d: D,
    parse: fn(&str) -> Option<T>,
    all: &[T],
    what: &str,
) -> std::result::Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    let text: Option<String> = Option::deserialize(d)?;
    text.map(|t| {
        parse(&t).ok_or_else(|| {
            let allowed: Vec<String> = all.iter().map(|v| format!("\"{v}\"")).collect();
            serde::de::Error::custom(format!("{what} \"{t}\" is none of {}", allowed.join(", ")))
        })
    })
    .transpose()
}

fn causality<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Option<Causality>, D::Error> {
    schema_attr(d, Causality::parse, Causality::ALL, "causality")
}
fn variability<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Option<Variability>, D::Error> {
    schema_attr(d, Variability::parse, Variability::ALL, "variability")
}
fn initial<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Option<Initial>, D::Error> {
    schema_attr(d, Initial::parse, Initial::ALL, "initial")
}

#[derive(Debug, Clone, Deserialize)]
pub struct RealAttrs {
    #[serde(rename = "@unit", default)]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", default)]
    pub display_unit: Option<String>,
    #[serde(rename = "@min", default)]
    pub min: Option<f64>,
    #[serde(rename = "@max", default)]
    pub max: Option<f64>,
    #[serde(rename = "@start", default)]
    pub start: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct IntAttrs {
    /// The simple type (for an Enumeration, the one that names its items).
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@min", default)]
    pub min: Option<i64>,
    #[serde(rename = "@max", default)]
    pub max: Option<i64>,
    #[serde(rename = "@start", default)]
    pub start: Option<i64>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct BoolAttrs {
    #[serde(rename = "@start", default)]
    pub start: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct StrAttrs {
    /// The simple type; `File` marks a String that names a file.
    #[serde(rename = "@declaredType", default)]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", default)]
    pub start: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", default)]
    pub description: Option<String>,
    #[serde(rename = "@causality", default, deserialize_with = "causality")]
    pub causality: Option<Causality>,
    #[serde(rename = "@variability", default, deserialize_with = "variability")]
    pub variability: Option<Variability>,
    #[serde(rename = "@initial", default, deserialize_with = "initial")]
    pub initial: Option<Initial>,
    #[serde(rename = "Real", default)]
    pub real: Option<RealAttrs>,
    #[serde(rename = "Integer", default)]
    pub integer: Option<IntAttrs>,
    #[serde(rename = "Boolean", default)]
    pub boolean: Option<BoolAttrs>,
    #[serde(rename = "String", default)]
    pub string: Option<StrAttrs>,
    #[serde(rename = "Enumeration", default)]
    pub enumeration: Option<IntAttrs>,
    /// Why rampsim cannot exchange the variable (an FMI 3.0 array, Binary or Clock), if so.
    #[serde(skip)]
    pub unsupported: Option<String>,
}

impl ScalarVariable {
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
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or(Causality::Local)
    }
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
    pub fn unit(&self) -> Option<&str> {
        self.real.as_ref().and_then(|r| r.unit.as_deref())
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

#[derive(Debug, Clone, Default, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs", default)]
    pub outputs: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns", default)]
    pub initial_unknowns: Option<Unknowns>,
}

#[derive(Debug, Clone, Default, Deserialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: usize,
}

fn line_of(text: &str, pos: usize) -> usize {
    text.as_bytes()[..pos.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Checks that the text is well-formed XML; the error names the line.
/// Checks one element's attributes before serde reads them, so that an error names the
/// line and the variable: attribute syntax, a ScalarVariable's name (unique) and value
/// reference (an unsigned 32-bit number), and the start value of its type element.
fn check_element(
    e: &quick_xml::events::BytesStart,
    line: usize,
    current: &mut (String, usize),
    names: &mut std::collections::HashMap<String, usize>,
) -> Result<()> {
    let err = |msg: String| Error::ModelDescription { line: Some(line), msg };
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|x| err(format!("a malformed attribute in <{}>: {x}", e.name().0)))?;
        let value = a.normalized_value(quick_xml::XmlVersion::Implicit1_0).map_err(|x| err(format!("attribute {}: {x}", a.key.0)))?;
        attrs.push((a.key.0.to_string(), value.into_owned()));
    }
    let get = |k: &str| attrs.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str());
    let tag = e.name().0.to_string();
    match tag.as_str() {
        "ScalarVariable" => {
            let name = get("name").unwrap_or_default().to_string();
            if let Some(first) = names.insert(name.clone(), line) {
                return Err(err(format!("variable \"{name}\" is declared twice (first at line {first})")));
            }
            if let Some(vr) = get("valueReference") {
                vr.parse::<u32>().map_err(|_| err(format!("variable \"{name}\": valueReference \"{vr}\" is not an unsigned 32-bit number")))?;
            }
            *current = (name, line);
        }
        "Real" | "Integer" | "Enumeration" | "Boolean" => {
            if let Some(start) = get("start") {
                let ok = match tag.as_str() {
                    "Real" => start.trim().parse::<f64>().is_ok() || matches!(start.trim(), "INF" | "-INF" | "NaN"),
                    "Boolean" => matches!(start.trim(), "true" | "false" | "1" | "0"),
                    _ => start.trim().parse::<i32>().is_ok(),
                };
                if !ok {
                    return Err(err(format!("variable \"{}\": start=\"{start}\" is not a valid {tag} value", current.0)));
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// Line numbers of byte positions that only move forward, counted incrementally: one
/// pass over the text in all (counting from the start for every element made reading
/// quadratic in the file's size).
struct Lines<'t> {
    text: &'t [u8],
    pos: usize,
    line: usize,
}

impl<'t> Lines<'t> {
    fn new(text: &'t str) -> Self {
        Lines { text: text.as_bytes(), pos: 0, line: 1 }
    }

    fn at(&mut self, pos: usize) -> usize {
        let pos = pos.min(self.text.len());
        if pos < self.pos {
            return line_of(std::str::from_utf8(self.text).unwrap_or(""), pos);
        }
        self.line += self.text[self.pos..pos].iter().filter(|&&b| b == b'\n').count();
        self.pos = pos;
        self.line
    }
}

fn well_formed(text: &str) -> Result<()> {
    let mut lines = Lines::new(text);
    let mut r = quick_xml::Reader::from_str(text);
    let mut depth: i64 = 0;
    let mut seen_root = false;
    let mut current = (String::new(), 0usize);
    let mut names = std::collections::HashMap::new();
    loop {
        let pos = r.buffer_position() as usize;
        match r.read_event() {
            Ok(quick_xml::events::Event::Start(e)) => {
                check_element(&e, lines.at(pos), &mut current, &mut names)?;
                depth += 1;
                seen_root = true;
            }
            Ok(quick_xml::events::Event::Empty(e)) => {
                check_element(&e, lines.at(pos), &mut current, &mut names)?;
                seen_root = true;
            }
            Ok(quick_xml::events::Event::End(_)) => depth -= 1,
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(_) => {}
            Err(e) => {
                return Err(Error::ModelDescription { line: Some(lines.at(r.error_position() as usize)), msg: format!("not well-formed XML: {e}") })
            }
        }
    }
    if depth != 0 || !seen_root {
        return Err(Error::ModelDescription {
            line: Some(line_of(text, text.len())),
            msg: "the document ends before its elements are closed".into(),
        });
    }
    Ok(())
}

/// The fmiVersion attribute of the root element, read without the FMI 2.0 schema.
fn fmi_version(text: &str) -> Option<String> {
    let doc = roxmltree::Document::parse(text).ok()?;
    doc.root_element().attribute("fmiVersion").map(|v| v.trim().to_string())
}

impl ModelDescription {
    /// Reads an FMI 2.0 or FMI 3.0 model description; for FMI 3.0 also the exact type of
    /// each variable (see `md3`).
    pub fn parse_any(text: &str) -> Result<(Self, Option<crate::fmi3::TypeMap>)> {
        well_formed(text)?;
        match fmi_version(text) {
            Some(v) if v.split('.').next() == Some("3") => crate::md3::parse(text).map(|(md, t)| (md, Some(t))),
            _ => Self::parse(text).map(|md| (md, None)),
        }
    }

    /// Reads an FMI 2.0 model description.
    pub fn parse(text: &str) -> Result<Self> {
        well_formed(text)?;
        // Another FMI version is told apart before the FMI 2.0 fields are read (FMI 3.0 has
        // no guid attribute, FMI 1.0 no CoSimulation element).
        if let Some(v) = fmi_version(text) {
            if v != "2.0" {
                let which = match v.split('.').next() {
                    Some("1") => format!("an FMI 1.0 FMU (fmiVersion \"{v}\")"),
                    Some("3") => format!("an FMI 3.0 FMU (fmiVersion \"{v}\"), read with ModelDescription::parse_any"),
                    _ => format!("an FMU of fmiVersion \"{v}\""),
                };
                return Err(Error::ModelDescription {
                    line: None,
                    msg: format!("this is {which}; rampsim runs FMI 2.0 and FMI 3.0 Co-Simulation FMUs"),
                });
            }
        }
        let md: ModelDescription = quick_xml::de::from_str(text).map_err(|e| Error::ModelDescription { line: None, msg: e.to_string() })?;
        if md.fmi_version != "2.0" {
            return Err(Error::ModelDescription { line: None, msg: format!("fmiVersion is \"{}\", this master reads FMI 2.0", md.fmi_version) });
        }
        for v in &md.model_variables.variables {
            let n = [v.real.is_some(), v.integer.is_some(), v.boolean.is_some(), v.string.is_some(), v.enumeration.is_some()]
                .iter()
                .filter(|b| **b)
                .count();
            if n != 1 {
                let line = text.find(&format!("name=\"{}\"", v.name)).map(|p| line_of(text, p));
                return Err(Error::ModelDescription { line, msg: format!("variable \"{}\" must have exactly one type element", v.name) });
            }
        }
        Ok(md)
    }

    /// The items of an Enumeration variable's type as "1 = linear, 2 = square" (None for
    /// other variables or an undeclared type).
    pub fn enumeration_items(&self, v: &ScalarVariable) -> Option<String> {
        let items: Vec<String> = self.enumeration_item_values(v).iter().map(|(n, i)| format!("{i} = {n}")).collect();
        (!items.is_empty()).then(|| items.join(", "))
    }

    /// The (name, value) items of an Enumeration variable's type (empty for other
    /// variables or an undeclared type).
    pub fn enumeration_item_values(&self, v: &ScalarVariable) -> Vec<(String, i64)> {
        let Some(ty) = v.enumeration.as_ref().and_then(|e| e.declared_type.as_deref()) else {
            return Vec::new();
        };
        let st = self.type_definitions.iter().flat_map(|t| &t.simple_types).find(|t| t.name == ty);
        st.and_then(|t| t.enumeration.as_ref()).map(|e| e.items.iter().map(|i| (i.name.clone(), i.value)).collect()).unwrap_or_default()
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables.variables.iter().find(|v| v.name == name)
    }

    /// The outputs rampsim can exchange (an FMI 3.0 array output is left out).
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.model_variables.variables.iter().filter(|v| v.causality() == Causality::Output && v.unsupported.is_none())
    }

    /// The Co-Simulation model identifier, checked to be what FMI 2.0 allows (a C
    /// identifier, §2.2.1): it names the binary's file, so anything else (`../x`, `/lib/x`)
    /// could point the master at a library outside the archive.
    pub fn model_identifier(&self) -> Result<&str> {
        let id = self.co_simulation.as_ref().map(|c| c.model_identifier.as_str()).ok_or_else(|| Error::ModelDescription {
            line: None,
            msg: "the FMU has no <CoSimulation> element: this master runs Co-Simulation FMUs".into(),
        })?;
        let mut chars = id.chars();
        let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_') && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            return Err(Error::ModelDescription {
                line: None,
                msg: format!(
                    "modelIdentifier \"{id}\" is not a C identifier (letters, digits and _, not starting with a digit), as FMI 2.0 and 3.0 require"
                ),
            });
        }
        Ok(id)
    }
}

/// A valid FMI 2.0 model description of `n` Real parameters (and an output), for the
/// benchmark and the test that reading is linear in the file's size.
pub fn synthetic_description(n: usize) -> String {
    let mut s = String::with_capacity(n * 160 + 1000);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"big\" guid=\"{big}\">\n");
    s.push_str("  <CoSimulation modelIdentifier=\"big\"/>\n  <ModelVariables>\n");
    for i in 0..n {
        s.push_str(&format!(
            "    <ScalarVariable name=\"p{i}\" valueReference=\"{i}\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\"><Real start=\"1\"/></ScalarVariable>\n"
        ));
    }
    s.push_str(&format!("    <ScalarVariable name=\"y\" valueReference=\"{n}\" causality=\"output\"><Real/></ScalarVariable>\n"));
    s.push_str(&format!(
        "  </ModelVariables>\n  <ModelStructure><Outputs><Unknown index=\"{}\"/></Outputs></ModelStructure>\n</fmiModelDescription>\n",
        n + 1
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hundred_thousand_variables_are_read_and_errors_keep_their_lines() {
        // The benchmark (`cargo xtask bench`) times this; here it must read, and an error
        // near the end must still name its line.
        let text = synthetic_description(100_000);
        let md = ModelDescription::parse(&text).expect("parses");
        assert_eq!(md.model_variables.variables.len(), 100_001);
        let dup = text.replacen("name=\"p99999\"", "name=\"p5\"", 1);
        let e = ModelDescription::parse(&dup).unwrap_err().to_string();
        assert!(e.contains("line 100004") && e.contains("declared twice (first at line 10)"), "{e}");
    }

    #[test]
    fn a_truncated_file_names_a_line() {
        let text = "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\">\n  <ModelVariables>\n    <ScalarVar";
        let e = ModelDescription::parse(text).unwrap_err().to_string();
        assert!(e.starts_with("modelDescription.xml, line "), "{e}");
    }

    const ES: &str = include_str!("../../../modelDescription/ExtremumSeeking.xml");

    fn refused(text: &str, needle: &str) {
        let e = ModelDescription::parse(text).expect_err("refused").to_string();
        assert!(e.contains(needle) && e.contains(", line "), "{needle}: {e}");
    }

    #[test]
    fn bad_attributes_name_the_line_and_the_variable() {
        // Regressions: these errors named neither line nor variable, or were accepted.
        assert!(ModelDescription::parse(ES).is_ok());
        refused(&ES.replacen("valueReference=\"1\"", "valueReference=\"-5\"", 1), "valueReference \"-5\" is not an unsigned");
        refused(&ES.replacen("start=\"0.0\"", "start=\"abc\"", 1), "is not a valid Real value");
        refused(&ES.replacen("name=\"p1.initial\"", "name=\"y\"", 1), "is declared twice");
        refused(&ES.replacen("causality=\"input\"", "causality=input", 1), "malformed attribute");
    }
}
