//! Parameter values as SSP 1.0 gives them: `ssv:ParameterSet`s inline or in `.ssv`
//! files, bound on components and systems, renamed by `ssm:ParameterMapping`s inline or
//! in `.ssm` files; and the paths a file names, resolved inside an archive.

use super::{NS_SSC, NS_SSD, NS_SSM, NS_SSV};
use crate::error::Result;
use crate::spec::StartValue;
use crate::xml::{attr, bad, elements, is, line, number, parse_file, read_file, unsupported};
use fmi_import::archive::safe_relative;
use std::path::{Path, PathBuf};

/// A path named in the file, relative to `base`; inside `jail` when given (an archive's
/// folder), so that an archive cannot point outside itself.
pub(super) fn resolve(
    file: &Path,
    base: &Path,
    jail: Option<&Path>,
    source: &str,
    what: &str,
) -> Result<PathBuf> {
    let rel = source.strip_prefix("file:").unwrap_or(source);
    if rel.contains("://") {
        return Err(bad(file, format!("{what} \"{source}\": only relative paths are supported")));
    }
    match jail {
        Some(j) => {
            let inner = base.strip_prefix(j).unwrap_or(Path::new(""));
            let joined = inner.join(rel);
            let safe = safe_relative(&joined.to_string_lossy()).ok_or_else(|| {
                bad(file, format!("{what} \"{source}\" points outside the archive"))
            })?;
            Ok(j.join(safe))
        }
        None => Ok(base.join(rel)),
    }
}

/// The parameter values of an `ssv:ParameterSet` element.
fn parameter_set(file: &Path, set: roxmltree::Node) -> Result<Vec<(String, StartValue)>> {
    let mut out = Vec::new();
    for params in elements(set).filter(|c| is(*c, NS_SSV, "Parameters")) {
        for p in elements(params) {
            if !is(p, NS_SSV, "Parameter") {
                continue;
            }
            let name = attr(file, p, "name")?.to_string();
            let Some(v) = elements(p).find(|c| c.tag_name().namespace() == Some(NS_SSV)) else {
                return Err(bad(
                    file,
                    format!("line {}: parameter \"{name}\" has no value", line(p)),
                ));
            };
            let text = attr(file, v, "value")?;
            let value = match v.tag_name().name() {
                "Real" => StartValue::Real(number(file, v, "value")?),
                "Integer" => StartValue::Int(text.trim().parse().map_err(|_| {
                    bad(
                        file,
                        format!(
                            "line {}: parameter \"{name}\": \"{text}\" is not an integer",
                            line(v)
                        ),
                    )
                })?),
                "Boolean" => StartValue::Bool(match text.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => {
                        return Err(bad(
                            file,
                            format!(
                                "line {}: parameter \"{name}\": \"{text}\" is not true or false",
                                line(v)
                            ),
                        ))
                    }
                }),
                "String" => StartValue::Text(text.to_string()),
                // An item's name; the plan turns it into the item's value with the FMU's
                // own type definition.
                "Enumeration" => StartValue::Text(text.to_string()),
                other => {
                    return Err(bad(
                        file,
                        format!(
                            "line {}: parameter \"{name}\" has a value of unknown type <{other}>",
                            line(v)
                        ),
                    ))
                }
            };
            out.push((name, value));
        }
    }
    Ok(out)
}

/// The parameter values of an element's `ssd:ParameterBindings`, after their parameter
/// mappings, with the line of each binding.
pub(super) fn bindings(
    path: &Path,
    el: roxmltree::Node,
    base: &Path,
    jail: Option<&Path>,
    who: &str,
    warnings: &mut Vec<String>,
) -> Result<Vec<(String, StartValue, u32)>> {
    let mut start = Vec::new();
    let Some(bindings) = elements(el).find(|c| is(*c, NS_SSD, "ParameterBindings")) else {
        return Ok(start);
    };
    for b in elements(bindings) {
        if !is(b, NS_SSD, "ParameterBinding") {
            continue;
        }
        if b.attribute("prefix").is_some_and(|p| !p.is_empty()) {
            return Err(unsupported(path, b, "a parameter binding with a prefix"));
        }
        if let Some(t) = b.attribute("type") {
            if t != "application/x-ssp-parameter-set" {
                return Err(unsupported(path, b, &format!("parameter bindings of type {t}")));
            }
        }
        // A source relative to the component's own (inside its FMU) is not read.
        if b.attribute("sourceBase") == Some("component") {
            return Err(unsupported(
                path,
                b,
                "a parameter binding with sourceBase=\"component\" (a parameter set inside the FMU); give its source relative to the system file",
            ));
        }
        // An empty source is an elided one: the values are inline.
        let mut values = match b.attribute("source").filter(|s| !s.trim().is_empty()) {
            Some(src) => {
                let ssv = resolve(path, base, jail, src, &format!("{who}: parameter set"))?;
                let t = read_file(&ssv, "parameter set (.ssv)")?;
                let d = parse_file(&ssv, &t)?;
                let set = d.root_element();
                if !is(set, NS_SSV, "ParameterSet") {
                    return Err(bad(
                        &ssv,
                        format!(
                            "the root element is <{}>, not ssv:ParameterSet",
                            set.tag_name().name()
                        ),
                    ));
                }
                parameter_set(&ssv, set)?
            }
            None => {
                let values = elements(b).find(|c| is(*c, NS_SSD, "ParameterValues"));
                match values.and_then(|v| elements(v).find(|c| is(*c, NS_SSV, "ParameterSet"))) {
                    Some(set) => parameter_set(path, set)?,
                    None => Vec::new(),
                }
            }
        };
        if let Some(m) = elements(b).find(|c| is(*c, NS_SSD, "ParameterMapping")) {
            values = mapped(path, m, base, jail, who, values, warnings)?;
        }
        start.extend(values.into_iter().map(|(n, v)| (n, v, line(b))));
    }
    Ok(start)
}

