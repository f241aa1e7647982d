//! SSP 1.0 (the Modelica Association's System Structure and Parameterization): a system
//! as `SystemStructure.ssd` with its FMUs and `.ssv` parameter sets, alone or packed in a
//! `.ssp` archive. Reading gives the same [`SystemSpec`] a TOML system file gives;
//! writing packs a system with its FMUs into an archive that libcosim and rampsim run.
//!
//! Supported: one flat system of FMU components (Co-Simulation), their connectors,
//! connections between components with an optional linear transformation, parameter
//! bindings (inline or from `.ssv` files) of Real, Integer, Boolean and String values,
//! the default experiment, and the OSP fixed-step annotation for the step size. Anything
//! else (nested systems, signal dictionaries, parameter mappings, connections to the
//! system's own connectors, other transformations) is an error that names the element.

use crate::archive::{extract, safe_relative, TempDir, DEFAULT_MAX_UNPACKED};
use crate::error::{io, Error, Result};
use crate::md::{Causality, ModelDescription, VarType};
use crate::spec::{Algorithm, Connection, ExperimentSpec, InstanceSpec, StartValue, SystemSpec};
use std::io::Write;
use std::path::{Path, PathBuf};

pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
pub const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// The annotation type rampsim reads and writes: the recorded variables and the data
/// exchange, which the SSP standard leaves to tools.
pub const RAMPSIM_ANNOTATION: &str = "org.rampcraft.rampsim";
pub const NS_RAMPSIM: &str = "https://github.com/rampcraft/rampsim/ssp-annotation";

/// A system read from a file: the FMU of each instance (indexed by its `fmu`), the
/// system, and the folder an archive was unpacked into (kept while the system is used).
pub struct Loaded {
    pub fmus: Vec<PathBuf>,
    pub spec: SystemSpec,
    /// The experiment's step and stop time, if the file gives them (a caller's own
    /// values override them).
    pub step: Option<f64>,
    pub stop: Option<f64>,
    pub dir: Option<TempDir>,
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
        return Err(Error::Archive { path: path.to_path_buf(), msg: "the archive has no SystemStructure.ssd at its root".into() });
    }
    let mut loaded = read_ssd_inside(&ssd, Some(dir.path())).map_err(|e| match e {
        Error::System(m) => Error::System(m.replace(&ssd.display().to_string(), &format!("{} (SystemStructure.ssd)", path.display()))),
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
fn resolve(file: &Path, base: &Path, jail: Option<&Path>, source: &str, what: &str) -> Result<PathBuf> {
    let rel = source.strip_prefix("file:").unwrap_or(source);
    if rel.contains("://") {
        return Err(bad(file, format!("{what} \"{source}\": only relative paths are supported")));
    }
    match jail {
        Some(j) => {
            let inner = base.strip_prefix(j).unwrap_or(Path::new(""));
            let joined = inner.join(rel);
            let safe =
                safe_relative(&joined.to_string_lossy()).ok_or_else(|| bad(file, format!("{what} \"{source}\" points outside the archive")))?;
            Ok(j.join(safe))
        }
        None => Ok(base.join(rel)),
    }
}

pub(crate) fn attr<'a>(file: &Path, n: roxmltree::Node<'a, '_>, name: &str) -> Result<&'a str> {
    n.attribute(name).ok_or_else(|| bad(file, format!("line {}: <{}> has no {name} attribute", line(n), n.tag_name().name())))
}

pub(crate) fn line(n: roxmltree::Node) -> u32 {
    n.document().text_pos_at(n.range().start).row
}

fn number(file: &Path, n: roxmltree::Node, name: &str) -> Result<f64> {
    let s = attr(file, n, name)?;
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| bad(file, format!("line {}: {name} = \"{s}\" is not a finite number", line(n))))
}

fn is(n: roxmltree::Node, ns: &str, name: &str) -> bool {
    n.is_element() && n.tag_name().name() == name && n.tag_name().namespace() == Some(ns)
}

pub(crate) fn elements<'a, 'i>(n: roxmltree::Node<'a, 'i>) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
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
                return Err(bad(file, format!("line {}: parameter \"{name}\" has no value", line(p))));
            };
            let text = attr(file, v, "value")?;
            let value = match v.tag_name().name() {
                "Real" => StartValue::Real(number(file, v, "value")?),
                "Integer" => StartValue::Int(
                    text.trim().parse().map_err(|_| bad(file, format!("line {}: parameter \"{name}\": \"{text}\" is not an integer", line(v))))?,
                ),
                "Boolean" => StartValue::Bool(match text.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad(file, format!("line {}: parameter \"{name}\": \"{text}\" is not true or false", line(v)))),
                }),
                "String" => StartValue::Text(text.to_string()),
                "Enumeration" => return Err(unsupported(file, v, "enumeration parameters (give the Integer value instead)")),
                other => return Err(bad(file, format!("line {}: parameter \"{name}\" has a value of unknown type <{other}>", line(v)))),
            };
            out.push((name, value));
        }
    }
    Ok(out)
}

