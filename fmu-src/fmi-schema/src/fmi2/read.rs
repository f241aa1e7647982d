//! The reader: one parse into a tree, one walk over it. Line numbers are computed only
//! for an error (from the element's byte position), so reading stays linear in the
//! file's size.

use crate::*;
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// The 1-based line of a byte position in a text.
pub fn line_of(text: &str, pos: usize) -> usize {
    text.as_bytes()[..pos.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

pub(crate) fn line(n: Node) -> usize {
    n.document().text_pos_at(n.range().start).row as usize
}

pub(crate) fn err(n: Node, msg: String) -> Error {
    Error { line: Some(line(n)), msg }
}

/// Parses the text as XML (well-formed, one root element); the error names the line.
pub fn document(text: &str) -> Result<Document<'_>> {
    Document::parse(text).map_err(|e| match e {
        // Reported at the root's start; the end of the text is where the reader stopped.
        roxmltree::Error::UnclosedRootNode => Error {
            line: Some(line_of(text, text.len())),
            msg: "not well-formed XML: the document ends before its elements are closed".into(),
        },
        e => Error { line: Some(e.pos().row as usize), msg: format!("not well-formed XML: {e}") },
    })
}

/// Refuses a root element that is not `<fmiModelDescription>`.
pub(crate) fn check_root(root: Node) -> Result<()> {
    if root.tag_name().name() != "fmiModelDescription" {
        return Err(err(
            root,
            format!("the root element is <{}>, not <fmiModelDescription>", root.tag_name().name()),
        ));
    }
    Ok(())
}

/// The trimmed `fmiVersion` of a document's root element.
pub fn fmi_version<'a>(doc: &'a Document) -> Option<&'a str> {
    doc.root_element().attribute("fmiVersion").map(str::trim)
}

pub(crate) fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && c.tag_name().name() == name)
}

pub(crate) fn children<'a, 'i: 'a>(
    n: Node<'a, 'i>,
    name: &'a str,
) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    n.children().filter(move |c| c.is_element() && c.tag_name().name() == name)
}

pub(crate) fn need(n: Node, a: &str) -> Result<String> {
    n.attribute(a)
        .map(str::to_string)
        .ok_or_else(|| err(n, format!("<{}> has no {a} attribute", n.tag_name().name())))
}

pub(crate) fn text(n: Node, a: &str) -> Option<String> {
    n.attribute(a).map(str::to_string)
}

pub(crate) fn boolean(n: Node, a: &str) -> Result<bool> {
    match n.attribute(a).map(str::trim) {
        None | Some("false") | Some("0") => Ok(false),
        Some("true") | Some("1") => Ok(true),
        Some(x) => Err(err(n, format!("{a}=\"{x}\" is not a boolean (true or false)"))),
    }
}

pub(crate) fn real(n: Node, a: &str, what: &dyn Fn() -> String) -> Result<Option<f64>> {
    let Some(t) = n.attribute(a) else { return Ok(None) };
    let t = t.trim();
    match t {
        "INF" => Ok(Some(f64::INFINITY)),
        "-INF" => Ok(Some(f64::NEG_INFINITY)),
        "NaN" => Ok(Some(f64::NAN)),
        _ => t
            .parse()
            .map(Some)
            .map_err(|_| err(n, format!("{}{a}=\"{t}\" is not a valid Real value", what()))),
    }
}

pub(crate) fn integer<T: std::str::FromStr>(
    n: Node,
    a: &str,
    what: &dyn Fn() -> String,
    kind: &str,
) -> Result<Option<T>> {
    let Some(t) = n.attribute(a) else { return Ok(None) };
    t.trim()
        .parse()
        .map(Some)
        .map_err(|_| err(n, format!("{}{a}=\"{}\" is not a valid {kind} value", what(), t.trim())))
}

