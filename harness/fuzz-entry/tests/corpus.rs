//! Replays every file of `fuzz/corpus/<target>/` and `fuzz/regressions/<target>/` through
//! the target's entry function, on the stable toolchain (the fuzz targets themselves need
//! cargo-fuzz and nightly): a reader that panics, or an FMU call sequence that breaks an
//! invariant, fails here as it failed the fuzzer.

use std::path::{Path, PathBuf};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.is_file()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// Runs `target` on each file of its corpus and its regressions; returns how many it ran.
fn replay(target: &str) -> usize {
    let entry = fuzz_entry::target(target).unwrap_or_else(|| panic!("no target {target}"));
    let mut n = 0;
    for kind in ["corpus", "regressions"] {
        for f in files(&fuzz_dir().join(kind).join(target)) {
            let data = std::fs::read(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            if let Err(e) = std::panic::catch_unwind(|| entry(&data)) {
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                panic!("{target}: {} fails: {msg}", f.display());
            }
            n += 1;
        }
    }
    n
}

macro_rules! replays {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                let n = replay(stringify!($name));
                assert!(n > 0, "fuzz/corpus/{} is empty", stringify!($name));
            }
        )*

        #[test]
        fn every_target_is_replayed() {
            let tested = [$(stringify!($name)),*];
            for (t, _) in fuzz_entry::TARGETS {
                assert!(tested.contains(t), "target {t} has no replay test");
            }
        }
    };
}

replays!(
    model_description_fmi2,
    model_description_fmi3,
    ssd,
    ssv,
    ssm,
    osp,
    system_toml,
    study,
    csv,
    hydro,
    fmi2_calls,
    fmi3_calls,
);
