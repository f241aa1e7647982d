//! The reader: FMI 3.0's rules checked on the parsed tree, every error with its line.

use super::{
    Alias, Bounds, CoSimulation, ModelDescription, ModelExchange, ModelStructure, SimpleType,
    Values, Variable,
};
use crate::fmi2::read::{check_root, child, err, need};
use crate::{
    unit_definitions, Category, Causality3, DefaultExperiment, Element3, Error, Initial, Result,
    Variability,
};
use roxmltree::{Document, Node};
use std::collections::HashMap;

fn float_attr(n: Node, name: &str) -> Result<Option<f64>> {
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

/// The first value of an integer attribute (an Enumeration's, whose range is not checked).
fn int_attr(n: Node, name: &str) -> Result<Option<i128>> {
    let Some(t) = n.attribute(name) else { return Ok(None) };
    let first = t.split_whitespace().next().unwrap_or("");
    match first.parse::<i128>() {
        Ok(x) => Ok(Some(x)),
        Err(_) => Err(err(n, format!("{name}=\"{t}\" is not an integer"))),
    }
}

/// The scalar variable elements of FMI 3.0 (`fmi3Variable.xsd`).
const VARIABLES: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

/// The elements FMI 3.0's schema allows inside `parent` (`fmi3ModelDescription.xsd` and
/// the schemas it includes); `None` for an element whose content is not checked
/// (`<Annotations>`, which holds any tool's own XML).
fn allowed_children(parent: &str) -> Option<&'static [&'static str]> {
    const TYPES: [&str; 15] = [
        "Float32Type",
        "Float64Type",
        "Int8Type",
        "UInt8Type",
        "Int16Type",
        "UInt16Type",
        "Int32Type",
        "UInt32Type",
        "Int64Type",
        "UInt64Type",
        "BooleanType",
        "StringType",
        "BinaryType",
        "EnumerationType",
        "ClockType",
    ];
    Some(match parent {
        "Annotations" => return None,
        "fmiModelDescription" => &[
            "ModelExchange",
            "CoSimulation",
            "ScheduledExecution",
            "UnitDefinitions",
            "TypeDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure",
            "Annotations",
        ],
        "UnitDefinitions" => &["Unit"],
        "Unit" => &["BaseUnit", "DisplayUnit", "Annotations"],
        "TypeDefinitions" => &TYPES,
        "EnumerationType" => &["Item", "Annotations"],
        "LogCategories" => &["Category"],
        "ModelVariables" => &VARIABLES,
        "String" | "Binary" => &["Dimension", "Alias", "Start", "Annotations"],
        t if VARIABLES.contains(&t) => &["Dimension", "Alias", "Annotations"],
        "ModelStructure" => &[
            "Output",
            "ContinuousStateDerivative",
            "ClockedState",
            "InitialUnknown",
            "EventIndicator",
        ],
        "BaseUnit" | "Dimension" | "Start" => &[],
        // The interface types, display units, the other types, enumeration items, log
        // categories, the default experiment, aliases and the model structure's entries.
        _ => &["Annotations"],
    })
}

/// Refuses an element FMI 3.0 does not define where it stands, naming it, its parent and
/// its line.
fn check_elements(n: Node) -> Result<()> {
    let parent = n.tag_name().name();
    let Some(allowed) = allowed_children(parent) else { return Ok(()) };
    for c in n.children().filter(|c| c.is_element()) {
        let name = c.tag_name().name();
        if !allowed.contains(&name) {
            return Err(err(
                c,
                format!("<{name}> is not an element FMI 3.0 defines in <{parent}>"),
            ));
        }
        check_elements(c)?;
    }
    Ok(())
}

/// Whether `v` is FMI 3.0's version: 3.0, 3.0.x, or a development version of them
/// (3.0-alpha.2; FMI 3.0 §2.4.1). 3.1 and later are minor revisions this reader does not know.
fn is_fmi_3_0(v: &str) -> bool {
    let release = v.split_once('-').map_or(v, |(r, _)| r);
    let mut parts = release.split('.');
    let digits =
        |p: Option<&str>| p.is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    let (major, minor, patch) = (parts.next(), parts.next(), parts.next());
    major == Some("3")
        && minor == Some("0")
        && (patch.is_none() || digits(patch))
        && parts.next().is_none()
}

/// Every value of a numeric attribute (an array's start lists several), as written.
fn values<'a>(n: Node<'a, 'a>, attr: &str) -> impl Iterator<Item = &'a str> {
    n.attribute(attr).unwrap_or("").split_whitespace()
}

