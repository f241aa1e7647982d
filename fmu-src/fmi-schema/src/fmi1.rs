//! The FMI 1.0 model description, read into the FMI 2.0 type ([`crate::ModelDescription`])
//! so that an importer treats an FMI 1.0 Co-Simulation FMU as it treats the later
//! versions. FMI 1.0 writes several things differently, and the reader translates them:
//!
//! - the model identifier is an attribute of the root, and Co-Simulation is declared by
//!   `<Implementation><CoSimulation_StandAlone><Capabilities …/>` (an FMU that needs its
//!   tool, `<CoSimulation_Tool>`, and one without `<Implementation>`, which is Model
//!   Exchange, are refused with what they are);
//! - causality is `input`, `output`, `internal` or `none` and a parameter is a variable of
//!   variability `parameter`: read as FMI 2.0's `parameter` (or `calculatedParameter` when
//!   it has no fixed start value), `local` for the rest;
//! - a `start` with `fixed="false"` is a guess (FMI 2.0's `initial="approx"`);
//! - a variable inherits unit, display unit, min and max from its declared type
//!   (`<TypeDefinitions><Type><RealType …/>`), and Enumeration items are numbered 1, 2, …
//!   in their order;
//! - units are `<BaseUnit unit=…>` with `<DisplayUnitDefinition displayUnit gain offset>`
//!   (FMI 2.0's display unit factor and offset); a unit a variable names and the
//!   definitions do not list is a unit without display units, which FMI 1.0 allows;
//! - an `alias` shares its original's value reference, as in FMI 2.0; a `negatedAlias`
//!   holds the negated value under the same reference, which no value-reference exchange
//!   can tell apart, so it is kept with that reason and refused where a system uses it;
//! - an output's `<DirectDependency>` lists the inputs it depends on by name (without the
//!   element, FMI 1.0 says it depends on all of them), read as FMI 2.0's dependencies.

use crate::fmi2::read::{
    boolean, boolean_start, check_root, child, children, err, integer, need, real, text,
};
use crate::*;
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// What a `<Type>` gives the variables that declare it.
#[derive(Default, Clone)]
struct Inherited {
    unit: Option<String>,
    display_unit: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
    imin: Option<i64>,
    imax: Option<i64>,
}