/// Applies an `ssd:ParameterMapping` (inline `ssm:ParameterMapping` or an `.ssm` file):
/// each mapping entry renames a parameter of the set to the connector it targets,
/// through a linear transformation for Real values; parameters without an entry keep
/// their names.
fn mapped(
    path: &Path,
    m: roxmltree::Node,
    base: &Path,
    jail: Option<&Path>,
    who: &str,
    values: Vec<(String, StartValue)>,
    warnings: &mut Vec<String>,
) -> Result<Vec<(String, StartValue)>> {
    if let Some(t) = m.attribute("type") {
        if t != "application/x-ssp-parameter-mapping" {
            return Err(unsupported(path, m, &format!("parameter mappings of type {t}")));
        }
    }
    let text;
    let doc;
    let (file, mapping) = match m.attribute("source") {
        Some(src) => {
            let ssm = resolve(path, base, jail, src, &format!("{who}: parameter mapping"))?;
            text = read_file(&ssm, "parameter mapping (.ssm)")?;
            doc = parse_file(&ssm, &text)?;
            (ssm, doc.root_element())
        }
        None => match elements(m).find(|c| is(*c, NS_SSM, "ParameterMapping")) {
            Some(inner) => (path.to_path_buf(), inner),
            None => return Ok(values),
        },
    };
    if !is(mapping, NS_SSM, "ParameterMapping") {
        return Err(bad(
            &file,
            format!(
                "line {}: <{}> is not an ssm:ParameterMapping",
                line(mapping),
                mapping.tag_name().name()
            ),
        ));
    }
    // Each entry gives its target the value of its source, transformed; one parameter
    // may feed several targets. A parameter that an entry maps is known by its targets
    // alone; the others keep their names.
    let mut targets: Vec<Vec<(String, StartValue)>> = vec![Vec::new(); values.len()];
    for e in elements(mapping).filter(|c| is(*c, NS_SSM, "MappingEntry")) {
        let (source, target) = (attr(&file, e, "source")?, attr(&file, e, "target")?);
        // Of a name the set gives twice, the later value counts (as for bindings).
        let Some(k) = values.iter().rposition(|(n, _)| n == source) else {
            // SSP: what matches nothing is ignored.
            warnings.push(format!(
                "{}: line {}: mapping entry \"{source}\" names no parameter of the set; ignored",
                file.display(),
                line(e)
            ));
            continue;
        };
        let mut value = values[k].1.clone();
        for t in elements(e) {
            if is(t, NS_SSC, "LinearTransformation") {
                let factor =
                    if t.attribute("factor").is_some() { number(&file, t, "factor")? } else { 1.0 };
                let offset =
                    if t.attribute("offset").is_some() { number(&file, t, "offset")? } else { 0.0 };
                value = match &value {
                    StartValue::Real(x) => StartValue::Real(factor * x + offset),
                    StartValue::Int(i) => StartValue::Real(factor * *i as f64 + offset),
                    _ => return Err(bad(&file, format!("line {}: a linear transformation of the non-numeric parameter \"{source}\"", line(t)))),
                };
            } else {
                return Err(unsupported(
                    &file,
                    t,
                    "only linear transformations in parameter mappings",
                ));
            }
        }
        targets[k].push((target.to_string(), value));
    }
    // A mapped name is known by its targets alone, also where the set gives it twice.
    let mapped_names: std::collections::HashSet<String> = values
        .iter()
        .zip(&targets)
        .filter(|(_, t)| !t.is_empty())
        .map(|((n, _), _)| n.clone())
        .collect();
    let out = values
        .into_iter()
        .zip(targets)
        .flat_map(|(own, mapped)| {
            if !mapped.is_empty() {
                mapped
            } else if mapped_names.contains(&own.0) {
                vec![]
            } else {
                vec![own]
            }
        })
        .collect();
    Ok(out)
}
