//! Writing SSP 1.0: the `SystemStructure.ssd` of a system and the `.ssp` archive that
//! packs it with its FMUs and the files its start values name.

use super::{NS_OSP, NS_RAMPSIM, NS_SSC, NS_SSD, NS_SSV, RAMPSIM_ANNOTATION};
use crate::error::{io, Error, Result};
use crate::spec::{StartValue, SystemSpec};
use crate::xml::{esc, num};
use fmi_import::md::{Causality, ModelDescription, VarType};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The start value `inst.name = val` as the element and value a file writes for it: typed
/// by the variable as a run types it (a Real given with a unit, "30deg", in the
/// variable's own unit, as other tools read it), then [`typed_value`].
pub fn start_element(
    md: &ModelDescription,
    inst: &str,
    name: &str,
    val: &StartValue,
) -> Result<(&'static str, String)> {
    let var = md
        .variable(name)
        .ok_or_else(|| Error::System(format!("instance \"{inst}\" has no variable \"{name}\"")))?;
    // An Enumeration keeps its item's name (SSP writes items by name).
    let typed = if var.enumeration.is_some() {
        val.clone()
    } else {
        crate::plan::typed_start(md, var, var.var_type(), inst, name, val)?
    };
    Ok(typed_value(var.var_type(), &typed))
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
    // SSP joins one output to an input per connection, and has no sum of several.
    if let Some(c) = spec.connections.iter().find(|c| c.sum.is_some()) {
        return Err(crate::error::Error::System(format!(
            "{}.{} is fed by the sum function \"{}\", which SSP 1.0 cannot express (export-osp writes it as an OSP Sum)",
            c.to.0,
            c.to.1,
            c.sum.as_deref().unwrap_or_default()
        )));
    }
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
        // The interface the instance asks for (none: the FMU's default).
        let implementation = match inst.interface {
            Some(fmi_import::fmu::Interface::CoSimulation) => " implementation=\"CoSimulation\"",
            Some(fmi_import::fmu::Interface::ModelExchange(_)) => {
                " implementation=\"ModelExchange\""
            }
            None => "",
        };
        o.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\"{implementation}>\n",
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
                let (ty, text) = start_element(md, &inst.name, v, val)?;
                o.push_str(&format!("                  <ssv:Parameter name=\"{}\"><ssv:{ty} value=\"{text}\"/></ssv:Parameter>\n", esc(v)));
            }
            o.push_str(
                "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          \
                </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n",
            );
        }
        // A step of its own, as libcosim reads it.
        if let Some(h) = inst.step {
            o.push_str(&format!(
                "        <ssd:Annotations>\n          <ssc:Annotation type=\"com.opensimulationplatform\">\n            \
                 <osp:StepSizeHint value=\"{}\"/>\n          </ssc:Annotation>\n        </ssd:Annotations>\n",
                num(h)
            ));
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