/// Reads an FMI 1.0 model description (fmiVersion "1.0") from a parsed document.
pub fn from_document(doc: &Document) -> Result<ModelDescription> {
    let root = doc.root_element();
    check_root(root)?;
    let fmi_version = need(root, "fmiVersion")?;
    if fmi_version.trim().split('.').next() != Some("1") {
        return Err(err(
            root,
            format!("fmiVersion \"{fmi_version}\": the FMI 1.0 reader reads fmiVersion \"1.0\""),
        ));
    }
    let model_identifier = need(root, "modelIdentifier")?;
    let co_simulation = co_simulation(root, model_identifier)?;
    let mut units: Vec<Unit> = match child(root, "UnitDefinitions") {
        Some(ud) => children(ud, "BaseUnit").map(base_unit).collect::<Result<_>>()?,
        None => Vec::new(),
    };
    let mut inherited: HashMap<String, Inherited> = HashMap::new();
    let mut simple_types = Vec::new();
    if let Some(td) = child(root, "TypeDefinitions") {
        for t in children(td, "Type") {
            let (st, inh) = declared_type(t)?;
            inherited.insert(st.name.clone(), inh);
            simple_types.push(st);
        }
    }
    let nothing = String::new;
    let default_experiment = match child(root, "DefaultExperiment") {
        Some(de) => Some(DefaultExperiment {
            start_time: real(de, "startTime", &nothing)?,
            stop_time: real(de, "stopTime", &nothing)?,
            tolerance: real(de, "tolerance", &nothing)?,
            step_size: None,
        }),
        None => None,
    };
    let Some(mv) = child(root, "ModelVariables") else {
        return Err(err(root, "there is no <ModelVariables>".into()));
    };
    let mut variables = Vec::new();
    let mut names: HashMap<String, usize> = HashMap::new();
    // Each name's 1-based index, for the dependencies.
    let mut position: HashMap<String, usize> = HashMap::new();
    // Each output's <DirectDependency> names, resolved once every variable is read.
    let mut depends: Vec<(Node, usize, Option<Vec<String>>)> = Vec::new();
    for v in children(mv, "ScalarVariable") {
        let sv = scalar_variable(v, &inherited)?;
        if let Some(first) = names.insert(sv.name.clone(), v.range().start) {
            let first = doc.text_pos_at(first).row;
            return Err(err(
                v,
                format!("variable \"{}\" is declared twice (first at line {first})", sv.name),
            ));
        }
        if let Some(u) = sv.unit() {
            if !units.iter().any(|x| x.name == u) {
                units.push(Unit { name: u.to_string(), ..Default::default() });
            }
        }
        if sv.causality() == Causality::Output {
            let listed = child(v, "DirectDependency").map(|d| {
                children(d, "Name")
                    .map(|n| n.text().unwrap_or_default().trim().to_string())
                    .collect()
            });
            depends.push((v, variables.len() + 1, listed));
        }
        position.insert(sv.name.clone(), variables.len() + 1);
        variables.push(sv);
    }
    let mut outputs = Vec::new();
    for (node, index, listed) in depends {
        let dependencies = match listed {
            None => None,
            Some(list) => Some(
                list.iter()
                    .map(|n| {
                        position
                            .get(n)
                            .copied()
                            .ok_or_else(|| {
                                err(
                                    node,
                                    format!(
                                        "variable \"{}\": <DirectDependency> names \"{n}\", which is not a variable",
                                        variables[index - 1].name
                                    ),
                                )
                            })
                    })
                    .collect::<Result<Vec<usize>>>()?,
            ),
        };
        outputs.push(Unknown { index, dependencies });
    }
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
        co_simulation: Some(co_simulation),
        model_exchange: None,
        unit_definitions: (!units.is_empty()).then_some(UnitDefinitions { units }),
        type_definitions: (!simple_types.is_empty()).then_some(TypeDefinitions { simple_types }),
        log_categories: None,
        default_experiment,
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: Some(Unknowns { unknowns: outputs }),
            initial_unknowns: None,
            derivatives: None,
        },
    })
}

/// `<Implementation>`: a stand-alone Co-Simulation slave, its capabilities as FMI 2.0's.
fn co_simulation(root: Node, model_identifier: String) -> Result<CoSimulation> {
    let Some(imp) = child(root, "Implementation") else {
        return Err(err(
            root,
            "this is an FMI 1.0 Model Exchange FMU (it has no <Implementation>); rampsim runs FMI 1.0 Co-Simulation FMUs".into(),
        ));
    };
    if let Some(tool) = child(imp, "CoSimulation_Tool") {
        return Err(err(
            tool,
            "the FMU is an FMI 1.0 <CoSimulation_Tool>: it needs its simulation tool, which rampsim does not provide".into(),
        ));
    }
    let Some(sa) = child(imp, "CoSimulation_StandAlone") else {
        return Err(err(imp, "<Implementation> has no <CoSimulation_StandAlone>".into()));
    };
    let mut cs = CoSimulation { model_identifier, ..Default::default() };
    if let Some(c) = child(sa, "Capabilities") {
        cs.can_handle_variable_communication_step_size =
            boolean(c, "canHandleVariableCommunicationStepSize")?;
        cs.can_interpolate_inputs = boolean(c, "canInterpolateInputs")?;
        cs.max_output_derivative_order =
            integer(c, "maxOutputDerivativeOrder", &String::new, "unsigned")?.unwrap_or(0);
        cs.can_run_asynchronuously = boolean(c, "canRunAsynchronuously")?;
        cs.can_be_instantiated_only_once_per_process =
            boolean(c, "canBeInstantiatedOnlyOncePerProcess")?;
        cs.can_not_use_memory_management_functions =
            boolean(c, "canNotUseMemoryManagementFunctions")?;
    }
    Ok(cs)
}

