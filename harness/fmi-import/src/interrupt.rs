//! A request to stop, set from a signal handler (rampsim installs one for SIGINT, SIGTERM
//! and SIGHUP) and read while an archive unpacks (between chunks of each entry) and by the
//! run loop between steps: either then ends as after an error, with its observers flushed,
//! and the caller's FMUs (and their extraction folders) are dropped as usual.
//!
//! A phase that does not look at the request (a model description being parsed, a file
//! being hashed) would keep the signal waiting until it ends: [`on_signal`], the handler a
//! binary installs, gives the program one second to notice the request and otherwise ends
//! the process itself, with exit code 130, after removing the extraction folders that are
//! still open. A phase that does look at it (a run, an unpacking, a sweep) holds a
//! [`Polling`] guard while it runs: then the handler leaves the stop to it however long its
//! current step takes, so that its observers flush and its files close. A second signal
//! ends the process at once, the same way.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

static REQUESTED: AtomicBool = AtomicBool::new(false);
/// Set when the program has seen the request (a `requested()` that answered true).
static NOTICED: AtomicBool = AtomicBool::new(false);
static SIGNALS: AtomicUsize = AtomicUsize::new(0);
/// The phases alive that look at the request (see [`Polling`]).
static POLLING: AtomicUsize = AtomicUsize::new(0);

/// Held by a phase that looks at [`requested`] as it goes (between steps, between chunks):
/// while one is alive, a signal is left for it to notice, never answered by an exit.
pub struct Polling(());

impl Polling {
    /// Marks a phase that polls the request, until the guard is dropped.
    pub fn start() -> Self {
        POLLING.fetch_add(1, Ordering::SeqCst);
        Polling(())
    }
}

impl Drop for Polling {
    fn drop(&mut self) {
        POLLING.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Whether the program will stop by itself: it has seen the request, or a phase that
/// polls is running.
fn in_hand() -> bool {
    NOTICED.load(Ordering::SeqCst) || POLLING.load(Ordering::SeqCst) > 0
}

/// How long the program has to notice a stop before [`on_signal`] ends it.
pub const GRACE: Duration = Duration::from_secs(1);

/// Asks every run in this process to stop after its current step.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Whether a stop was asked for (and, if so, that the program has seen it).
pub fn requested() -> bool {
    let r = REQUESTED.load(Ordering::SeqCst);
    if r {
        NOTICED.store(true, Ordering::SeqCst);
    }
    r
}

/// The temporary folders alive in this process (`archive::TempDir`), which a signal that
/// ends the process removes.
static OPEN: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

fn open_folders() -> std::sync::MutexGuard<'static, Vec<std::path::PathBuf>> {
    OPEN.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A temporary folder was created: [`on_signal`] removes it if the process ends first.
pub fn folder_opened(path: &std::path::Path) {
    open_folders().push(path.to_path_buf());
}

/// A temporary folder was removed by its owner.
pub fn folder_closed(path: &std::path::Path) {
    open_folders().retain(|q| q != path);
}

/// Removes every temporary folder this process still has open: for a process that is about
/// to end without dropping them (a signal in a phase that cannot stop, see [`on_signal`]).
pub fn remove_open_folders() {
    for p in open_folders().drain(..) {
        let _ = std::fs::remove_dir_all(p);
    }
}

/// The signal handler of a binary named `program` (run on the handler's own thread, as
/// the `ctrlc` crate does): asks for a stop, and ends the process with exit code 130 if
/// nothing has seen the request within [`GRACE`] and no [`Polling`] phase runs, or at a
/// second signal, after removing
/// the extraction folders still open (the rows an observer has written stay written).
pub fn on_signal(program: &str) {
    request();
    if SIGNALS.fetch_add(1, Ordering::SeqCst) == 0 {
        let step = Duration::from_millis(20);
        let mut waited = Duration::ZERO;
        while !in_hand() && waited < GRACE {
            std::thread::sleep(step);
            waited += step;
        }
        if in_hand() {
            return;
        }
    }
    remove_open_folders();
    eprintln!("{program}: stopped by a signal (its temporary folders removed)");
    std::process::exit(130);
}
