//! modelDescription.xml of FMI 3.0, read into the same [`ModelDescription`] as FMI 2.0 so
//! that plans, records and connections treat both alike, with the exact FMI 3.0 type of
//! each variable kept beside it ([`TypeMap`]) for the instance's getters and setters.
//!
//! Float64 and Float32 read as Real; Int8–Int64, UInt8–UInt64 and Enumeration as Integer
//! (read and set as i128, exactly over each type's range; carried between FMUs and into
//! results as f64, exactly up to 2^53); Boolean; String. Arrays (a `<Dimension>`), Binary and
//! Clock variables and structural parameters are kept with the reason rampsim cannot
//! exchange them, and refused by name when a system uses them.

use crate::error::{Error, Result};
use crate::fmi3::{Type3, TypeMap};
use crate::md::{
    BoolAttrs, CoSimulation, DefaultExperiment, IntAttrs, ModelDescription, ModelStructure, ModelVariables, RealAttrs, ScalarVariable, StrAttrs,
};
use fmi_schema::{Causality, Initial, Variability};

fn line(n: roxmltree::Node) -> usize {
    n.document().text_pos_at(n.range().start).row as usize
}

fn err(n: roxmltree::Node, msg: String) -> Error {
    Error::ModelDescription { line: Some(line(n)), msg }
}

fn float_attr(n: roxmltree::Node, name: &str) -> Result<Option<f64>> {
    let Some(t) = n.attribute(name) else { return Ok(None) };
    let t = t.trim();
    // A start value of an array lists several numbers; the first is enough for a listing.
    let first = t.split_whitespace().next().unwrap_or("");
    match first {
        "INF" => Ok(Some(f64::INFINITY)),
        "-INF" => Ok(Some(f64::NEG_INFINITY)),
        "NaN" => Ok(Some(f64::NAN)),
        x => x.parse().map(Some).map_err(|_| err(n, format!("{name}=\"{t}\" is not a number"))),
    }
}

fn int_attr(n: roxmltree::Node, name: &str) -> Result<Option<i64>> {
    let Some(t) = n.attribute(name) else { return Ok(None) };
    let first = t.split_whitespace().next().unwrap_or("");
    match first.parse::<i128>() {
        // A UInt64 start beyond i64 is kept out of the listing, not refused.
        Ok(x) => Ok(i64::try_from(x).ok()),
        Err(_) => Err(err(n, format!("{name}=\"{t}\" is not an integer"))),
    }
}