/// `<BaseUnit unit=…>` with its `<DisplayUnitDefinition>`s.
fn base_unit(b: Node) -> Result<Unit> {
    let display_units = children(b, "DisplayUnitDefinition")
        .map(|d| {
            Ok(DisplayUnit {
                name: need(d, "displayUnit")?,
                factor: real(d, "gain", &String::new)?,
                offset: real(d, "offset", &String::new)?,
            })
        })
        .collect::<Result<_>>()?;
    Ok(Unit { name: need(b, "unit")?, base_unit: None, display_units })
}

/// `<Type name=…>` with its one type element.
fn declared_type(t: Node) -> Result<(SimpleType, Inherited)> {
    let name = need(t, "name")?;
    let Some(e) = t.children().find(|c| c.is_element()) else {
        return Err(err(t, format!("type \"{name}\" has no type element")));
    };
    let what = || format!("type \"{name}\": ");
    let mut inh = Inherited::default();
    let (base, enumeration) = match e.tag_name().name() {
        "RealType" => {
            inh.unit = text(e, "unit");
            inh.display_unit = text(e, "displayUnit");
            inh.min = real(e, "min", &what)?;
            inh.max = real(e, "max", &what)?;
            (Some(VarType::Real), None)
        }
        "IntegerType" => {
            inh.imin = integer(e, "min", &what, "Integer")?;
            inh.imax = integer(e, "max", &what, "Integer")?;
            (Some(VarType::Integer), None)
        }
        "BooleanType" => (Some(VarType::Boolean), None),
        "StringType" => (Some(VarType::String), None),
        "EnumerationType" => {
            inh.imin = integer(e, "min", &what, "Integer")?;
            inh.imax = integer(e, "max", &what, "Integer")?;
            // FMI 1.0 numbers the items 1, 2, … in their order.
            let items = children(e, "Item")
                .enumerate()
                .map(|(k, i)| {
                    Ok(EnumItem {
                        name: need(i, "name")?,
                        value: k as i64 + 1,
                        description: text(i, "description"),
                    })
                })
                .collect::<Result<_>>()?;
            (None, Some(EnumerationType { items }))
        }
        other => return Err(err(e, format!("type \"{name}\": <{other}> is not a type element"))),
    };
    Ok((SimpleType { name, description: text(t, "description"), base, enumeration }, inh))
}

