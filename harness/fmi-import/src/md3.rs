//! modelDescription.xml of FMI 3.0, read into the same [`ModelDescription`] as FMI 2.0 so
//! that plans, records and connections treat both alike, with the exact FMI 3.0 type of
//! each variable kept beside it ([`TypeMap`]) for the instance's getters and setters.
//!
//! Float64 and Float32 read as Real; Int8–Int64, UInt8–UInt64 and Enumeration as Integer
//! (read and set as i128, exactly over each type's range; carried between FMUs and into
//! results as f64, exactly up to 2^53); Boolean; String. Arrays (a `<Dimension>`), Binary and
//! Clock variables and structural parameters are kept with the reason rampsim cannot
//! exchange them, and refused by name when a system uses them.

use crate::error::{Error, Result};
use crate::fmi3::{Type3, TypeMap};
use crate::md::{
    BoolAttrs, CoSimulation, DefaultExperiment, IntAttrs, ModelDescription, ModelStructure,
    ModelVariables, RealAttrs, ScalarVariable, StrAttrs,
};
use fmi_schema::{Causality, Initial, Variability};

fn line(n: roxmltree::Node) -> usize {
    n.document().text_pos_at(n.range().start).row as usize
}

fn err(n: roxmltree::Node, msg: String) -> Error {
    Error::ModelDescription { line: Some(line(n)), msg }
}

