//! The writer: an FMI 3.0 model description as indented XML, one element per line (a
//! unit with its base and display units on one line).

use super::{Bounds, ModelDescription, Values, Variable};
use crate::fmi2::write::{
    attr, document_start, flag, log_categories_and_experiment, real_attr, write_units,
};
use crate::{escape, number, Causality3, Initial, Variability};
use std::fmt::Write;

/// ` min="…" max="…"` of a type or a variable.
fn bounds(a: &mut String, b: &Bounds) {
    match *b {
        Bounds::Float(min, max) => {
            real_attr(a, "min", min);
            real_attr(a, "max", max);
        }
        Bounds::Int(min, max) => {
            attr(a, "min", min.map(|x| x.to_string()).as_deref());
            attr(a, "max", max.map(|x| x.to_string()).as_deref());
        }
        Bounds::None => {}
    }
}

/// Several values of an attribute as one, separated by spaces (None when there is none).
fn list<T>(values: &[T], text: impl Fn(&T) -> String) -> Option<String> {
    (!values.is_empty()).then(|| values.iter().map(text).collect::<Vec<_>>().join(" "))
}

/// A variable's element, with its `<Start>` children for a String.
fn variable(w: &mut String, v: &Variable) {
    let element = v.element.as_str();
    let mut a = String::new();
    attr(&mut a, "name", Some(&v.name));
    let _ = write!(a, r#" valueReference="{}""#, v.value_reference);
    attr(&mut a, "description", v.description.as_deref());
    attr(&mut a, "causality", v.causality.map(Causality3::as_str));
    attr(&mut a, "variability", v.variability.map(Variability::as_str));
    attr(&mut a, "declaredType", v.declared_type.as_deref());
    attr(&mut a, "initial", v.initial.map(Initial::as_str));
    let mut starts: &[String] = &[];
    match &v.values {
        Values::Float { min, max, unit, display_unit, start } => {
            bounds(&mut a, &Bounds::Float(*min, *max));
            attr(&mut a, "unit", unit.as_deref());
            attr(&mut a, "displayUnit", display_unit.as_deref());
            attr(&mut a, "start", list(start, |x| number(*x)).as_deref());
        }
        Values::Int { min, max, start } => {
            bounds(&mut a, &Bounds::Int(*min, *max));
            attr(&mut a, "start", list(start, |x| x.to_string()).as_deref());
        }
        Values::Boolean { start } => attr(&mut a, "start", start.as_deref()),
        Values::String { start } => starts = start,
        Values::Other => {}
    }
    if starts.is_empty() && v.aliases.is_empty() {
        let _ = writeln!(w, "    <{element}{a}/>");
    } else {
        let _ = writeln!(w, "    <{element}{a}>");
        for s in starts {
            let _ = writeln!(w, "      <Start value=\"{}\"/>", escape(s));
        }
        // After a String's starts, as the schema orders them.
        for al in &v.aliases {
            let mut b = String::new();
            attr(&mut b, "name", Some(&al.name));
            attr(&mut b, "description", al.description.as_deref());
            attr(&mut b, "displayUnit", al.display_unit.as_deref());
            let _ = writeln!(w, "      <Alias{b}/>");
        }
        let _ = writeln!(w, "    </{element}>");
    }
}

impl ModelDescription {
    /// The modelDescription.xml text (UTF-8, with its XML declaration).
    pub fn to_xml(&self) -> String {
        let mut x = document_start(
            [&self.fmi_version, &self.model_name],
            ("instantiationToken", &self.instantiation_token),
            [
                self.description.as_deref(),
                self.generation_tool.as_deref(),
                self.generation_date_and_time.as_deref(),
                self.variable_naming_convention.as_deref(),
            ],
            "",
        );
        // Writing into a String cannot fail; the results of write! are ignored for that reason.
        let w = &mut x;

        if let Some(me) = &self.model_exchange {
            let mut a = String::new();
            attr(&mut a, "modelIdentifier", Some(&me.model_identifier));
            if me.needs_execution_tool {
                flag(&mut a, "needsExecutionTool", true);
            }
            flag(&mut a, "needsCompletedIntegratorStep", me.needs_completed_integrator_step);
            let _ = writeln!(w, "  <ModelExchange{a}/>");
        }
        if let Some(cs) = &self.co_simulation {
            let mut a = String::new();
            attr(&mut a, "modelIdentifier", Some(&cs.model_identifier));
            if cs.needs_execution_tool {
                flag(&mut a, "needsExecutionTool", true);
            }
            flag(
                &mut a,
                "canHandleVariableCommunicationStepSize",
                cs.can_handle_variable_communication_step_size,
            );
            flag(&mut a, "canGetAndSetFMUState", cs.can_get_and_set_fmu_state);
            flag(&mut a, "canSerializeFMUState", cs.can_serialize_fmu_state);
            if cs.can_be_instantiated_only_once_per_process {
                flag(&mut a, "canBeInstantiatedOnlyOncePerProcess", true);
            }
            flag(&mut a, "hasEventMode", cs.has_event_mode);
            flag(&mut a, "providesIntermediateUpdate", cs.provides_intermediate_update);
            flag(
                &mut a,
                "canReturnEarlyAfterIntermediateUpdate",
                cs.can_return_early_after_intermediate_update,
            );
            let _ = writeln!(w, "  <CoSimulation{a}/>");
        }

        write_units(w, &self.unit_definitions, true);

        if let Some(types) = &self.type_definitions {
            let _ = writeln!(w, "  <TypeDefinitions>");
            for t in types {
                let mut a = String::new();
                attr(&mut a, "name", Some(&t.name));
                attr(&mut a, "description", t.description.as_deref());
                bounds(&mut a, &t.bounds);
                let _ = writeln!(w, "    <{}{a}/>", t.element);
            }
            let _ = writeln!(w, "  </TypeDefinitions>");
        }

        log_categories_and_experiment(w, &self.log_categories, &self.default_experiment);

        let _ = writeln!(w, "  <ModelVariables>");
        for v in &self.model_variables {
            variable(w, v);
        }
        let _ = writeln!(w, "  </ModelVariables>");

        let _ = writeln!(w, "  <ModelStructure>");
        for vr in &self.model_structure.outputs {
            if let Some(d) = self.model_structure.output_dependencies.get(vr) {
                let list: Vec<String> = d.iter().map(u32::to_string).collect();
                let _ = writeln!(
                    w,
                    "    <Output valueReference=\"{vr}\" dependencies=\"{}\"/>",
                    list.join(" ")
                );
                continue;
            }
            let _ = writeln!(w, "    <Output valueReference=\"{vr}\"/>");
        }
        for vr in &self.model_structure.continuous_state_derivatives {
            let _ = writeln!(w, "    <ContinuousStateDerivative valueReference=\"{vr}\"/>");
        }
        for vr in &self.model_structure.initial_unknowns {
            let _ = writeln!(w, "    <InitialUnknown valueReference=\"{vr}\"/>");
        }
        for vr in &self.model_structure.event_indicators {
            let _ = writeln!(w, "    <EventIndicator valueReference=\"{vr}\"/>");
        }
        let _ = writeln!(w, "  </ModelStructure>");
        let _ = writeln!(w, "</fmiModelDescription>");
        x
    }
}

#[cfg(test)]
mod tests {
    use super::super::ModelDescription;

    /// The project's FMI 3.0 descriptions, as written by fmi3-export.
    const OURS: [(&str, &str); 3] = [
        ("ExtremumSeeking", include_str!("../../../../modelDescription/3.0/ExtremumSeeking.xml")),
        ("FinLqr", include_str!("../../../../modelDescription/3.0/FinLqr.xml")),
        ("ShipRampShip", include_str!("../../../../modelDescription/3.0/ShipRampShip.xml")),
    ];

    #[test]
    fn the_project_s_descriptions_read_and_write_back_to_the_same_bytes() {
        for (name, xml) in OURS {
            let md = ModelDescription::parse(xml).expect(name);
            assert_eq!(md.to_xml(), xml, "{name}");
            assert_eq!(ModelDescription::parse(&md.to_xml()).as_ref(), Ok(&md), "{name}");
        }
    }

    #[test]
    fn a_written_description_reads_back_to_its_value() {
        let xml = include_str!("../../../../tests/fmus/Fmi3Types.xml");
        let mut md = ModelDescription::parse(xml).expect("the C test FMU's description");
        assert_eq!(md.model_variables.iter().map(|v| v.dimensions).sum::<usize>(), 1);
        // The writer writes scalars: an array's dimensions are counted, not modelled.
        md.model_variables.iter_mut().for_each(|v| v.dimensions = 0);
        assert_eq!(ModelDescription::parse(&md.to_xml()), Ok(md));
    }

    #[test]
    fn aliases_are_written_where_the_schema_puts_them_and_read_back() {
        let text = include_str!("../../../../tests/fmus/Fmi3Types.xml");
        let md = ModelDescription::parse(text).expect("the C test FMU's description");
        let u = md.model_variables.iter().find(|v| v.name == "u").expect("u");
        assert_eq!(u.aliases.len(), 1);
        let xml = md.to_xml();
        // A String's aliases after its starts.
        let label = &xml[xml.find("name=\"label\"").expect("label")..];
        assert!(label.find("<Start").expect("start") < label.find("<Alias").expect("alias"));
        // The writer writes scalars: the one array comes back without its dimension.
        let mut want = md.clone();
        want.model_variables.iter_mut().for_each(|v| v.dimensions = 0);
        assert_eq!(ModelDescription::parse(&xml).expect("reads back"), want);
    }

    #[test]
    fn an_output_s_dependencies_are_read_and_written_by_value_reference() {
        let text = include_str!("../../../../tests/fmus/Fmi3Types.xml").replacen(
            r#"<Output valueReference="2"/>"#,
            r#"<Output valueReference="2" dependencies="1 3"/>"#,
            1,
        );
        let md = ModelDescription::parse(&text).expect("read");
        assert_eq!(md.model_structure.output_dependencies.get(&2), Some(&vec![1, 3]));
        let xml = md.to_xml();
        assert!(xml.contains(r#"<Output valueReference="2" dependencies="1 3"/>"#), "{xml}");
        let bad = text.replace(r#"dependencies="1 3""#, r#"dependencies="1 u""#);
        let e = ModelDescription::parse(&bad).unwrap_err().to_string();
        assert!(e.contains("\"u\" is not a value reference"), "{e}");
    }
}
