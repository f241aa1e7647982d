//! The FMI 2.0 modelDescription.xml of a table and the GUID derived from it, which the
//! FMI 3.0 description also carries as its instantiation token; the FMU's documentation
//! page and the check of the committed description.

use crate::units::{schema_unit, UNITS};
use crate::vars::{Causality, Initial, ModelInfo, Start, VarType, FILE_TYPE, LOG_CATEGORIES};
use std::fmt::Write;

use fmi_schema::{escape as esc, number as num};

/// The model description of `info` with the given GUID, as the schema's type.
pub fn schema(info: &ModelInfo, guid: &str) -> fmi_schema::ModelDescription {
    use fmi_schema as s;
    let mut md = s::ModelDescription::new(info.model_identifier, guid);
    md.description = Some(info.description.to_string());
    md.generation_tool = Some(format!("ramp-craft fmi2-export {}", env!("CARGO_PKG_VERSION")));
    md.generation_date_and_time = Some(info.generation_date.to_string());
    md.variable_naming_convention = Some("structured".into());
    md.number_of_event_indicators = Some(0);
    md.co_simulation = Some(s::CoSimulation {
        model_identifier: info.model_identifier.to_string(),
        can_handle_variable_communication_step_size: true,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        ..Default::default()
    });

    // Units actually used: the catalogue's in its order, then any other one (declared
    // without base units, which the schema allows), so every unit a variable names is
    // declared.
    let mut used: Vec<(&str, [i32; 4])> = UNITS
        .iter()
        .filter(|(n, _)| info.variables.iter().any(|v| v.unit == Some(*n)))
        .copied()
        .collect();
    for v in &info.variables {
        if let Some(u) = v.unit {
            if !used.iter().any(|(n, _)| *n == u) {
                used.push((u, [0; 4]));
            }
        }
    }
    if !used.is_empty() {
        let units = used.iter().map(|(name, _)| schema_unit(name)).collect();
        md.unit_definitions = Some(s::UnitDefinitions { units });
    }

    if info.variables.iter().any(|v| v.declared_type == Some(FILE_TYPE)) {
        md.type_definitions = Some(s::TypeDefinitions {
            simple_types: vec![s::SimpleType {
                name: FILE_TYPE.into(),
                description: Some("a path to a file; a master resolves a relative path against the file that gives the value".into()),
                base: Some(VarType::String),
                enumeration: None,
            }],
        });
    }
    md.log_categories = Some(
        LOG_CATEGORIES
            .iter()
            .map(|c| s::Category { name: c.name.into(), description: Some(c.description.into()) })
            .collect(),
    );
    md.default_experiment = info.default_experiment.map(|d| s::DefaultExperiment {
        start_time: Some(d.start),
        stop_time: Some(d.stop),
        tolerance: None,
        step_size: Some(d.step),
    });

    for v in &info.variables {
        let declared_type = v.declared_type.map(str::to_string);
        let int = |x: Option<f64>| x.map(|m| m as i64);
        let mut sv = s::ScalarVariable {
            description: (!v.description.is_empty()).then(|| v.description.clone()),
            causality: Some(v.causality),
            variability: Some(v.variability),
            // Inputs and the independent variable carry no initial attribute.
            initial: v
                .initial
                .filter(|_| !matches!(v.causality, Causality::Input | Causality::Independent)),
            ..s::ScalarVariable::new(&v.name, v.vr)
        };
        match v.ty {
            VarType::Real => {
                sv.real = Some(s::RealAttrs {
                    declared_type,
                    unit: v.unit.map(str::to_string),
                    display_unit: v.display_unit.map(str::to_string),
                    min: v.min,
                    max: v.max,
                    start: match v.start {
                        Some(Start::Real(x)) => Some(x),
                        _ => None,
                    },
                })
            }
            VarType::Integer => {
                sv.integer = Some(s::IntAttrs {
                    declared_type,
                    min: int(v.min),
                    max: int(v.max),
                    start: match v.start {
                        Some(Start::Integer(x)) => Some(x.into()),
                        _ => None,
                    },
                })
            }
            VarType::Boolean => {
                sv.boolean = Some(s::BoolAttrs {
                    start: match v.start {
                        Some(Start::Boolean(x)) => Some(x.to_string()),
                        _ => None,
                    },
                })
            }
            VarType::String => {
                sv.string = Some(s::StrAttrs {
                    declared_type,
                    start: match &v.start {
                        Some(Start::String(x)) => Some(x.clone()),
                        _ => None,
                    },
                })
            }
        }
        md.model_variables.variables.push(sv);
    }

    let index = |keep: &dyn Fn(&crate::vars::Variable) -> bool| -> Vec<s::Unknown> {
        info.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| keep(v))
            .map(|(i, _)| s::Unknown { index: i + 1, dependencies: None })
            .collect()
    };
    md.model_structure.outputs =
        Some(s::Unknowns { unknowns: index(&|v| v.causality == Causality::Output) });
    let initial_unknowns = index(&|v| {
        (v.causality == Causality::Output
            && matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated)))
            || v.causality == Causality::CalculatedParameter
    });
    if !initial_unknowns.is_empty() {
        md.model_structure.initial_unknowns = Some(s::Unknowns { unknowns: initial_unknowns });
    }
    md
}

