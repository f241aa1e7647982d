//! rampsim: run FMUs and systems of FMUs from the command line.

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use cosim::csv::{CsvWriter, InputTable};
use cosim::execution::{Simulation, Summary};
use cosim::observer::Observer;
use cosim::plan::Plan;
use cosim::spec::{Algorithm, ExperimentSpec, InstanceSpec, StartValue, SystemSpec};
use cosim::system::{load_fmus, load_system, Overrides};
use fmi_import::md::Causality;
use fmi_import::Fmu;
use progress::Progress;
use std::path::{Path, PathBuf};

mod progress;

#[derive(Parser)]
#[command(name = "rampsim", version, about = "Run FMI 2.0 and FMI 3.0 Co-Simulation FMUs and systems of them")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Print a model's variables as a table.
    Info { fmu: PathBuf },
    /// Run one FMU.
    Simulate {
        fmu: PathBuf,
        #[arg(long, allow_negative_numbers = true)]
        start_time: Option<f64>,
        #[arg(long, allow_negative_numbers = true)]
        stop_time: Option<f64>,
        /// Communication step and output interval [s].
        #[arg(long)]
        output_interval: Option<f64>,
        /// NAME=VALUE, repeatable.
        #[arg(long = "start-value", value_name = "NAME=VALUE")]
        start_values: Vec<String>,
        /// CSV with a time column and one column per input (linearly interpolated).
        #[arg(long)]
        input_file: Option<PathBuf>,
        /// Where to write the results (default: standard output).
        #[arg(long)]
        output_file: Option<PathBuf>,
        /// Comma-separated variables to record (default: every output).
        #[arg(long, value_delimiter = ',')]
        output: Vec<String>,
        /// No progress bar and no informational messages.
        #[arg(long)]
        quiet: bool,
        /// Switch on the FMU's debug logging and echo its messages.
        #[arg(long)]
        debug_logging: bool,
        /// Record NaN and infinite outputs (with a warning per variable) instead of
        /// stopping the run at the first.
        #[arg(long)]
        allow_nonfinite: bool,
    },
    /// Run a system: a TOML system file, an SSP archive (.ssp) or system structure
    /// (.ssd), or an OSP system structure (OspSystemStructure.xml).
    Run {
        system: PathBuf,
        #[arg(long)]
        output_file: Option<PathBuf>,
        /// Start time [s] (overrides the file's).
        #[arg(long, allow_negative_numbers = true)]
        start_time: Option<f64>,
        /// Stop time [s] (overrides the file's; needed where the file has none).
        #[arg(long, allow_negative_numbers = true)]
        stop_time: Option<f64>,
        /// Communication step [s] (overrides the file's).
        #[arg(long)]
        step_size: Option<f64>,
        /// Comma-separated INSTANCE.VARIABLE to record (default: the file's list, or every
        /// output).
        #[arg(long, value_delimiter = ',')]
        output: Vec<String>,
        #[arg(long)]
        quiet: bool,
        /// Record NaN and infinite outputs (with a warning per variable) instead of
        /// stopping the run at the first.
        #[arg(long)]
        allow_nonfinite: bool,
    },
    /// Run a study: one row per cell of its sweep, with the metrics computed as each run
    /// streams. Cells already in the output file are not run again.
    Sweep {
        study: PathBuf,
        #[arg(long, required_unless_present_any = ["describe", "bundle"])]
        output_file: Option<PathBuf>,
        /// Print the table's header, the number of cells and the provenance as JSON, and stop.
        #[arg(long)]
        describe: bool,
        /// Write a self-contained copy of the study (zip: study.toml and the systems as SSP
        /// archives with their FMUs) for machines that share no folder with this one, and stop.
        #[arg(long)]
        bundle: Option<PathBuf>,
        /// Threads (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only these cells (comma-separated indices; for distributed engines).
        #[arg(long, value_delimiter = ',')]
        cells: Vec<usize>,
        #[arg(long)]
        quiet: bool,
    },
    /// Write a system (any format `run` reads) as an SSP archive with its FMUs.
    ExportSsp { system: PathBuf, out: PathBuf },
    /// Write a system (any format `run` reads) as an OspSystemStructure.xml in a folder,
    /// with its FMUs copied beside it.
    ExportOsp { system: PathBuf, out_dir: PathBuf },
}