fn schema<T: Copy + std::fmt::Display>(
    n: Node,
    a: &str,
    parse: fn(&str) -> Option<T>,
    all: &[T],
    name: &str,
) -> Result<Option<T>> {
    let Some(t) = n.attribute(a) else { return Ok(None) };
    parse(t.trim()).map(Some).ok_or_else(|| {
        let allowed: Vec<String> = all.iter().map(|v| format!("\"{v}\"")).collect();
        err(n, format!("variable \"{name}\": {a} \"{t}\" is none of {}", allowed.join(", ")))
    })
}

impl ModelDescription {
    /// Reads an FMI 2.0 model description; another fmiVersion is refused with what it is.
    pub fn parse(text: &str) -> Result<Self> {
        let doc = document(text)?;
        Self::from_document(&doc)
    }

    /// Reads an FMI 2.0 model description from a parsed document.
    pub fn from_document(doc: &Document) -> Result<Self> {
        let root = doc.root_element();
        check_root(root)?;
        let fmi_version = need(root, "fmiVersion")?;
        let v = fmi_version.trim();
        if v != "2.0" {
            let which = match v.split('.').next() {
                Some("1") => format!("an FMI 1.0 FMU (fmiVersion \"{v}\")"),
                Some("3") => {
                    format!("an FMI 3.0 FMU (fmiVersion \"{v}\"), which this reader does not read")
                }
                _ => format!("an FMU of fmiVersion \"{v}\""),
            };
            return Err(err(
                root,
                format!("this is {which}; the FMI 2.0 reader reads fmiVersion \"2.0\""),
            ));
        }
        let co_simulation = match child(root, "CoSimulation") {
            Some(cs) => Some(CoSimulation {
                model_identifier: need(cs, "modelIdentifier")?,
                needs_execution_tool: boolean(cs, "needsExecutionTool")?,
                can_handle_variable_communication_step_size: boolean(
                    cs,
                    "canHandleVariableCommunicationStepSize",
                )?,
                can_interpolate_inputs: boolean(cs, "canInterpolateInputs")?,
                max_output_derivative_order: integer(
                    cs,
                    "maxOutputDerivativeOrder",
                    &String::new,
                    "unsigned",
                )?
                .unwrap_or(0),
                can_run_asynchronuously: boolean(cs, "canRunAsynchronuously")?,
                can_be_instantiated_only_once_per_process: boolean(
                    cs,
                    "canBeInstantiatedOnlyOncePerProcess",
                )?,
                can_not_use_memory_management_functions: boolean(
                    cs,
                    "canNotUseMemoryManagementFunctions",
                )?,
                can_get_and_set_fmu_state: boolean(cs, "canGetAndSetFMUstate")?,
                can_serialize_fmu_state: boolean(cs, "canSerializeFMUstate")?,
                provides_directional_derivative: boolean(cs, "providesDirectionalDerivative")?,
            }),
            None => None,
        };
        let model_exchange = match child(root, "ModelExchange") {
            Some(me) => Some(ModelExchange {
                model_identifier: need(me, "modelIdentifier")?,
                needs_execution_tool: boolean(me, "needsExecutionTool")?,
                completed_integrator_step_not_needed: boolean(
                    me,
                    "completedIntegratorStepNotNeeded",
                )?,
                can_be_instantiated_only_once_per_process: boolean(
                    me,
                    "canBeInstantiatedOnlyOncePerProcess",
                )?,
                can_get_and_set_fmu_state: boolean(me, "canGetAndSetFMUstate")?,
            }),
            None => None,
        };
        let unit_definitions = unit_definitions(root)?;
        let type_definitions = match child(root, "TypeDefinitions") {
            Some(td) => Some(TypeDefinitions {
                simple_types: children(td, "SimpleType").map(simple_type).collect::<Result<_>>()?,
            }),
            None => None,
        };
        let log_categories = match child(root, "LogCategories") {
            Some(lc) => Some(
                children(lc, "Category")
                    .map(|c| {
                        Ok(Category { name: need(c, "name")?, description: text(c, "description") })
                    })
                    .collect::<Result<_>>()?,
            ),
            None => None,
        };
        let nothing = String::new;
        let default_experiment = match child(root, "DefaultExperiment") {
            Some(de) => Some(DefaultExperiment {
                start_time: real(de, "startTime", &nothing)?,
                stop_time: real(de, "stopTime", &nothing)?,
                tolerance: real(de, "tolerance", &nothing)?,
                step_size: real(de, "stepSize", &nothing)?,
            }),
            None => None,
        };
        let Some(mv) = child(root, "ModelVariables") else {
            return Err(err(root, "there is no <ModelVariables>".into()));
        };
        let mut variables = Vec::new();
        // Each name with the byte position of its first declaration.
        let mut names: HashMap<&str, usize> = HashMap::new();
        for v in children(mv, "ScalarVariable") {
            let sv = scalar_variable(v)?;
            let name = v.attribute("name").unwrap_or_default();
            if let Some(first) = names.insert(name, v.range().start) {
                let first = doc.text_pos_at(first).row;
                return Err(err(
                    v,
                    format!("variable \"{name}\" is declared twice (first at line {first})"),
                ));
            }
            variables.push(sv);
        }
        let Some(ms) = child(root, "ModelStructure") else {
            return Err(err(root, "there is no <ModelStructure>".into()));
        };
        let unknowns = |name: &str| -> Result<Option<Unknowns>> {
            let Some(list) = child(ms, name) else { return Ok(None) };
            let unknowns = children(list, "Unknown")
                .map(|u| {
                    let index: usize =
                        integer(u, "index", &String::new, "index")?.ok_or_else(|| err(u, "<Unknown> has no index attribute".into()))?;
                    if index == 0 || index > variables.len() {
                        return Err(err(u, format!("<Unknown index=\"{index}\"> is not the index of a variable (1 to {})", variables.len())));
                    }
                    let dependencies = match u.attribute("dependencies") {
                        None => None,
                        Some(list) => Some(
                            list.split_whitespace()
                                .map(|d| match d.parse::<usize>() {
                                    Ok(k) if k >= 1 && k <= variables.len() => Ok(k),
                                    _ => Err(err(u, format!("<Unknown index=\"{index}\"> dependencies: \"{d}\" is not the index of a variable (1 to {})", variables.len()))),
                                })
                                .collect::<Result<Vec<usize>>>()?,
                        ),
                    };
                    Ok(Unknown { index, dependencies })
                })
                .collect::<Result<_>>()?;
            Ok(Some(Unknowns { unknowns }))
        };
        let model_structure = ModelStructure {
            outputs: unknowns("Outputs")?,
            initial_unknowns: unknowns("InitialUnknowns")?,
            derivatives: unknowns("Derivatives")?,
        };
        Ok(ModelDescription {
            fmi_version,
            model_name: need(root, "modelName")?,
            guid: need(root, "guid")?,
            description: text(root, "description"),
            generation_tool: text(root, "generationTool"),
            generation_date_and_time: text(root, "generationDateAndTime"),
            variable_naming_convention: text(root, "variableNamingConvention"),
            number_of_event_indicators: integer(
                root,
                "numberOfEventIndicators",
                &String::new,
                "unsigned",
            )?,
            co_simulation,
            model_exchange,
            unit_definitions,
            type_definitions,
            log_categories,
            default_experiment,
            model_variables: ModelVariables { variables },
            model_structure,
        })
    }
}

