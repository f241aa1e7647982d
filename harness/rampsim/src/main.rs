//! rampsim: run FMUs and systems of FMUs from the command line.

use anyhow::Context;
use clap::{Parser, Subcommand};
use cosim::system::Overrides;
use std::path::{Path, PathBuf};

mod bench;
mod export;
mod front;
mod info;
mod parquet_out;
mod plot;
mod progress;
mod run;
mod simulate;
mod sweep;

#[derive(Parser)]
#[command(
    name = "rampsim",
    version,
    about = "Run FMI 2.0 and FMI 3.0 Co-Simulation FMUs and systems of them"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Print a model's variables as a table.
    Info { fmu: PathBuf },
    /// Run one FMU.
    Simulate(simulate::SimulateArgs),
    /// Run a system: a TOML system file, an SSP archive (.ssp) or system structure
    /// (.ssd), or an OSP system structure (OspSystemStructure.xml).
    Run {
        system: PathBuf,
        /// Start time in seconds (overrides the file's).
        #[arg(long, allow_negative_numbers = true)]
        start_time: Option<f64>,
        /// Stop time in seconds (overrides the file's; needed where the file has none).
        #[arg(long, allow_negative_numbers = true)]
        stop_time: Option<f64>,
        /// Communication step in seconds (overrides the file's).
        #[arg(long, allow_negative_numbers = true)]
        step_size: Option<f64>,
        /// INSTANCE.VARIABLE=VALUE, repeatable: set after the file's own start values (a
        /// Real may carry a unit: plant.cmd.heading=45deg).
        #[arg(long = "start-value", value_name = "INSTANCE.VARIABLE=VALUE")]
        start_values: Vec<String>,
        #[command(flatten)]
        opts: run::RunOptions,
    },
    /// Run a bench: every case of a system (start values, scenarios of events and faults)
    /// against the criteria on its recorded variables; a table of the measured values
    /// against their limits, exit code 1 when any fails.
    Test {
        bench: PathBuf,
        /// Write the results as JUnit XML (for CI servers).
        #[arg(long)]
        junit: Option<PathBuf>,
        /// Draw each failing criterion's signal, limits and event times here (PNG files).
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Write the table as CSV: case, criterion, measured, limit, result (pass, fail,
        /// error) and the error's text.
        #[arg(long)]
        output_file: Option<PathBuf>,
        /// Cases run at once (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// No line per finished case.
        #[arg(long)]
        quiet: bool,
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
        #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_parser = cell_index)]
        cells: Vec<usize>,
        /// Check the output file against the study (header, provenance, rows), put its rows
        /// in cell order, print the cells it holds as JSON, and stop (for distributed
        /// engines, which resume by the same rules).
        #[arg(long, requires = "output_file")]
        check: bool,
        #[arg(long)]
        quiet: bool,
    },
    /// The operability of a study with an [tool.operability] table: the fraction of the year
    /// the ramp is usable per configuration and heading, over its scatter diagram or
    /// sea-state table, into a folder (cells.csv, summary.json, report.md, figures). The
    /// cells already in the folder's cells.csv are not run again.
    Operability(front::OperabilityArgs),
    /// Draw a results table as a PNG: a run's CSV as panels against time, a sweep's table
    /// as its metrics against a swept variable (a line per configuration) or one metric as
    /// a heat map over two swept variables.
    Plot {
        table: PathBuf,
        #[arg(long)]
        output_file: PathBuf,
        /// Comma-separated columns to draw (default: every column of a run, every metric of
        /// a sweep; the first metric on a heat map).
        #[arg(long, value_delimiter = ',')]
        output: Vec<String>,
        /// A sweep's swept variable along x (default: the first).
        #[arg(long)]
        x: Option<String>,
        /// A second swept variable: a heat map over x and y (default with two or more swept).
        #[arg(long)]
        y: Option<String>,
        /// The configuration a heat map shows (default: the first).
        #[arg(long)]
        configuration: Option<String>,
        #[arg(long)]
        title: Option<String>,
        /// A polar plot over --x (a heading): one metric over its largest, a curve per
        /// configuration.
        #[arg(long)]
        polar: bool,
        /// The unit of --x on a polar plot, deg or rad (default: rad if every value is
        /// within 2 pi).
        #[arg(long)]
        angle_unit: Option<String>,
    },
    /// Write a run's CSV as a 3-D replay in one HTML file that opens offline (the hulls,
    /// the ramp, the joints and the sea at each recorded time; play, speed, a time slider,
    /// camera orbit and views; `#t=SECONDS` in the address opens it paused there).
    Replay(front::ReplayArgs),
    /// Write a system (any format `run` reads) as an SSP archive with its FMUs.
    ExportSsp { system: PathBuf, out: PathBuf },
    /// Write a system (any format `run` reads) as an OspSystemStructure.xml in a folder,
    /// with its FMUs copied beside it.
    ExportOsp { system: PathBuf, out_dir: PathBuf },
}

/// A cell's index for `--cells`: a whole number from 0.
fn cell_index(s: &str) -> Result<usize, String> {
    s.trim().parse::<usize>().map_err(|_| {
        format!(
            "{s:?} is not a cell: cells are numbered from 0 (see `rampsim sweep STUDY --describe`)"
        )
    })
}

