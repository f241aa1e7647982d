//! Start values that name files (the plant's hydrodynamic databases): resolved against
//! the file that gives them, not the working folder; packed into bundles and exported
//! archives; and inside an `.ssp`, unable to point outside it.

#![allow(clippy::unwrap_used)]

use std::io::{Read, Write};
use std::path::Path;
use std::process::Command;
mod common;
use common::{fmu, root, stderr, tmp};

/// The T-Craft database the plant FMU carries in its resources.
fn t_craft_database() -> Vec<u8> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(fmu("ShipRampShip")).unwrap()).unwrap();
    let mut e = z.by_name("resources/t-craft.json").unwrap();
    let mut v = Vec::new();
    e.read_to_end(&mut v).unwrap();
    v
}

/// Runs rampsim with `args` in the folder `cwd`.
fn rampsim_in(cwd: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rampsim")).args(args).current_dir(cwd).output().unwrap()
}

/// A study beside a `db/` folder whose configuration names `db/t.json` relatively.
fn study_with_database(d: &Path, database: &[u8]) -> std::path::PathBuf {
    let dir = d.join("study");
    std::fs::create_dir_all(dir.join("db")).unwrap();
    std::fs::write(dir.join("db/t.json"), database).unwrap();
    let system = root().join("harness/systems/plant.toml");
    let text = format!(
        r#"
[experiment]
stop = 2.0

[[configuration]]
name = "seakeeping"
system = "{}"
start = {{ "plant.hydro.model" = 2, "plant.hydro.tcraft.database" = "db/t.json" }}

[[sweep]]
variables = ["plant.heading.initial", "plant.cmd.heading"]
values = [0.0, 0.5]

[[metric]]
name = "pitch_max"
kind = "max_abs"
variable = "plant.ramp.pitch"
"#,
        system.display()
    );
    let p = dir.join("s.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn rows(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p).unwrap().lines().skip(1).map(str::to_string).collect()
}

#[test]
fn a_database_named_in_a_study_resolves_against_the_study_and_travels_in_its_bundle() {
    let d = tmp("files-study");
    let study = study_with_database(&d, &t_craft_database());
    let elsewhere = d.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let out = d.join("out.csv");
    let o = rampsim_in(
        &elsewhere,
        &["sweep", study.to_str().unwrap(), "--output-file", out.to_str().unwrap(), "--quiet"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let got = rows(&out);
    assert_eq!(got.len(), 2);
    assert!(got.iter().all(|r| r.ends_with(',')), "a cell failed: {got:?}");

    // The file is read: a damaged one makes every cell an error that names the parameter.
    let bad = d.join("bad");
    let study_bad = study_with_database(&bad, b"{ not a database");
    let out_bad = d.join("bad.csv");
    let o = rampsim_in(
        &elsewhere,
        &[
            "sweep",
            study_bad.to_str().unwrap(),
            "--output-file",
            out_bad.to_str().unwrap(),
            "--quiet",
        ],
    );
    let text = std::fs::read_to_string(&out_bad).unwrap_or_default();
    assert!(
        text.contains("hydro.tcraft.database") && text.contains("not a hydrodynamic database"),
        "{text}\n{}",
        stderr(&o)
    );

    // The bundle carries the database inside its system archive; unpacked elsewhere and
    // run from another folder, it gives the same rows.
    let bundle = d.join("b.zip");
    let o = rampsim_in(
        &elsewhere,
        &["sweep", study.to_str().unwrap(), "--bundle", bundle.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let unpacked = d.join("unpacked");
    std::fs::create_dir_all(&unpacked).unwrap();
    let mut z = zip::ZipArchive::new(std::fs::File::open(&bundle).unwrap()).unwrap();
    z.extract(&unpacked).unwrap();
    let bundled_study = std::fs::read_to_string(unpacked.join("study.toml")).unwrap();
    assert!(
        !bundled_study.contains("db/t.json"),
        "the study still names the file:\n{bundled_study}"
    );
    let ssp =
        zip::ZipArchive::new(std::fs::File::open(unpacked.join("system-0.ssp")).unwrap()).unwrap();
    let names: Vec<&str> = ssp.file_names().collect();
    assert!(names.contains(&"resources/files/0-t.json"), "{names:?}");
    std::fs::remove_dir_all(d.join("study")).unwrap();
    let out2 = d.join("out2.csv");
    let o = rampsim_in(
        &elsewhere,
        &[
            "sweep",
            unpacked.join("study.toml").to_str().unwrap(),
            "--output-file",
            out2.to_str().unwrap(),
            "--quiet",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(rows(&out2), got);
}

/// Rewrites `SystemStructure.ssd` inside an `.ssp` archive.
fn edit_ssd(ssp: &Path, out: &Path, edit: impl Fn(&str) -> String) {
    let mut z = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut w = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    let opts =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for i in 0..z.len() {
        let mut e = z.by_index(i).unwrap();
        let name = e.name().to_string();
        let mut v = Vec::new();
        e.read_to_end(&mut v).unwrap();
        if name.ends_with('/') {
            w.add_directory(name.as_str(), opts).unwrap();
            continue;
        }
        if name == "SystemStructure.ssd" {
            v = edit(std::str::from_utf8(&v).unwrap()).into_bytes();
        }
        w.start_file(name.as_str(), opts).unwrap();
        w.write_all(&v).unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn an_archive_packs_the_files_it_names_and_cannot_point_outside_itself() {
    let d = tmp("files-ssp");
    std::fs::write(d.join("t.json"), t_craft_database()).unwrap();
    let plant = fmu("ShipRampShip");
    std::fs::write(
        d.join("sys.toml"),
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.1\n\n[[instance]]\nname = \"plant\"\nfmu = \"{}\"\nstart = {{ \"hydro.model\" = 2, \
                \"hydro.tcraft.database\" = \"t.json\" }}\n",
            plant.display()
        ),
    )
    .unwrap();
    let ssp = d.join("sys.ssp");
    let o = rampsim_in(&d, &["export-ssp", "sys.toml", ssp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let z = zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap();
    assert!(
        z.file_names().any(|n| n == "resources/files/0-t.json"),
        "{:?}",
        z.file_names().collect::<Vec<_>>()
    );
    // The archive runs on its own, from any folder, with the original file gone.
    std::fs::remove_file(d.join("t.json")).unwrap();
    let o = rampsim_in(
        &std::env::temp_dir(),
        &["run", ssp.to_str().unwrap(), "--output-file", d.join("a.csv").to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    // A value that leaves the archive is refused with the parameter's name.
    for outside in ["../t.json", "/etc/passwd", "resources/../../t.json"] {
        let evil = d.join("evil.ssp");
        edit_ssd(&ssp, &evil, |t| t.replace("resources/files/0-t.json", outside));
        let o = rampsim_in(
            &d,
            &["run", evil.to_str().unwrap(), "--output-file", d.join("b.csv").to_str().unwrap()],
        );
        let e = stderr(&o);
        assert!(
            !o.status.success()
                && e.contains("hydro.tcraft.database")
                && e.contains("points outside the archive"),
            "{outside}: {e}"
        );
    }
}