/// The `<UnitDefinitions>` of a model description's root element, which FMI 2.0 and FMI 3.0
/// write alike (FMI 3.0's `inverse` display units aside).
pub fn unit_definitions(root: Node) -> Result<Option<UnitDefinitions>> {
    match child(root, "UnitDefinitions") {
        Some(ud) => Ok(Some(UnitDefinitions {
            units: children(ud, "Unit").map(unit).collect::<Result<_>>()?,
        })),
        None => Ok(None),
    }
}

fn unit(u: Node) -> Result<Unit> {
    let base_unit = match child(u, "BaseUnit") {
        Some(b) => {
            let mut base = BaseUnit::default();
            for (k, name) in BaseUnit::NAMES.iter().enumerate() {
                base.exponents[k] = integer(b, name, &String::new, "exponent")?.unwrap_or(0);
            }
            base.factor = real(b, "factor", &String::new)?.unwrap_or(1.0);
            base.offset = real(b, "offset", &String::new)?.unwrap_or(0.0);
            Some(base)
        }
        None => None,
    };
    let display_units = children(u, "DisplayUnit")
        .map(|d| {
            Ok(DisplayUnit {
                name: need(d, "name")?,
                factor: real(d, "factor", &String::new)?,
                offset: real(d, "offset", &String::new)?,
            })
        })
        .collect::<Result<_>>()?;
    Ok(Unit { name: need(u, "name")?, base_unit, display_units })
}