/// Reads an FMI 3.0 model description (fmiVersion 3.x) from its parsed document.
pub fn from_document(doc: &roxmltree::Document) -> Result<(ModelDescription, TypeMap)> {
    let root = doc.root_element();
    let need = |n: roxmltree::Node, a: &str| {
        n.attribute(a).map(str::to_string).ok_or_else(|| err(n, format!("<{}> has no {a} attribute", n.tag_name().name())))
    };
    let fmi_version = need(root, "fmiVersion")?;
    let model_name = need(root, "modelName")?;
    let guid = need(root, "instantiationToken")?;
    let child = |name: &str| root.children().find(|c| c.is_element() && c.tag_name().name() == name);
    let co_simulation = match child("CoSimulation") {
        Some(cs) => {
            let flag = |a: &str| cs.attribute(a).is_some_and(|v| v.trim() == "true");
            if flag("needsExecutionTool") {
                return Err(err(cs, "the FMU needs its execution tool, which rampsim does not provide".into()));
            }
            Some(CoSimulation {
                model_identifier: need(cs, "modelIdentifier")?,
                can_handle_variable_communication_step_size: flag("canHandleVariableCommunicationStepSize"),
                can_get_and_set_fmu_state: flag("canGetAndSetFMUState"),
                can_serialize_fmu_state: flag("canSerializeFMUState"),
                can_be_instantiated_only_once_per_process: flag("canBeInstantiatedOnlyOncePerProcess"),
                ..Default::default()
            })
        }
        None => None,
    };
    let default_experiment = match child("DefaultExperiment") {
        Some(de) => Some(DefaultExperiment {
            start_time: float_attr(de, "startTime")?,
            stop_time: float_attr(de, "stopTime")?,
            tolerance: float_attr(de, "tolerance")?,
            step_size: float_attr(de, "stepSize")?,
        }),
        None => None,
    };
    let mut variables = Vec::new();
    let mut types = TypeMap::new();
    let mut names = std::collections::HashMap::new();
    let Some(mv) = child("ModelVariables") else {
        return Err(Error::ModelDescription { line: None, msg: "there is no <ModelVariables>".into() });
    };
    for v in mv.children().filter(|c| c.is_element()) {
        let tag = v.tag_name().name();
        let name = need(v, "name")?;
        let vr_text = need(v, "valueReference")?;
        let vr: u32 = vr_text
            .trim()
            .parse()
            .map_err(|_| err(v, format!("variable \"{name}\": valueReference \"{vr_text}\" is not an unsigned 32-bit number")))?;
        // The byte position of the first declaration; its line is counted only on error.
        if let Some(first) = names.insert(name.clone(), v.range().start) {
            let first = doc.text_pos_at(first).row;
            return Err(err(v, format!("variable \"{name}\" is declared twice (first at line {first})")));
        }
        let schema = |attr: &str| v.attribute(attr).map(str::trim);
        let mut unsupported = None;
        let causality = match schema("causality") {
            None => None,
            Some("structuralParameter") => {
                unsupported = Some("a structural parameter (set in configuration mode, which rampsim does not enter)".to_string());
                Some(Causality::Parameter)
            }
            Some(c) => {
                Some(Causality::parse(c).ok_or_else(|| err(v, format!("variable \"{name}\": causality \"{c}\" is not an FMI 3.0 causality")))?)
            }
        };
        let variability = match schema("variability") {
            Some(x) => Some(Variability::parse(x).ok_or_else(|| err(v, format!("variable \"{name}\": variability \"{x}\" is unknown")))?),
            None => Some(if tag.starts_with("Float") { Variability::Continuous } else { Variability::Discrete }),
        };
        let initial = match schema("initial") {
            Some(x) => Some(Initial::parse(x).ok_or_else(|| err(v, format!("variable \"{name}\": initial \"{x}\" is unknown")))?),
            None => None,
        };
        let dims = v.children().filter(|c| c.is_element() && c.tag_name().name() == "Dimension").count();
        if dims > 0 {
            unsupported = Some(format!("an array ({dims} dimension{}); rampsim exchanges scalars", if dims == 1 { "" } else { "s" }));
        }
        let mut sv = ScalarVariable {
            name: name.clone(),
            value_reference: vr,
            description: v.attribute("description").map(str::to_string),
            causality,
            variability,
            initial,
            real: None,
            integer: None,
            boolean: None,
            string: None,
            enumeration: None,
            unsupported: None,
        };
        match Type3::parse(tag) {
            Some(Type3::Float64 | Type3::Float32) => {
                sv.real = Some(RealAttrs {
                    declared_type: v.attribute("declaredType").map(str::to_string),
                    unit: v.attribute("unit").map(str::to_string),
                    display_unit: v.attribute("displayUnit").map(str::to_string),
                    min: float_attr(v, "min")?,
                    max: float_attr(v, "max")?,
                    start: float_attr(v, "start")?,
                })
            }
            Some(Type3::Boolean) => sv.boolean = Some(BoolAttrs { start: v.attribute("start").map(str::to_string) }),
            Some(Type3::String) => {
                let start = v.children().find(|c| c.is_element() && c.tag_name().name() == "Start").and_then(|s| s.attribute("value"));
                sv.string = Some(StrAttrs { declared_type: None, start: start.map(str::to_string) })
            }
            Some(_) => {
                let attrs = IntAttrs {
                    declared_type: v.attribute("declaredType").map(str::to_string),
                    min: int_attr(v, "min")?,
                    max: int_attr(v, "max")?,
                    start: int_attr(v, "start")?,
                };
                if tag == "Enumeration" {
                    sv.enumeration = Some(attrs);
                } else {
                    sv.integer = Some(attrs);
                }
            }
            None => {
                // Binary and Clock: listed, never exchanged.
                unsupported = Some(format!("of type {tag}"));
                sv.string = Some(StrAttrs { declared_type: None, start: None });
            }
        }
        if let Some(t) = Type3::parse(tag) {
            types.insert(vr, (t, name.clone()));
        }
        sv.unsupported = unsupported;
        variables.push(sv);
    }
    let md = ModelDescription {
        fmi_version,
        model_name,
        guid,
        description: root.attribute("description").map(str::to_string),
        generation_tool: root.attribute("generationTool").map(str::to_string),
        variable_naming_convention: root.attribute("variableNamingConvention").map(str::to_string),
        co_simulation,
        // The same elements as FMI 2.0's: display units such as deg for rad work alike.
        unit_definitions: fmi_schema::unit_definitions(root)?,
        type_definitions: None,
        default_experiment,
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure::default(),
        ..Default::default()
    };
    Ok((md, types))
}
