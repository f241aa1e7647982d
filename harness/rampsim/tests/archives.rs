//! FMU archives as rampsim opens them: hostile, oversized, truncated or foreign ones are
//! refused before anything is written or loaded, with a message that names the entry.

#![allow(clippy::unwrap_used)]

use std::io::Write;
use std::path::Path;
use std::process::Command;
mod common;
use common::{fmu_entries, text, tmp};

fn make_zip(path: &Path, entries: &[(&str, &[u8])], symlink: Option<(&str, &str)>) {
    let f = std::fs::File::create(path).unwrap();
    let mut z = zip::ZipWriter::new(f);
    let o = zip::write::SimpleFileOptions::default();
    for (name, data) in entries {
        z.start_file(*name, o).unwrap();
        z.write_all(data).unwrap();
    }
    if let Some((name, target)) = symlink {
        z.add_symlink(name, target, o).unwrap();
    }
    z.finish().unwrap();
}

fn refused(archive: &Path, needle: &str) {
    let child = Command::new(env!("CARGO_BIN_EXE_rampsim"))
        .args(["info", archive.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains(needle), "{needle}: {}", text(&o).1);
    // The run's own extraction folder is gone too.
    let left = common::extraction_folders_left(pid);
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn hostile_archives_are_refused_and_write_nothing_outside() {
    let d = tmp("hostile");
    let mut entries = fmu_entries();
    let marker = format!("rampsim-escape-{}.txt", std::process::id());
    for (i, evil) in [format!("../{marker}"), format!("/tmp/{marker}"), format!("a/../../{marker}")]
        .iter()
        .enumerate()
    {
        entries.push((evil.clone(), b"pwned".to_vec()));
        let refs: Vec<(&str, &[u8])> =
            entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
        let p = d.join(format!("evil{i}.fmu"));
        make_zip(&p, &refs, None);
        refused(&p, "outside the extraction folder");
        entries.pop();
        assert!(!std::env::temp_dir().join(&marker).exists());
        assert!(!Path::new("/tmp").join(&marker).exists());
    }
    let refs: Vec<(&str, &[u8])> =
        entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let p = d.join("link.fmu");
    make_zip(&p, &refs, Some(("resources/passwd", "/etc/passwd")));
    refused(&p, "symbolic link");
}

#[test]
fn an_oversize_archive_is_refused() {
    let d = tmp("big");
    let mut entries = fmu_entries();
    let big = vec![0u8; 4 << 20];
    entries.push(("resources/big.bin".into(), big));
    let refs: Vec<(&str, &[u8])> =
        entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let p = d.join("big.fmu");
    make_zip(&p, &refs, None);
    let e = fmi_import::Fmu::load_with_limit(&p, 1 << 20).err().expect("refused");
    assert!(e.to_string().contains("unpacks to more than 1048576 bytes"), "{e}");
    assert!(fmi_import::Fmu::load_with_limit(&p, 64 << 20).is_ok());
}

#[test]
fn a_truncated_model_description_and_a_missing_binary_give_clear_errors() {
    let d = tmp("broken");
    let entries = fmu_entries();
    let mut cut: Vec<(String, Vec<u8>)> = entries.clone();
    for e in &mut cut {
        if e.0 == "modelDescription.xml" {
            let n = e.1.len() / 2;
            e.1.truncate(n);
        }
    }
    let refs: Vec<(&str, &[u8])> = cut.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let p = d.join("cut.fmu");
    make_zip(&p, &refs, None);
    refused(&p, "modelDescription.xml, line ");
    let nobin: Vec<(&str, &[u8])> = entries
        .iter()
        .filter(|(n, _)| !n.starts_with("binaries/"))
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    let p = d.join("nobin.fmu");
    make_zip(&p, &nobin, None);
    refused(&p, "looked for binaries/linux64/Trivial.so");
    std::fs::write(d.join("junk.fmu"), b"not a zip").unwrap();
    refused(&d.join("junk.fmu"), "not a valid FMU (zip) archive");
}

#[test]
fn a_model_identifier_that_leaves_the_archive_is_refused() {
    // Regression: the identifier named the binary's path unchecked, so "../x" or an
    // absolute path loaded and ran a library from elsewhere on disk.
    let d = tmp("modelid");
    for (i, evil) in ["../../../../tmp/x", "/usr/lib/x", "a.b", "1abc"].iter().enumerate() {
        let mut entries = fmu_entries();
        for e in &mut entries {
            if e.0 == "modelDescription.xml" {
                let text = String::from_utf8(e.1.clone())
                    .unwrap()
                    .replace("modelIdentifier=\"Trivial\"", &format!("modelIdentifier=\"{evil}\""));
                e.1 = text.into_bytes();
            }
        }
        let refs: Vec<(&str, &[u8])> =
            entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
        let p = d.join(format!("id{i}.fmu"));
        make_zip(&p, &refs, None);
        refused(&p, "is not a C identifier");
    }
}

#[test]
fn a_truncated_or_foreign_binary_is_refused_before_it_is_loaded() {
    // Regression: a truncated library was mapped and killed rampsim with SIGBUS.
    let d = tmp("badlib");
    for (i, (cut, needle)) in
        [(Some(0.6), "truncated"), (None, "not an ELF file")].iter().enumerate()
    {
        let mut entries = fmu_entries();
        for e in &mut entries {
            if e.0.ends_with(".so") {
                match cut {
                    Some(f) => {
                        let n = (e.1.len() as f64 * f) as usize;
                        e.1.truncate(n);
                    }
                    None => e.1 = b"#!/bin/sh\necho not a library\n".to_vec(),
                }
            }
        }
        let refs: Vec<(&str, &[u8])> =
            entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
        let p = d.join(format!("lib{i}.fmu"));
        make_zip(&p, &refs, None);
        refused(&p, needle);
    }
}

#[test]
fn archives_with_duplicate_or_too_many_entries_are_refused_before_writing() {
    // Regressions: a second entry of one name silently won, and 200 000 empty entries took
    // 40 s to unpack.
    let d = tmp("entries");
    let mut entries = fmu_entries();
    let md = entries.iter().find(|(n, _)| n == "modelDescription.xml").unwrap().1.clone();
    // The zip writer refuses a second name: write another of the same length, then rename
    // it in the bytes (local header and central directory).
    entries.push(("modelDescription.xmX".into(), md));
    let refs: Vec<(&str, &[u8])> =
        entries.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let p = d.join("dup.fmu");
    make_zip(&p, &refs, None);
    let mut bytes = std::fs::read(&p).unwrap();
    let (from, to) = (b"modelDescription.xmX", b"modelDescription.xml");
    let mut i = 0;
    while let Some(k) = bytes[i..].windows(from.len()).position(|w| w == from) {
        bytes[i + k..i + k + to.len()].copy_from_slice(to);
        i += k + 1;
    }
    std::fs::write(&p, bytes).unwrap();
    refused(&p, "twice");
    let mut many = fmu_entries();
    for i in 0..fmi_import::archive::MAX_ENTRIES {
        many.push((format!("resources/e{i}"), Vec::new()));
    }
    let refs: Vec<(&str, &[u8])> = many.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect();
    let p = d.join("many.fmu");
    make_zip(&p, &refs, None);
    refused(&p, "entries, more than");
}