fn sweep(path: &Path, out: &Path, jobs: Option<usize>, cells: &[usize], quiet: bool) -> Result<()> {
    use std::io::IsTerminal;
    let study = cosim_study::Study::read(path)?;
    if let Some(&c) = cells.iter().find(|&&c| c >= study.cells.len()) {
        bail!("--cells: the study has {} cells, there is no cell {c}", study.cells.len());
    }
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let t0 = std::time::Instant::now();
    let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} cells, eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    // Without a terminal (a log, a batch job), a line every 10 s instead of a bar.
    let last = std::sync::Mutex::new(std::time::Instant::now());
    let progress = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        } else if !quiet {
            if let Ok(mut l) = last.lock() {
                if l.elapsed().as_secs_f64() >= 10.0 {
                    *l = std::time::Instant::now();
                    let el = t0.elapsed().as_secs_f64();
                    eprintln!("rampsim: {done}/{total} cells, {el:.0} s, eta {:.0} s", el / done.max(1) as f64 * (total - done) as f64);
                }
            }
        }
    };
    let only = (!cells.is_empty()).then_some(cells);
    let (run, failed) = cosim_study::sweep(&study, out, jobs, only, &progress).with_context(|| format!("sweeping {}", path.display()))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if !quiet {
        eprintln!(
            "rampsim: {run} cells run ({failed} failed) of {} in {:.1} s on {jobs} threads; results in {}",
            study.cells.len(),
            t0.elapsed().as_secs_f64(),
            out.display()
        );
    }
    Ok(())
}

fn export(system: &Path, out: &Path, ssp: bool) -> Result<()> {
    let mut loaded = load_system(system, &Overrides::default())?;
    let fmus = load_fmus(&mut loaded)?;
    let refs: Vec<&Fmu> = fmus.iter().collect();
    // The same checks as a run, so that what is written runs.
    Plan::new(&refs, &loaded.spec).with_context(|| format!("checking {}", system.display()))?;
    let d = cosim::ssp::Described { spec: &loaded.spec, fmus: &loaded.fmus, mds: fmus.iter().map(|f| &f.md).collect() };
    let name = system.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "system".into());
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

fn parse_start(fmu: &Fmu, s: &str) -> Result<(String, StartValue)> {
    let (name, value) = s.split_once('=').with_context(|| format!("--start-value \"{s}\" is not NAME=VALUE"))?;
    let v = fmu.md.variable(name).with_context(|| {
        format!(
            "--start-value: {} has no variable \"{name}\"{}",
            fmu.md.model_name,
            cosim::system::did_you_mean(name, fmu.md.model_variables.variables.iter().map(|v| v.name.as_str()))
        )
    })?;
    let value = value.trim();
    let parsed = match v.var_type() {
        fmi_import::md::VarType::Real => {
            StartValue::Real(value.parse().with_context(|| format!("--start-value {name}: \"{value}\" is not a number"))?)
        }
        fmi_import::md::VarType::Integer => {
            StartValue::Int(value.parse().with_context(|| format!("--start-value {name}: \"{value}\" is not an integer"))?)
        }
        fmi_import::md::VarType::Boolean => StartValue::Bool(match value {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => bail!("--start-value {name}: \"{value}\" is not true or false"),
        }),
        fmi_import::md::VarType::String => StartValue::Text(value.to_string()),
    };
    Ok((name.to_string(), parsed))
}