/// The full modelDescription.xml text for `info` with the given GUID.
pub fn model_description(info: &ModelInfo, guid: &str) -> String {
    schema(info, guid).to_xml()
}

/// The namespace of the project's name-based GUIDs (itself the version-5 UUID of the
/// URL of the FMI standard's page in the URL namespace, so that it is reproducible).
fn namespace() -> uuid::Uuid {
    uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_URL, b"https://fmi-standard.org/")
}

/// A GUID that is the name-based UUID (version 5, RFC 9562) of the model description
/// written with a placeholder GUID: it changes whenever a variable, unit or attribute
/// changes, and differs between models.
pub fn guid_of(info: &ModelInfo) -> String {
    let text = model_description(info, "{GUID}");
    format!("{{{}}}", uuid::Uuid::new_v5(&namespace(), text.as_bytes()).hyphenated())
}

impl ModelInfo {
    /// The modelDescription.xml of this table.
    pub fn model_description(&self) -> String {
        model_description(self, &self.guid)
    }

    /// `documentation/index.html` of the FMU: the model's description and every variable
    /// with its causality, variability, type, unit, start value, range and description,
    /// from the same table as the model description.
    pub fn documentation(&self) -> String {
        let mut h = String::new();
        let id = esc(self.model_identifier);
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\n<style>body{{font-family:sans-serif;margin:2em}}\
             table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px \
             6px;text-align:left;vertical-align:top}}</style></head><body>\n\
             <h1>{id}</h1>\n<p>{}</p>\n<p>FMI 2.0 Co-Simulation, GUID <code>{}</code>, {} variables.</p>\n",
            esc(self.description),
            esc(&self.guid),
            self.variables.len()
        );
        let _ = writeln!(h, "<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>");
        let bound = |v: &crate::vars::Variable, x: Option<f64>| match x {
            Some(m) if v.ty == VarType::Integer => format!("{}", m as i64),
            Some(m) => num(m),
            None => String::new(),
        };
        for v in &self.variables {
            let start = match &v.start {
                Some(Start::Real(x)) => num(*x),
                Some(Start::Integer(x)) => x.to_string(),
                Some(Start::Boolean(x)) => x.to_string(),
                Some(Start::String(x)) => format!("\"{}\"", esc(x)),
                None => String::new(),
            };
            let ty = match v.declared_type {
                Some(t) => format!("{} ({})", v.ty.name(), esc(t)),
                None => v.ty.name().to_string(),
            };
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{ty}</td><td>{}</td><td>{start}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&v.name),
                v.causality.as_str(),
                v.variability.as_str(),
                esc(v.unit.unwrap_or("")),
                bound(v, v.min),
                bound(v, v.max),
                esc(&v.description)
            );
        }
        let _ = writeln!(h, "</table>\n</body></html>");
        h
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

#[cfg(test)]
mod tests {
    use crate::builder::ModelBuilder;

    #[test]
    fn every_unit_a_variable_names_is_declared() {
        let mut b = ModelBuilder::new("U", "units", "2026-12-12T00:00:00Z");
        b.real("a").output().unit("m").add();
        b.real("b").output().unit("furlong/fortnight").add();
        b.real("c").output().unit("rad").add();
        let xml = b.finish().model_description();
        for u in ["m", "furlong/fortnight", "rad"] {
            assert!(xml.contains(&format!("<Unit name=\"{u}\">")), "{u} not declared:\n{xml}");
        }
        assert!(xml.contains("<DisplayUnit name=\"deg\""));
    }

    #[test]
    fn the_documentation_lists_every_variable_with_its_unit_and_range() {
        let mut b = ModelBuilder::new("D", "a <documented> model", "2026-12-12T00:00:00Z");
        b.real("x.pos").parameter(1.5).unit("m").range(0.0, 10.0).desc("where & how").add();
        b.int("n").parameter(3).range(1.0, 7.0).add();
        let info = b.finish();
        let html = info.documentation();
        assert!(
            html.contains("a &lt;documented&gt; model") && html.contains("where &amp; how"),
            "{html}"
        );
        assert!(
            html.contains("<td><code>x.pos</code></td><td>parameter</td><td>fixed</td><td>Real</td><td>m</td><td>1.5</td><td>0.0</td><td>10.0</td>"),
            "{html}"
        );
        assert!(
            html.contains("<td><code>n</code></td>")
                && html.contains("<td>3</td><td>1</td><td>7</td>"),
            "{html}"
        );
        assert!(html.contains(&info.guid));
    }

    #[test]
    fn a_string_that_names_a_file_declares_the_file_type() {
        let mut b = ModelBuilder::new("F", "files", "2026-12-12T00:00:00Z");
        b.string("plain").parameter("").add();
        let xml = b.finish().model_description();
        assert!(!xml.contains("TypeDefinitions"), "{xml}");
        let mut b = ModelBuilder::new("F", "files", "2026-12-12T00:00:00Z");
        b.string("db").parameter("x.json").file().add();
        let xml = b.finish().model_description();
        let (types, log) =
            (xml.find("<TypeDefinitions>").unwrap(), xml.find("<LogCategories>").unwrap());
        assert!(types < log, "TypeDefinitions must precede LogCategories:\n{xml}");
        assert!(
            xml.contains(r#"<SimpleType name="File""#)
                && xml.contains(r#"<String declaredType="File" start="x.json"/>"#),
            "{xml}"
        );
    }
}