fn simple_type(t: Node) -> Result<SimpleType> {
    let name = need(t, "name")?;
    let element = t
        .children()
        .find(|c| c.is_element())
        .ok_or_else(|| err(t, format!("simple type \"{name}\" has no type element")))?;
    let (base, enumeration) = match element.tag_name().name() {
        "Enumeration" => {
            let items = children(element, "Item")
                .map(|i| {
                    let value = integer(i, "value", &String::new, "Integer")?
                        .ok_or_else(|| err(i, "<Item> has no value attribute".into()))?;
                    Ok(EnumItem {
                        name: need(i, "name")?,
                        value,
                        description: text(i, "description"),
                    })
                })
                .collect::<Result<_>>()?;
            (None, Some(EnumerationType { items }))
        }
        other => match VarType::parse(other) {
            Some(ty) => (Some(ty), None),
            None => {
                return Err(err(
                    element,
                    format!("simple type \"{name}\": <{other}> is not a type element"),
                ))
            }
        },
    };
    Ok(SimpleType { name, description: text(t, "description"), base, enumeration })
}

/// A Boolean element's `start` as written, refused unless true, false, 1 or 0.
pub(crate) fn boolean_start(e: Node, what: &dyn Fn() -> String) -> Result<Option<String>> {
    let start = text(e, "start");
    if let Some(s) = &start {
        if !matches!(s.trim(), "true" | "false" | "1" | "0") {
            return Err(err(e, format!("{}start=\"{s}\" is not a valid Boolean value", what())));
        }
    }
    Ok(start)
}

fn scalar_variable(v: Node) -> Result<ScalarVariable> {
    let name = need(v, "name")?;
    let vr = need(v, "valueReference")?;
    let value_reference = vr.trim().parse::<u32>().map_err(|_| {
        err(
            v,
            format!(
                "variable \"{name}\": valueReference \"{vr}\" is not an unsigned 32-bit number"
            ),
        )
    })?;
    let mut sv = ScalarVariable {
        name: name.clone(),
        value_reference,
        description: text(v, "description"),
        causality: schema(v, "causality", Causality::parse, Causality::ALL, &name)?,
        variability: schema(v, "variability", Variability::parse, Variability::ALL, &name)?,
        initial: schema(v, "initial", Initial::parse, Initial::ALL, &name)?,
        ..Default::default()
    };
    let what = || format!("variable \"{name}\": ");
    let mut n = 0;
    for e in v.children().filter(|c| c.is_element()) {
        let tag = e.tag_name().name();
        match tag {
            "Real" => {
                sv.real = Some(RealAttrs {
                    declared_type: text(e, "declaredType"),
                    unit: text(e, "unit"),
                    display_unit: text(e, "displayUnit"),
                    min: real(e, "min", &what)?,
                    max: real(e, "max", &what)?,
                    start: real(e, "start", &what)?,
                })
            }
            "Integer" | "Enumeration" => {
                let attrs = IntAttrs {
                    declared_type: text(e, "declaredType"),
                    min: integer(e, "min", &what, tag)?,
                    max: integer(e, "max", &what, tag)?,
                    start: integer::<i32>(e, "start", &what, tag)?.map(i64::from),
                };
                if tag == "Integer" {
                    sv.integer = Some(attrs)
                } else {
                    sv.enumeration = Some(attrs)
                }
            }
            "Boolean" => sv.boolean = Some(BoolAttrs { start: boolean_start(e, &what)? }),
            "String" => {
                sv.string = Some(StrAttrs {
                    declared_type: text(e, "declaredType"),
                    start: text(e, "start"),
                })
            }
            _ => continue,
        }
        n += 1;
    }
    if n != 1 {
        return Err(err(
            v,
            format!("variable \"{name}\" must have exactly one type element (it has {n})"),
        ));
    }
    Ok(sv)
}

