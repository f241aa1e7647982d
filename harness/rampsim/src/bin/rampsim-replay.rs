//! `rampsim replay` (this program, which rampsim runs in its place): a run's CSV as a 3-D
//! replay in one HTML file (the `replay` crate, which links the plant's geometry and sea).

// The shared front; rampsim's own dispatch to the tools is not used here.
#[allow(dead_code)]
#[path = "../front.rs"]
mod front;

use anyhow::Context;
use clap::Parser;

/// The command line: `rampsim replay`'s.
#[derive(Parser)]
#[command(name = "rampsim replay", bin_name = "rampsim replay", version)]
struct Cli {
    #[command(flatten)]
    a: front::ReplayArgs,
}

fn replay(a: &front::ReplayArgs) -> anyhow::Result<()> {
    let out = &a.output_file;
    fmi_import::files::check_output(out, "output file")
        .with_context(|| format!("--output-file {}", out.display()))?;
    if fmi_import::files::same_file(&a.table, out) {
        anyhow::bail!(
            "--output-file {} is also an input of this command (the table): it would be overwritten; choose another output file",
            out.display()
        );
    }
    let r =
        replay::Replay { table: &a.table, start_values: &a.start_values, folded_at: a.folded_at };
    replay::write(&r, out)
}

fn main() {
    let Cli { a } = Cli::parse();
    front::start("rampsim");
    front::finish("rampsim", replay(&a));
}
