//! `rampsim export-ssp` and `export-osp`: a system (any format `run` reads) written as an
//! SSP archive or an OSP system structure with its FMUs.

use anyhow::{Context, Result};
use cosim::plan::Plan;
use cosim::spec::Algorithm;
use cosim::system::{load_fmus, load_system, Overrides};
use fmi_import::Fmu;
use std::path::Path;

pub fn export(system: &Path, out: &Path, ssp: bool) -> Result<()> {
    let mut loaded = load_system(system, &Overrides::default())?;
    let fmus = load_fmus(&mut loaded)?;
    let refs: Vec<&Fmu> = fmus.iter().collect();
    // The same checks as a run, so that what is written runs.
    let plan =
        Plan::new(&refs, &loaded.spec).with_context(|| format!("checking {}", system.display()))?;
    for w in loaded.warnings.iter().chain(&plan.warnings) {
        eprintln!("rampsim: warning: {w}");
    }
    let d = cosim::ssp::Described {
        spec: &loaded.spec,
        fmus: &loaded.fmus,
        mds: fmus.iter().map(|f| &f.md).collect(),
    };
    let name = system
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "system".into());
    if ssp {
        cosim::ssp::write_archive(out, &name, &d)?;
        eprintln!("rampsim: wrote {}", out.display());
    } else {
        let p = cosim::osp::write(out, &d)?;
        eprintln!("rampsim: wrote {}", p.display());
    }
    if loaded.spec.experiment.algorithm != Algorithm::Jacobi {
        eprintln!("rampsim: note: the system exchanges data Gauss-Seidel; other tools run it the Jacobi way");
    }
    Ok(())
}
