//! modelDescription.xml of FMI 3.0, read by `fmi_schema::fmi3` (which checks FMI 3.0's
//! rules) into the same [`ModelDescription`] as FMI 2.0 so that plans, records and
//! connections treat both alike, with the exact FMI 3.0 type of each variable kept beside
//! it ([`TypeMap`]) for the instance's getters and setters.
//!
//! Float64 and Float32 read as Real; Int8–Int64, UInt8–UInt64 and Enumeration as Integer
//! (read and set as i128, exactly over each type's range; carried between FMUs and into
//! results as f64, exactly up to 2^53); Boolean; String. Arrays (a `<Dimension>`), Binary and
//! Clock variables and structural parameters are kept with the reason rampsim cannot
//! exchange them, and refused by name when a system uses them.

use crate::error::{Error, Result};
use crate::fmi3::{Type3, TypeMap};
// The FMI 2.0 types the rest of the crate reads (`md` re-exports them).
use fmi_schema::fmi3::{self, Values};
use fmi_schema::{
    BoolAttrs, CoSimulation, DefaultExperiment, IntAttrs, ModelDescription, ModelStructure,
    ModelVariables, RealAttrs, ScalarVariable, StrAttrs, Unknown, Unknowns,
};
use fmi_schema::{Causality, Element3, Variability};

pub use fmi_schema::fmi3::float32_misfit;

/// A variable of FMI 3.0 as the FMI 2.0-shaped variable plans and records use, with the
/// reason rampsim cannot exchange it, if so.
fn scalar(v: fmi3::Variable) -> ScalarVariable {
    let mut unsupported = None;
    let causality = v.causality.map(|c| match c {
        fmi3::Causality::StructuralParameter => {
            unsupported = Some(
                "a structural parameter (set in configuration mode, which rampsim does not enter)"
                    .to_string(),
            );
            Causality::Parameter
        }
        // Every other FMI 3.0 causality is spelled as in FMI 2.0.
        c => Causality::parse(c.as_str()).unwrap_or(Causality::Local),
    });
    if v.dimensions > 0 {
        unsupported = Some(format!(
            "an array ({} dimension{}); rampsim exchanges scalars",
            v.dimensions,
            if v.dimensions == 1 { "" } else { "s" }
        ));
    }
    let variability = v.variability.or(Some(if v.element.is_float() {
        Variability::Continuous
    } else {
        Variability::Discrete
    }));
    let mut sv = ScalarVariable {
        name: v.name,
        value_reference: v.value_reference,
        description: v.description,
        causality,
        variability,
        initial: v.initial,
        ..Default::default()
    };
    // A UInt64 value beyond i64 is kept out of the listing, not refused.
    let int = |x: Option<i128>| x.and_then(|x| i64::try_from(x).ok());
    match v.values {
        Values::Float { min, max, unit, display_unit, start } => {
            sv.real = Some(RealAttrs {
                declared_type: v.declared_type,
                unit,
                display_unit,
                min,
                max,
                // An array lists several values; the first is enough for a listing.
                start: start.first().copied(),
            })
        }
        Values::Int { min, max, start } => {
            let attrs = IntAttrs {
                declared_type: v.declared_type,
                min: int(min),
                max: int(max),
                start: int(start.first().copied()),
            };
            if v.element == Element3::Enumeration {
                sv.enumeration = Some(attrs);
            } else {
                sv.integer = Some(attrs);
            }
        }
        Values::Boolean { start } => sv.boolean = Some(BoolAttrs { start }),
        Values::String { start } => {
            sv.string = Some(StrAttrs { declared_type: None, start: start.into_iter().next() })
        }
        Values::Other => {
            // Binary and Clock: listed, never exchanged.
            unsupported = Some(format!("of type {}", v.element));
            sv.string = Some(StrAttrs { declared_type: None, start: None });
        }
    }
    sv.unsupported = unsupported;
    sv
}