#[cfg(test)]
mod tests {
    use crate::*;

    #[test]
    fn a_hundred_thousand_variables_are_read_and_errors_keep_their_lines() {
        // The benchmark (`cargo xtask bench`) times this; here it must read, and an error
        // near the end must still name its line.
        let text = synthetic_description(100_000);
        let md = ModelDescription::parse(&text).expect("parses");
        assert_eq!(md.model_variables.variables.len(), 100_001);
        let dup = text.replacen("name=\"p99999\"", "name=\"p5\"", 1);
        let e = ModelDescription::parse(&dup).unwrap_err().to_string();
        assert!(
            e.contains("line 100004") && e.contains("declared twice (first at line 10)"),
            "{e}"
        );
    }

    #[test]
    fn a_truncated_file_names_a_line() {
        let text = "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\">\n  <ModelVariables>\n    <ScalarVar";
        let e = ModelDescription::parse(text).unwrap_err().to_string();
        assert!(e.starts_with("modelDescription.xml, line 4: not well-formed"), "{e}");
    }

    const ES: &str = include_str!("../../../../modelDescription/ExtremumSeeking.xml");

    fn refused(text: &str, needle: &str) {
        let e = ModelDescription::parse(text).expect_err("refused").to_string();
        assert!(e.contains(needle) && e.contains(", line "), "{needle}: {e}");
    }

    #[test]
    fn bad_attributes_name_the_line_and_the_variable() {
        assert!(ModelDescription::parse(ES).is_ok());
        refused(
            &ES.replacen("valueReference=\"1\"", "valueReference=\"-5\"", 1),
            "valueReference \"-5\" is not an unsigned",
        );
        refused(
            &ES.replacen("start=\"0.0\"", "start=\"abc\"", 1),
            "start=\"abc\" is not a valid Real value",
        );
        refused(&ES.replacen("name=\"p1.initial\"", "name=\"y\"", 1), "is declared twice");
        refused(&ES.replacen("causality=\"input\"", "causality=input", 1), "not well-formed XML");
        refused(
            &ES.replacen("causality=\"input\"", "causality=\"Input\"", 1),
            "causality \"Input\" is none of \"parameter\"",
        );
        refused(
            &ES.replacen("<Unknown index=\"", "<Unknown index=\"9", 1),
            "is not the index of a variable",
        );
        refused(
            &ES.replacen("canGetAndSetFMUstate=\"true\"", "canGetAndSetFMUstate=\"yes\"", 1),
            "is not a boolean",
        );
        refused(&ES.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"", 1), "an FMI 1.0 FMU");
    }

    #[test]
    fn an_integer_start_must_fit_in_32_bits() {
        let text = synthetic_description(1)
            .replace("<Real start=\"1\"/>", "<Integer start=\"4294967296\"/>");
        let e = ModelDescription::parse(&text).unwrap_err().to_string();
        assert!(
            e.contains("variable \"p0\": start=\"4294967296\" is not a valid Integer value"),
            "{e}"
        );
    }
}
