//! rampsim-fmu-host: one FMU instance in a process of its own, answering the master's calls
//! on its standard input and output (see `fmi_import::remote`). Started by rampsim for an
//! instance with `process = "separate"`; not meant to be run by hand.
//!
//! The protocol keeps the standard output it was started with; the FMU's own writes to
//! standard output go to standard error instead, so that they cannot corrupt it.

use std::os::unix::io::FromRawFd;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // SAFETY: dup and dup2 on the process's own standard descriptors, before any thread or
    // FMU code runs; the duplicate is owned by the File below alone.
    let protocol = unsafe {
        let fd = libc::dup(1);
        if fd < 0 || libc::dup2(2, 1) < 0 {
            eprintln!("rampsim-fmu-host: cannot set up its pipes");
            std::process::exit(2);
        }
        std::fs::File::from_raw_fd(fd)
    };
    // When the master dies, so does the host (a dead master cannot close the pipe of a
    // host that is stuck in an FMU).
    #[cfg(target_os = "linux")]
    // SAFETY: prctl with PR_SET_PDEATHSIG and a signal number has no memory effects.
    unsafe {
        libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
    }
    let mut input = std::io::BufReader::new(std::io::stdin().lock());
    let mut output = std::io::BufWriter::new(protocol);
    if let Err(e) = fmi_import::remote::serve(&args, &mut input, &mut output) {
        eprintln!("rampsim-fmu-host: {e}");
        std::process::exit(2);
    }
}