/// Reads an FMI 3.0 model description (fmiVersion 3.0 or 3.0.x) from its parsed document,
/// refusing what FMI 3.0 forbids with the element, attribute and line (see
/// `fmi_schema::fmi3`: another version, an element the schema does not define there, a
/// value reference used twice, more than one independent variable, a min above a max, a
/// min, max or start outside the range of its type, a start outside its min and max), and
/// an FMU that needs its execution tool.
pub fn from_document(doc: &roxmltree::Document) -> Result<(ModelDescription, TypeMap)> {
    let md = fmi3::ModelDescription::from_document(doc)?;
    let model_exchange = match md.model_exchange {
        Some(me) if me.needs_execution_tool => {
            let root = doc.root_element();
            let node = root.children().find(|c| c.has_tag_name("ModelExchange"));
            return Err(Error::ModelDescription {
                line: node.map(|n| doc.text_pos_at(n.range().start).row as usize),
                msg: "the FMU needs its execution tool, which rampsim does not provide".into(),
            });
        }
        Some(me) => Some(fmi_schema::ModelExchange {
            model_identifier: me.model_identifier,
            completed_integrator_step_not_needed: !me.needs_completed_integrator_step,
            ..Default::default()
        }),
        None => None,
    };
    let co_simulation = match md.co_simulation {
        Some(cs) => {
            if cs.needs_execution_tool {
                let root = doc.root_element();
                let node = root.children().find(|c| c.has_tag_name("CoSimulation"));
                return Err(Error::ModelDescription {
                    line: node.map(|n| doc.text_pos_at(n.range().start).row as usize),
                    msg: "the FMU needs its execution tool, which rampsim does not provide".into(),
                });
            }
            Some(CoSimulation {
                model_identifier: cs.model_identifier,
                can_handle_variable_communication_step_size: cs
                    .can_handle_variable_communication_step_size,
                can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
                can_serialize_fmu_state: cs.can_serialize_fmu_state,
                can_be_instantiated_only_once_per_process: cs
                    .can_be_instantiated_only_once_per_process,
                ..Default::default()
            })
        }
        None => None,
    };
    let mut types = TypeMap::new();
    let mut variables = Vec::new();
    let structure = md.model_structure;
    for mut v in md.model_variables {
        if let Some(t) = Type3::parse(v.element.as_str()) {
            types.insert(v.value_reference, (t, v.name.clone()));
        }
        let aliases = std::mem::take(&mut v.aliases);
        let sv = scalar(v);
        variables.push(sv.clone());
        // An alias is the same variable under another name (as FMI 2.0 writes aliases: a
        // second ScalarVariable of the same value reference), with its own description and
        // display unit (else the variable's).
        for a in aliases {
            let mut alias = sv.clone();
            alias.name = a.name;
            alias.description = a.description;
            if let (Some(r), Some(d)) = (alias.real.as_mut(), a.display_unit) {
                r.display_unit = Some(d);
            }
            variables.push(alias);
        }
    }
    // The outputs as FMI 2.0 lists them (1-based indices of the variables), with the
    // dependencies FMI 3.0 gives by value reference, for the plan's loop check.
    let mut first: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
    for (i, v) in variables.iter().enumerate() {
        first.entry(v.value_reference).or_insert(i + 1);
    }
    let index_of = |vr: u32| first.get(&vr).copied();
    let outputs = structure
        .outputs
        .iter()
        .filter_map(|&vr| {
            let index = index_of(vr)?;
            let dependencies = structure
                .output_dependencies
                .get(&vr)
                .map(|d| d.iter().filter_map(|&x| index_of(x)).collect());
            Some(Unknown { index, dependencies })
        })
        .collect();
    // One state per continuous-state derivative (Model Exchange), as FMI 2.0's <Derivatives>.
    let derivatives = structure
        .continuous_state_derivatives
        .iter()
        .filter_map(|&vr| Some(Unknown { index: index_of(vr)?, dependencies: None }))
        .collect::<Vec<_>>();
    let model_structure = ModelStructure {
        outputs: Some(Unknowns { unknowns: outputs }),
        derivatives: (!derivatives.is_empty()).then_some(Unknowns { unknowns: derivatives }),
        ..Default::default()
    };
    let event_indicators = structure.event_indicators.len() as u32;
    let default_experiment: Option<DefaultExperiment> = md.default_experiment;
    let md = ModelDescription {
        fmi_version: md.fmi_version,
        model_name: md.model_name,
        guid: md.instantiation_token,
        description: md.description,
        generation_tool: md.generation_tool,
        variable_naming_convention: md.variable_naming_convention,
        co_simulation,
        model_exchange,
        number_of_event_indicators: (event_indicators > 0).then_some(event_indicators),
        unit_definitions: md.unit_definitions,
        type_definitions: None,
        default_experiment,
        model_variables: ModelVariables { variables },
        model_structure,
        ..Default::default()
    };
    Ok((md, types))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TYPES: &str = include_str!("../../../tests/fmus/Fmi3Types.xml");

    fn read(xml: &str) -> Result<(ModelDescription, TypeMap)> {
        from_document(&fmi_schema::document(xml)?)
    }

    /// The error of reading `xml`, with its line.
    fn refused(xml: &str) -> (String, Option<usize>) {
        match read(xml) {
            Err(Error::ModelDescription { line, msg }) => (msg, line),
            other => panic!(
                "not refused as a model description: {:?}",
                other.map(|(md, _)| md.model_name)
            ),
        }
    }

    /// Fmi3Types.xml with one line edited.
    fn edited(from: &str, to: &str) -> String {
        assert!(TYPES.contains(from), "{from}");
        TYPES.replacen(from, to, 1)
    }

    /// The line of `needle` in `xml`.
    fn line_of(xml: &str, needle: &str) -> usize {
        xml.lines().position(|l| l.contains(needle)).expect("the edited line") + 1
    }

    #[test]
    fn the_project_s_descriptions_and_the_c_test_fmu_s_read() {
        for xml in [
            TYPES,
            include_str!("../../../modelDescription/3.0/ExtremumSeeking.xml"),
            include_str!("../../../modelDescription/3.0/ShipRampShip.xml"),
            include_str!("../../../modelDescription/3.0/FinLqr.xml"),
        ] {
            read(xml).expect("an FMI 3.0 description");
        }
        for v in ["3.0", "3.0.2", "3.0-beta.2", "3.0.1-rc.1"] {
            read(&TYPES.replacen(r#"fmiVersion="3.0""#, &format!(r#"fmiVersion="{v}""#), 1))
                .expect(v);
        }
    }

    #[test]
    fn another_fmi_version_than_3_0_is_refused() {
        // Regression: fmiVersion="3.1" was read as FMI 3.0.
        for v in ["3.1", "3.10", "3", "3.0.x", "3.0.1.2"] {
            let (msg, line) =
                refused(&TYPES.replacen(r#"fmiVersion="3.0""#, &format!(r#"fmiVersion="{v}""#), 1));
            assert_eq!(msg, format!("<fmiModelDescription> fmiVersion=\"{v}\" is not FMI 3.0 (3.0 or 3.0.x); rampsim reads FMI 2.0 and FMI 3.0"));
            assert_eq!(line, Some(2));
        }
    }

    #[test]
    fn elements_fmi_3_0_does_not_define_are_refused_with_their_line() {
        let cases = [
            (
                r#"  <DefaultExperiment"#,
                r#"  <Extras/><DefaultExperiment"#,
                "<Extras> is not an element FMI 3.0 defines in <fmiModelDescription>",
            ),
            (
                r#"<Int8 name="i8_in" valueReference="7" causality="input" variability="discrete" start="0"/>"#,
                r#"<Int8 name="i8_in" valueReference="7" causality="input" variability="discrete" start="0"><Start value="1"/></Int8>"#,
                "<Start> is not an element FMI 3.0 defines in <Int8>",
            ),
            (
                r#"<Float64 name="u""#,
                r#"<Real name="r" valueReference="99"/><Float64 name="u""#,
                "<Real> is not an element FMI 3.0 defines in <ModelVariables>",
            ),
            (
                r#"    <Output valueReference="2"/>"#,
                r#"    <Output valueReference="2"/><Outputs valueReference="4"/>"#,
                "<Outputs> is not an element FMI 3.0 defines in <ModelStructure>",
            ),
        ];
        for (from, to, want) in cases {
            let xml = edited(from, to);
            let (msg, line) = refused(&xml);
            assert_eq!(msg, want);
            assert_eq!(line, Some(line_of(&xml, to)), "{want}");
        }
        // Annotations hold any tool's XML.
        read(&edited("</fmiModelDescription>", "<Annotations><Annotation type=\"t\"><Anything/></Annotation></Annotations></fmiModelDescription>"))
            .expect("the content of <Annotations> is the tools' own");
    }

    #[test]
    fn a_value_reference_of_two_variables_and_a_second_independent_variable_are_refused() {
        let to =
            r#"<Float64 name="y" valueReference="1" causality="output" variability="continuous"/>"#;
        let xml = edited(
            r#"<Float64 name="y" valueReference="2" causality="output" variability="continuous"/>"#,
            to,
        );
        let (msg, line) = refused(&xml);
        assert_eq!(
            msg,
            format!("<Float64 name=\"y\"> valueReference=\"1\" is that of \"u\" (line {}); each variable has its own", line_of(&xml, "name=\"u\""))
        );
        assert_eq!(line, Some(line_of(&xml, to)));
        let to = r#"<Float64 name="angle" valueReference="99" causality="independent" variability="continuous"/><Float64 name="u""#;
        let xml = edited(r#"<Float64 name="u""#, to);
        let (msg, _) = refused(&xml);
        assert!(
            msg.starts_with("<Float64 name=\"angle\"> causality=\"independent\": \"time\" (line 6) is the independent variable already"),
            "{msg}"
        );
        let xml = edited(
            r#"<Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>"#,
            r#"<Int32 name="time" valueReference="0" causality="independent" variability="discrete"/>"#,
        );
        assert!(refused(&xml)
            .0
            .contains("the independent variable is a Float32 or Float64 without a start"));
    }

    #[test]
    fn bounds_and_start_values_outside_their_type_or_each_other_are_refused() {
        let i8_in = r#"<Int8 name="i8_in" valueReference="7" causality="input" variability="discrete" start="0"/>"#;
        let f32_in = r#"<Float32 name="f32_in" valueReference="5" causality="input" variability="continuous" start="0"/>"#;
        let u = r#"<Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0">"#;
        let cases = [
            // Regression: start="300" for an Int8 was read (and kept out of the range check).
            (
                i8_in,
                i8_in.replace(r#"start="0""#, r#"start="300""#),
                "<Int8 name=\"i8_in\">: start=\"300\" is outside the range of Int8 (-128 to 127)",
            ),
            (i8_in, i8_in.replace(r#"start="0""#, r#"min="-200""#), "<Int8 name=\"i8_in\">: min=\"-200\" is outside the range of Int8 (-128 to 127)"),
            (i8_in, i8_in.replace(r#"start="0""#, r#"min="5" max="4""#), "<Int8 name=\"i8_in\">: min = 5 is above max = 4"),
            (i8_in, i8_in.replace(r#"start="0""#, r#"start="9" max="4""#), "<Int8 name=\"i8_in\">: start = 9 is outside its min and max (-128 to 4)"),
            (u, u.replace(r#"start="0""#, r#"min="2" max="1""#), "<Float64 name=\"u\">: min = 2 is above max = 1"),
            (u, u.replace(r#"start="0""#, r#"start="3" max="1""#), "<Float64 name=\"u\">: start = 3 is outside its min and max (none to 1)"),
            (
                f32_in,
                f32_in.replace(r#"start="0""#, r#"start="1e-46""#),
                "<Float32 name=\"f32_in\">: start=\"1e-46\" is below the smallest Float32 (1e-45), which would make it 0",
            ),
            (
                f32_in,
                f32_in.replace(r#"start="0""#, r#"max="1e39""#),
                "<Float32 name=\"f32_in\">: max=\"1e39\" is beyond the largest Float32 (3.4028235e38)",
            ),
        ];
        for (from, to, want) in cases {
            let xml = edited(from, &to);
            let (msg, line) = refused(&xml);
            assert_eq!(msg, want);
            assert_eq!(line, Some(line_of(&xml, &to)), "{want}");
        }
        // A simple type with min above max, and a variable's start outside its type's bounds.
        let types = r#"  <TypeDefinitions><Float64Type name="Angle" min="1" max="0"/><Int16Type name="Small" min="0" max="9"/></TypeDefinitions>
  <ModelVariables>"#;
        let xml = edited("  <ModelVariables>", types);
        assert_eq!(
            refused(&xml),
            (
                "<Float64Type name=\"Angle\">: min = 1 is above max = 0".to_string(),
                Some(line_of(&xml, "Angle"))
            )
        );
        let xml = edited(
            "  <ModelVariables>",
            &types.replace(r#"min="1" max="0""#, r#"min="0" max="1""#),
        );
        let xml = xml.replacen(
            r#"<UInt16 name="u16_in" valueReference="9" causality="input" variability="discrete" start="0"/>"#,
            r#"<Int16 name="u16_in" valueReference="9" causality="input" variability="discrete" declaredType="Small" start="10"/>"#,
            1,
        );
        assert_eq!(
            refused(&xml).0,
            "<Int16 name=\"u16_in\">: start = 10 is outside its min and max (0 to 9)"
        );
    }

    #[test]
    fn an_alias_is_the_variable_under_another_name_and_a_name_is_used_once() {
        let (md, types) = read(TYPES).expect("read");
        let (u, alias) = (md.variable("u").expect("u"), md.variable("gain.u").expect("alias"));
        assert_eq!((alias.value_reference, alias.causality()), (u.value_reference, u.causality()));
        assert_eq!(alias.description.as_deref(), Some("u under its block's name"));
        assert_eq!(md.variable("tag").expect("a String's alias").value_reference, 19);
        // The type map keeps the variable's own name for the value reference.
        assert_eq!(types[&1].1, "u");
        let gain_u = r#"<Alias name="gain.u" description="u under its block's name"/>"#;
        let (msg, line) = refused(&edited(gain_u, r#"<Alias name="time"/>"#));
        assert!(msg.contains("alias \"time\" is a name declared already (line 6)"), "{msg}");
        assert_eq!(line, Some(line_of(TYPES, gain_u)));
        // An alias named as a later variable: that variable is the second declaration.
        let (msg, _) = refused(&edited(gain_u, r#"<Alias name="k"/>"#));
        assert!(msg.contains("variable \"k\" is declared twice"), "{msg}");
        let (msg, _) =
            refused(&edited(r#"<Alias name="tag"/>"#, r#"<Alias name="tag" displayUnit="m"/>"#));
        assert!(msg.contains("only a Float variable's alias may have"), "{msg}");
    }
}
