//! A request to stop, set from a signal handler (rampsim installs one for SIGINT, SIGTERM
//! and SIGHUP) and read while an archive unpacks (between chunks of each entry) and by the
//! run loop between steps: either then ends as after an error, with its observers flushed,
//! and the caller's FMUs (and their extraction folders) are dropped as usual.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every run in this process to stop after its current step.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Whether a stop was asked for.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