fn read_ssd_inside(path: &Path, jail: Option<&Path>) -> Result<Loaded> {
    let text = std::fs::read_to_string(path).map_err(io(format!("reading {}", path.display())))?;
    let doc = roxmltree::Document::parse(&text).map_err(|e| bad(path, format!("not well-formed XML: {e}")))?;
    let root = doc.root_element();
    if !is(root, NS_SSD, "SystemStructureDescription") {
        return Err(bad(path, format!("the root element is <{}>, not an SSP 1.0 ssd:SystemStructureDescription", root.tag_name().name())));
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let system = elements(root).find(|c| is(*c, NS_SSD, "System")).ok_or_else(|| bad(path, "there is no ssd:System"))?;
    let mut fmus: Vec<PathBuf> = Vec::new();
    let mut instances = Vec::new();
    let mut connections = Vec::new();
    for part in elements(system) {
        match part.tag_name().name() {
            "Connectors" | "Annotations" | "Geometry" | "GraphicalElements" | "Elements" | "Connections" => {}
            "ParameterBindings" => return Err(unsupported(path, part, "parameter bindings of the system itself (bind them to its components)")),
            "SignalDictionaries" => return Err(unsupported(path, part, "signal dictionaries")),
            _ => {}
        }
    }
    if let Some(els) = elements(system).find(|c| is(*c, NS_SSD, "Elements")) {
        for el in elements(els) {
            match el.tag_name().name() {
                "Component" => {}
                "System" => return Err(unsupported(path, el, "nested systems (flatten the system into one)")),
                "SignalDictionaryReference" => return Err(unsupported(path, el, "signal dictionaries")),
                _ => return Err(unsupported(path, el, "only FMU components")),
            }
            let name = attr(path, el, "name")?.to_string();
            if let Some(t) = el.attribute("type") {
                if t != "application/x-fmu-sharedlibrary" {
                    return Err(unsupported(path, el, &format!("component \"{name}\" of type {t} (only FMUs, application/x-fmu-sharedlibrary)")));
                }
            }
            if let Some(i) = el.attribute("implementation") {
                if i != "CoSimulation" && i != "any" {
                    return Err(unsupported(path, el, &format!("component \"{name}\" with implementation {i} (rampsim runs FMI 2.0 Co-Simulation)")));
                }
            }
            let source = resolve(path, base, jail, attr(path, el, "source")?, &format!("component \"{name}\": source"))?;
            let fmu = fmu_index(&mut fmus, source);
            let mut start = Vec::new();
            if let Some(bindings) = elements(el).find(|c| is(*c, NS_SSD, "ParameterBindings")) {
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
                    if let Some(m) = elements(b).find(|c| is(*c, NS_SSD, "ParameterMapping")) {
                        return Err(unsupported(path, m, "parameter mappings"));
                    }
                    match b.attribute("source") {
                        Some(src) => {
                            let ssv = resolve(path, base, jail, src, &format!("component \"{name}\": parameter set"))?;
                            let t = std::fs::read_to_string(&ssv).map_err(io(format!("reading {}", ssv.display())))?;
                            let d = roxmltree::Document::parse(&t).map_err(|e| bad(&ssv, format!("not well-formed XML: {e}")))?;
                            let set = d.root_element();
                            if !is(set, NS_SSV, "ParameterSet") {
                                return Err(bad(&ssv, format!("the root element is <{}>, not ssv:ParameterSet", set.tag_name().name())));
                            }
                            start.extend(parameter_set(&ssv, set)?);
                        }
                        None => {
                            let values = elements(b).find(|c| is(*c, NS_SSD, "ParameterValues"));
                            if let Some(set) = values.and_then(|v| elements(v).find(|c| is(*c, NS_SSV, "ParameterSet"))) {
                                start.extend(parameter_set(path, set)?);
                            }
                        }
                    }
                }
            }
            instances.push(InstanceSpec { name, fmu, start });
        }
    }
    if let Some(conns) = elements(system).find(|c| is(*c, NS_SSD, "Connections")) {
        for c in elements(conns).filter(|c| is(*c, NS_SSD, "Connection")) {
            let (Some(se), Some(ee)) = (c.attribute("startElement"), c.attribute("endElement")) else {
                return Err(unsupported(path, c, "connections to the system's own connectors (connect components to components)"));
            };
            let (sc, ec) = (attr(path, c, "startConnector")?, attr(path, c, "endConnector")?);
            let (mut factor, mut offset) = (1.0, 0.0);
            for t in elements(c) {
                if is(t, NS_SSC, "LinearTransformation") {
                    factor = if t.attribute("factor").is_some() { number(path, t, "factor")? } else { 1.0 };
                    offset = if t.attribute("offset").is_some() { number(path, t, "offset")? } else { 0.0 };
                } else if t.tag_name().name().ends_with("Transformation") {
                    return Err(unsupported(path, t, "only linear transformations on connections"));
                }
            }
            connections.push(Connection { from: (se.to_string(), sc.to_string()), to: (ee.to_string(), ec.to_string()), factor, offset });
        }
    }
    let (mut start, mut stop, mut step, mut record, mut algorithm) = (0.0, None, None, Vec::new(), Algorithm::Jacobi);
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
                        for alg in a.descendants().filter(|d| d.is_element() && d.tag_name().name() == "FixedStepAlgorithm") {
                            step = Some(number(path, alg, "baseStepSize")?);
                        }
                    }
                    Some(RAMPSIM_ANNOTATION) => {
                        for r in a.descendants().filter(|d| d.is_element() && d.tag_name().name() == "Record") {
                            record.push(attr(path, r, "variable")?.to_string());
                        }
                        for r in a.descendants().filter(|d| d.is_element() && d.tag_name().name() == "Order") {
                            order.push(attr(path, r, "instance")?.to_string());
                        }
                        if let Some(x) = a.descendants().find(|d| d.is_element() && d.tag_name().name() == "Exchange") {
                            algorithm = match attr(path, x, "algorithm")? {
                                "jacobi" => Algorithm::Jacobi,
                                "gauss-seidel" => Algorithm::GaussSeidel,
                                other => return Err(bad(path, format!("line {}: unknown data exchange \"{other}\"", line(x)))),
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
        experiment: ExperimentSpec { start, stop: stop.unwrap_or(f64::NAN), step: step.unwrap_or(f64::NAN), algorithm, order },
        input_table: None,
    };
    Ok(Loaded { fmus, spec, step, stop, dir: None })
}

/// Escapes text for an XML attribute.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' => o.push_str("&#10;"),
            c => o.push(c),
        }
    }
    o
}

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
    pub spec: &'a SystemSpec,
    pub fmus: &'a [PathBuf],
    pub mds: Vec<&'a ModelDescription>,
}