/// The integer values of `attr` (all of an array's start), exactly.
fn int_values(n: Node, what: &str, attr: &str) -> Result<Vec<i128>> {
    values(n, attr)
        .map(|t| {
            t.parse::<i128>()
                .map_err(|_| err(n, format!("{what}: {attr}=\"{t}\" is not an integer")))
        })
        .collect()
}

/// The float values of `attr` (INF, -INF and NaN as FMI 3.0 writes them).
fn float_values(n: Node, what: &str, attr: &str) -> Result<Vec<f64>> {
    values(n, attr)
        .map(|t| match t {
            "INF" => Ok(f64::INFINITY),
            "-INF" => Ok(f64::NEG_INFINITY),
            "NaN" => Ok(f64::NAN),
            x => x
                .parse::<f64>()
                .map_err(|_| err(n, format!("{what}: {attr}=\"{t}\" is not a number"))),
        })
        .collect()
}

/// A finite Float32 value that the type cannot hold: beyond its largest value (it would
/// become infinite) or, not zero, below half its smallest subnormal value (it would
/// become zero). `None` when the type holds it (to its nearest value).
pub fn float32_misfit(x: f64) -> Option<&'static str> {
    if !x.is_finite() {
        return None;
    }
    let y = x as f32;
    if y.is_infinite() {
        Some("beyond the largest Float32 (3.4028235e38)")
    } else if y == 0.0 && x != 0.0 {
        Some("below the smallest Float32 (1e-45), which would make it 0")
    } else {
        None
    }
}

/// The min and max of a `<TypeDefinitions>` entry or a variable, checked: each within the
/// range of the type (integers) or representable (Float32), and min not above max.
/// Returns them for the check of a start value (floats as f64, integers exactly), with
/// the inherited ones where the variable gives none (and an integer type's range).
fn bounds(n: Node, what: &str, ty: &str, inherited: Option<&Bounds>) -> Result<Bounds> {
    let base = ty.strip_suffix("Type").unwrap_or(ty);
    let one = |vals: Vec<f64>, attr: &str| -> Result<Option<f64>> {
        match vals.as_slice() {
            [] => Ok(None),
            [x] => Ok(Some(*x)),
            _ => Err(err(n, format!("{what}: {attr} holds more than one value"))),
        }
    };
    if base == "Float32" || base == "Float64" {
        let (mut min, mut max) = (
            one(float_values(n, what, "min")?, "min")?,
            one(float_values(n, what, "max")?, "max")?,
        );
        if base == "Float32" {
            for (attr, x) in [("min", min), ("max", max)] {
                if let Some(why) = x.and_then(float32_misfit) {
                    return Err(err(
                        n,
                        format!(
                            "{what}: {attr}=\"{}\" is {why}",
                            n.attribute(attr).unwrap_or("").trim()
                        ),
                    ));
                }
            }
        }
        if let Some(Bounds::Float(a, b)) = inherited {
            min = min.or(*a);
            max = max.or(*b);
        }
        if let (Some(a), Some(b)) = (min, max) {
            if a > b {
                return Err(err(n, format!("{what}: min = {a} is above max = {b}")));
            }
        }
        return Ok(Bounds::Float(min, max));
    }
    let Some((lo, hi)) = Element3::parse(base).and_then(Element3::range) else {
        return Ok(Bounds::None);
    };
    let mut m = [None, None];
    for (k, attr) in ["min", "max"].into_iter().enumerate() {
        let vals = int_values(n, what, attr)?;
        if vals.len() > 1 {
            return Err(err(n, format!("{what}: {attr} holds more than one value")));
        }
        if let Some(&x) = vals.first() {
            if x < lo || x > hi {
                return Err(err(
                    n,
                    format!("{what}: {attr}=\"{x}\" is outside the range of {base} ({lo} to {hi})"),
                ));
            }
            m[k] = Some(x);
        }
    }
    if let Some(Bounds::Int(a, b)) = inherited {
        m[0] = m[0].or(*a);
        m[1] = m[1].or(*b);
    }
    if let [Some(a), Some(b)] = m {
        if a > b {
            return Err(err(n, format!("{what}: min = {a} is above max = {b}")));
        }
    }
    Ok(Bounds::Int(m[0].or(Some(lo)), m[1].or(Some(hi))))
}

