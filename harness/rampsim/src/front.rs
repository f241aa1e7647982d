//! What every rampsim program does around its work, and the arguments of the plant's own
//! tools: `rampsim replay` and `rampsim operability` are the programs `rampsim-replay`
//! and `rampsim-operability` beside rampsim, which link the plant's model (its geometry,
//! sea and linear model); rampsim itself knows FMUs only through their archives.

use std::path::PathBuf;

/// `rampsim replay`'s arguments.
#[derive(clap::Args, Debug)]
pub struct ReplayArgs {
    pub table: PathBuf,
    #[arg(long)]
    pub output_file: PathBuf,
    /// The time the run ended in a fold-over (marked on its last frame).
    #[arg(long)]
    pub folded_at: Option<f64>,
    /// NAME=VALUE, repeatable: the plant start values the run was given, as for
    /// simulate (those of the sea and the hulls make the replay's sea and geometry; the
    /// replay checks its sea against the run's recorded elevations).
    #[arg(long = "start-value", value_name = "NAME=VALUE")]
    pub start_values: Vec<String>,
}

/// `rampsim operability`'s arguments.
#[derive(clap::Args, Debug)]
pub struct OperabilityArgs {
    pub study: PathBuf,
    #[arg(long)]
    pub output_dir: PathBuf,
    /// Threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    #[arg(long)]
    pub quiet: bool,
}

/// The start of a program: it stops with a driver that asks so, and at SIGINT, SIGTERM
/// and SIGHUP its run stops after the current step, its rows are flushed and the FMUs
/// (with their extraction folders) are dropped before [`finish`] exits.
pub fn start(name: &'static str) {
    stop_with_parent();
    if let Err(e) = ctrlc::set_handler(move || cosim::interrupt::on_signal(name)) {
        eprintln!("{name}: warning: no signal handler ({e}); an interrupt will not clean up");
    }
}

/// The end of a program: an error printed with its causes, then the exit (130 after a
/// stop that was asked for, 2 after an error).
pub fn finish(name: &str, r: anyhow::Result<()>) {
    if let Err(e) = r {
        // Every part of rampsim stops at a signal with an error of its own (unpacking,
        // stepping, sweeping), however deep it is wrapped: a requested stop is the cause.
        let interrupted = cosim::interrupt::requested();
        // The reader of standard output went away (`rampsim simulate FMU | head`): what it
        // read is what it wanted, as for any Unix filter; not an error.
        let broken_pipe = e.chain().any(|c| {
            c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
                || c.to_string().contains("Broken pipe")
        });
        if broken_pipe && !interrupted {
            std::process::exit(0);
        }
        eprintln!(
            "{name}: {}: {}",
            if interrupted { "stopped" } else { "error" },
            bounded(&e.to_string())
        );
        for cause in e.chain().skip(1) {
            eprintln!("  caused by: {}", bounded(&cause.to_string()));
        }
        if interrupted {
            eprintln!("{name}: the rows computed so far are in the output");
        }
        std::process::exit(if interrupted { 130 } else { 2 });
    }
}

/// Runs the tool `rampsim-NAME` beside this program with the arguments that follow
/// `NAME` on the command line, in this process's place (its exit is this one's).
pub fn tool(name: &str) -> anyhow::Result<()> {
    use anyhow::Context;
    let program = format!("rampsim-{name}{}", std::env::consts::EXE_SUFFIX);
    let here = std::env::current_exe().context("finding rampsim's own folder")?;
    let path = here.parent().map(|d| d.join(&program)).unwrap_or_else(|| program.clone().into());
    if !path.is_file() {
        anyhow::bail!(
            "rampsim {name} is the program {program}, which is not beside rampsim in {}: build both (cargo build --release -p rampsim)",
            path.parent().map(|d| d.display().to_string()).unwrap_or_default()
        );
    }
    let args: Vec<std::ffi::OsString> =
        std::env::args_os().skip(1).skip_while(|a| a.as_os_str() != name).skip(1).collect();
    let mut cmd = std::process::Command::new(&path);
    cmd.args(&args);
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        let e = cmd.exec();
        Err(e).with_context(|| format!("starting {}", path.display()))
    }
    #[cfg(not(unix))]
    {
        let st = cmd.status().with_context(|| format!("starting {}", path.display()))?;
        std::process::exit(st.code().unwrap_or(2))
    }
}

/// The most characters of one message printed: a message that quotes a user's input (a
/// name of 10 MB in a system file) is cut, with the count of what was left out.
const MAX_MESSAGE: usize = 4000;

pub fn bounded(msg: &str) -> std::borrow::Cow<'_, str> {
    match msg.char_indices().nth(MAX_MESSAGE) {
        None => msg.into(),
        Some((at, _)) => {
            format!("{}… ({} more characters)", &msg[..at], msg[at..].chars().count()).into()
        }
    }
}

/// `RAMPSIM_STOP_WITH_PARENT=PID` (a driver that starts rampsim, such as the Dask workers
/// of `python -m rampcraft sweep`): rampsim stops, as at SIGTERM, when that process ends,
/// however it ends (a worker killed outright leaves no rampsim running on).
fn stop_with_parent() {
    #[cfg(target_os = "linux")]
    if let Some(parent) =
        std::env::var("RAMPSIM_STOP_WITH_PARENT").ok().and_then(|v| v.parse::<libc::pid_t>().ok())
    {
        // SAFETY: prctl(PR_SET_PDEATHSIG) and getppid() take and return plain integers.
        unsafe {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM as libc::c_ulong);
            // The parent may have gone before the request was made (rampsim was then
            // adopted). A parent that is alive but not the direct one (a wrapper script that
            // does not exec) is no reason to stop.
            if libc::getppid() == 1 || libc::kill(parent, 0) != 0 {
                libc::raise(libc::SIGTERM);
            }
        }
    }
}