fn scalar_variable(v: Node, types: &HashMap<String, Inherited>) -> Result<ScalarVariable> {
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
    let attr = |a: &str, all: &[&str], default: &'static str| -> Result<String> {
        let t = v.attribute(a).map(str::trim).unwrap_or(default);
        if all.contains(&t) {
            Ok(t.to_string())
        } else {
            let allowed: Vec<String> = all.iter().map(|x| format!("\"{x}\"")).collect();
            Err(err(
                v,
                format!("variable \"{name}\": {a} \"{t}\" is none of {}", allowed.join(", ")),
            ))
        }
    };
    let causality1 = attr("causality", &["input", "output", "internal", "none"], "internal")?;
    let variability1 =
        attr("variability", &["constant", "parameter", "discrete", "continuous"], "continuous")?;
    let alias = attr("alias", &["noAlias", "alias", "negatedAlias"], "noAlias")?;
    let what = || format!("variable \"{name}\": ");
    let elements: Vec<Node> = v
        .children()
        .filter(|c| {
            c.is_element()
                && matches!(
                    c.tag_name().name(),
                    "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
                )
        })
        .collect();
    let [e] = elements[..] else {
        return Err(err(
            v,
            format!(
                "variable \"{name}\" must have exactly one type element (it has {})",
                elements.len()
            ),
        ));
    };
    let declared = text(e, "declaredType");
    let inh = match &declared {
        Some(t) => types.get(t).cloned().ok_or_else(|| {
            err(e, format!("variable \"{name}\": declaredType \"{t}\" is not a <Type> of <TypeDefinitions>"))
        })?,
        None => Inherited::default(),
    };
    let fixed = boolean_or(e, "fixed", true)?;
    let has_start = e.attribute("start").is_some();
    let mut sv = ScalarVariable {
        name: name.clone(),
        value_reference,
        description: text(v, "description"),
        ..Default::default()
    };
    match e.tag_name().name() {
        "Real" => {
            sv.real = Some(RealAttrs {
                declared_type: declared,
                unit: text(e, "unit").or(inh.unit),
                display_unit: text(e, "displayUnit").or(inh.display_unit),
                min: real(e, "min", &what)?.or(inh.min),
                max: real(e, "max", &what)?.or(inh.max),
                start: real(e, "start", &what)?,
            })
        }
        tag @ ("Integer" | "Enumeration") => {
            let attrs = IntAttrs {
                declared_type: declared,
                min: integer(e, "min", &what, tag)?.or(inh.imin),
                max: integer(e, "max", &what, tag)?.or(inh.imax),
                start: integer::<i32>(e, "start", &what, tag)?.map(i64::from),
            };
            if tag == "Integer" {
                sv.integer = Some(attrs)
            } else {
                sv.enumeration = Some(attrs)
            }
        }
        "Boolean" => sv.boolean = Some(BoolAttrs { start: boolean_start(e, &what)? }),
        _ => sv.string = Some(StrAttrs { declared_type: declared, start: text(e, "start") }),
    }
    let parameter = variability1 == "parameter";
    sv.causality = Some(match causality1.as_str() {
        "input" if parameter => Causality::Parameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        _ if parameter && has_start && fixed => Causality::Parameter,
        _ if parameter => Causality::CalculatedParameter,
        _ => Causality::Local,
    });
    sv.variability = Some(match variability1.as_str() {
        "constant" => Variability::Constant,
        "parameter" => Variability::Fixed,
        "discrete" => Variability::Discrete,
        _ => Variability::Continuous,
    });
    sv.initial = match sv.causality() {
        Causality::Parameter => Some(Initial::Exact),
        Causality::CalculatedParameter => Some(Initial::Calculated),
        Causality::Output | Causality::Local if has_start && !fixed => Some(Initial::Approx),
        Causality::Output | Causality::Local if has_start => Some(Initial::Exact),
        Causality::Output | Causality::Local => Some(Initial::Calculated),
        _ => None,
    };
    if alias == "negatedAlias" {
        sv.unsupported = Some(
            "an FMI 1.0 negated alias (the negated value under its original's value reference)"
                .into(),
        );
    }
    Ok(sv)
}

