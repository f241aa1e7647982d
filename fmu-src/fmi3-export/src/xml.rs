//! The FMI 3.0 modelDescription.xml of a model, written from the same variable table as
//! its FMI 2.0 one (`fmi2_export::xml`): the same variables, value references, units,
//! start values and ranges, in FMI 3.0's elements, with the independent variable FMI 3.0
//! asks for and the GUID as the instantiation token.

use fmi2_export::vars::{Causality, Initial, ModelInfo, Start, VarType, FILE_TYPE, LOG_CATEGORIES};
use fmi2_export::xml::unit_exponents;
use fmi_schema::{escape as esc, number as num};
use std::fmt::Write;

/// The value reference of `time`, the independent variable: one FMI 2.0 has no variable
/// for, so it lies outside the table's references.
pub const TIME_VR: u32 = 1_000_000_000;

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// The text of `info`'s FMI 3.0 model description.
pub fn model_description(info: &ModelInfo) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        w,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" description=\"{}\" generationTool=\"ramp-craft \
         fmi3-export {}\" generationDateAndTime=\"{}\" variableNamingConvention=\"structured\">",
        esc(info.model_identifier),
        esc(&info.guid),
        esc(info.description),
        env!("CARGO_PKG_VERSION"),
        esc(info.generation_date)
    );
    let _ = writeln!(
        w,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUState=\"true\" \
         canSerializeFMUState=\"true\" hasEventMode=\"false\" providesIntermediateUpdate=\"false\" \
         canReturnEarlyAfterIntermediateUpdate=\"false\"/>",
        esc(info.model_identifier)
    );
    // The units the variables name, in their order of first use, each with its SI base
    // units and, for angles, degrees as the display unit.
    let mut units: Vec<&str> = Vec::new();
    // `time`'s second first among them.
    for u in std::iter::once("s").chain(info.variables.iter().filter_map(|v| v.unit)) {
        if !units.contains(&u) {
            units.push(u);
        }
    }
    if !units.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for u in &units {
            let _ = write!(w, "    <Unit name=\"{}\">", esc(u));
            if let Some(e) = unit_exponents(u).filter(|e| *e != [0; 4]) {
                let _ = write!(w, "<BaseUnit");
                for (name, k) in ["kg", "m", "s", "rad"].iter().zip(e) {
                    if k != 0 {
                        let _ = write!(w, " {name}=\"{k}\"");
                    }
                }
                let _ = write!(w, "/>");
            }
            let display = match *u {
                "rad" => Some("deg"),
                "rad/s" => Some("deg/s"),
                _ => None,
            };
            if let Some(d) = display {
                let _ = write!(w, "<DisplayUnit name=\"{d}\" factor=\"{}\"/>", num(DEG_PER_RAD));
            }
            let _ = writeln!(w, "</Unit>");
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }
    if info.variables.iter().any(|v| v.declared_type == Some(FILE_TYPE)) {
        let _ = writeln!(
            w,
            "  <TypeDefinitions>\n    <StringType name=\"{FILE_TYPE}\" description=\"a path to a file; a master resolves a relative path against \
             the file that gives the value\"/>\n  </TypeDefinitions>"
        );
    }
    let _ = writeln!(w, "  <LogCategories>");
    for c in LOG_CATEGORIES {
        let _ = writeln!(
            w,
            "    <Category name=\"{}\" description=\"{}\"/>",
            esc(c.name),
            esc(&c.description.replace("fmi2", "fmi3"))
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
    if let Some(d) = info.default_experiment {
        let _ = writeln!(
            w,
            "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
            num(d.start),
            num(d.stop),
            num(d.step)
        );
    }
    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VR}\" description=\"Simulation time\" causality=\"independent\" \
         variability=\"continuous\" unit=\"s\"/>"
    );
    for v in &info.variables {
        let element = match v.ty {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        };
        let _ = write!(w, "    <{element} name=\"{}\" valueReference=\"{}\"", esc(&v.name), v.vr);
        if !v.description.is_empty() {
            let _ = write!(w, " description=\"{}\"", esc(&v.description));
        }
        let _ = write!(
            w,
            " causality=\"{}\" variability=\"{}\"",
            v.causality.as_str(),
            v.variability.as_str()
        );
        if let Some(t) = v.declared_type {
            let _ = write!(w, " declaredType=\"{}\"", esc(t));
        }
        if let Some(i) =
            v.initial.filter(|_| !matches!(v.causality, Causality::Input | Causality::Independent))
        {
            let _ = write!(w, " initial=\"{}\"", i.as_str());
        }
        match v.ty {
            VarType::Real => {
                for (name, x) in [("min", v.min), ("max", v.max)] {
                    if let Some(x) = x {
                        let _ = write!(w, " {name}=\"{}\"", num(x));
                    }
                }
                if let Some(u) = v.unit {
                    let _ = write!(w, " unit=\"{}\"", esc(u));
                }
                if let Some(d) = v.display_unit {
                    let _ = write!(w, " displayUnit=\"{}\"", esc(d));
                }
                if let Some(Start::Real(x)) = v.start {
                    let _ = write!(w, " start=\"{}\"", num(x));
                }
            }
            VarType::Integer => {
                for (name, x) in [("min", v.min), ("max", v.max)] {
                    if let Some(x) = x {
                        let _ = write!(w, " {name}=\"{}\"", x as i64);
                    }
                }
                if let Some(Start::Integer(x)) = v.start {
                    let _ = write!(w, " start=\"{x}\"");
                }
            }
            VarType::Boolean => {
                if let Some(Start::Boolean(x)) = v.start {
                    let _ = write!(w, " start=\"{x}\"");
                }
            }
            VarType::String => {}
        }
        match (&v.ty, &v.start) {
            (VarType::String, Some(Start::String(s))) => {
                let _ = writeln!(w, ">\n      <Start value=\"{}\"/>\n    </{element}>", esc(s));
            }
            _ => {
                let _ = writeln!(w, "/>");
            }
        }
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    for v in info.variables.iter().filter(|v| v.causality == Causality::Output) {
        let _ = writeln!(w, "    <Output valueReference=\"{}\"/>", v.vr);
    }
    // As in FMI 2.0: outputs whose initial value is computed, and calculated parameters.
    for v in info.variables.iter().filter(|v| {
        (v.causality == Causality::Output
            && matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated)))
            || v.causality == Causality::CalculatedParameter
    }) {
        let _ = writeln!(w, "    <InitialUnknown valueReference=\"{}\"/>", v.vr);
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

#[cfg(test)]
mod tests {
    use fmi2_export::ModelBuilder;

    #[test]
    fn the_description_has_the_tables_variables_the_time_and_the_token() {
        let mut b = ModelBuilder::new("D", "a <model>", "2026-12-12T00:00:00Z");
        b.real("x").parameter(1.5).unit("rad").range(0.0, 3.0).desc("an angle").add();
        b.int("n").parameter(3).range(1.0, 7.0).add();
        b.boolean("on").parameter(true).add();
        b.string("db").parameter("a&b.json").file().add();
        b.real("y").output().unit("m").add();
        let info = b.finish();
        let xml = super::model_description(&info);
        assert!(
            xml.contains(&format!("instantiationToken=\"{}\"", info.guid))
                && xml.contains("description=\"a &lt;model&gt;\""),
            "{xml}"
        );
        assert!(xml.contains("<Float64 name=\"time\" valueReference=\"1000000000\""), "{xml}");
        assert!(
            xml.contains("<Unit name=\"s\"><BaseUnit s=\"1\"/></Unit>"),
            "the time's unit is declared:\n{xml}"
        );
        assert!(
            xml.contains("<Unit name=\"rad\"><BaseUnit rad=\"1\"/><DisplayUnit name=\"deg\""),
            "{xml}"
        );
        assert!(
            xml.contains(
                "<Float64 name=\"x\" valueReference=\"0\" description=\"an angle\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\" \
                 min=\"0.0\" max=\"3.0\" unit=\"rad\" displayUnit=\"deg\" start=\"1.5\"/>"
            ),
            "{xml}"
        );
        assert!(
            xml.contains("<Int32 name=\"n\" valueReference=\"1\"")
                && xml.contains("min=\"1\" max=\"7\" start=\"3\"/>"),
            "{xml}"
        );
        assert!(
            xml.contains("<Boolean name=\"on\" valueReference=\"2\"")
                && xml.contains("start=\"true\"/>"),
            "{xml}"
        );
        assert!(
            xml.contains("declaredType=\"File\"")
                && xml.contains("<Start value=\"a&amp;b.json\"/>"),
            "{xml}"
        );
        assert!(xml.contains("<StringType name=\"File\""), "{xml}");
        assert!(xml.contains("<Output valueReference=\"4\"/>"), "{xml}");
        let order = [
            "<CoSimulation",
            "<UnitDefinitions>",
            "<TypeDefinitions>",
            "<LogCategories>",
            "<ModelVariables>",
            "<ModelStructure>",
        ];
        let at: Vec<usize> = order.iter().map(|e| xml.find(e).unwrap()).collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "the schema's element order:\n{xml}");
    }

    #[test]
    fn the_instances_messages_reach_an_fmi3_importer_in_its_names() {
        let m = crate::ffi::fmi3_names("fmi2GetReal: value reference 3 is Integer \"n\", not Real; fmi2DeSerializeFMUstate; fmi2DoStep");
        assert_eq!(m, "fmi3GetFloat64: value reference 3 is Int32 \"n\", not Float64; fmi3DeserializeFMUState; fmi3DoStep");
    }
}