/// Refuses a start value outside its min and max.
fn within<T: PartialOrd + std::fmt::Display>(
    n: Node,
    what: &str,
    x: T,
    min: &Option<T>,
    max: &Option<T>,
) -> Result<()> {
    if min.as_ref().is_some_and(|m| x < *m) || max.as_ref().is_some_and(|m| x > *m) {
        let bound = |b: &Option<T>| b.as_ref().map_or("none".to_string(), |b| b.to_string());
        return Err(err(
            n,
            format!(
                "{what}: start = {x} is outside its min and max ({} to {})",
                bound(min),
                bound(max)
            ),
        ));
    }
    Ok(())
}

/// A variable's start values against its type and bounds.
fn check_start(n: Node, what: &str, tag: &str, b: &Bounds) -> Result<()> {
    match b {
        Bounds::Float(min, max) => {
            for x in float_values(n, what, "start")? {
                if tag == "Float32" {
                    if let Some(why) = float32_misfit(x) {
                        return Err(err(n, format!("{what}: start=\"{x:e}\" is {why}")));
                    }
                }
                within(n, what, x, min, max)?;
            }
        }
        Bounds::Int(min, max) => {
            let (lo, hi) =
                Element3::parse(tag).and_then(Element3::range).unwrap_or((i128::MIN, i128::MAX));
            for x in int_values(n, what, "start")? {
                if x < lo || x > hi {
                    return Err(err(
                        n,
                        format!(
                            "{what}: start=\"{x}\" is outside the range of {tag} ({lo} to {hi})"
                        ),
                    ));
                }
                within(n, what, x, min, max)?;
            }
        }
        Bounds::None => {}
    }
    Ok(())
}

/// The values of a variable's type, read after its bounds and start are checked.
fn type_values(v: Node, what: &str, element: Element3) -> Result<Values> {
    Ok(match element {
        Element3::Float32 | Element3::Float64 => Values::Float {
            min: float_attr(v, "min")?,
            max: float_attr(v, "max")?,
            unit: v.attribute("unit").map(str::to_string),
            display_unit: v.attribute("displayUnit").map(str::to_string),
            start: float_values(v, what, "start")?,
        },
        Element3::Enumeration => Values::Int {
            min: int_attr(v, "min")?,
            max: int_attr(v, "max")?,
            start: int_attr(v, "start")?.into_iter().collect(),
        },
        Element3::Boolean => Values::Boolean { start: v.attribute("start").map(str::to_string) },
        Element3::String => Values::String {
            start: v
                .children()
                .filter(|c| c.is_element() && c.tag_name().name() == "Start")
                .filter_map(|s| s.attribute("value").map(str::to_string))
                .collect(),
        },
        Element3::Binary | Element3::Clock => Values::Other,
        _ => Values::Int {
            min: int_attr(v, "min")?,
            max: int_attr(v, "max")?,
            start: int_values(v, what, "start")?,
        },
    })
}

/// The value references of the `<Output>` and `<InitialUnknown>` elements.
fn model_structure(root: Node) -> Result<ModelStructure> {
    let mut ms = ModelStructure::default();
    let Some(s) = child(root, "ModelStructure") else { return Ok(ms) };
    for e in s.children().filter(|c| c.is_element()) {
        let list = match e.tag_name().name() {
            "Output" => &mut ms.outputs,
            "InitialUnknown" => &mut ms.initial_unknowns,
            "ContinuousStateDerivative" => &mut ms.continuous_state_derivatives,
            "EventIndicator" => &mut ms.event_indicators,
            _ => continue,
        };
        let t = need(e, "valueReference")?;
        let vr: u32 = t.trim().parse().map_err(|_| {
            err(
                e,
                format!(
                    "<{}> valueReference=\"{t}\" is not an unsigned 32-bit number",
                    e.tag_name().name()
                ),
            )
        })?;
        list.push(vr);
        if let (Some(d), "Output") = (e.attribute("dependencies"), e.tag_name().name()) {
            let deps = d
                .split_whitespace()
                .map(|x| {
                    x.parse::<u32>().map_err(|_| {
                        err(e, format!("<Output valueReference=\"{vr}\"> dependencies: \"{x}\" is not a value reference"))
                    })
                })
                .collect::<Result<Vec<u32>>>()?;
            ms.output_dependencies.insert(vr, deps);
        }
    }
    Ok(ms)
}

