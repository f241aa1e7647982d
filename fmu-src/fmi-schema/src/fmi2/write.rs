//! The writer: a model description as indented XML, one element per line, each variable
//! preceded by a comment with its index (the number ModelStructure refers to it by).

use crate::*;
use std::fmt::Write;

/// Text escaped for an XML attribute or element (`& < > "`).
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The shortest text that reads back to the same f64 (`INF`, `-INF` and `NaN` as the
/// schema spells them).
pub fn number(x: f64) -> String {
    if x == f64::INFINITY {
        "INF".into()
    } else if x == f64::NEG_INFINITY {
        "-INF".into()
    } else if x.is_nan() {
        "NaN".into()
    } else {
        format!("{x:?}")
    }
}

/// Appends ` name="value"` (escaped) when the value is given.
pub(crate) fn attr(out: &mut String, name: &str, value: Option<&str>) {
    if let Some(v) = value {
        let _ = write!(out, r#" {name}="{}""#, escape(v));
    }
}

pub(crate) fn real_attr(out: &mut String, name: &str, value: Option<f64>) {
    attr(out, name, value.map(number).as_deref());
}

fn int_attr(out: &mut String, name: &str, value: Option<i64>) {
    attr(out, name, value.map(|x| x.to_string()).as_deref());
}

pub(crate) fn flag(out: &mut String, name: &str, value: bool) {
    let _ = write!(out, r#" {name}="{value}""#);
}

/// The XML declaration and the root's start tag with the attributes both versions write,
/// in their order: `fmiVersion` and `modelName`, the GUID or the instantiation token
/// (`token`: its attribute and value), `description`, `generationTool`,
/// `generationDateAndTime` and `variableNamingConvention` when given, then `more`.
pub(crate) fn document_start(
    [version, name]: [&str; 2],
    token: (&str, &str),
    [description, tool, date, naming]: [Option<&str>; 4],
    more: &str,
) -> String {
    let mut root = String::new();
    attr(&mut root, "fmiVersion", Some(version));
    attr(&mut root, "modelName", Some(name));
    attr(&mut root, token.0, Some(token.1));
    attr(&mut root, "description", description);
    attr(&mut root, "generationTool", tool);
    attr(&mut root, "generationDateAndTime", date);
    attr(&mut root, "variableNamingConvention", naming);
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription{root}{more}>\n")
}

/// `<UnitDefinitions>`: each unit's base and display units on lines of their own (FMI 2.0)
/// or on the unit's line (`one_line`, FMI 3.0).
pub(crate) fn write_units(w: &mut String, ud: &Option<UnitDefinitions>, one_line: bool) {
    let Some(ud) = ud else { return };
    let (before, end) = if one_line { ("", "") } else { ("\n      ", "\n    ") };
    let _ = writeln!(w, "  <UnitDefinitions>");
    for u in &ud.units {
        let _ = write!(w, r#"    <Unit name="{}">"#, escape(&u.name));
        if let Some(b) = &u.base_unit {
            let _ = write!(w, "{before}<BaseUnit{}/>", base_unit_attrs(b));
        }
        for d in &u.display_units {
            let _ = write!(w, "{before}<DisplayUnit{}/>", display_unit_attrs(d));
        }
        let _ = writeln!(w, "{end}</Unit>");
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
}

/// The attributes of a `<BaseUnit>`: its exponents that are not 0, a factor other than 1
/// and an offset other than 0.
fn base_unit_attrs(b: &BaseUnit) -> String {
    let mut a = String::new();
    for (k, name) in BaseUnit::NAMES.iter().enumerate() {
        if b.exponents[k] != 0 {
            let _ = write!(a, r#" {name}="{}""#, b.exponents[k]);
        }
    }
    if b.factor != 1.0 {
        real_attr(&mut a, "factor", Some(b.factor));
    }
    if b.offset != 0.0 {
        real_attr(&mut a, "offset", Some(b.offset));
    }
    a
}

/// The attributes of a `<DisplayUnit>`.
fn display_unit_attrs(d: &DisplayUnit) -> String {
    let mut a = String::new();
    attr(&mut a, "name", Some(&d.name));
    real_attr(&mut a, "factor", d.factor);
    real_attr(&mut a, "offset", d.offset);
    a
}

/// `<LogCategories>` and `<DefaultExperiment>`, which FMI 2.0 and FMI 3.0 write alike.
pub(crate) fn log_categories_and_experiment(
    w: &mut String,
    categories: &Option<Vec<Category>>,
    experiment: &Option<DefaultExperiment>,
) {
    if let Some(cats) = categories {
        let _ = writeln!(w, "  <LogCategories>");
        for c in cats {
            let mut a = String::new();
            attr(&mut a, "name", Some(&c.name));
            attr(&mut a, "description", c.description.as_deref());
            let _ = writeln!(w, "    <Category{a}/>");
        }
        let _ = writeln!(w, "  </LogCategories>");
    }
    if let Some(d) = experiment {
        let mut a = String::new();
        real_attr(&mut a, "startTime", d.start_time);
        real_attr(&mut a, "stopTime", d.stop_time);
        real_attr(&mut a, "tolerance", d.tolerance);
        real_attr(&mut a, "stepSize", d.step_size);
        let _ = writeln!(w, "  <DefaultExperiment{a}/>");
    }
}

fn unknowns(w: &mut String, tag: &str, list: &Option<Unknowns>) {
    if let Some(list) = list {
        let _ = writeln!(w, "    <{tag}>");
        for u in &list.unknowns {
            match &u.dependencies {
                None => {
                    let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, u.index);
                }
                Some(d) => {
                    let list: Vec<String> = d.iter().map(usize::to_string).collect();
                    let _ = writeln!(
                        w,
                        r#"      <Unknown index="{}" dependencies="{}"/>"#,
                        u.index,
                        list.join(" ")
                    );
                }
            }
        }
        let _ = writeln!(w, "    </{tag}>");
    }
}

impl ModelDescription {
    /// The modelDescription.xml text (UTF-8, with its XML declaration).
    pub fn to_xml(&self) -> String {
        let mut events = String::new();
        int_attr(
            &mut events,
            "numberOfEventIndicators",
            self.number_of_event_indicators.map(i64::from),
        );
        let mut x = document_start(
            [&self.fmi_version, &self.model_name],
            ("guid", &self.guid),
            [
                self.description.as_deref(),
                self.generation_tool.as_deref(),
                self.generation_date_and_time.as_deref(),
                self.variable_naming_convention.as_deref(),
            ],
            &events,
        );
        // Writing into a String cannot fail; the results of write! are ignored for that reason.
        let w = &mut x;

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
            flag(&mut a, "canInterpolateInputs", cs.can_interpolate_inputs);
            let _ = write!(a, r#" maxOutputDerivativeOrder="{}""#, cs.max_output_derivative_order);
            flag(&mut a, "canRunAsynchronuously", cs.can_run_asynchronuously);
            flag(
                &mut a,
                "canBeInstantiatedOnlyOncePerProcess",
                cs.can_be_instantiated_only_once_per_process,
            );
            flag(
                &mut a,
                "canNotUseMemoryManagementFunctions",
                cs.can_not_use_memory_management_functions,
            );
            flag(&mut a, "canGetAndSetFMUstate", cs.can_get_and_set_fmu_state);
            flag(&mut a, "canSerializeFMUstate", cs.can_serialize_fmu_state);
            flag(&mut a, "providesDirectionalDerivative", cs.provides_directional_derivative);
            let _ = writeln!(w, "  <CoSimulation{a}/>");
        }
        if let Some(me) = &self.model_exchange {
            let mut a = format!(r#" modelIdentifier="{}""#, escape(&me.model_identifier));
            flag(&mut a, "needsExecutionTool", me.needs_execution_tool);
            flag(
                &mut a,
                "completedIntegratorStepNotNeeded",
                me.completed_integrator_step_not_needed,
            );
            flag(
                &mut a,
                "canBeInstantiatedOnlyOncePerProcess",
                me.can_be_instantiated_only_once_per_process,
            );
            flag(&mut a, "canGetAndSetFMUstate", me.can_get_and_set_fmu_state);
            let _ = writeln!(w, "  <ModelExchange{a}/>");
        }

        write_units(w, &self.unit_definitions, false);

        if let Some(td) = &self.type_definitions {
            let _ = writeln!(w, "  <TypeDefinitions>");
            for t in &td.simple_types {
                let mut a = String::new();
                attr(&mut a, "name", Some(&t.name));
                attr(&mut a, "description", t.description.as_deref());
                match (&t.enumeration, t.base) {
                    (Some(e), _) => {
                        let _ = writeln!(w, "    <SimpleType{a}>");
                        let _ = writeln!(w, "      <Enumeration>");
                        for i in &e.items {
                            let mut a = String::new();
                            attr(&mut a, "name", Some(&i.name));
                            int_attr(&mut a, "value", Some(i.value));
                            attr(&mut a, "description", i.description.as_deref());
                            let _ = writeln!(w, "        <Item{a}/>");
                        }
                        let _ = writeln!(w, "      </Enumeration>");
                        let _ = writeln!(w, "    </SimpleType>");
                    }
                    (None, base) => {
                        let _ = writeln!(
                            w,
                            "    <SimpleType{a}><{}/></SimpleType>",
                            base.unwrap_or(VarType::String).name()
                        );
                    }
                }
            }
            let _ = writeln!(w, "  </TypeDefinitions>");
        }

        log_categories_and_experiment(w, &self.log_categories, &self.default_experiment);

        let _ = writeln!(w, "  <ModelVariables>");
        for (i, v) in self.model_variables.variables.iter().enumerate() {
            let _ = writeln!(w, "    <!-- index {} -->", i + 1);
            let mut a = String::new();
            attr(&mut a, "name", Some(&v.name));
            let _ = write!(a, r#" valueReference="{}""#, v.value_reference);
            attr(&mut a, "description", v.description.as_deref());
            attr(&mut a, "causality", v.causality.map(Causality::as_str));
            attr(&mut a, "variability", v.variability.map(Variability::as_str));
            attr(&mut a, "initial", v.initial.map(Initial::as_str));
            let _ = writeln!(w, "    <ScalarVariable{a}>");
            let mut t = String::new();
            let tag = if let Some(r) = &v.real {
                attr(&mut t, "declaredType", r.declared_type.as_deref());
                attr(&mut t, "unit", r.unit.as_deref());
                attr(&mut t, "displayUnit", r.display_unit.as_deref());
                real_attr(&mut t, "min", r.min);
                real_attr(&mut t, "max", r.max);
                real_attr(&mut t, "start", r.start);
                "Real"
            } else if let Some((i, tag)) = v
                .integer
                .as_ref()
                .map(|i| (i, "Integer"))
                .or(v.enumeration.as_ref().map(|i| (i, "Enumeration")))
            {
                attr(&mut t, "declaredType", i.declared_type.as_deref());
                int_attr(&mut t, "min", i.min);
                int_attr(&mut t, "max", i.max);
                int_attr(&mut t, "start", i.start);
                tag
            } else if let Some(b) = &v.boolean {
                attr(&mut t, "start", b.start.as_deref());
                "Boolean"
            } else {
                let s = v.string.clone().unwrap_or_default();
                attr(&mut t, "declaredType", s.declared_type.as_deref());
                attr(&mut t, "start", s.start.as_deref());
                "String"
            };
            let _ = writeln!(w, "      <{tag}{t}/>");
            let _ = writeln!(w, "    </ScalarVariable>");
        }
        let _ = writeln!(w, "  </ModelVariables>");

        let _ = writeln!(w, "  <ModelStructure>");
        unknowns(w, "Outputs", &self.model_structure.outputs);
        unknowns(w, "Derivatives", &self.model_structure.derivatives);
        unknowns(w, "InitialUnknowns", &self.model_structure.initial_unknowns);
        let _ = writeln!(w, "  </ModelStructure>");
        let _ = writeln!(w, "</fmiModelDescription>");
        x
    }
}

#[cfg(test)]
mod tests {
    use crate::*;

    const COMMITTED: [(&str, &str); 3] = [
        ("ExtremumSeeking", include_str!("../../../../modelDescription/ExtremumSeeking.xml")),
        ("FinLqr", include_str!("../../../../modelDescription/FinLqr.xml")),
        ("ShipRampShip", include_str!("../../../../modelDescription/ShipRampShip.xml")),
    ];

    #[test]
    fn the_committed_descriptions_read_and_write_back_to_the_same_text() {
        for (name, text) in COMMITTED {
            let md = ModelDescription::parse(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(md.model_name, name);
            let back = md.to_xml();
            assert!(back == text, "{name}: the written text differs from the read one");
            assert_eq!(ModelDescription::parse(&back).expect("reads back"), md);
        }
    }

    #[test]
    fn every_part_the_writer_knows_reads_back_to_the_same_value() {
        let mut md = ModelDescription::new("All", "{g}");
        md.description = Some("a \"quoted\" <model> & more".into());
        md.unit_definitions = Some(UnitDefinitions {
            units: vec![Unit {
                name: "degC".into(),
                base_unit: Some(BaseUnit {
                    exponents: [0, 0, 0, 0, 1, 0, 0, 0],
                    factor: 1.0,
                    offset: 273.15,
                }),
                display_units: vec![DisplayUnit {
                    name: "degF".into(),
                    factor: Some(1.8),
                    offset: Some(32.0),
                }],
            }],
        });
        md.type_definitions = Some(TypeDefinitions {
            simple_types: vec![
                SimpleType {
                    name: "Mode".into(),
                    description: None,
                    base: None,
                    enumeration: Some(EnumerationType {
                        items: vec![
                            EnumItem {
                                name: "off".into(),
                                value: 1,
                                description: Some("no".into()),
                            },
                            EnumItem { name: "on".into(), value: 2, description: None },
                        ],
                    }),
                },
                SimpleType {
                    name: "File".into(),
                    description: Some("a path".into()),
                    base: Some(VarType::String),
                    enumeration: None,
                },
            ],
        });
        md.log_categories = Some(vec![Category { name: "logAll".into(), description: None }]);
        md.default_experiment = Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: None,
        });
        let vars = &mut md.model_variables.variables;
        vars.push(ScalarVariable {
            causality: Some(Causality::Parameter),
            variability: Some(Variability::Fixed),
            initial: Some(Initial::Exact),
            real: Some(RealAttrs {
                min: Some(f64::NEG_INFINITY),
                max: Some(1e300),
                start: Some(0.1),
                ..Default::default()
            }),
            ..ScalarVariable::new("r", 1)
        });
        vars.push(ScalarVariable {
            enumeration: Some(IntAttrs {
                declared_type: Some("Mode".into()),
                start: Some(2),
                ..Default::default()
            }),
            ..ScalarVariable::new("m", 2)
        });
        vars.push(ScalarVariable {
            boolean: Some(BoolAttrs { start: Some("true".into()) }),
            ..ScalarVariable::new("b", 3)
        });
        vars.push(ScalarVariable {
            string: Some(StrAttrs {
                declared_type: Some("File".into()),
                start: Some("a&b.json".into()),
            }),
            ..ScalarVariable::new("f", 4)
        });
        md.model_structure.outputs =
            Some(Unknowns { unknowns: vec![Unknown { index: 1, dependencies: None }] });
        let back = ModelDescription::parse(&md.to_xml()).expect("reads back");
        assert_eq!(back, md);
        assert_eq!(
            back.enumeration_items(back.variable("m").expect("m")).as_deref(),
            Some("1 = off, 2 = on")
        );
    }
}
