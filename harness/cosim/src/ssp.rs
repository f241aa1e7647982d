//! SSP 1.0 (the Modelica Association's System Structure and Parameterization): a system
//! as `SystemStructure.ssd` with its FMUs and `.ssv` parameter sets, alone or packed in a
//! `.ssp` archive. Reading gives the same [`SystemSpec`] a TOML system file gives;
//! writing packs a system with its FMUs into an archive that libcosim and rampsim run.
//!
//! Supported: FMU components (Co-Simulation) in a system and in systems nested in it
//! (flattened: a component `c` of a nested system `s` becomes the instance `s/c`),
//! connections between components and through systems' own connectors with optional
//! linear transformations (composed along the way), parameter bindings (inline or from
//! `.ssv` files; on components and on systems, where a name is one of the system's
//! connectors or `element.connector`) of Real, Integer, Boolean, String and Enumeration
//! values, parameter mappings (inline or `.ssm`, with linear transformations), the
//! default experiment, and the OSP fixed-step annotation for the step size. Anything else
//! (signal dictionaries, binding prefixes, other transformations) is an error that names
//! the element and its line.

use crate::error::{io, Error, Result};
use crate::spec::{Algorithm, Connection, ExperimentSpec, InstanceSpec, StartValue, SystemSpec};
use fmi_import::archive::{extract, safe_relative, TempDir, DEFAULT_MAX_UNPACKED};
use fmi_import::md::{Causality, ModelDescription, VarType};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The XML namespace of SSP 1.0 system structure descriptions (`.ssd`).
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// The XML namespace of SSP 1.0's common elements (annotations, linear transformations, connector types).
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// The XML namespace of SSP 1.0 parameter values (`.ssv`).
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The XML namespace of SSP 1.0 parameter mappings (`.ssm`).
pub const NS_SSM: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping";
/// The XML namespace of the Open Simulation Platform's SSP annotations (the fixed-step algorithm's step size).
pub const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// The annotation type rampsim reads and writes: the recorded variables and the data
/// exchange, which the SSP standard leaves to tools.
pub const RAMPSIM_ANNOTATION: &str = "org.rampcraft.rampsim";
/// The XML namespace of the elements inside rampsim's annotation (`rampsim:Run`).
pub const NS_RAMPSIM: &str = "https://github.com/rampcraft/rampsim/ssp-annotation";

/// A system read from a file: the FMU of each instance (indexed by its `fmu`), the
/// system, and the folder an archive was unpacked into (kept while the system is used).
pub struct Loaded {
    /// The FMU files the instances use, each listed once.
    pub fmus: Vec<PathBuf>,
    /// The system as the file describes it.
    pub spec: SystemSpec,
    /// The experiment's step and stop time, if the file gives them (a caller's own
    /// values override them).
    pub step: Option<f64>,
    /// The experiment's stop time \[s\], if the file gives one.
    pub stop: Option<f64>,
    /// The temporary folder a `.ssp` archive was unpacked into, removed when this is dropped; `None` for a plain file.
    pub dir: Option<TempDir>,
    /// The folder the file's relative paths resolve against (the file's own; in an
    /// archive, the archive's root, which they may not leave).
    pub base: PathBuf,
    /// The connectors an SSP file declares for its components, checked against the FMUs'
    /// variables when they are loaded.
    pub connectors: Vec<DeclaredConnector>,
}