/// The variables of `<ModelVariables>`, each checked by FMI 3.0's rules.
fn variables(
    doc: &Document,
    mv: Node,
    declared: &HashMap<String, Bounds>,
) -> Result<Vec<Variable>> {
    let mut variables = Vec::new();
    let mut names = HashMap::new();
    let mut refs = HashMap::new();
    let mut independent: Option<(String, usize)> = None;
    for v in mv.children().filter(|c| c.is_element()) {
        let tag = v.tag_name().name();
        // check_elements let only the variable elements and <Annotations> through.
        let Some(element) = Element3::parse(tag) else { continue };
        let name = need(v, "name")?;
        let vr_text = need(v, "valueReference")?;
        let vr: u32 = vr_text
            .trim()
            .parse()
            .map_err(|_| err(v, format!("variable \"{name}\": valueReference \"{vr_text}\" is not an unsigned 32-bit number")))?;
        // The byte position of the first declaration; its line is counted only on error.
        if let Some(first) = names.insert(name.clone(), v.range().start) {
            let first = doc.text_pos_at(first).row;
            return Err(err(
                v,
                format!("variable \"{name}\" is declared twice (first at line {first})"),
            ));
        }
        // FMI 3.0 §2.4.7: a value reference is unique among all variables (aliases are
        // <Alias> elements of one variable).
        if let Some((other, at)) = refs.insert(vr, (name.clone(), v.range().start)) {
            let first = doc.text_pos_at(at).row;
            return Err(err(
                v,
                format!("<{tag} name=\"{name}\"> valueReference=\"{vr}\" is that of \"{other}\" (line {first}); each variable has its own"),
            ));
        }
        let what = format!("<{tag} name=\"{name}\">");
        if v.attribute("causality").map(str::trim) == Some("independent") {
            if let Some((first, at)) = &independent {
                let first_line = doc.text_pos_at(*at).row;
                return Err(err(
                    v,
                    format!("{what} causality=\"independent\": \"{first}\" (line {first_line}) is the independent variable already; FMI 3.0 has exactly one"),
                ));
            }
            if !element.is_float() || v.attribute("start").is_some() {
                return Err(err(v, format!("{what} causality=\"independent\": the independent variable is a Float32 or Float64 without a start")));
            }
            independent = Some((name.clone(), v.range().start));
        }
        let inherited = v.attribute("declaredType").and_then(|t| declared.get(t.trim()));
        let b = bounds(v, &what, tag, inherited)?;
        check_start(v, &what, tag, &b)?;
        let schema = |attr: &str| v.attribute(attr).map(str::trim);
        let causality = match schema("causality") {
            None => None,
            Some(c) => Some(Causality3::parse(c).ok_or_else(|| {
                err(
                    v,
                    format!("variable \"{name}\": causality \"{c}\" is not an FMI 3.0 causality"),
                )
            })?),
        };
        let variability = match schema("variability") {
            Some(x) => Some(Variability::parse(x).ok_or_else(|| {
                err(v, format!("variable \"{name}\": variability \"{x}\" is unknown"))
            })?),
            None => None,
        };
        let initial = match schema("initial") {
            Some(x) => Some(Initial::parse(x).ok_or_else(|| {
                err(v, format!("variable \"{name}\": initial \"{x}\" is unknown"))
            })?),
            None => None,
        };
        let values = type_values(v, &what, element)?;
        let mut aliases = Vec::new();
        for a in v.children().filter(|c| c.is_element() && c.tag_name().name() == "Alias") {
            let an = need(a, "name")?;
            if let Some(first) = names.insert(an.clone(), a.range().start) {
                let first = doc.text_pos_at(first).row;
                return Err(err(
                    a,
                    format!("{what}: alias \"{an}\" is a name declared already (line {first})"),
                ));
            }
            let display_unit = a.attribute("displayUnit").map(str::to_string);
            if display_unit.is_some() && !element.is_float() {
                return Err(err(a, format!("{what}: alias \"{an}\" has a displayUnit, which only a Float variable's alias may have")));
            }
            aliases.push(Alias {
                name: an,
                description: a.attribute("description").map(str::to_string),
                display_unit,
            });
        }
        variables.push(Variable {
            element,
            value_reference: vr,
            description: v.attribute("description").map(str::to_string),
            causality,
            variability,
            declared_type: v.attribute("declaredType").map(str::to_string),
            initial,
            dimensions: v
                .children()
                .filter(|c| c.is_element() && c.tag_name().name() == "Dimension")
                .count(),
            values,
            aliases,
            name,
        });
    }
    Ok(variables)
}

impl ModelDescription {
    /// Reads an FMI 3.0 model description from its text.
    pub fn parse(text: &str) -> Result<Self> {
        Self::from_document(&crate::document(text)?)
    }