/// A Boolean attribute with its default when absent.
fn boolean_or(n: Node, a: &str, default: bool) -> Result<bool> {
    if n.attribute(a).is_none() {
        return Ok(default);
    }
    boolean(n, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="Tank" modelIdentifier="Tank"
    guid="{1}" numberOfContinuousStates="1" numberOfEventIndicators="0">
  <UnitDefinitions>
    <BaseUnit unit="rad"><DisplayUnitDefinition displayUnit="deg" gain="57.29577951308232"/></BaseUnit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Type name="Angle"><RealType quantity="Angle" unit="rad" displayUnit="deg" min="-4" max="4"/></Type>
    <Type name="Mode"><EnumerationType><Item name="off"/><Item name="on"/></EnumerationType></Type>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" tolerance="1e-6"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real declaredType="Angle" start="0"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="1" variability="parameter"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="k2" valueReference="2" variability="parameter"><Real/></ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output"><Real unit="m"/>
      <DirectDependency><Name>u</Name></DirectDependency></ScalarVariable>
    <ScalarVariable name="x" valueReference="4" causality="output"><Real start="1" fixed="false"/>
      <DirectDependency/></ScalarVariable>
    <ScalarVariable name="y_same" valueReference="3" causality="output" alias="alias"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="y_neg" valueReference="3" causality="output" alias="negatedAlias"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="5" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="2"/></ScalarVariable>
    <ScalarVariable name="all" valueReference="6" causality="output"><Integer/></ScalarVariable>
  </ModelVariables>
  <Implementation><CoSimulation_StandAlone>
    <Capabilities canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false"/>
  </CoSimulation_StandAlone></Implementation>
</fmiModelDescription>
"#;

    fn read(text: &str) -> Result<ModelDescription> {
        from_document(&document(text)?)
    }

    #[test]
    fn an_fmi1_description_reads_as_fmi2_says_it() {
        let md = read(ONE).expect("reads");
        assert_eq!((md.fmi_version.as_str(), md.model_identifier()), ("1.0", Ok("Tank")));
        assert!(md.co_simulation.as_ref().unwrap().can_handle_variable_communication_step_size);
        let v = |n: &str| md.variable(n).unwrap();
        // Inherited from the declared type.
        let u = v("u").real.clone().unwrap();
        assert_eq!((u.unit.as_deref(), u.display_unit.as_deref()), (Some("rad"), Some("deg")));
        assert_eq!((u.min, u.max), (Some(-4.0), Some(4.0)));
        assert_eq!(v("u").causality(), Causality::Input);
        assert_eq!(
            (v("k").causality(), v("k").variability()),
            (Causality::Parameter, Variability::Fixed)
        );
        assert!(v("k").settable_in_initialization());
        assert_eq!(v("k2").causality(), Causality::CalculatedParameter);
        assert_eq!(v("x").initial, Some(Initial::Approx));
        assert_eq!(v("y").initial, Some(Initial::Calculated));
        assert!(v("y_same").unsupported.is_none() && v("y_same").value_reference == 3);
        assert!(v("y_neg").unsupported.as_deref().unwrap().contains("negated alias"));
        assert_eq!(md.enumeration_items(v("mode")).as_deref(), Some("1 = off, 2 = on"));
        // Units: the display unit's gain is FMI 2.0's factor; "m" is defined by its use.
        let units = &md.unit_definitions.as_ref().unwrap().units;
        assert_eq!(units[0].display_units[0].factor, Some(57.29577951308232));
        assert!(units.iter().any(|u| u.name == "m" && u.display_units.is_empty()));
        let de = md.default_experiment.unwrap();
        assert_eq!((de.stop_time, de.tolerance), (Some(3.0), Some(1e-6)));
        // Dependencies: y on u (index 1), x on nothing, "all" on every input (None).
        let outs = &md.model_structure.outputs.as_ref().unwrap().unknowns;
        let dep = |n: &str| {
            let i = md.model_variables.variables.iter().position(|x| x.name == n).unwrap() + 1;
            outs.iter().find(|o| o.index == i).unwrap().dependencies.clone()
        };
        assert_eq!((dep("y"), dep("x"), dep("all")), (Some(vec![1]), Some(vec![]), None));
        // The alias is not a second output column.
        let names: Vec<&str> = md.outputs().map(|o| o.name.as_str()).collect();
        assert_eq!(names, ["y", "x", "all"]);
    }

    #[test]
    fn what_fmi1_cannot_run_here_is_named() {
        let me = ONE.replace(
            &ONE[ONE.find("<Implementation>").unwrap()
                ..ONE.find("</fmiModelDescription>").unwrap()],
            "",
        );
        let e = read(&me).unwrap_err().to_string();
        assert!(e.contains("FMI 1.0 Model Exchange FMU") && e.contains("line 2"), "{e}");
        let tool = ONE.replace("CoSimulation_StandAlone", "CoSimulation_Tool");
        let e = read(&tool).unwrap_err().to_string();
        assert!(e.contains("needs its simulation tool"), "{e}");
        let e = read(&ONE.replace(r#"declaredType="Angle""#, r#"declaredType="Length""#))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("declaredType \"Length\" is not a <Type>") && e.contains("line 13"),
            "{e}"
        );
        let e = read(&ONE.replace("<Name>u</Name>", "<Name>w</Name>")).unwrap_err().to_string();
        assert!(e.contains("variable \"y\": <DirectDependency> names \"w\""), "{e}");
        let e = read(&ONE.replace(r#"causality="input""#, r#"causality="parameter""#))
            .unwrap_err()
            .to_string();
        assert!(e.contains("causality \"parameter\" is none of \"input\", \"output\""), "{e}");
        let e = read(&ONE.replace(r#"name="k2""#, r#"name="k""#)).unwrap_err().to_string();
        assert!(e.contains("variable \"k\" is declared twice (first at line 14)"), "{e}");
    }
}