/// A path a command reads or writes, with what it is (`--output-file`, "the study").
type Door<'a> = (&'a str, &'a Path);

/// The paths a command reads and those it writes, checked before anything is read: an
/// output that exists as anything but a regular file (a FIFO, a device, a folder) is
/// refused without being opened, and so is an output that is one of the inputs (it would
/// be overwritten by the command that reads it).
fn check_doors(cmd: &Cmd) -> anyhow::Result<()> {
    let default_table = PathBuf::from("sweep.csv");
    let (inputs, outputs): (Vec<Door>, Vec<Door>) = match cmd {
        Cmd::Info { fmu } => (vec![("the FMU", fmu)], vec![]),
        Cmd::Simulate(a) => {
            let mut i = vec![("the FMU", a.fmu.as_path())];
            i.extend(a.input_file.as_deref().map(|p| ("--input-file", p)));
            (i, a.opts.output_file.as_deref().map(|p| ("--output-file", p)).into_iter().collect())
        }
        Cmd::Run { system, opts, .. } => (
            vec![("the system", system)],
            opts.output_file.as_deref().map(|p| ("--output-file", p)).into_iter().collect(),
        ),
        Cmd::Sweep { study, output_file, describe, bundle, check, .. } => {
            let mut o: Vec<Door> = bundle.as_deref().map(|p| ("--bundle", p)).into_iter().collect();
            if !describe && bundle.is_none() && !check {
                o.push(("--output-file", output_file.as_deref().unwrap_or(&default_table)));
            }
            (vec![("the study", study)], o)
        }
        Cmd::Operability(a) => (vec![("the study", &a.study)], vec![]),
        Cmd::Test { bench, junit, .. } => (
            vec![("the bench", bench)],
            junit.as_deref().map(|p| ("--junit", p)).into_iter().collect(),
        ),
        Cmd::Plot { table, output_file, .. } => {
            (vec![("the table", table)], vec![("--output-file", output_file)])
        }
        Cmd::Replay(a) => (vec![("the table", &a.table)], vec![("--output-file", &a.output_file)]),
        Cmd::ExportSsp { system, out } => {
            (vec![("the system", system)], vec![("the archive", out)])
        }
        Cmd::ExportOsp { system, .. } => (vec![("the system", system)], vec![]),
    };
    for (what, out) in &outputs {
        fmi_import::files::check_output(out, "output file")
            .with_context(|| format!("{what} {}", out.display()))?;
        if let Some((iwhat, i)) = inputs.iter().find(|(_, i)| fmi_import::files::same_file(i, out))
        {
            anyhow::bail!(
                "{what} {} is also an input of this command ({iwhat}, {}): it would be overwritten; choose another output file",
                out.display(),
                i.display()
            );
        }
    }
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    front::start("rampsim");
    let r = check_doors(&cli.cmd).and_then(|()| match &cli.cmd {
        Cmd::Info { fmu } => info::info(fmu),
        Cmd::Simulate(a) => simulate::simulate(a),
        Cmd::Run { system, start_time, stop_time, step_size, start_values, opts } => {
            let over = Overrides {
                start: *start_time,
                stop: *stop_time,
                step: *step_size,
                record: opts.output.clone(),
            };
            run::run_system(system, &over, start_values, opts)
        }
        Cmd::ExportSsp { system, out } => export::export(system, out, true),
        Cmd::Test { bench, junit, plots, output_file, jobs, quiet } => {
            let outputs = bench::Outputs {
                junit: junit.as_deref(),
                plots: plots.as_deref(),
                table: output_file.as_deref(),
            };
            match bench::test(bench, &outputs, *jobs, *quiet) {
                Ok(false) => std::process::exit(1),
                r => r.map(|_| ()),
            }
        }
        Cmd::Sweep { study, output_file, describe, bundle, jobs, cells, check, quiet } => {
            if *check {
                sweep::check(study, output_file.as_deref().unwrap_or(Path::new("sweep.csv")))
            } else if *describe {
                cosim_study::Study::read(study)
                    .and_then(|s| cosim_study::describe(&s))
                    .map(|d| println!("{d}"))
                    .map_err(Into::into)
            } else if let Some(b) = bundle {
                cosim_study::Study::read(study)
                    .and_then(|s| cosim_study::bundle(&s, b))
                    .map_err(Into::into)
            } else {
                sweep::sweep(
                    study,
                    output_file.as_deref().unwrap_or(Path::new("sweep.csv")),
                    *jobs,
                    cells,
                    *quiet,
                )
            }
        }
        Cmd::ExportOsp { system, out_dir } => export::export(system, out_dir, false),
        // The plant's own tools, programs beside rampsim (which links no model).
        Cmd::Operability(_) => front::tool("operability"),
        Cmd::Replay(_) => front::tool("replay"),
        Cmd::Plot { table, output_file, output, x, y, configuration, title, polar, angle_unit } => {
            plot::plot(&plot::PlotArgs {
                table,
                output_file,
                output,
                x: x.as_deref(),
                y: y.as_deref(),
                configuration: configuration.as_deref(),
                title: title.as_deref(),
                polar: *polar,
                angle_unit: angle_unit.as_deref(),
            })
        }
    });
    front::finish("rampsim", r);
}