    /// Reads an FMI 3.0 model description (fmiVersion 3.0 or 3.0.x) from its parsed
    /// document, refusing what FMI 3.0 forbids with the element, attribute and line (see
    /// the [module](super)).
    pub fn from_document(doc: &Document) -> Result<Self> {
        let root = doc.root_element();
        let fmi_version = need(root, "fmiVersion")?;
        if !is_fmi_3_0(fmi_version.trim()) {
            return Err(err(
                root,
                format!("<fmiModelDescription> fmiVersion=\"{fmi_version}\" is not FMI 3.0 (3.0 or 3.0.x); rampsim reads FMI 2.0 and FMI 3.0"),
            ));
        }
        check_root(root)?;
        check_elements(root)?;
        // The simple types' bounds, by name, for the variables that declare them.
        let mut declared = HashMap::new();
        let mut type_definitions = None;
        if let Some(td) = child(root, "TypeDefinitions") {
            let mut types = Vec::new();
            for t in td.children().filter(|c| c.is_element()) {
                let tname = need(t, "name")?;
                let what = format!("<{} name=\"{tname}\">", t.tag_name().name());
                let b = bounds(t, &what, t.tag_name().name(), None)?;
                declared.insert(tname.clone(), b);
                types.push(SimpleType {
                    element: t.tag_name().name().to_string(),
                    name: tname,
                    description: t.attribute("description").map(str::to_string),
                    bounds: b,
                });
            }
            type_definitions = Some(types);
        }
        let model_name = need(root, "modelName")?;
        let instantiation_token = need(root, "instantiationToken")?;
        let co_simulation = match child(root, "CoSimulation") {
            Some(cs) => {
                let flag = |a: &str| cs.attribute(a).is_some_and(|v| v.trim() == "true");
                Some(CoSimulation {
                    model_identifier: need(cs, "modelIdentifier")?,
                    needs_execution_tool: flag("needsExecutionTool"),
                    can_handle_variable_communication_step_size: flag(
                        "canHandleVariableCommunicationStepSize",
                    ),
                    can_get_and_set_fmu_state: flag("canGetAndSetFMUState"),
                    can_serialize_fmu_state: flag("canSerializeFMUState"),
                    can_be_instantiated_only_once_per_process: flag(
                        "canBeInstantiatedOnlyOncePerProcess",
                    ),
                    has_event_mode: flag("hasEventMode"),
                    provides_intermediate_update: flag("providesIntermediateUpdate"),
                    can_return_early_after_intermediate_update: flag(
                        "canReturnEarlyAfterIntermediateUpdate",
                    ),
                })
            }
            None => None,
        };
        let model_exchange = match child(root, "ModelExchange") {
            Some(me) => {
                let flag = |a: &str| me.attribute(a).is_some_and(|v| v.trim() == "true");
                Some(ModelExchange {
                    model_identifier: need(me, "modelIdentifier")?,
                    needs_execution_tool: flag("needsExecutionTool"),
                    needs_completed_integrator_step: flag("needsCompletedIntegratorStep"),
                })
            }
            None => None,
        };
        let default_experiment = match child(root, "DefaultExperiment") {
            Some(de) => Some(DefaultExperiment {
                start_time: float_attr(de, "startTime")?,
                stop_time: float_attr(de, "stopTime")?,
                tolerance: float_attr(de, "tolerance")?,
                step_size: float_attr(de, "stepSize")?,
            }),
            None => None,
        };
        let Some(mv) = child(root, "ModelVariables") else {
            return Err(Error { line: None, msg: "there is no <ModelVariables>".into() });
        };
        let model_variables = variables(doc, mv, &declared)?;
        let log_categories = match child(root, "LogCategories") {
            Some(lc) => Some(
                lc.children()
                    .filter(|c| c.is_element())
                    .map(|c| {
                        Ok(Category {
                            name: need(c, "name")?,
                            description: c.attribute("description").map(str::to_string),
                        })
                    })
                    .collect::<Result<_>>()?,
            ),
            None => None,
        };
        Ok(ModelDescription {
            fmi_version,
            model_name,
            instantiation_token,
            description: root.attribute("description").map(str::to_string),
            generation_tool: root.attribute("generationTool").map(str::to_string),
            generation_date_and_time: root.attribute("generationDateAndTime").map(str::to_string),
            variable_naming_convention: root
                .attribute("variableNamingConvention")
                .map(str::to_string),
            co_simulation,
            model_exchange,
            // The same elements as FMI 2.0's: display units such as deg for rad work alike.
            unit_definitions: unit_definitions(root)?,
            type_definitions,
            log_categories,
            default_experiment,
            model_variables,
            model_structure: model_structure(root)?,
        })
    }
}
