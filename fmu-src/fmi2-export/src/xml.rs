//! The modelDescription.xml writer and the GUID derived from it.

use crate::vars::{Causality, Initial, ModelInfo, Start, VarType, FILE_TYPE, LOG_CATEGORIES};
use std::fmt::Write;

/// SI base-unit exponents (kg, m, s, rad) of every unit a variable may name.
/// A unit missing here is a programming error caught by the layer's tests.
const UNITS: &[(&str, [i32; 4])] = &[
    ("m", [0, 1, 0, 0]),
    ("m2", [0, 2, 0, 0]),
    ("m3", [0, 3, 0, 0]),
    ("s", [0, 0, 1, 0]),
    ("kg", [1, 0, 0, 0]),
    ("kg/m", [1, -1, 0, 0]),
    ("kg/m3", [1, -3, 0, 0]),
    ("kg.m2", [1, 2, 0, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("N", [1, 1, -2, 0]),
    ("N/m", [1, 0, -2, 0]),
    ("N.s/m", [1, 0, -1, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("N.m/rad", [1, 2, -2, -1]),
    ("N.m.s/rad", [1, 2, -1, -1]),
    ("J", [1, 2, -2, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("m2.s", [0, 2, 1, 0]),
];

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// The SI base-unit exponents (kg, m, s, rad) of a unit this writer knows, for its `<BaseUnit>`.
pub fn unit_exponents(unit: &str) -> Option<[i32; 4]> {
    UNITS.iter().find(|(n, _)| *n == unit).map(|(_, e)| *e)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Shortest text that parses back to the same f64.
fn num(x: f64) -> String {
    if x == f64::INFINITY {
        "INF".into()
    } else if x == f64::NEG_INFINITY {
        "-INF".into()
    } else {
        format!("{x:?}")
    }
}

/// The full modelDescription.xml text for `info` with the given GUID.
pub fn model_description(info: &ModelInfo, guid: &str) -> String {
    let mut x = String::new();
    let w = &mut x;
    // Writing into a String cannot fail; the results of write! are ignored for that reason.
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="ramp-craft fmi2-export {}" generationDateAndTime="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        info.model_identifier,
        guid,
        esc(info.description),
        env!("CARGO_PKG_VERSION"),
        info.generation_date
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        info.model_identifier
    );

    // Units actually used: the catalogue's in its order, then any other one (declared
    // without base units, which the schema allows), so every unit a variable names is
    // declared.
    let mut used: Vec<(&str, [i32; 4])> = UNITS.iter().filter(|(n, _)| info.variables.iter().any(|v| v.unit == Some(*n))).copied().collect();
    for v in &info.variables {
        if let Some(u) = v.unit {
            if !used.iter().any(|(n, _)| *n == u) {
                used.push((u, [0; 4]));
            }
        }
    }
    if !used.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for (name, e) in &used {
            let mut base = String::new();
            for (k, sym) in ["kg", "m", "s", "rad"].iter().enumerate() {
                if e[k] != 0 {
                    let _ = write!(base, r#" {}="{}""#, sym, e[k]);
                }
            }
            let _ = writeln!(w, r#"    <Unit name="{}">"#, esc(name));
            if !base.is_empty() {
                let _ = writeln!(w, "      <BaseUnit{base}/>");
            }
            if *name == "rad" {
                let _ = writeln!(w, r#"      <DisplayUnit name="deg" factor="{}"/>"#, num(DEG_PER_RAD));
            }
            if *name == "rad/s" {
                let _ = writeln!(w, r#"      <DisplayUnit name="deg/s" factor="{}"/>"#, num(DEG_PER_RAD));
            }
            let _ = writeln!(w, "    </Unit>");
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }

    if info.variables.iter().any(|v| v.declared_type == Some(FILE_TYPE)) {
        let _ = writeln!(w, "  <TypeDefinitions>");
        let _ = writeln!(
            w,
            r#"    <SimpleType name="{FILE_TYPE}" description="a path to a file; a master resolves a relative path against the file that gives the value"><String/></SimpleType>"#
        );
        let _ = writeln!(w, "  </TypeDefinitions>");
    }

    let _ = writeln!(w, "  <LogCategories>");
    for c in LOG_CATEGORIES {
        let _ = writeln!(w, r#"    <Category name="{}" description="{}"/>"#, c.name, esc(c.description));
    }
    let _ = writeln!(w, "  </LogCategories>");

    if let Some(d) = info.default_experiment {
        let _ = writeln!(w, r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#, num(d.start), num(d.stop), num(d.step));
    }

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in info.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = write!(w, r#"    <ScalarVariable name="{}" valueReference="{}""#, esc(&v.name), v.vr);
        if !v.description.is_empty() {
            let _ = write!(w, r#" description="{}""#, esc(&v.description));
        }
        let _ = write!(w, r#" causality="{}" variability="{}""#, v.causality.as_str(), v.variability.as_str());
        // Inputs and the independent variable carry no initial attribute.
        if let Some(ini) = v.initial {
            if !matches!(v.causality, Causality::Input | Causality::Independent) {
                let _ = write!(w, r#" initial="{}""#, ini.as_str());
            }
        }
        let _ = writeln!(w, ">");
        let mut attrs = String::new();
        if let Some(t) = v.declared_type {
            let _ = write!(attrs, r#" declaredType="{}""#, esc(t));
        }
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, esc(u));
        }
        if let Some(u) = v.display_unit {
            let _ = write!(attrs, r#" displayUnit="{}""#, esc(u));
        }
        let show_range = v.ty != VarType::Boolean && v.ty != VarType::String;
        if show_range {
            if let Some(m) = v.min {
                let _ = write!(attrs, r#" min="{}""#, if v.ty == VarType::Integer { format!("{}", m as i64) } else { num(m) });
            }
            if let Some(m) = v.max {
                let _ = write!(attrs, r#" max="{}""#, if v.ty == VarType::Integer { format!("{}", m as i64) } else { num(m) });
            }
        }
        match &v.start {
            Some(Start::Real(s)) => {
                let _ = write!(attrs, r#" start="{}""#, num(*s));
            }
            Some(Start::Integer(s)) => {
                let _ = write!(attrs, r#" start="{s}""#);
            }
            Some(Start::Boolean(s)) => {
                let _ = write!(attrs, r#" start="{s}""#);
            }
            Some(Start::String(s)) => {
                let _ = write!(attrs, r#" start="{}""#, esc(s));
            }
            None => {}
        }
        let _ = writeln!(w, "      <{}{attrs}/>", v.ty.name());
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<usize> = info.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| i + 1).collect();
    let _ = writeln!(w, "    <Outputs>");
    for i in &outputs {
        let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
    }
    let _ = writeln!(w, "    </Outputs>");
    let initial_unknowns: Vec<usize> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output && matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| i + 1)
        .collect();
    if !initial_unknowns.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for i in &initial_unknowns {
            let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// FNV-1a, 64 bit, with a chosen offset basis.
fn fnv1a(bytes: &[u8], basis: u64) -> u64 {
    let mut h = basis;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A GUID that is a hash of the model description written with a placeholder GUID: it
/// changes whenever a variable, unit or attribute changes, and differs between models.
pub fn guid_of(info: &ModelInfo) -> String {
    let text = model_description(info, "{GUID}");
    let a = fnv1a(text.as_bytes(), 0xcbf2_9ce4_8422_2325);
    let b = fnv1a(text.as_bytes(), 0x6c62_272e_07bb_0142);
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", (a >> 32) as u32, (a >> 16) as u16, a as u16, (b >> 48) as u16, b & 0xffff_ffff_ffff)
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
             table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}}</style></head><body>\n\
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
        assert!(html.contains("a &lt;documented&gt; model") && html.contains("where &amp; how"), "{html}");
        assert!(
            html.contains("<td><code>x.pos</code></td><td>parameter</td><td>fixed</td><td>Real</td><td>m</td><td>1.5</td><td>0.0</td><td>10.0</td>"),
            "{html}"
        );
        assert!(html.contains("<td><code>n</code></td>") && html.contains("<td>3</td><td>1</td><td>7</td>"), "{html}");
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
        let (types, log) = (xml.find("<TypeDefinitions>").unwrap(), xml.find("<LogCategories>").unwrap());
        assert!(types < log, "TypeDefinitions must precede LogCategories:\n{xml}");
        assert!(xml.contains(r#"<SimpleType name="File""#) && xml.contains(r#"<String declaredType="File" start="x.json"/>"#), "{xml}");
    }
}