fn info(path: &Path) -> Result<()> {
    use std::io::Write;
    let fmu = Fmu::load(path)?;
    let md = &fmu.md;
    // Output errors (a closed pipe, as with `| head`) end the listing quietly.
    let mut o = std::io::stdout().lock();
    let _ = writeln!(o, "{} ({})", md.model_name, md.description.clone().unwrap_or_default());
    let _ = writeln!(o, "FMI {}  GUID {}  binary reports FMI {}", md.fmi_version, md.guid, fmu.lib.version());
    if let Some(d) = md.default_experiment {
        let show = |x: Option<f64>| x.map_or("-".to_string(), |v| v.to_string());
        let _ = writeln!(o, "default experiment: start {}, stop {}, step {}", show(d.start_time), show(d.stop_time), show(d.step_size));
    }
    let _ = writeln!(o);
    let _ =
        writeln!(o, "{:<28} {:>5} {:<8} {:<20} {:<11} {:>14} {:<10} description", "name", "vr", "type", "causality", "variability", "start", "unit");
    for v in &md.model_variables.variables {
        let r = writeln!(
            o,
            "{:<28} {:>5} {:<8} {:<20} {:<11} {:>14} {:<10} {}",
            v.name,
            v.value_reference,
            match &fmu.lib {
                fmi_import::fmu::Binary::Fmi3(_, types) => types.get(&v.value_reference).map(|t| format!("{:?}", t.0)).unwrap_or_else(|| "-".into()),
                fmi_import::fmu::Binary::Fmi2(_) => v.var_type().name().to_string(),
            },
            v.causality().as_str(),
            v.variability().as_str(),
            v.start_text().unwrap_or_default(),
            v.unit().unwrap_or(""),
            match (md.enumeration_items(v), &v.unsupported) {
                (Some(items), _) => format!("{} [{items}]", v.description.clone().unwrap_or_default()).trim_start().to_string(),
                (None, Some(why)) => format!("{} [{why}: not exchanged]", v.description.clone().unwrap_or_default()).trim_start().to_string(),
                (None, None) => v.description.clone().unwrap_or_default(),
            }
        );
        if r.is_err() {
            break;
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn simulate(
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
) -> Result<()> {
    let fmu = Fmu::load(path)?;
    let de = fmu.md.default_experiment;
    let start = start_time.or(de.and_then(|d| d.start_time)).unwrap_or(0.0);
    let stop = stop_time.or(de.and_then(|d| d.stop_time)).unwrap_or(start + 1.0);
    let step = interval.or(de.and_then(|d| d.step_size)).unwrap_or((stop - start) / 500.0);
    let starts = start_values.iter().map(|s| parse_start(&fmu, s)).collect::<Result<Vec<_>>>()?;
    let table = input_file.map(|p| InputTable::read(p)).transpose()?;
    let spec = SystemSpec {
        // The instance is named by the modelIdentifier, a C identifier: a modelName such as
        // Modelica.Blocks.Math.Add may hold dots, which instance names cannot.
        instances: vec![InstanceSpec { name: fmu.md.model_identifier()?.to_string(), fmu: 0, start: starts }],
        connections: vec![],
        record: output.to_vec(),
        experiment: ExperimentSpec { start, stop, step, algorithm: Algorithm::Jacobi, order: vec![] },
        input_table: table,
    };
    let fmus = [&fmu];
    let plan = Plan::new(&fmus, &spec)?;
    let s = run(&fmus, &plan, output_file, quiet, debug, allow_nonfinite).with_context(|| format!("simulating {}", path.display()))?;
    if let Some(why) = s.ended_early {
        eprintln!("rampsim: {why}");
    }
    if !quiet {
        eprintln!("rampsim: {} steps to t = {} in {:.3} s", s.steps, s.final_time, s.wall.as_secs_f64());
    }
    Ok(())
}

fn run_system(path: &Path, over: &Overrides, output_file: Option<&PathBuf>, quiet: bool, allow_nonfinite: bool) -> Result<()> {
    let mut loaded = load_system(path, over)?;
    let fmus = load_fmus(&mut loaded)?;
    let fmus: Vec<&Fmu> = fmus.iter().collect();
    let spec = &loaded.spec;
    let conns = &spec.connections;
    let plan = Plan::new(&fmus, spec).with_context(|| format!("checking {}", path.display()))?;
    let s = run(&fmus, &plan, output_file, quiet, false, allow_nonfinite).with_context(|| format!("running {}", path.display()))?;
    if let Some(why) = s.ended_early {
        eprintln!("rampsim: {why}");
    }
    if !quiet {
        let inputs: usize = fmus.iter().map(|f| f.md.model_variables.variables.iter().filter(|v| v.causality() == Causality::Input).count()).sum();
        eprintln!(
            "rampsim: {} instances, {} connections ({} inputs in all), {} data exchange, {} steps to t = {} in {:.3} s",
            plan.names.len(),
            conns.len(),
            inputs,
            plan.algorithm.name(),
            s.steps,
            s.final_time,
            s.wall.as_secs_f64()
        );
    }
    Ok(())
}

/// Runs a plan with a CSV writer (and a progress bar unless quiet) as its observers.
fn run(fmus: &[&Fmu], plan: &Plan, output_file: Option<&PathBuf>, quiet: bool, debug: bool, allow_nonfinite: bool) -> cosim::Result<Summary> {
    let header: Vec<String> = plan.record.iter().map(|r| r.1.clone()).collect();
    let mut csv = CsvWriter::create(output_file.map(|p| p.as_path()), &header)?;
    let mut progress = Progress::default();
    let mut sim = Simulation::new(fmus, plan, debug)?;
    sim.allow_nonfinite(allow_nonfinite);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut csv];
    if !quiet {
        observers.push(&mut progress);
    }
    sim.run(&mut observers)
}

fn main() {
    let cli = Cli::parse();
    // SIGINT, SIGTERM, SIGHUP: the run stops after its current step, its rows are flushed,
    // and the FMUs (with their extraction folders) are dropped before the exit below.
    if let Err(e) = ctrlc::set_handler(cosim::interrupt::request) {
        eprintln!("rampsim: warning: no signal handler ({e}); an interrupt will not clean up");
    }
    let r = match &cli.cmd {
        Cmd::Info { fmu } => info(fmu),
        Cmd::Simulate {
            fmu,
            start_time,
            stop_time,
            output_interval,
            start_values,
            input_file,
            output_file,
            output,
            quiet,
            debug_logging,
            allow_nonfinite,
        } => simulate(
            fmu,
            *start_time,
            *stop_time,
            *output_interval,
            start_values,
            input_file.as_ref(),
            output_file.as_ref(),
            output,
            *quiet,
            *debug_logging,
            *allow_nonfinite,
        ),
        Cmd::Run { system, output_file, start_time, stop_time, step_size, output, quiet, allow_nonfinite } => {
            let over = Overrides { start: *start_time, stop: *stop_time, step: *step_size, record: output.clone() };
            run_system(system, &over, output_file.as_ref(), *quiet, *allow_nonfinite)
        }
        Cmd::ExportSsp { system, out } => export(system, out, true),
        Cmd::Sweep { study, output_file, describe, bundle, jobs, cells, quiet } => {
            if *describe {
                cosim_study::Study::read(study).and_then(|s| cosim_study::describe(&s)).map(|d| println!("{d}")).map_err(Into::into)
            } else if let Some(b) = bundle {
                cosim_study::Study::read(study).and_then(|s| cosim_study::bundle(&s, b)).map_err(Into::into)
            } else {
                sweep(study, output_file.as_deref().unwrap_or(Path::new("sweep.csv")), *jobs, cells, *quiet)
            }
        }
        Cmd::ExportOsp { system, out_dir } => export(system, out_dir, false),
    };
    if let Err(e) = r {
        let interrupted = e.chain().any(|c| matches!(c.downcast_ref::<cosim::Error>(), Some(cosim::Error::Interrupted { .. })));
        eprintln!("rampsim: {}: {e}", if interrupted { "stopped" } else { "error" });
        for cause in e.chain().skip(1) {
            eprintln!("  caused by: {cause}");
        }
        if interrupted {
            eprintln!("rampsim: the rows computed so far are in the output");
        }
        std::process::exit(if interrupted { 130 } else { 2 });
    }
}
