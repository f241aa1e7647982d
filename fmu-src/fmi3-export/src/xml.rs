//! The FMI 3.0 modelDescription.xml of a model, written from the same variable table as
//! its FMI 2.0 one (`fmi_export_core::fmi2_xml`): the same variables, value references, units,
//! start values and ranges, in FMI 3.0's elements, with the independent variable FMI 3.0
//! asks for and the GUID as the instantiation token, as `fmi_schema::fmi3`'s type, which
//! writes the text.

use fmi_export_core::units::schema_unit;
use fmi_export_core::vars::{
    Causality, Initial, ModelInfo, Start, VarType, FILE_TYPE, LOG_CATEGORIES,
};
use fmi_schema::fmi3::{self, Bounds, SimpleType, Values, Variable};
use fmi_schema::{Category, DefaultExperiment, Element3, UnitDefinitions};

/// The value reference of `time`, the independent variable: one FMI 2.0 has no variable
/// for, so it lies outside the table's references.
pub const TIME_VR: u32 = 1_000_000_000;

/// The units the variables name, in their order of first use (`time`'s second first).
fn units(info: &ModelInfo) -> UnitDefinitions {
    let mut names: Vec<&str> = Vec::new();
    for u in std::iter::once("s").chain(info.variables.iter().filter_map(|v| v.unit)) {
        if !names.contains(&u) {
            names.push(u);
        }
    }
    UnitDefinitions { units: names.into_iter().map(schema_unit).collect() }
}

/// A variable of the table in FMI 3.0's element for its type.
fn variable(v: &fmi_export_core::vars::Variable) -> Variable {
    let (element, values) = match v.ty {
        VarType::Real => (
            Element3::Float64,
            Values::Float {
                min: v.min,
                max: v.max,
                unit: v.unit.map(str::to_string),
                display_unit: v.display_unit.map(str::to_string),
                start: match v.start {
                    Some(Start::Real(x)) => vec![x],
                    _ => vec![],
                },
            },
        ),
        VarType::Integer => (
            Element3::Int32,
            Values::Int {
                min: v.min.map(|x| x as i64 as i128),
                max: v.max.map(|x| x as i64 as i128),
                start: match v.start {
                    Some(Start::Integer(x)) => vec![x.into()],
                    _ => vec![],
                },
            },
        ),
        VarType::Boolean => (
            Element3::Boolean,
            Values::Boolean {
                start: match v.start {
                    Some(Start::Boolean(x)) => Some(x.to_string()),
                    _ => None,
                },
            },
        ),
        VarType::String => (
            Element3::String,
            Values::String {
                start: match &v.start {
                    Some(Start::String(s)) => vec![s.to_string()],
                    _ => vec![],
                },
            },
        ),
    };
    Variable {
        description: (!v.description.is_empty()).then(|| v.description.to_string()),
        causality: fmi3::Causality::parse(v.causality.as_str()),
        variability: Some(v.variability),
        declared_type: v.declared_type.map(str::to_string),
        initial: v
            .initial
            .filter(|_| !matches!(v.causality, Causality::Input | Causality::Independent)),
        values,
        ..Variable::new(element, &v.name, v.vr)
    }
}

/// `info`'s FMI 3.0 model description: the table's variables after the independent
/// `time`, the GUID as the instantiation token.
pub fn description(info: &ModelInfo) -> fmi3::ModelDescription {
    let mut md = fmi3::ModelDescription::new(info.model_identifier, &info.guid);
    md.description = Some(info.description.to_string());
    md.generation_tool = Some(format!("ramp-craft fmi3-export {}", env!("CARGO_PKG_VERSION")));
    md.generation_date_and_time = Some(info.generation_date.to_string());
    md.variable_naming_convention = Some("structured".into());
    md.co_simulation = Some(fmi3::CoSimulation {
        model_identifier: info.model_identifier.into(),
        can_handle_variable_communication_step_size: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        ..Default::default()
    });
    md.unit_definitions = Some(units(info));
    if info.variables.iter().any(|v| v.declared_type == Some(FILE_TYPE)) {
        md.type_definitions = Some(vec![SimpleType {
            element: "StringType".into(),
            name: FILE_TYPE.into(),
            description: Some(
                "a path to a file; a master resolves a relative path against the file that \
                 gives the value"
                    .into(),
            ),
            bounds: Bounds::None,
        }]);
    }
    md.log_categories = Some(
        LOG_CATEGORIES
            .iter()
            .map(|c| Category {
                name: c.name.into(),
                description: Some(c.description.replace("fmi2", "fmi3")),
            })
            .collect(),
    );
    md.default_experiment = info.default_experiment.map(|d| DefaultExperiment {
        start_time: Some(d.start),
        stop_time: Some(d.stop),
        tolerance: None,
        step_size: Some(d.step),
    });
    let mut time = Variable::new(Element3::Float64, "time", TIME_VR);
    time.description = Some("Simulation time".into());
    time.causality = Some(fmi3::Causality::Independent);
    time.variability = Some(fmi_schema::Variability::Continuous);
    if let Values::Float { unit, .. } = &mut time.values {
        *unit = Some("s".into());
    }
    md.model_variables = std::iter::once(time).chain(info.variables.iter().map(variable)).collect();
    let outputs = info.variables.iter().filter(|v| v.causality == Causality::Output);
    md.model_structure.outputs = outputs.map(|v| v.vr).collect();
    // As in FMI 2.0: outputs whose initial value is computed, and calculated parameters.
    md.model_structure.initial_unknowns = info
        .variables
        .iter()
        .filter(|v| {
            (v.causality == Causality::Output
                && matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|v| v.vr)
        .collect();
    md
}

/// The text of `info`'s FMI 3.0 model description.
pub fn model_description(info: &ModelInfo) -> String {
    description(info).to_xml()
}

#[cfg(test)]
mod tests {
    use fmi_export_core::ModelBuilder;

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
