//! `rampsim simulate`: one FMU run as fmusim and `fmpy simulate` run it.

use crate::run::run;
use anyhow::{Context, Result};
use cosim::csv::InputTable;
use cosim::plan::Plan;
use cosim::spec::{Algorithm, ExperimentSpec, InstanceSpec, StartValue, SystemSpec};
use fmi_import::Fmu;
use std::path::{Path, PathBuf};

/// A `--start-value NAME=VALUE` as the plan takes it: the value's text, which the plan
/// types where it looks the variable up (a Real with its unit or a display unit, `45deg`;
/// an Integer's digits and a Boolean's word read as such, never through a float).
pub fn parse_start(s: &str) -> Result<(String, StartValue)> {
    let (name, value) =
        s.split_once('=').with_context(|| format!("--start-value \"{s}\" is not NAME=VALUE"))?;
    Ok((name.to_string(), StartValue::Text(value.trim().to_string())))
}

#[allow(clippy::too_many_arguments)]
pub fn simulate(
    path: &Path,
    start_time: Option<f64>,
    stop_time: Option<f64>,
    interval: Option<f64>,
    start_values: &[String],
    input_file: Option<&PathBuf>,
    output_file: Option<&PathBuf>,
    output: &[String],
    quiet: bool,
    debug: bool,
    allow_nonfinite: bool,
    display_units: bool,
    output_format: Option<&str>,
) -> Result<()> {
    let out = crate::run::Output::new(output_file, output_format, display_units)?;
    let fmu = Fmu::load(path)?;
    let de = fmu.md.default_experiment;
    let start = start_time.or(de.and_then(|d| d.start_time)).unwrap_or(0.0);
    let stop = stop_time.or(de.and_then(|d| d.stop_time)).unwrap_or(start + 1.0);
    let step = interval.or(de.and_then(|d| d.step_size)).unwrap_or((stop - start) / 500.0);
    let starts = start_values.iter().map(|s| parse_start(s)).collect::<Result<Vec<_>>>()?;
    let table = input_file.map(|p| InputTable::read(p)).transpose()?;
    let spec = SystemSpec {
        // The instance is named by the modelIdentifier, a C identifier: a modelName such as
        // Modelica.Blocks.Math.Add may hold dots, which instance names cannot.
        instances: vec![InstanceSpec {
            name: fmu.md.model_identifier()?.to_string(),
            fmu: 0,
            start: starts,
        }],
        connections: vec![],
        record: output.to_vec(),
        experiment: ExperimentSpec {
            start,
            stop,
            step,
            algorithm: Algorithm::Jacobi,
            order: vec![],
        },
        input_table: table,
    };
    let fmus = [&fmu];
    let plan = Plan::new(&fmus, &spec)?;
    let s = run(&fmus, &plan, &out, quiet, debug, allow_nonfinite)
        .with_context(|| format!("simulating {}", path.display()))?;
    if let Some(why) = s.ended_early {
        eprintln!("rampsim: {why}");
    }
    if !quiet {
        eprintln!(
            "rampsim: {} steps to t = {} in {:.3} s",
            s.steps,
            s.final_time,
            s.wall.as_secs_f64()
        );
    }
    Ok(())
}
