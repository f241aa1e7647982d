//! `rampsim info`: a model's variables as a table.

use anyhow::Result;
use fmi_import::Fmu;
use std::path::Path;

pub fn info(path: &Path) -> Result<()> {
    use std::io::Write;
    let fmu = Fmu::load(path)?;
    let md = &fmu.md;
    // Output errors (a closed pipe, as with `| head`) end the listing quietly.
    let mut o = std::io::stdout().lock();
    let _ = writeln!(o, "{} ({})", md.model_name, md.description.clone().unwrap_or_default());
    let (cs, me) = fmu.interfaces();
    let mut offers = Vec::new();
    if cs {
        offers.push("Co-Simulation".to_string());
    }
    if me {
        let nx = md.model_structure.derivatives.as_ref().map_or(0, |d| d.unknowns.len());
        let nz = md.number_of_event_indicators.unwrap_or(0);
        offers.push(format!("Model Exchange ({nx} states, {nz} event indicators)"));
    }
    let _ = writeln!(
        o,
        "FMI {}  GUID {}  binary reports FMI {}  interfaces: {}",
        md.fmi_version,
        md.guid,
        fmu.lib.version(),
        if offers.is_empty() { "none rampsim runs".to_string() } else { offers.join(", ") }
    );
    if let Some(d) = md.default_experiment {
        let show = |x: Option<f64>| x.map_or("-".to_string(), |v| v.to_string());
        let _ = writeln!(
            o,
            "default experiment: start {}, stop {}, step {}",
            show(d.start_time),
            show(d.stop_time),
            show(d.step_size)
        );
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{:<28} {:>5} {:<8} {:<20} {:<11} {:>14} {:>10} {:>10} {:<12} description",
        "name", "vr", "type", "causality", "variability", "start", "min", "max", "unit (show)"
    );
    // A bound as declared, or "-"; the unit with its display unit, "rad (deg)".
    let bound = |x: Option<f64>| x.map_or("-".to_string(), |b| b.to_string());
    for v in &md.model_variables.variables {
        let r = writeln!(
            o,
            "{:<28} {:>5} {:<8} {:<20} {:<11} {:>14} {:>10} {:>10} {:<12} {}",
            v.name,
            v.value_reference,
            match &fmu.lib {
                fmi_import::fmu::Binary::Fmi3(_, types) => types
                    .get(&v.value_reference)
                    .map(|t| format!("{:?}", t.0))
                    .unwrap_or_else(|| "-".into()),
                fmi_import::fmu::Binary::Fmi1(_) | fmi_import::fmu::Binary::Fmi2(_) => {
                    v.var_type().name().to_string()
                }
            },
            v.causality().as_str(),
            v.variability().as_str(),
            v.start_text().unwrap_or_default(),
            bound(v.range().0),
            bound(v.range().1),
            match (v.unit(), v.real.as_ref().and_then(|r| r.display_unit.as_deref())) {
                (Some(u), Some(d)) if d != u => format!("{u} ({d})"),
                (u, _) => u.unwrap_or("").to_string(),
            },
            match (md.enumeration_items(v), &v.unsupported) {
                (Some(items), _) =>
                    format!("{} [{items}]", v.description.clone().unwrap_or_default())
                        .trim_start()
                        .to_string(),
                (None, Some(why)) =>
                    format!("{} [{why}: not exchanged]", v.description.clone().unwrap_or_default())
                        .trim_start()
                        .to_string(),
                (None, None) => v.description.clone().unwrap_or_default(),
            }
        );
        if r.is_err() {
            break;
        }
    }
    Ok(())
}
