//! The rampsim binary, run for real: outputs, files and exit codes.

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
mod common;
use common::{fmu, fmu_entries, rampsim, root, text, tmp, FOLD_OVER};

#[test]
fn info_prints_the_variables() {
    let o = rampsim(&["info", fmu("ShipRampShip").to_str().unwrap()]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    for n in ["ramp.pitch", "cmd.rampLength", "jointCase", "causality", "min", "max", "unit (show)"]
    {
        assert!(out.contains(n), "{n} missing from\n{out}");
    }
    // Each variable's range and display unit, as its model description declares them.
    let hs = out.lines().find(|l| l.starts_with("wave.Hs ")).unwrap_or_default();
    let cols: Vec<&str> = hs.split_whitespace().collect();
    assert_eq!(&cols[5..9], ["1.88", "0.01", "20", "m"], "{hs}");
    let heading = out.lines().find(|l| l.starts_with("cmd.heading ")).unwrap_or_default();
    assert!(heading.contains("-3.2") && heading.contains("rad (deg)"), "{heading}");
}

#[test]
fn simulate_writes_time_then_every_output() {
    let d = tmp("sim");
    let csv = d.join("out.csv");
    let o = rampsim(&[
        "simulate",
        fmu("ExtremumSeeking").to_str().unwrap(),
        "--stop-time",
        "5",
        "--output-interval",
        "0.5",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let t = std::fs::read_to_string(&csv).unwrap();
    let mut lines = t.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,p1,p1.estimate,p1.gradient,p2,p2.estimate,p2.gradient,cost,amplitude"
    );
    assert_eq!(t.lines().count(), 1 + 11);
    assert!(t.lines().last().unwrap().starts_with("5.0,"));
}

#[test]
fn start_values_and_chosen_outputs_and_input_files() {
    let d = tmp("inputs");
    let input = d.join("in.csv");
    std::fs::write(&input, "time,u\n0,0\n1,10\n").unwrap();
    let csv = d.join("out.csv");
    let o = rampsim(&[
        "simulate",
        fmu("Trivial").to_str().unwrap(),
        "--stop-time",
        "1",
        "--output-interval",
        "0.25",
        "--input-file",
        input.to_str().unwrap(),
        "--output",
        "y,steps",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let t = std::fs::read_to_string(&csv).unwrap();
    // y = u sampled after each step: u is interpolated at the start of the step. The
    // Integer `steps` is written as an integer.
    assert_eq!(t, "time,y,steps\n0.0,0.0,0\n0.25,0.0,1\n0.5,2.5,2\n0.75,5.0,3\n1.0,7.5,4\n");
}

#[test]
fn simulate_records_chosen_outputs_whose_names_contain_dots() {
    let d = tmp("dotted");
    let csv = d.join("out.csv");
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--stop-time",
        "1",
        "--output-interval",
        "0.5",
        "--output",
        "ramp.pitch,attach.dz",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(std::fs::read_to_string(&csv).unwrap().starts_with("time,ramp.pitch,attach.dz\n"));
}

#[test]
fn a_bad_start_value_name_gets_a_suggestion_and_exit_code_2() {
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--start-value",
        "jointCas=2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("did you mean \"jointCase\""), "{}", text(&o).1);
}

#[test]
fn a_start_value_outside_the_fmus_declared_range_is_refused_before_instantiation() {
    let d = tmp("declared-range");
    for (value, shown) in [
        ("wave.Hs=25", "= 25 is outside its declared range (min 0.01, max 20"),
        ("jointCase=4", "= 4 is outside its declared range (min 1, max 3"),
    ] {
        let csv = d.join("o.csv");
        let o = rampsim(&[
            "simulate",
            fmu("ShipRampShip").to_str().unwrap(),
            "--start-value",
            value,
            "--output-file",
            csv.to_str().unwrap(),
        ]);
        let err = text(&o).1;
        assert!(
            !o.status.success()
                && err.contains(shown)
                && err.contains("ShipRampShip's model description"),
            "{value}: {err}"
        );
        // Refused by the master's plan: no instance was made, so the FMU logged nothing.
        assert!(!err.contains("fmi2Set"), "{value}: {err}");
    }
}

#[test]
fn start_values_take_display_units_on_the_command_line_and_in_files_and_run_takes_them_too() {
    let d = tmp("units");
    let first = |csv: &Path| -> f64 {
        let t = std::fs::read_to_string(csv).unwrap();
        t.lines().nth(1).unwrap().split(',').nth(1).unwrap().parse().unwrap()
    };
    // simulate: 45deg is pi/4 in the variable's rad.
    let csv = d.join("sim.csv");
    let fmu_path = fmu("ShipRampShip");
    let o = rampsim(&[
        "simulate",
        fmu_path.to_str().unwrap(),
        "--stop-time",
        "1",
        "--start-value",
        "heading.initial=45deg",
        "--start-value",
        "cmd.heading=45deg",
        "--output",
        "heading",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!((first(&csv) - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    // run: a system file's instance, with a start value the file does not give.
    let sys = d.join("plant.toml");
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.5\n[[instance]]\nname = \"plant\"\nfmu = \"{}\"\nstart = {{ \"cmd.heading\" = \"30 deg\" }}\n",
            fmu_path.display()
        ),
    )
    .unwrap();
    let csv = d.join("run.csv");
    let o = rampsim(&[
        "run",
        sys.to_str().unwrap(),
        "--start-value",
        "plant.heading.initial=30deg",
        "--output",
        "plant.heading",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!((first(&csv) - std::f64::consts::FRAC_PI_6).abs() < 1e-15, "{}", first(&csv));
    // A unit the variable does not have, and an instance the system does not have.
    let o = rampsim(&[
        "simulate",
        fmu_path.to_str().unwrap(),
        "--stop-time",
        "1",
        "--start-value",
        "cmd.heading=45furlong",
        "--quiet",
    ]);
    assert!(text(&o).1.contains("\"furlong\" is not a unit of \"cmd.heading\" (give a number or a number with rad or deg)"), "{}", text(&o).1);
    let o =
        rampsim(&["run", sys.to_str().unwrap(), "--start-value", "plnt.jointCase=2", "--quiet"]);
    assert!(
        text(&o).1.contains("the system has no instance \"plnt\" (did you mean \"plant\"?)"),
        "{}",
        text(&o).1
    );
}

#[test]
fn a_whole_float_is_an_integer_and_a_closed_pipe_is_not_an_error() {
    let d = tmp("whole-float");
    let sys = d.join("s.toml");
    let body = |model: &str| {
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.5\n[[instance]]\nname = \"plant\"\nfmu = \"{}\"\nstart = {{ \"jointCase\" = 2.0, \
                \"wave.model\" = {model} }}\n",
            fmu("ShipRampShip").display()
        )
    };
    std::fs::write(&sys, body("1.0")).unwrap();
    let o = rampsim(&[
        "run",
        sys.to_str().unwrap(),
        "--quiet",
        "--output-file",
        d.join("o.csv").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    std::fs::write(&sys, body("1.5")).unwrap();
    let o = rampsim(&[
        "run",
        sys.to_str().unwrap(),
        "--quiet",
        "--output-file",
        d.join("o.csv").to_str().unwrap(),
    ]);
    assert!(
        text(&o).1.contains("\"plant.wave.model\" is Integer but was given the number 1.5"),
        "{}",
        text(&o).1
    );
    // `rampsim simulate FMU | head -1`: the reader leaves; rampsim ends quietly with 0.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_rampsim"))
        .args(["simulate", fmu("ShipRampShip").to_str().unwrap(), "--stop-time", "600", "--quiet"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 64];
    std::io::Read::read_exact(&mut out, &mut first).unwrap();
    drop(out);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn write_system(d: &Path, body: &str) -> PathBuf {
    let p = d.join("system.toml");
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn a_connection_typo_is_an_error_naming_it() {
    let d = tmp("typo");
    let sys = write_system(
        &d,
        &format!(
            "[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \"{}\"\n[[instance]]\nname = \"b\"\nfmu = \
                \"{}\"\n[[connection]]\nfrom = \"a.yy\"\nto = \"b.u\"\n",
            fmu("Trivial").display(),
            fmu("Trivial").display()
        ),
    );
    let o = rampsim(&["run", sys.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o).1;
    assert!(err.contains("connection a.yy -> b.u") && err.contains("did you mean \"y\""), "{err}");
}

#[test]
fn an_input_connected_twice_and_a_type_mismatch_are_errors() {
    let d = tmp("twice");
    let t = fmu("Trivial");
    let sys = write_system(
        &d,
        &format!(
            "connections = [\"a.y -> b.u\", \"c.y -> b.u\"]\n[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \
                \"{0}\"\n[[instance]]\nname = \"b\"\nfmu = \"{0}\"\n[[instance]]\nname = \"c\"\nfmu = \"{0}\"\n",
            t.display()
        ),
    );
    let o = rampsim(&["run", sys.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("input \"b.u\" is connected twice"), "{}", text(&o).1);
    let sys = write_system(
        &d,
        &format!(
            "connections = [\"a.steps -> b.u\"]\n[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \
            \"{0}\"\n[[instance]]\nname = \"b\"\nfmu = \"{0}\"\n",
            t.display()
        ),
    );
    let o = rampsim(&["run", sys.to_str().unwrap()]);
    assert!(text(&o).1.contains("connects Integer to Real"), "{}", text(&o).1);
}

#[test]
fn jacobi_delays_a_chain_by_one_step_and_gauss_seidel_does_not() {
    let d = tmp("chain");
    let t = fmu("Trivial");
    for (alg, want) in [("jacobi", 0.2), ("gauss-seidel", 0.3)] {
        let order = if alg == "gauss-seidel" { "order = [\"a\", \"b\"]\n" } else { "" };
        let sys = write_system(
            &d,
            &format!(
                "connections = [\"a.clock -> b.u\"]\nrecord = [\"a.clock\", \"b.y\"]\n[experiment]\nstop = 0.3\nstep = 0.1\nalgorithm = \
                    \"{alg}\"\n{order}[[instance]]\nname = \"a\"\nfmu = \"{0}\"\n[[instance]]\nname = \"b\"\nfmu = \"{0}\"\n",
                t.display()
            ),
        );
        let csv = d.join(format!("{alg}.csv"));
        let o = rampsim(&["run", sys.to_str().unwrap(), "--output-file", csv.to_str().unwrap()]);
        assert!(o.status.success(), "{}", text(&o).1);
        assert!(
            text(&o).1.contains(&format!("{alg} data exchange")),
            "the run says which algorithm it used: {}",
            text(&o).1
        );
        let s = std::fs::read_to_string(&csv).unwrap();
        let last: Vec<f64> =
            s.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
        assert!((last[0] - 0.3).abs() < 1e-12 && (last[1] - 0.3).abs() < 1e-12, "{s}");
        assert!((last[2] - want).abs() < 1e-12, "{alg}: b.y = {} ({s})", last[2]);
    }
}

#[test]
fn an_fmu_failing_mid_run_leaves_a_partial_csv_and_exit_code_2() {
    let d = tmp("fail");
    let csv = d.join("out.csv");
    let o = rampsim(&[
        "simulate",
        fmu("Trivial").to_str().unwrap(),
        "--stop-time",
        "10",
        "--output-interval",
        "0.5",
        "--start-value",
        "failAt=3.2",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o).1;
    assert!(
        err.contains("instance \"Trivial\": fmi2DoStep returned fmi2Error at t = 3")
            && err.contains("failAt = 3.2 reached"),
        "{err}"
    );
    let t = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(t.lines().count(), 1 + 7, "header and rows up to t = 3.0:\n{t}");
    assert!(t.lines().last().unwrap().starts_with("3.0,"));
}

#[test]
fn the_plant_diverging_mid_run_is_reported_with_the_time() {
    let d = tmp("diverge");
    let csv = d.join("out.csv");
    // PR joints without the default roll springs: the ramp spins about its own axis and
    // folds over.
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--stop-time",
        "600",
        "--output-interval",
        "0.1",
        "--start-value",
        "jointCase=2",
        "--start-value",
        "joint.tc.roll.k=0",
        "--start-value",
        "joint.sb.roll.k=0",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("the plant diverged"), "{}", text(&o).1);
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!(rows > 100 && rows < 6002, "{rows}");
}

#[test]
fn an_fmu_ending_the_run_itself_stops_it_cleanly() {
    let d = tmp("discard");
    let csv = d.join("out.csv");
    let o = rampsim(&[
        "simulate",
        fmu("Trivial").to_str().unwrap(),
        "--stop-time",
        "10",
        "--output-interval",
        "1",
        "--start-value",
        "stopAt=4",
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(text(&o).1.contains("ended the run at t = 4"), "{}", text(&o).1);
    let t = std::fs::read_to_string(&csv).unwrap();
    assert!(t.lines().last().unwrap().starts_with("4.0,"), "{t}");
}

// ---- hostile and broken archives --------------------------------------------------------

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
fn saved_system_states_continue_bit_identically() {
    use cosim::execution::Simulation;
    use cosim::plan::Plan;
    use cosim::spec::{
        Algorithm, Connection, ExperimentSpec, InstanceSpec, StartValue, SystemSpec,
    };
    let plant = fmi_import::Fmu::load(&fmu("ShipRampShip")).unwrap();
    let es = fmi_import::Fmu::load(&fmu("ExtremumSeeking")).unwrap();
    let fmus = [&plant, &es];
    let instances = vec![
        InstanceSpec {
            name: "plant".into(),
            fmu: 0,
            start: vec![("wave.model".into(), StartValue::Int(2))],
        },
        InstanceSpec {
            name: "es".into(),
            fmu: 1,
            start: vec![("start.delay".into(), StartValue::Real(5.0))],
        },
    ];
    let connections = vec![
        Connection {
            from: ("plant".into(), "ramp.pitch".into()),
            to: ("es".into(), "y".into()),
            factor: 1.0,
            offset: 0.0,
        },
        Connection {
            from: ("es".into(), "p1".into()),
            to: ("plant".into(), "cmd.rampLength".into()),
            factor: 1.0,
            offset: 0.0,
        },
    ];
    let record =
        vec!["plant.ramp.pitch".to_string(), "es.p1".to_string(), "plant.ramp.length".to_string()];
    let experiment = ExperimentSpec {
        start: 0.0,
        stop: 100.0,
        step: 0.1,
        algorithm: Algorithm::Jacobi,
        order: vec![],
    };
    let spec = SystemSpec { instances, connections, record, experiment, input_table: None };
    let plan = Plan::new(&fmus, &spec).unwrap();
    let mut sim = Simulation::new(&fmus, &plan, false).unwrap();
    for _ in 0..200 {
        sim.step().unwrap();
    }
    let saved = sim.save().unwrap();
    let run = |sim: &mut Simulation| {
        let mut rows = Vec::new();
        let mut row = Vec::new();
        for _ in 0..300 {
            sim.step().unwrap();
            sim.sample(&mut row).unwrap();
            rows.push(row.clone());
        }
        rows
    };
    let first = run(&mut sim);
    sim.restore(&saved).unwrap();
    let again = run(&mut sim);
    assert_eq!(first, again);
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
fn careless_numbers_on_the_command_line_are_errors_not_silent_changes() {
    let d = tmp("careless");
    let out = d.join("o.csv");
    let f = fmu("Trivial");
    let f = f.to_str().unwrap();
    let o = out.to_str().unwrap();
    // Regression: an integer beyond 32 bits ran saturated.
    let plant = fmu("ShipRampShip");
    let r = rampsim(&[
        "simulate",
        plant.to_str().unwrap(),
        "--start-value",
        "wave.seed=4294967301",
        "--stop-time",
        "1",
        "--output-file",
        o,
        "--quiet",
    ]);
    assert_eq!(r.status.code(), Some(2), "{}", text(&r).1);
    assert!(text(&r).1.contains("outside the range of an FMI Integer"), "{}", text(&r).1);
    // Regression: an output interval of 1e-300 was accepted and ran until the disk was full.
    let r = rampsim(&[
        "simulate",
        f,
        "--stop-time",
        "1",
        "--output-interval",
        "1e-300",
        "--output-file",
        o,
        "--quiet",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r).1.contains("below the resolution of times near 1e0 s"), "{}", text(&r).1);
    // Regression: --start-time -1 got clap's tip about unexpected arguments.
    let r = rampsim(&[
        "simulate",
        f,
        "--start-time",
        "-1",
        "--stop-time",
        "1",
        "--output-interval",
        "0.5",
        "--output-file",
        o,
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", text(&r).1);
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 1 + 5);
    // Regression: a run far from t = 0 ended a second early (a tolerance relative to t).
    let r = rampsim(&[
        "simulate",
        f,
        "--start-time",
        "1e9",
        "--stop-time",
        "1000000010",
        "--output-interval",
        "0.1",
        "--output-file",
        o,
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", text(&r).1);
    let t = std::fs::read_to_string(&out).unwrap();
    assert_eq!(t.lines().count(), 1 + 101, "rows");
    assert!(t.lines().last().unwrap().starts_with("1000000010"), "{}", t.lines().last().unwrap());
}

#[test]
fn careless_system_and_input_files_are_errors() {
    let d = tmp("carelessfiles");
    let trivial = fmu("Trivial");
    let sys = |body: &str| {
        let p = d.join("s.toml");
        std::fs::write(&p, body).unwrap();
        rampsim(&[
            "run",
            p.to_str().unwrap(),
            "--quiet",
            "--output-file",
            d.join("o.csv").to_str().unwrap(),
        ])
    };
    let inst = format!("[[instance]]\nname = \"a\"\nfmu = \"{}\"\n", trivial.display());
    // Regression: a system without instances ran and exited 0.
    let r = sys("[experiment]\nstop = 1.0\nstep = 0.1\n");
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r).1.contains("no instances"), "{}", text(&r).1);
    // Regression: an order naming an unknown instance passed under Jacobi.
    let r = sys(&format!("[experiment]\nstop = 1.0\nstep = 0.1\norder = [\"nobody\"]\n{inst}"));
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r).1.contains("order"), "{}", text(&r).1);
    // Regression: a start value of the wrong shape said "did not match any variant".
    let r =
        sys(&format!("[experiment]\nstop = 1.0\nstep = 0.1\n{inst}start = {{ \"u\" = [1, 2] }}\n"));
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r).1.contains("a number, a boolean or a string"), "{}", text(&r).1);
    // Regression: a connection table with a misspelt field said "did not match any variant".
    let r = sys(&format!("connections = [{{ from = \"a.y\", too = \"a.u\" }}]\n[experiment]\nstop = 1.0\nstep = 0.1\n{inst}"));
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r).1.contains("too"), "{}", text(&r).1);
    // An input CSV with a byte-order mark reads; a column given twice is an error.
    let f = trivial.to_str().unwrap();
    let csv = d.join("in.csv");
    std::fs::write(&csv, "\u{feff}time,u\n0,1\n1,2\n").unwrap();
    let r = rampsim(&[
        "simulate",
        f,
        "--stop-time",
        "1",
        "--input-file",
        csv.to_str().unwrap(),
        "--output-file",
        d.join("o.csv").to_str().unwrap(),
        "--quiet",
    ]);
    assert!(r.status.success(), "{}", text(&r).1);
    std::fs::write(&csv, "time,u,u\n0,1,1\n1,2,2\n").unwrap();
    let r = rampsim(&[
        "simulate",
        f,
        "--stop-time",
        "1",
        "--input-file",
        csv.to_str().unwrap(),
        "--output-file",
        d.join("o.csv").to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r).1.contains("appears twice"), "{}", text(&r).1);
}

#[test]
fn an_interrupt_stops_cleanly_keeps_the_rows_and_removes_the_extraction_folder() {
    // Regression: SIGINT, SIGTERM and SIGHUP left the extraction folder and lost rows.
    let d = tmp("interrupt");
    for signal in ["INT", "TERM", "HUP"] {
        let out = d.join(format!("{signal}.csv"));
        let child = Command::new(env!("CARGO_BIN_EXE_rampsim"))
            .args([
                "simulate",
                fmu("ShipRampShip").to_str().unwrap(),
                "--stop-time",
                "1e7",
                "--output-file",
                out.to_str().unwrap(),
                "--quiet",
            ])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let pid = child.id();
        std::thread::sleep(std::time::Duration::from_millis(1500));
        assert!(Command::new("kill")
            .args([format!("-{signal}"), pid.to_string()])
            .status()
            .unwrap()
            .success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{signal}: {}", text(&o).1);
        assert!(text(&o).1.contains("interrupted at t ="), "{}", text(&o).1);
        let t = std::fs::read_to_string(&out).unwrap();
        let last = t.lines().last().unwrap();
        assert!(
            t.ends_with('\n') && t.lines().count() > 100,
            "{signal}: {} rows",
            t.lines().count()
        );
        assert_eq!(
            last.split(',').count(),
            t.lines().next().unwrap().split(',').count(),
            "the last row is whole"
        );
        assert!(
            common::extraction_folders_left(pid).is_empty(),
            "{signal}: extraction folder left behind"
        );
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

/// A command-line value is text the plan types where it looks the variable up: an Integer's
/// digits and a Boolean's word are read as such, and a wrong one names the variable.
#[test]
fn command_line_integers_and_booleans_are_typed_by_the_plan_once() {
    let d = tmp("typed-once");
    let csv = d.join("o.csv");
    let plant = fmu("ShipRampShip");
    let args = |v: &'static str| {
        [
            "simulate",
            plant.to_str().unwrap(),
            "--stop-time",
            "1",
            "--start-value",
            v,
            "--output-file",
            csv.to_str().unwrap(),
            "--quiet",
        ]
        .map(String::from)
    };
    for ok in ["ramp.detached=true", "ramp.detached=0", "jointCase=3"] {
        let o = rampsim(&args(ok).iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{ok}: {}", text(&o).1);
    }
    for (bad, says) in [
        ("ramp.detached=maybe", "\"ShipRampShip.ramp.detached\": \"maybe\" is not true or false"),
        ("jointCase=two", "\"ShipRampShip.jointCase\": \"two\" is not an integer"),
    ] {
        let o = rampsim(&args(bad).iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(text(&o).1.contains(says), "{bad}: {}", text(&o).1);
    }
}

/// Off a terminal (here stderr is a pipe) long work reports itself in lines with the rate
/// and the time left, and closes with a summary line; no carriage returns.
#[test]
fn long_work_reports_itself_in_lines_off_a_terminal() {
    let d = tmp("progress-lines");
    let csv = d.join("o.csv");
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_rampsim"))
            .args(args)
            .env("RAMPCRAFT_PROGRESS_SECONDS", "0")
            .output()
            .unwrap()
    };
    let plant = fmu("ShipRampShip");
    let o = run(&[
        "simulate",
        plant.to_str().unwrap(),
        "--stop-time",
        "300",
        "--output-file",
        csv.to_str().unwrap(),
    ]);
    let err = text(&o).1;
    assert!(o.status.success(), "{err}");
    assert!(
        err.lines().any(|l| l.starts_with("rampsim: ")
            && l.contains("/3000 steps, ")
            && l.contains(" s left, t = ")),
        "{err}"
    );
    assert!(err.contains("rampsim: 3000 of 3000 steps in "), "{err}");
    assert!(!err.contains('\r'), "{err:?}");
    let smoke = root().join("studies/smoke.toml");
    let table = d.join("s.csv");
    let o = run(&[
        "sweep",
        smoke.to_str().unwrap(),
        "--output-file",
        table.to_str().unwrap(),
        "--jobs",
        "1",
    ]);
    let err = text(&o).1;
    assert!(o.status.success(), "{err}");
    assert!(
        err.lines().any(|l| l.starts_with("rampsim: ")
            && l.contains("/9 cells, ")
            && l.contains("cells/s")),
        "{err}"
    );
    assert!(err.contains("cells run (0 failed) of 9"), "{err}");
}

/// An FMU's error is printed once: in rampsim's error, not also as a log line before it.
#[test]
fn an_fmus_error_is_one_message() {
    let d = tmp("one-message");
    let csv = d.join("o.csv");
    let plant = fmu("ShipRampShip");
    // PR with the cross turned folds over within 20 s at a = 0.3 m.
    let mut args = vec![
        "simulate",
        plant.to_str().unwrap(),
        "--stop-time",
        "60",
        "--output-file",
        csv.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(FOLD_OVER);
    let o = rampsim(&args);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.matches("the ramp folds over").count(), 1, "{err}");
    assert!(err.contains("fmi2DoStep returned fmi2Error"), "{err}");
    // The rows before the failing step are kept.
    assert!(std::fs::read_to_string(&csv).unwrap().lines().count() > 50);
}

/// `--display-units`: Reals in their display units, every unit named in the header.
#[test]
fn display_units_convert_the_columns_and_name_the_units() {
    let d = tmp("display-units");
    let plant = fmu("ShipRampShip");
    let (a, b) = (d.join("a.csv"), d.join("b.csv"));
    for (out, extra) in [(&a, None), (&b, Some("--display-units"))] {
        let mut args = vec![
            "simulate",
            plant.to_str().unwrap(),
            "--stop-time",
            "20",
            "--output",
            "ramp.pitch,attach.dz,jointCase",
            "--quiet",
        ];
        args.extend(["--output-file", out.to_str().unwrap()]);
        args.extend(extra);
        let o = rampsim(&args);
        assert!(o.status.success(), "{}", text(&o).1);
    }
    let (ta, tb) = (std::fs::read_to_string(&a).unwrap(), std::fs::read_to_string(&b).unwrap());
    assert_eq!(tb.lines().next().unwrap(), "time,ramp.pitch [deg],attach.dz [m],jointCase");
    for (la, lb) in ta.lines().zip(tb.lines()).skip(1) {
        let (ra, rb): (Vec<f64>, Vec<f64>) = (
            la.split(',').map(|x| x.parse().unwrap()).collect(),
            lb.split(',').map(|x| x.parse().unwrap()).collect(),
        );
        assert_eq!(ra[0], rb[0]);
        assert!((ra[1].to_degrees() - rb[1]).abs() <= 1e-12 * rb[1].abs().max(1.0), "{la} / {lb}");
        assert_eq!((ra[2], ra[3]), (rb[2], rb[3]), "columns without a display unit are unchanged");
    }
}

/// An input file's column may name its unit: "cmd.heading [deg]" gives the same run as the
/// column in radians; a unit the variable does not take is named.
#[test]
fn an_input_files_column_may_be_in_a_display_unit() {
    let d = tmp("input-units");
    let plant = fmu("ShipRampShip");
    let (deg, rad) = (d.join("deg.csv"), d.join("rad.csv"));
    std::fs::write(&deg, "time,cmd.heading [deg]\n0,0\n10,90\n").unwrap();
    std::fs::write(&rad, format!("time,cmd.heading\n0,0\n10,{:?}\n", std::f64::consts::FRAC_PI_2))
        .unwrap();
    let out = |input: &std::path::Path, name: &str| {
        let csv = d.join(name);
        let o = rampsim(&[
            "simulate",
            plant.to_str().unwrap(),
            "--stop-time",
            "20",
            "--input-file",
            input.to_str().unwrap(),
            "--output",
            "heading,ramp.pitch",
            "--output-file",
            csv.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        std::fs::read_to_string(csv).unwrap()
    };
    let (a, b) = (out(&deg, "a.csv"), out(&rad, "b.csv"));
    for (la, lb) in a.lines().zip(b.lines()).skip(1) {
        for (x, y) in la.split(',').zip(lb.split(',')) {
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{la} / {lb}");
        }
    }
    std::fs::write(&deg, "time,cmd.heading [furlong]\n0,0\n").unwrap();
    let o = rampsim(&[
        "simulate",
        plant.to_str().unwrap(),
        "--stop-time",
        "1",
        "--input-file",
        deg.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        text(&o).1.contains("column \"cmd.heading [furlong]\": \"furlong\" is not a unit of \"cmd.heading\" (it takes rad or deg)"),
        "{}",
        text(&o).1
    );
}

/// An input file's value outside the FMU's declared range is refused by its row and time
/// before the run, not found later as an interpolated value.
#[test]
fn an_out_of_range_input_file_value_is_named_by_its_row() {
    let d = tmp("input-range");
    let input = d.join("in.csv");
    std::fs::write(&input, "time,wave.amplitude\n0,0.5\n5,25\n").unwrap();
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--stop-time",
        "10",
        "--input-file",
        input.to_str().unwrap(),
        "--quiet",
    ]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("input file: row 2 (time 5): column \"wave.amplitude\" = 25 is outside its declared range (min 0, max 20"), "{err}");
    assert!(!err.contains("fmi2DoStep"), "refused before the run: {err}");
}
