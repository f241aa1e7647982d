//! Helpers of the tests that run the rampsim binary.

#![allow(dead_code, clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().to_path_buf()
}

/// A packaged FMU: the project's (`target/fmu`) or a test one (`target/test-fmu`).
pub fn fmu(name: &str) -> PathBuf {
    let p = root().join("target/fmu").join(format!("{name}.fmu"));
    let p = if p.exists() { p } else { root().join("target/test-fmu").join(format!("{name}.fmu")) };
    assert!(p.exists(), "{} is missing: run `cargo xtask fmus` first", p.display());
    p
}

/// Runs rampsim with `args`.
pub fn rampsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rampsim")).args(args).output().unwrap()
}

/// A new empty folder for one test.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rampsim-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Standard output and standard error as text.
pub fn text(o: &std::process::Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

pub fn stderr(o: &std::process::Output) -> String {
    text(o).1
}

/// The extraction folders a rampsim process (by its pid) left in the temporary folder.
pub fn extraction_folders_left(pid: u32) -> Vec<String> {
    let prefix = format!("rampsim-fmu-{pid}-");
    std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&prefix))
        .collect()
}

/// The file entries of the Trivial test FMU (name, bytes).
pub fn fmu_entries() -> Vec<(String, Vec<u8>)> {
    fmu_entries_of("Trivial")
}

/// Test FMU `name` written to `out` with its modelDescription.xml changed by `edit`, as
/// another exporter would have written it (the binary is the same).
pub fn repacked(name: &str, out: &Path, edit: impl Fn(&str) -> String) {
    use std::io::Write;
    let mut z = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for (entry, bytes) in fmu_entries_of(name) {
        z.start_file(entry.as_str(), zip::write::SimpleFileOptions::default()).unwrap();
        if entry == "modelDescription.xml" {
            z.write_all(edit(std::str::from_utf8(&bytes).unwrap()).as_bytes()).unwrap();
        } else {
            z.write_all(&bytes).unwrap();
        }
    }
    z.finish().unwrap();
}

/// The file entries of test FMU `name` (name, bytes).
pub fn fmu_entries_of(name: &str) -> Vec<(String, Vec<u8>)> {
    let f = std::fs::File::open(fmu(name)).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    let mut v = Vec::new();
    for i in 0..z.len() {
        let mut e = z.by_index(i).unwrap();
        if e.is_dir() {
            continue;
        }
        let mut b = Vec::new();
        std::io::Read::read_to_end(&mut e, &mut b).unwrap();
        v.push((e.name().to_string(), b));
    }
    v
}

/// Start values under which the plant folds over within 20 s (PR, the joints' cross turned,
/// a = 0.3 m): a run that fails mid-way.
pub const FOLD_OVER: [&str; 6] = [
    "--start-value",
    "jointCase=2",
    "--start-value",
    "joint.rollAxis=2",
    "--start-value",
    "wave.amplitude=0.3",
];