/// A component's connector as an SSP file declares it.
#[derive(Debug, Clone)]
pub struct DeclaredConnector {
    /// The instance it belongs to (a nested system's component as `system/component`).
    pub instance: String,
    /// The connector's name, which names a variable of the FMU.
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter`, ...
    pub kind: String,
    /// The type element: `Real`, `Integer`, `Boolean`, `String`, `Enumeration` (or empty).
    pub ty: String,
    /// Where it is declared ("FILE, line N"), for messages.
    pub at: String,
}

/// The index of an FMU in a system's list, adding it the first time.
pub(crate) fn fmu_index(fmus: &mut Vec<PathBuf>, source: PathBuf) -> usize {
    match fmus.iter().position(|f| *f == source) {
        Some(i) => i,
        None => {
            fmus.push(source);
            fmus.len() - 1
        }
    }
}

pub(crate) fn bad(path: &Path, msg: impl std::fmt::Display) -> Error {
    Error::System(format!("{}: {msg}", path.display()))
}

/// Reads a `.ssp` archive: unpacked with the same limits as an FMU archive, then its
/// `SystemStructure.ssd`, whose FMUs must lie inside the archive.
pub fn read_archive(path: &Path) -> Result<Loaded> {
    let dir = extract(path, DEFAULT_MAX_UNPACKED)?;
    let ssd = dir.path().join("SystemStructure.ssd");
    if !ssd.is_file() {
        return Err(fmi_import::Error::Archive {
            path: path.to_path_buf(),
            msg: "the archive has no SystemStructure.ssd at its root".into(),
        }
        .into());
    }
    let mut loaded = read_ssd_inside(&ssd, Some(dir.path())).map_err(|e| match e {
        Error::System(m) => Error::System(m.replace(
            &ssd.display().to_string(),
            &format!("{} (SystemStructure.ssd)", path.display()),
        )),
        e => e,
    })?;
    loaded.dir = Some(dir);
    Ok(loaded)
}

/// Reads a `SystemStructure.ssd` whose FMU sources are relative to its folder.
pub fn read_ssd(path: &Path) -> Result<Loaded> {
    read_ssd_inside(path, None)
}

/// A path named in the file, relative to `base`; inside `jail` when given (an archive's
/// folder), so that an archive cannot point outside itself.
fn resolve(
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

/// A file-naming start value (a String whose declared type is `File`) as the FMU should
/// get it: a relative path joined to `base`, and, in an archive (`jail`), refused unless
/// it stays inside.
pub fn resolve_file_value(
    value: &str,
    base: &Path,
    jail: Option<&Path>,
) -> std::result::Result<String, String> {
    if value.is_empty() {
        return Ok(String::new());
    }
    let rel = value.strip_prefix("file:").unwrap_or(value);
    if rel.contains("://") {
        return Err(format!("\"{value}\": only paths are supported, not URIs"));
    }
    let path = match jail {
        Some(j) => {
            let inner = base.strip_prefix(j).unwrap_or(Path::new(""));
            let safe = safe_relative(&inner.join(rel).to_string_lossy())
                .ok_or_else(|| format!("\"{value}\" points outside the archive (a path inside it, relative to its root, is needed)"))?;
            j.join(safe)
        }
        None => base.join(rel),
    };
    Ok(path.to_string_lossy().into_owned())
}

pub(crate) fn attr<'a>(file: &Path, n: roxmltree::Node<'a, '_>, name: &str) -> Result<&'a str> {
    n.attribute(name).ok_or_else(|| {
        bad(file, format!("line {}: <{}> has no {name} attribute", line(n), n.tag_name().name()))
    })
}

thread_local! {
    /// For [`line`]: the address and length of the text last asked about and the offsets
    /// where its lines start; emptied by [`parse_xml`] for every new document, so that a
    /// new text at a freed one's address is never read with the old offsets.
    static LINE_STARTS: std::cell::RefCell<(usize, usize, Vec<usize>)> = const { std::cell::RefCell::new((0, 0, Vec::new())) };
}

/// Parses an XML text (and forgets the line starts of the document before).
pub(crate) fn parse_xml(
    text: &str,
) -> std::result::Result<roxmltree::Document<'_>, roxmltree::Error> {
    LINE_STARTS.with(|c| c.borrow_mut().2.clear());
    roxmltree::Document::parse(text)
}

/// The 1-based line of a node. roxmltree counts lines from the start of the text on
/// every call, which made reading quadratic in a file's size (every connection keeps its
/// line); the offsets of the line starts are found once per document instead and
/// searched.
pub(crate) fn line(n: roxmltree::Node) -> u32 {
    let text = n.document().input_text();
    let pos = n.range().start;
    LINE_STARTS.with(|c| {
        let mut c = c.borrow_mut();
        let key = (text.as_ptr() as usize, text.len());
        if (c.0, c.1) != key || c.2.is_empty() {
            let starts = std::iter::once(0)
                .chain(text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i + 1))
                .collect();
            *c = (key.0, key.1, starts);
        }
        c.2.partition_point(|&s| s <= pos) as u32
    })
}

fn number(file: &Path, n: roxmltree::Node, name: &str) -> Result<f64> {
    let s = attr(file, n, name)?;
    s.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
        bad(file, format!("line {}: {name} = \"{s}\" is not a finite number", line(n)))
    })
}

fn is(n: roxmltree::Node, ns: &str, name: &str) -> bool {
    n.is_element() && n.tag_name().name() == name && n.tag_name().namespace() == Some(ns)
}

pub(crate) fn elements<'a, 'i>(
    n: roxmltree::Node<'a, 'i>,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    n.children().filter(|c| c.is_element())
}

/// An element rampsim does not support: an error naming it and its line.
pub(crate) fn unsupported(file: &Path, n: roxmltree::Node, why: &str) -> Error {
    bad(file, format!("line {}: <{}> is not supported: {why}", line(n), n.tag_name().name()))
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

/// An end of a connection in the flattened system: a component's connector (by its
/// flattened instance name) or a system's own connector (by the system's path, "" for the
/// root).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum End {
    Component(String, String),
    System(String, String),
}

/// A connection as written in some system of the hierarchy, with its line.
struct Edge {
    from: End,
    to: End,
    factor: f64,
    offset: f64,
    line: u32,
}

/// What reading the hierarchy collects: every component as an instance (named by its path,
/// "sub/comp" inside a system "sub"), every connection and the values bound to systems'
/// own connectors.
#[derive(Default)]
struct Flat {
    fmus: Vec<PathBuf>,
    instances: Vec<InstanceSpec>,
    edges: Vec<Edge>,
    /// Values bound to a system's own (parameter) connectors: (system path, connector).
    bound: Vec<(End, StartValue, u32)>,
    /// The paths of the nested systems.
    systems: Vec<String>,
    /// The connectors components declare.
    connectors: Vec<DeclaredConnector>,
    /// Lookups, so that reading stays linear in the file's size: instance by name, and
    /// connector by (instance, name).
    instance_at: std::collections::HashMap<String, usize>,
    connector_at: std::collections::HashMap<(String, String), usize>,
    with_connectors: std::collections::HashSet<String>,
}

/// The separator of nested system names in flattened instance names ("sub/comp"): a dot
/// would be read as the start of a variable name.
pub const NESTED: char = '/';

/// The parameter values of an element's `ssd:ParameterBindings`, after their parameter
/// mappings, with the line of each binding.
fn bindings(
    path: &Path,
    el: roxmltree::Node,
    base: &Path,
    jail: Option<&Path>,
    who: &str,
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
        let mut values = match b.attribute("source") {
            Some(src) => {
                let ssv = resolve(path, base, jail, src, &format!("{who}: parameter set"))?;
                let t = fmi_import::archive::read_text(
                    &ssv,
                    fmi_import::archive::MAX_DESCRIPTION,
                    "parameter set (.ssv)",
                )
                .map_err(io(format!("reading {}", ssv.display())))?;
                let d =
                    parse_xml(&t).map_err(|e| bad(&ssv, format!("not well-formed XML: {e}")))?;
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
            values = mapped(path, m, base, jail, who, values)?;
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
            text = fmi_import::archive::read_text(
                &ssm,
                fmi_import::archive::MAX_DESCRIPTION,
                "parameter mapping (.ssm)",
            )
            .map_err(io(format!("reading {}", ssm.display())))?;
            doc = parse_xml(&text).map_err(|e| bad(&ssm, format!("not well-formed XML: {e}")))?;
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
    let mut out = values;
    for e in elements(mapping).filter(|c| is(*c, NS_SSM, "MappingEntry")) {
        let (source, target) = (attr(&file, e, "source")?, attr(&file, e, "target")?);
        let Some(entry) = out.iter_mut().find(|(n, _)| n == source) else {
            return Err(bad(
                &file,
                format!(
                    "line {}: mapping entry \"{source}\" names no parameter of the set",
                    line(e)
                ),
            ));
        };
        entry.0 = target.to_string();
        for t in elements(e) {
            if is(t, NS_SSC, "LinearTransformation") {
                let factor =
                    if t.attribute("factor").is_some() { number(&file, t, "factor")? } else { 1.0 };
                let offset =
                    if t.attribute("offset").is_some() { number(&file, t, "offset")? } else { 0.0 };
                entry.1 = match &entry.1 {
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
    }
    Ok(out)
}

/// The names of a system's own connectors.
fn system_connectors(system: roxmltree::Node) -> Vec<String> {
    elements(system)
        .filter(|c| is(*c, NS_SSD, "Connectors"))
        .flat_map(elements)
        .filter(|c| is(*c, NS_SSD, "Connector"))
        .filter_map(|c| c.attribute("name").map(str::to_string))
        .collect()
}

/// Reads one `ssd:System` (at `sys_path`, "" for the root) and what it contains into `flat`.
fn read_system(
    path: &Path,
    system: roxmltree::Node,
    sys_path: &str,
    base: &Path,
    jail: Option<&Path>,
    flat: &mut Flat,
) -> Result<()> {
    let prefix = if sys_path.is_empty() { String::new() } else { format!("{sys_path}{NESTED}") };
    for part in elements(system) {
        if part.tag_name().name() == "SignalDictionaries" {
            return Err(unsupported(path, part, "signal dictionaries"));
        }
    }
    // The elements first (their names say what a connection's element is).
    let mut components: Vec<String> = Vec::new();
    let mut systems: Vec<String> = Vec::new();
    if let Some(els) = elements(system).find(|c| is(*c, NS_SSD, "Elements")) {
        for el in elements(els) {
            match el.tag_name().name() {
                "Component" | "System" => {}
                "SignalDictionaryReference" => {
                    return Err(unsupported(path, el, "signal dictionaries"))
                }
                _ => return Err(unsupported(path, el, "only FMU components and systems")),
            }
            let name = attr(path, el, "name")?.to_string();
            if components.contains(&name) || systems.contains(&name) {
                return Err(bad(
                    path,
                    format!(
                        "line {}: element name \"{name}\" is used twice in one system",
                        line(el)
                    ),
                ));
            }
            if el.tag_name().name() == "System" {
                systems.push(name.clone());
                flat.systems.push(format!("{prefix}{name}"));
                read_system(path, el, &format!("{prefix}{name}"), base, jail, flat)?;
                continue;
            }
            if let Some(t) = el.attribute("type") {
                if t != "application/x-fmu-sharedlibrary" {
                    return Err(unsupported(path, el, &format!("component \"{name}\" of type {t} (only FMUs, application/x-fmu-sharedlibrary)")));
                }
            }
            if let Some(i) = el.attribute("implementation") {
                if i != "CoSimulation" && i != "any" {
                    return Err(unsupported(path, el, &format!("component \"{name}\" with implementation {i} (rampsim runs Co-Simulation FMUs)")));
                }
            }
            let who = format!("component \"{prefix}{name}\"");
            let source =
                resolve(path, base, jail, attr(path, el, "source")?, &format!("{who}: source"))?;
            let fmu = fmu_index(&mut flat.fmus, source);
            let instance = format!("{prefix}{name}");
            let mut declared: std::collections::HashMap<String, u32> =
                std::collections::HashMap::new();
            for c in elements(el)
                .filter(|c| is(*c, NS_SSD, "Connectors"))
                .flat_map(elements)
                .filter(|c| is(*c, NS_SSD, "Connector"))
            {
                let cname = attr(path, c, "name")?.to_string();
                if let Some(first) = declared.insert(cname.clone(), line(c)) {
                    return Err(bad(
                        path,
                        format!("line {}: component \"{instance}\" declares connector \"{cname}\" twice (first at line {first})", line(c)),
                    ));
                }
                flat.connector_at.insert((instance.clone(), cname.clone()), flat.connectors.len());
                flat.with_connectors.insert(instance.clone());
                let ty = elements(c)
                    .find(|t| t.tag_name().namespace() == Some(NS_SSC))
                    .map(|t| t.tag_name().name().to_string())
                    .unwrap_or_default();
                let kind = c.attribute("kind").unwrap_or("").to_string();
                flat.connectors.push(DeclaredConnector {
                    instance: instance.clone(),
                    name: cname,
                    kind,
                    ty,
                    at: format!("{}, line {}", path.display(), line(c)),
                });
            }
            let mut start: Vec<(String, StartValue)> = Vec::new();
            let mut given: std::collections::HashMap<String, u32> =
                std::collections::HashMap::new();
            for (n, v, at) in bindings(path, el, base, jail, &who)? {
                if let Some(first) = given.insert(n.clone(), at) {
                    return Err(bad(path, format!("line {at}: {who} is given parameter \"{n}\" twice (first in the binding at line {first})")));
                }
                start.push((n, v));
            }
            components.push(name.clone());
            flat.instance_at.insert(instance.clone(), flat.instances.len());
            flat.instances.push(InstanceSpec { name: instance, fmu, start });
        }
    }
    // The system's own parameter bindings: a name is one of its connectors (whose value
    // flows through its connections) or a connector of an element inside it
    // ("element.connector", "sub.element.connector").
    let own = system_connectors(system);
    for (name, value, at) in bindings(
        path,
        system,
        base,
        jail,
        &format!("system \"{}\"", if sys_path.is_empty() { "(root)" } else { sys_path }),
    )? {
        if own.contains(&name) {
            flat.bound.push((End::System(sys_path.to_string(), name), value, at));
            continue;
        }
        let target = bound_target(&name, &prefix, flat);
        match target {
            Some(End::Component(inst, var)) => match flat.instance_at.get(&inst).copied() {
                Some(i) => flat.instances[i].start.push((var, value)),
                None => return Err(bad(path, format!("line {at}: parameter \"{name}\" names no connector"))),
            },
            Some(end @ End::System(..)) => flat.bound.push((end, value, at)),
            None => {
                return Err(bad(
                    path,
                    format!(
                        "line {at}: the system's parameter \"{name}\" names none of its connectors nor \"element.connector\" of an element in it"
                    ),
                ))
            }
        }
    }
    if let Some(conns) = elements(system).find(|c| is(*c, NS_SSD, "Connections")) {
        for c in elements(conns).filter(|c| is(*c, NS_SSD, "Connection")) {
            let (sc, ec) = (attr(path, c, "startConnector")?, attr(path, c, "endConnector")?);
            let end = |element: Option<&str>, connector: &str| -> Result<End> {
                match element {
                    None => Ok(End::System(sys_path.to_string(), connector.to_string())),
                    Some(e) if systems.iter().any(|s| s == e) => Ok(End::System(format!("{prefix}{e}"), connector.to_string())),
                    Some(e) if components.iter().any(|s| s == e) => Ok(End::Component(format!("{prefix}{e}"), connector.to_string())),
                    Some(e) => Err(bad(path, format!("line {}: the connection names element \"{e}\", which the system does not have", line(c)))),
                }
            };
            let (from, to) =
                (end(c.attribute("startElement"), sc)?, end(c.attribute("endElement"), ec)?);
            for (e, starts) in [(&from, true), (&to, false)] {
                let End::Component(inst, conn) = e else { continue };
                // A component that declares no connectors is taken at its FMU's word (the
                // plan checks the names); one that declares some must declare this one.
                if !flat.with_connectors.contains(inst) {
                    continue;
                }
                let Some(d) = flat
                    .connector_at
                    .get(&(inst.clone(), conn.clone()))
                    .map(|&k| &flat.connectors[k])
                else {
                    return Err(bad(
                        path,
                        format!("line {}: the connection names connector \"{conn}\" of component \"{inst}\", which it does not declare", line(c)),
                    ));
                };
                let ok = if starts {
                    matches!(d.kind.as_str(), "output" | "parameter" | "calculatedParameter")
                } else {
                    matches!(d.kind.as_str(), "input" | "parameter")
                };
                if !ok {
                    return Err(bad(
                        path,
                        format!(
                            "line {}: connector \"{conn}\" of component \"{inst}\" is of kind \"{}\": a connection {} (declared at {})",
                            line(c),
                            d.kind,
                            if starts { "starts at an output" } else { "ends at an input or a parameter" },
                            d.at
                        ),
                    ));
                }
            }
            let (mut factor, mut offset) = (1.0, 0.0);
            for t in elements(c) {
                if is(t, NS_SSC, "LinearTransformation") {
                    factor = if t.attribute("factor").is_some() {
                        number(path, t, "factor")?
                    } else {
                        1.0
                    };
                    offset = if t.attribute("offset").is_some() {
                        number(path, t, "offset")?
                    } else {
                        0.0
                    };
                } else if t.tag_name().name().ends_with("Transformation") {
                    return Err(unsupported(path, t, "only linear transformations on connections"));
                }
            }
            flat.edges.push(Edge { from, to, factor, offset, line: line(c) });
        }
    }
    Ok(())
}

/// Where a hierarchical parameter name ("element.connector", "sub.element.connector")
/// bound on the system with instance-name prefix `prefix` points: the shortest run of
/// leading names that is a component (the rest is its variable, which may hold dots) or a
/// system whose connector the rest is.
fn bound_target(name: &str, prefix: &str, flat: &Flat) -> Option<End> {
    let parts: Vec<&str> = name.split('.').collect();
    for k in 1..parts.len() {
        let element = format!("{prefix}{}", parts[..k].join(&NESTED.to_string()));
        let rest = parts[k..].join(".");
        if flat.instance_at.contains_key(&element) {
            return Some(End::Component(element, rest));
        }
        if flat.systems.contains(&element) && k + 1 == parts.len() {
            return Some(End::System(element, rest));
        }
    }
    None
}

/// Resolves the flattened connections: every connection that ends at a component is
/// traced back through systems' own connectors (composing their linear transformations)
/// to a component's output, which gives a connection, or to a value bound to a system
/// connector, which gives a start value.
fn resolve_edges(path: &Path, flat: &mut Flat) -> Result<Vec<Connection>> {
    let show = |e: &End| match e {
        End::Component(i, v) => format!("{i}.{v}"),
        End::System(s, c) if s.is_empty() => format!("the system's connector \"{c}\""),
        End::System(s, c) => format!("connector \"{c}\" of system \"{s}\""),
    };
    let mut connections = Vec::new();
    let mut starts: Vec<(String, String, StartValue)> = Vec::new();
    // What feeds each end, and the value bound to each system connector: looked up by
    // hash so that resolving stays linear in the number of connections.
    let mut feeding_of: std::collections::HashMap<&End, Vec<&Edge>> =
        std::collections::HashMap::new();
    for x in &flat.edges {
        feeding_of.entry(&x.to).or_default().push(x);
    }
    let mut bound_of: std::collections::HashMap<&End, &StartValue> =
        std::collections::HashMap::new();
    for (b, v, _) in &flat.bound {
        bound_of.entry(b).or_insert(v);
    }
    for e in flat.edges.iter().filter(|e| matches!(e.to, End::Component(..))) {
        let (mut from, mut factor, mut offset) = (e.from.clone(), e.factor, e.offset);
        let mut hops = 0;
        while let End::System(..) = from {
            hops += 1;
            if hops > flat.edges.len() + 1 {
                return Err(bad(
                    path,
                    format!("line {}: the connections through {} form a loop", e.line, show(&from)),
                ));
            }
            if let Some(v) = bound_of.get(&from).copied() {
                let value = match v {
                    StartValue::Real(x) => StartValue::Real(factor * x + offset),
                    StartValue::Int(i) if factor != 1.0 || offset != 0.0 => {
                        StartValue::Real(factor * *i as f64 + offset)
                    }
                    other => other.clone(),
                };
                let End::Component(i, var) = &e.to else {
                    unreachable!("filtered to component ends")
                };
                starts.push((i.clone(), var.clone(), value));
                break;
            }
            let feeding: &[&Edge] = feeding_of.get(&from).map_or(&[], Vec::as_slice);
            match feeding {
                [one] => {
                    offset += factor * one.offset;
                    factor *= one.factor;
                    from = one.from.clone();
                }
                [] => {
                    return Err(bad(
                        path,
                        format!(
                            "line {}: {} feeds {} but is connected to nothing inside or outside and has no bound value",
                            e.line,
                            show(&from),
                            show(&e.to)
                        ),
                    ))
                }
                [a, b, ..] => return Err(bad(path, format!("lines {} and {}: {} is fed twice", a.line, b.line, show(&from)))),
            }
        }
        if let (End::Component(fi, fv), End::Component(ti, tv)) = (&from, &e.to) {
            connections.push(Connection {
                from: (fi.clone(), fv.clone()),
                to: (ti.clone(), tv.clone()),
                factor,
                offset,
            });
        }
    }
    for (inst, var, value) in starts {
        if let Some(&i) = flat.instance_at.get(&inst) {
            flat.instances[i].start.push((var, value));
        }
    }
    Ok(connections)
}

fn read_ssd_inside(path: &Path, jail: Option<&Path>) -> Result<Loaded> {
    let text = fmi_import::archive::read_text(
        path,
        fmi_import::archive::MAX_DESCRIPTION,
        "system structure (.ssd)",
    )
    .map_err(io(format!("reading {}", path.display())))?;
    let doc = parse_xml(&text).map_err(|e| bad(path, format!("not well-formed XML: {e}")))?;
    let root = doc.root_element();
    if !is(root, NS_SSD, "SystemStructureDescription") {
        return Err(bad(
            path,
            format!(
                "the root element is <{}>, not an SSP 1.0 ssd:SystemStructureDescription",
                root.tag_name().name()
            ),
        ));
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let system = elements(root)
        .find(|c| is(*c, NS_SSD, "System"))
        .ok_or_else(|| bad(path, "there is no ssd:System"))?;
    let mut flat = Flat::default();
    read_system(path, system, "", base, jail, &mut flat)?;
    let connections = resolve_edges(path, &mut flat)?;
    let Flat { fmus, instances, connectors, .. } = flat;
    let (mut start, mut stop, mut step, mut record, mut algorithm) =
        (0.0, None, None, Vec::new(), Algorithm::Jacobi);
    let mut order = Vec::new();
    if let Some(de) = elements(root).find(|c| is(*c, NS_SSD, "DefaultExperiment")) {
        if de.attribute("startTime").is_some() {
            start = number(path, de, "startTime")?;
        }
        if de.attribute("stopTime").is_some() {
            stop = Some(number(path, de, "stopTime")?);
        }
        for anns in elements(de).filter(|c| is(*c, NS_SSD, "Annotations")) {
            for a in elements(anns) {
                match a.attribute("type") {
                    Some("com.opensimulationplatform") => {
                        for alg in a.descendants().filter(|d| {
                            d.is_element() && d.tag_name().name() == "FixedStepAlgorithm"
                        }) {
                            step = Some(number(path, alg, "baseStepSize")?);
                        }
                    }
                    Some(RAMPSIM_ANNOTATION) => {
                        for r in a
                            .descendants()
                            .filter(|d| d.is_element() && d.tag_name().name() == "Record")
                        {
                            let v = attr(path, r, "variable")?.to_string();
                            if record.contains(&v) {
                                return Err(bad(
                                    path,
                                    format!("line {}: \"{v}\" is recorded twice", line(r)),
                                ));
                            }
                            record.push(v);
                        }
                        for r in a
                            .descendants()
                            .filter(|d| d.is_element() && d.tag_name().name() == "Order")
                        {
                            order.push(attr(path, r, "instance")?.to_string());
                        }
                        if let Some(x) = a
                            .descendants()
                            .find(|d| d.is_element() && d.tag_name().name() == "Exchange")
                        {
                            algorithm = match attr(path, x, "algorithm")? {
                                "jacobi" => Algorithm::Jacobi,
                                "gauss-seidel" => Algorithm::GaussSeidel,
                                other => {
                                    return Err(bad(
                                        path,
                                        format!(
                                            "line {}: unknown data exchange \"{other}\"",
                                            line(x)
                                        ),
                                    ))
                                }
                            };
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    if instances.is_empty() {
        return Err(bad(path, "the system has no components"));
    }
    let spec = SystemSpec {
        instances,
        connections,
        record,
        experiment: ExperimentSpec {
            start,
            stop: stop.unwrap_or(f64::NAN),
            step: step.unwrap_or(f64::NAN),
            algorithm,
            order,
        },
        input_table: None,
    };
    Ok(Loaded { fmus, spec, step, stop, dir: None, base: base.to_path_buf(), connectors })
}

/// Escapes text for an XML attribute: the model-description writer's escape, so that
/// every XML file the project writes escapes alike.
pub use fmi_import::md::escape as esc;

/// A number in the shortest form that reads back exactly.
pub fn num(x: f64) -> String {
    zmij::Buffer::new().format(x).to_string()
}

/// A start value as the element and value of its type (`Real`, `Integer`, ...) for a
/// variable of type `ty`.
pub fn typed_value(ty: VarType, v: &StartValue) -> (&'static str, String) {
    match (ty, v) {
        (VarType::Real, StartValue::Real(x)) => ("Real", num(*x)),
        (VarType::Real, StartValue::Int(i)) => ("Real", num(*i as f64)),
        (VarType::Integer, StartValue::Int(i)) => ("Integer", i.to_string()),
        (VarType::Boolean, StartValue::Bool(b)) => ("Boolean", b.to_string()),
        (VarType::Boolean, StartValue::Int(i)) => ("Boolean", (*i != 0).to_string()),
        (_, StartValue::Text(s)) => ("String", esc(s)),
        (_, StartValue::Real(x)) => ("Real", num(*x)),
        (_, StartValue::Int(i)) => ("Integer", i.to_string()),
        (_, StartValue::Bool(b)) => ("Boolean", b.to_string()),
    }
}

/// A system with the model description of each FMU it names (for the types and
/// causalities written into the files).
pub struct Described<'a> {
    /// The system.
    pub spec: &'a SystemSpec,
    /// The FMU files the instances index.
    pub fmus: &'a [PathBuf],
    /// The model description of each FMU, in the order of `fmus`.
    pub mds: Vec<&'a ModelDescription>,
}

/// The text of `SystemStructure.ssd` for the system `d`, named `name`, with its FMUs at `resources/<file name>`.
pub fn ssd_text(name: &str, d: &Described) -> Result<String> {
    let spec = d.spec;
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(&format!(
        "<ssd:SystemStructureDescription xmlns:ssd=\"{NS_SSD}\" xmlns:ssc=\"{NS_SSC}\" xmlns:ssv=\"{NS_SSV}\" xmlns:osp=\"{NS_OSP}\" name=\"{}\" \
            version=\"1.0\" generationTool=\"rampsim {}\">\n",
        esc(name),
        env!("CARGO_PKG_VERSION")
    ));
    o.push_str(&format!("  <ssd:System name=\"{}\">\n    <ssd:Elements>\n", esc(name)));
    for inst in &spec.instances {
        let md = d.mds[inst.fmu];
        let file = resource_name(d.fmus, inst.fmu);
        o.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\">\n",
            esc(&inst.name),
            esc(&file)
        ));
        // The connectors of every connected variable (tools check connections against them).
        let mut used: Vec<&str> = Vec::new();
        for c in &spec.connections {
            for (i, v) in [&c.from, &c.to] {
                if *i == inst.name && !used.contains(&v.as_str()) {
                    used.push(v);
                }
            }
        }
        if !used.is_empty() {
            o.push_str("        <ssd:Connectors>\n");
            for v in used {
                let var = md.variable(v).ok_or_else(|| {
                    Error::System(format!("instance \"{}\" has no variable \"{v}\"", inst.name))
                })?;
                let kind = match var.causality() {
                    Causality::Input => "input",
                    Causality::Output => "output",
                    Causality::Parameter => "parameter",
                    Causality::CalculatedParameter => "calculatedParameter",
                    _ => "output",
                };
                o.push_str(&format!(
                    "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:{}/></ssd:Connector>\n",
                    esc(v),
                    var.var_type().name()
                ));
            }
            o.push_str("        </ssd:Connectors>\n");
        }
        if !inst.start.is_empty() {
            o.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            o.push_str(&format!("              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n", esc(&inst.name)));
            for (v, val) in &inst.start {
                let var = md.variable(v).ok_or_else(|| {
                    Error::System(format!("instance \"{}\" has no variable \"{v}\"", inst.name))
                })?;
                let (ty, text) = typed_value(var.var_type(), val);
                o.push_str(&format!("                  <ssv:Parameter name=\"{}\"><ssv:{ty} value=\"{text}\"/></ssv:Parameter>\n", esc(v)));
            }
            o.push_str(
                "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          \
                </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n",
            );
        }
        o.push_str("      </ssd:Component>\n");
    }
    o.push_str("    </ssd:Elements>\n");
    if !spec.connections.is_empty() {
        o.push_str("    <ssd:Connections>\n");
        for c in &spec.connections {
            let head = format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"",
                esc(&c.from.0),
                esc(&c.from.1),
                esc(&c.to.0),
                esc(&c.to.1)
            );
            if c.factor != 1.0 || c.offset != 0.0 {
                o.push_str(&format!(
                    "{head}>\n        <ssc:LinearTransformation factor=\"{}\" offset=\"{}\"/>\n      </ssd:Connection>\n",
                    num(c.factor),
                    num(c.offset)
                ));
            } else {
                o.push_str(&format!("{head}/>\n"));
            }
        }
        o.push_str("    </ssd:Connections>\n");
    }
    o.push_str("  </ssd:System>\n");
    let e = &spec.experiment;
    o.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\">\n    <ssd:Annotations>\n",
        num(e.start),
        num(e.stop)
    ));
    o.push_str(&format!(
        "      <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm><osp:FixedStepAlgorithm \
            baseStepSize=\"{}\"/></osp:Algorithm>\n      </ssc:Annotation>\n",
        num(e.step)
    ));
    o.push_str(&format!("      <ssc:Annotation type=\"{RAMPSIM_ANNOTATION}\">\n        <rampsim:Run xmlns:rampsim=\"{NS_RAMPSIM}\">\n"));
    o.push_str(&format!("          <rampsim:Exchange algorithm=\"{}\"/>\n", e.algorithm.name()));
    for i in &e.order {
        o.push_str(&format!("          <rampsim:Order instance=\"{}\"/>\n", esc(i)));
    }
    for r in &spec.record {
        o.push_str(&format!("          <rampsim:Record variable=\"{}\"/>\n", esc(r)));
    }
    o.push_str("        </rampsim:Run>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n");
    o.push_str("</ssd:SystemStructureDescription>\n");
    Ok(o)
}

/// The file name FMU `i` gets inside the archive (its own, made unique).
pub fn resource_name(fmus: &[PathBuf], i: usize) -> String {
    let stem = |p: &Path| {
        p.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_else(|| "model.fmu".into())
    };
    let own = stem(&fmus[i]);
    let clash = fmus[..i].iter().any(|p| stem(p) == own);
    if clash {
        format!("{i}-{own}")
    } else {
        own
    }
}

/// The files the system's file-naming start values name, packed beside the system: a
/// copy of the system whose values name `<folder>/<n>-<file name>` instead, and (that
/// relative name, the file) for each file to copy. Empty values stay empty (the FMU's
/// own default).
pub fn pack_files(d: &Described, folder: &str) -> Result<(SystemSpec, Vec<(String, PathBuf)>)> {
    let mut spec = d.spec.clone();
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    for inst in &mut spec.instances {
        let md = d.mds[inst.fmu];
        for (k, v) in &mut inst.start {
            let (Some(var), StartValue::Text(t)) = (md.variable(k), &mut *v) else { continue };
            if !var.names_file() || t.is_empty() {
                continue;
            }
            let src = PathBuf::from(t.as_str());
            if !src.is_file() {
                return Err(Error::System(format!(
                    "instance \"{}\": {k} = \"{t}\" names no file to pack with the system",
                    inst.name
                )));
            }
            let rel = match files.iter().find(|(_, p)| *p == src) {
                Some((r, _)) => r.clone(),
                None => {
                    let own = src
                        .file_name()
                        .map(|f| f.to_string_lossy().into_owned())
                        .unwrap_or_else(|| "file".into());
                    let r = format!("{folder}/{}-{own}", files.len());
                    files.push((r.clone(), src));
                    r
                }
            };
            *t = rel;
        }
    }
    Ok((spec, files))
}

/// Writes an `.ssp` archive: the system's `SystemStructure.ssd`, its FMUs, and the files
/// its file-naming start values name (under `resources/files/`, the values rewritten to
/// point there).
pub fn write_archive(out: &Path, name: &str, d: &Described) -> Result<()> {
    let (spec, files) = pack_files(d, "resources/files")?;
    let d = &Described { spec: &spec, fmus: d.fmus, mds: d.mds.clone() };
    let ssd = ssd_text(name, d)?;
    let tmp = out.with_extension("ssp.part");
    let write = || -> std::io::Result<()> {
        let file = fmi_import::files::create(&tmp, "SSP archive")?;
        let mut z = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        z.start_file("SystemStructure.ssd", opts)?;
        z.write_all(ssd.as_bytes())?;
        z.add_directory("resources/", opts)?;
        for i in 0..d.fmus.len() {
            let name = resource_name(d.fmus, i);
            z.start_file(
                format!("resources/{name}"),
                opts.compression_method(zip::CompressionMethod::Stored),
            )?;
            let mut f = fmi_import::files::open_read(&d.fmus[i], "FMU")?;
            std::io::copy(&mut f, &mut z)?;
        }
        for (rel, src) in &files {
            z.start_file(rel.as_str(), opts)?;
            let mut f = fmi_import::files::open_read(src, "file a start value names")?;
            std::io::copy(&mut f, &mut z)?;
        }
        z.finish()?;
        Ok(())
    };
    let written = write().and_then(|_| std::fs::rename(&tmp, out));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written.map_err(io(format!("writing {}", out.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new().prefix(&format!("cosim-ssp-{name}-")).tempdir().expect("tempdir")
    }

    const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="t" version="1.0">"#;

    #[test]
    fn a_system_reads_into_instances_connections_and_start_values() {
        let d = folder("read");
        let ssd = d.path().join("s.ssd");
        let body = format!(
            r#"{HEAD}
  <ssd:System name="t">
    <ssd:Elements>
      <ssd:Component name="plant" source="fmus/Plant.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
          <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
          <ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="ctrl" source="fmus/Ctrl.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="plant" startConnector="y" endElement="ctrl" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="10"/>
</ssd:SystemStructureDescription>
"#
        );
        std::fs::write(&ssd, body).expect("write");
        let l = read_ssd(&ssd).expect("read");
        assert_eq!(l.fmus, [d.path().join("fmus/Plant.fmu"), d.path().join("fmus/Ctrl.fmu")]);
        let names: Vec<&str> = l.spec.instances.iter().map(|i| i.name.as_str()).collect();
        assert_eq!(names, ["plant", "ctrl"]);
        assert_eq!((l.spec.instances[0].fmu, l.spec.instances[1].fmu), (0, 1));
        assert!(
            matches!(l.spec.instances[0].start.as_slice(), [(k, StartValue::Real(x)), (n, StartValue::Int(3))] if k == "k" && *x == 2.5 && n == "n")
        );
        let c = &l.spec.connections[0];
        assert_eq!(
            (c.from.clone(), c.to.clone(), c.factor, c.offset),
            (("plant".into(), "y".into()), ("ctrl".into(), "u".into()), 1.0, 0.0)
        );
        assert_eq!(l.stop, Some(10.0));
    }

    #[test]
    fn refusals_name_the_file_and_the_line() {
        let d = folder("refuse");
        let ssd = d.path().join("s.ssd");
        let body = format!(
            "{HEAD}\n  <ssd:System name=\"t\">\n    <ssd:Elements>\n      <ssd:Component name=\"a\" source=\"http://host/a.fmu\"/>\n    </ssd:Elements>\n  </ssd:System>\n</ssd:SystemStructureDescription>\n"
        );
        std::fs::write(&ssd, body).expect("write");
        let e = read_ssd(&ssd).err().expect("a URI source is refused").to_string();
        assert!(e.contains(&ssd.display().to_string()) && e.contains("http://host/a.fmu"), "{e}");
        std::fs::write(&ssd, "<ssd:SystemStructureDescription").expect("write");
        let e = read_ssd(&ssd).err().expect("not XML").to_string();
        assert!(e.contains("s.ssd"), "{e}");
    }

    #[test]
    fn file_values_resolve_against_their_file_and_stay_in_an_archive() {
        let base = Path::new("/data/study");
        assert_eq!(
            resolve_file_value("db.json", base, None).expect("plain"),
            "/data/study/db.json"
        );
        assert_eq!(
            resolve_file_value("file:db.json", base, None).expect("file:"),
            "/data/study/db.json"
        );
        assert_eq!(resolve_file_value("", base, None).expect("empty"), "");
        assert!(resolve_file_value("https://x/db.json", base, None)
            .unwrap_err()
            .contains("only paths"));
        let jail = Path::new("/tmp/unpacked");
        assert_eq!(
            resolve_file_value("resources/db.json", jail, Some(jail)).expect("inside"),
            "/tmp/unpacked/resources/db.json"
        );
        assert!(resolve_file_value("../../etc/passwd", jail, Some(jail))
            .unwrap_err()
            .contains("points outside the archive"));
    }

    #[test]
    fn numbers_are_written_so_that_they_read_back_exactly() {
        for x in [0.1, 1.0 / 3.0, 1e-300, -2.5e17, 5e-324] {
            assert_eq!(num(x).parse::<f64>().expect("a number"), x, "{}", num(x));
        }
    }
}