/// Writes `SystemStructure.ssd` for `sys` with its FMUs at `resources/<file name>`.
pub fn ssd_text(name: &str, d: &Described) -> Result<String> {
    let spec = d.spec;
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(&format!(
        "<ssd:SystemStructureDescription xmlns:ssd=\"{NS_SSD}\" xmlns:ssc=\"{NS_SSC}\" xmlns:ssv=\"{NS_SSV}\" xmlns:osp=\"{NS_OSP}\" name=\"{}\" version=\"1.0\" generationTool=\"rampsim {}\">\n",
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
                let var = md.variable(v).ok_or_else(|| Error::System(format!("instance \"{}\" has no variable \"{v}\"", inst.name)))?;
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
                let var = md.variable(v).ok_or_else(|| Error::System(format!("instance \"{}\" has no variable \"{v}\"", inst.name)))?;
                let (ty, text) = typed_value(var.var_type(), val);
                o.push_str(&format!("                  <ssv:Parameter name=\"{}\"><ssv:{ty} value=\"{text}\"/></ssv:Parameter>\n", esc(v)));
            }
            o.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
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
    o.push_str(&format!("  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\">\n    <ssd:Annotations>\n", num(e.start), num(e.stop)));
    o.push_str(&format!(
        "      <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{}\"/></osp:Algorithm>\n      </ssc:Annotation>\n",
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
    let stem = |p: &Path| p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| "model.fmu".into());
    let own = stem(&fmus[i]);
    let clash = fmus[..i].iter().any(|p| stem(p) == own);
    if clash {
        format!("{i}-{own}")
    } else {
        own
    }
}

/// Writes an `.ssp` archive: the system's `SystemStructure.ssd` and its FMUs.
pub fn write_archive(out: &Path, name: &str, d: &Described) -> Result<()> {
    let ssd = ssd_text(name, d)?;
    let tmp = out.with_extension("ssp.part");
    let write = || -> std::io::Result<()> {
        let file = std::fs::File::create(&tmp)?;
        let mut z = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        z.start_file("SystemStructure.ssd", opts)?;
        z.write_all(ssd.as_bytes())?;
        z.add_directory("resources/", opts)?;
        for i in 0..d.fmus.len() {
            let name = resource_name(d.fmus, i);
            z.start_file(format!("resources/{name}"), opts.compression_method(zip::CompressionMethod::Stored))?;
            let mut f = std::fs::File::open(&d.fmus[i])?;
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