fn float_attr(n: roxmltree::Node, name: &str) -> Result<Option<f64>> {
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

fn int_attr(n: roxmltree::Node, name: &str) -> Result<Option<i64>> {
    let Some(t) = n.attribute(name) else { return Ok(None) };
    let first = t.split_whitespace().next().unwrap_or("");
    match first.parse::<i128>() {
        // A UInt64 start beyond i64 is kept out of the listing, not refused.
        Ok(x) => Ok(i64::try_from(x).ok()),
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
fn check_elements(n: roxmltree::Node) -> Result<()> {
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
fn values<'a>(n: roxmltree::Node<'a, 'a>, attr: &str) -> impl Iterator<Item = &'a str> {
    n.attribute(attr).unwrap_or("").split_whitespace()
}

/// The integer values of `attr` (all of an array's start), exactly.
fn int_values(n: roxmltree::Node, what: &str, attr: &str) -> Result<Vec<i128>> {
    values(n, attr)
        .map(|t| {
            t.parse::<i128>()
                .map_err(|_| err(n, format!("{what}: {attr}=\"{t}\" is not an integer")))
        })
        .collect()
}

/// The float values of `attr` (INF, -INF and NaN as FMI 3.0 writes them).
fn float_values(n: roxmltree::Node, what: &str, attr: &str) -> Result<Vec<f64>> {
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
/// Returns them for the check of a start value (floats as f64, integers exactly).
enum Bounds {
    Float(Option<f64>, Option<f64>),
    Int(Option<i128>, Option<i128>),
    None,
}

fn bounds(n: roxmltree::Node, what: &str, ty: &str, inherited: Option<&Bounds>) -> Result<Bounds> {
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
    let Some((lo, hi)) =
        Type3::parse(base).and_then(Type3::range).filter(|_| base != "Enumeration")
    else {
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

/// A variable's start values against its type and bounds.
fn check_start(n: roxmltree::Node, what: &str, tag: &str, b: &Bounds) -> Result<()> {
    match b {
        Bounds::Float(min, max) => {
            for x in float_values(n, what, "start")? {
                if tag == "Float32" {
                    if let Some(why) = float32_misfit(x) {
                        return Err(err(n, format!("{what}: start=\"{x:e}\" is {why}")));
                    }
                }
                if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                    let bound = |b: &Option<f64>| b.map_or("none".to_string(), |b| b.to_string());
                    return Err(err(
                        n,
                        format!(
                            "{what}: start = {x} is outside its min and max ({} to {})",
                            bound(min),
                            bound(max)
                        ),
                    ));
                }
            }
        }
        Bounds::Int(min, max) => {
            let (lo, hi) =
                Type3::parse(tag).and_then(Type3::range).unwrap_or((i128::MIN, i128::MAX));
            for x in int_values(n, what, "start")? {
                if x < lo || x > hi {
                    return Err(err(
                        n,
                        format!(
                            "{what}: start=\"{x}\" is outside the range of {tag} ({lo} to {hi})"
                        ),
                    ));
                }
                if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                    let bound = |b: &Option<i128>| b.map_or("none".to_string(), |b| b.to_string());
                    return Err(err(
                        n,
                        format!(
                            "{what}: start = {x} is outside its min and max ({} to {})",
                            bound(min),
                            bound(max)
                        ),
                    ));
                }
            }
        }
        Bounds::None => {}
    }
    Ok(())
}

/// Reads an FMI 3.0 model description (fmiVersion 3.0 or 3.0.x) from its parsed document,
/// refusing what FMI 3.0 forbids with the element, attribute and line: another version,
/// an element the schema does not define there, a value reference used twice, more than
/// one independent variable, a min above a max, a min, max or start outside the range of
/// its type (a Float32 value the type would make infinite or zero included), a start
/// outside its min and max.
pub fn from_document(doc: &roxmltree::Document) -> Result<(ModelDescription, TypeMap)> {
    let root = doc.root_element();
    let need = |n: roxmltree::Node, a: &str| {
        n.attribute(a)
            .map(str::to_string)
            .ok_or_else(|| err(n, format!("<{}> has no {a} attribute", n.tag_name().name())))
    };
    let fmi_version = need(root, "fmiVersion")?;
    if !is_fmi_3_0(fmi_version.trim()) {
        return Err(err(
            root,
            format!("<fmiModelDescription> fmiVersion=\"{fmi_version}\" is not FMI 3.0 (3.0 or 3.0.x); rampsim reads FMI 2.0 and FMI 3.0"),
        ));
    }
    if root.tag_name().name() != "fmiModelDescription" {
        return Err(err(
            root,
            format!("the root element is <{}>, not <fmiModelDescription>", root.tag_name().name()),
        ));
    }
    check_elements(root)?;
    // The simple types' bounds, by name, for the variables that declare them.
    let mut declared = std::collections::HashMap::new();
    if let Some(td) =
        root.children().find(|c| c.is_element() && c.tag_name().name() == "TypeDefinitions")
    {
        for t in td.children().filter(|c| c.is_element()) {
            let tname = need(t, "name")?;
            let what = format!("<{} name=\"{tname}\">", t.tag_name().name());
            let b = bounds(t, &what, t.tag_name().name(), None)?;
            declared.insert(tname, b);
        }
    }
    let model_name = need(root, "modelName")?;
    let guid = need(root, "instantiationToken")?;
    let child =
        |name: &str| root.children().find(|c| c.is_element() && c.tag_name().name() == name);
    let co_simulation = match child("CoSimulation") {
        Some(cs) => {
            let flag = |a: &str| cs.attribute(a).is_some_and(|v| v.trim() == "true");
            if flag("needsExecutionTool") {
                return Err(err(
                    cs,
                    "the FMU needs its execution tool, which rampsim does not provide".into(),
                ));
            }
            Some(CoSimulation {
                model_identifier: need(cs, "modelIdentifier")?,
                can_handle_variable_communication_step_size: flag(
                    "canHandleVariableCommunicationStepSize",
                ),
                can_get_and_set_fmu_state: flag("canGetAndSetFMUState"),
                can_serialize_fmu_state: flag("canSerializeFMUState"),
                can_be_instantiated_only_once_per_process: flag(
                    "canBeInstantiatedOnlyOncePerProcess",
                ),
                ..Default::default()
            })
        }
        None => None,
    };
    let default_experiment = match child("DefaultExperiment") {
        Some(de) => Some(DefaultExperiment {
            start_time: float_attr(de, "startTime")?,
            stop_time: float_attr(de, "stopTime")?,
            tolerance: float_attr(de, "tolerance")?,
            step_size: float_attr(de, "stepSize")?,
        }),
        None => None,
    };
    let mut variables = Vec::new();
    let mut types = TypeMap::new();
    let mut names = std::collections::HashMap::new();
    let Some(mv) = child("ModelVariables") else {
        return Err(Error::ModelDescription {
            line: None,
            msg: "there is no <ModelVariables>".into(),
        });
    };
    let mut refs = std::collections::HashMap::new();
    let mut independent: Option<(String, usize)> = None;
    for v in mv.children().filter(|c| c.is_element()) {
        let tag = v.tag_name().name();
        if tag == "Annotations" {
            continue;
        }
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
            if !tag.starts_with("Float") || v.attribute("start").is_some() {
                return Err(err(v, format!("{what} causality=\"independent\": the independent variable is a Float32 or Float64 without a start")));
            }
            independent = Some((name.clone(), v.range().start));
        }
        let inherited = v.attribute("declaredType").and_then(|t| declared.get(t.trim()));
        let b = bounds(v, &what, tag, inherited)?;
        check_start(v, &what, tag, &b)?;
        let schema = |attr: &str| v.attribute(attr).map(str::trim);
        let mut unsupported = None;
        let causality = match schema("causality") {
            None => None,
            Some("structuralParameter") => {
                unsupported = Some("a structural parameter (set in configuration mode, which rampsim does not enter)".to_string());
                Some(Causality::Parameter)
            }
            Some(c) => Some(Causality::parse(c).ok_or_else(|| {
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
            None => Some(if tag.starts_with("Float") {
                Variability::Continuous
            } else {
                Variability::Discrete
            }),
        };
        let initial = match schema("initial") {
            Some(x) => Some(Initial::parse(x).ok_or_else(|| {
                err(v, format!("variable \"{name}\": initial \"{x}\" is unknown"))
            })?),
            None => None,
        };
        let dims =
            v.children().filter(|c| c.is_element() && c.tag_name().name() == "Dimension").count();
        if dims > 0 {
            unsupported = Some(format!(
                "an array ({dims} dimension{}); rampsim exchanges scalars",
                if dims == 1 { "" } else { "s" }
            ));
        }
        let mut sv = ScalarVariable {
            name: name.clone(),
            value_reference: vr,
            description: v.attribute("description").map(str::to_string),
            causality,
            variability,
            initial,
            real: None,
            integer: None,
            boolean: None,
            string: None,
            enumeration: None,
            unsupported: None,
        };
        match Type3::parse(tag) {
            Some(Type3::Float64 | Type3::Float32) => {
                sv.real = Some(RealAttrs {
                    declared_type: v.attribute("declaredType").map(str::to_string),
                    unit: v.attribute("unit").map(str::to_string),
                    display_unit: v.attribute("displayUnit").map(str::to_string),
                    min: float_attr(v, "min")?,
                    max: float_attr(v, "max")?,
                    start: float_attr(v, "start")?,
                })
            }
            Some(Type3::Boolean) => {
                sv.boolean = Some(BoolAttrs { start: v.attribute("start").map(str::to_string) })
            }
            Some(Type3::String) => {
                let start = v
                    .children()
                    .find(|c| c.is_element() && c.tag_name().name() == "Start")
                    .and_then(|s| s.attribute("value"));
                sv.string = Some(StrAttrs { declared_type: None, start: start.map(str::to_string) })
            }
            Some(_) => {
                let attrs = IntAttrs {
                    declared_type: v.attribute("declaredType").map(str::to_string),
                    min: int_attr(v, "min")?,
                    max: int_attr(v, "max")?,
                    start: int_attr(v, "start")?,
                };
                if tag == "Enumeration" {
                    sv.enumeration = Some(attrs);
                } else {
                    sv.integer = Some(attrs);
                }
            }
            None => {
                // Binary and Clock: listed, never exchanged.
                unsupported = Some(format!("of type {tag}"));
                sv.string = Some(StrAttrs { declared_type: None, start: None });
            }
        }
        if let Some(t) = Type3::parse(tag) {
            types.insert(vr, (t, name.clone()));
        }
        sv.unsupported = unsupported;
        variables.push(sv);
    }
    let md = ModelDescription {
        fmi_version,
        model_name,
        guid,
        description: root.attribute("description").map(str::to_string),
        generation_tool: root.attribute("generationTool").map(str::to_string),
        variable_naming_convention: root.attribute("variableNamingConvention").map(str::to_string),
        co_simulation,
        // The same elements as FMI 2.0's: display units such as deg for rad work alike.
        unit_definitions: fmi_schema::unit_definitions(root)?,
        type_definitions: None,
        default_experiment,
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure::default(),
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
        let u = r#"<Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0"/>"#;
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
}
