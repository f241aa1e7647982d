//! Every file door checked: devices and oversized files refused before they are read,
//! zip64 archives given the same duplicate check as classic ones, and a zip header that
//! lies about an entry's size stopped at the size it declares.

#![allow(clippy::unwrap_used)]

use std::io::Write;
use std::path::Path;
mod common;
use common::{fmu, fmu_entries, rampsim, root, text, tmp};

fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let o = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (n, b) in entries {
        z.start_file(n.as_str(), o).unwrap();
        z.write_all(b).unwrap();
    }
    z.finish().unwrap();
}

fn u16_at(b: &[u8], o: usize) -> u16 {
    u16::from_le_bytes([b[o], b[o + 1]])
}
fn u32_at(b: &[u8], o: usize) -> u32 {
    u32::from_le_bytes(b[o..o + 4].try_into().unwrap())
}

/// The same archive in zip64 form: a zip64 end record and its locator before the classic
/// end record, whose counts say "see zip64" (0xffff), as zip64 writers leave them.
fn to_zip64(bytes: &[u8]) -> Vec<u8> {
    let e = bytes.windows(4).rposition(|w| w == [0x50, 0x4b, 0x05, 0x06]).unwrap();
    let n = u16_at(bytes, e + 10) as u64;
    let (cd_size, cd_off) = (u32_at(bytes, e + 12) as u64, u32_at(bytes, e + 16) as u64);
    let mut out = bytes[..e].to_vec();
    let rec_at = out.len() as u64;
    out.extend_from_slice(&[0x50, 0x4b, 0x06, 0x06]);
    out.extend_from_slice(&44u64.to_le_bytes());
    out.extend_from_slice(&45u16.to_le_bytes());
    out.extend_from_slice(&45u16.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&n.to_le_bytes());
    out.extend_from_slice(&n.to_le_bytes());
    out.extend_from_slice(&cd_size.to_le_bytes());
    out.extend_from_slice(&cd_off.to_le_bytes());
    out.extend_from_slice(&[0x50, 0x4b, 0x06, 0x07]);
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&rec_at.to_le_bytes());
    out.extend_from_slice(&1u32.to_le_bytes());
    let mut eocd = bytes[e..].to_vec();
    eocd[8..10].copy_from_slice(&0xffffu16.to_le_bytes());
    eocd[10..12].copy_from_slice(&0xffffu16.to_le_bytes());
    out.extend_from_slice(&eocd);
    out
}

/// Renames every occurrence of `from` to `to` (same length) in the archive's bytes, so that
/// two entries share a name (the zip writer refuses to write one twice).
fn rename(bytes: &mut [u8], from: &[u8], to: &[u8]) {
    let mut i = 0;
    while let Some(k) = bytes[i..].windows(from.len()).position(|w| w == from) {
        bytes[i + k..i + k + to.len()].copy_from_slice(to);
        i += k + 1;
    }
}

#[test]
fn zip64_archives_get_the_duplicate_entry_check_too() {
    let d = tmp("zip64");
    let entries = fmu_entries();
    // The zip64 form of a sound archive runs: the conversion is a valid zip64 archive.
    let plain = d.join("plain.fmu");
    write_zip(&plain, &entries);
    let z64 = d.join("z64.fmu");
    std::fs::write(&z64, to_zip64(&std::fs::read(&plain).unwrap())).unwrap();
    let o = rampsim(&["info", z64.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o).1);
    // A second modelDescription.xml: refused in classic and in zip64 form.
    let mut dup = entries.clone();
    let md = dup.iter().find(|(n, _)| n == "modelDescription.xml").unwrap().1.clone();
    dup.push(("modelDescription.xmX".into(), md));
    let p = d.join("dup.fmu");
    write_zip(&p, &dup);
    let mut bytes = std::fs::read(&p).unwrap();
    rename(&mut bytes, b"modelDescription.xmX", b"modelDescription.xml");
    for (name, b) in [("dup-classic.fmu", bytes.clone()), ("dup-zip64.fmu", to_zip64(&bytes))] {
        let p = d.join(name);
        std::fs::write(&p, b).unwrap();
        let o = rampsim(&["info", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", text(&o).1);
        assert!(text(&o).1.contains("appears twice"), "{name}: {}", text(&o).1);
    }
}

#[test]
fn an_entry_that_inflates_past_its_declared_size_is_stopped_there() {
    let d = tmp("liar");
    let mut entries = fmu_entries();
    entries.push(("resources/zeros.bin".into(), vec![0u8; 4 << 20]));
    let p = d.join("liar.fmu");
    write_zip(&p, &entries);
    // Patch the entry's uncompressed size to 1000 bytes in its local header (offset 22)
    // and its central-directory header (offset 24).
    let mut b = std::fs::read(&p).unwrap();
    let name = b"resources/zeros.bin";
    for (sig, off) in [([0x50u8, 0x4b, 0x03, 0x04], 22usize), ([0x50, 0x4b, 0x01, 0x02], 24)] {
        let name_at = if sig[2] == 3 { 30 } else { 46 };
        let at = (0..b.len() - 4)
            .find(|&i| b[i..i + 4] == sig && b[i + name_at..].starts_with(name))
            .unwrap();
        b[at + off..at + off + 4].copy_from_slice(&1000u32.to_le_bytes());
    }
    std::fs::write(&p, b).unwrap();
    let o = rampsim(&["info", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o).1);
    assert!(text(&o).1.contains("entry \"resources/zeros.bin\" inflates to more than the 1000 bytes its header declares"), "{}", text(&o).1);
}

#[test]
fn devices_are_refused_as_every_kind_of_file() {
    let smoke = root().join("studies/smoke.toml");
    let gain = fmu("Modelica_Blocks_Math_Gain");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "/dev/zero"], "not a system file"),
        (
            vec!["simulate", gain.to_str().unwrap(), "--input-file", "/dev/zero"],
            "the input file /dev/zero is a character device, not a regular file",
        ),
        (
            vec!["sweep", "/dev/zero", "--output-file", "/tmp/never.csv"],
            "the study file /dev/zero is a character device, not a regular file",
        ),
        (
            vec!["sweep", smoke.to_str().unwrap(), "--output-file", "/dev/zero"],
            "the results table /dev/zero is a character device, not a regular file",
        ),
    ];
    for (args, want) in cases {
        let o = rampsim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o).1);
        assert!(text(&o).1.contains(want), "{args:?}: {}", text(&o).1);
    }
    // A system file over its size limit is refused from its size, before it is read.
    let d = tmp("big-system");
    let big = d.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(fmi_import::archive::MAX_DESCRIPTION + 1).unwrap();
    let o = rampsim(&["run", big.to_str().unwrap()]);
    assert!(text(&o).1.contains("more than the 268435456 one may have"), "{}", text(&o).1);
}

#[test]
fn arguments_that_would_mislead_or_run_for_ever_are_named() {
    let gain = fmu("Modelica_Blocks_Math_Gain");
    let g = gain.to_str().unwrap();
    for (args, want) in [
        (
            vec!["simulate", g, "--output-interval", "-0.1"],
            "the step size must be positive, not -0.1",
        ),
        (
            vec![
                "simulate",
                g,
                "--start-time",
                "1e17",
                "--stop-time",
                "1.00000000000001e17",
                "--output-interval",
                "0.1",
            ],
            "below the resolution of times",
        ),
        (
            vec!["simulate", g, "--stop-time", "1e8", "--output-interval", "0.1"],
            "1.000e9 communication steps; a run takes fewer than 1000000000",
        ),
    ] {
        let o = rampsim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(text(&o).1.contains(want), "{args:?}: {}", text(&o).1);
    }
    let d = tmp("study-doors");
    let plant = root().join("harness/systems/plant.toml");
    let study = |name: &str, metric: &str| {
        let p = d.join(name);
        std::fs::write(
            &p,
            format!(
                "system = \"{}\"\n[experiment]\nstop = 1.0\n[[metric]]\n{metric}\n",
                plant.display()
            ),
        )
        .unwrap();
        p
    };
    let comma =
        study("comma.toml", "name = \"a,b\"\nkind = \"rms\"\nvariable = \"plant.ramp.pitch\"");
    let out = d.join("o.csv");
    let o = rampsim(&["sweep", comma.to_str().unwrap(), "--output-file", out.to_str().unwrap()]);
    assert!(
        text(&o).1.contains("metric name \"a,b\" must be non-empty, without commas"),
        "{}",
        text(&o).1
    );
    let ok = study("ok.toml", "name = \"m\"\nkind = \"rms\"\nvariable = \"plant.ramp.pitch\"");
    let o = rampsim(&[
        "sweep",
        ok.to_str().unwrap(),
        "--output-file",
        out.to_str().unwrap(),
        "--jobs",
        "100000",
    ]);
    assert!(text(&o).1.contains("--jobs 100000: at most 1024 threads"), "{}", text(&o).1);
    // A metric on a String variable (the typed test FMU's) has no numbers to give.
    let sys = d.join("typed.toml");
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.5\n[[instance]]\nname = \"t\"\nfmu = \"{}\"\n",
            fmu("Typed").display()
        ),
    )
    .unwrap();
    let s = d.join("string.toml");
    std::fs::write(
        &s,
        format!(
            "system = \"{}\"\n[[metric]]\nname = \"m\"\nkind = \"final\"\nvariable = \"t.label\"\n",
            sys.display()
        ),
    )
    .unwrap();
    let o = rampsim(&["sweep", s.to_str().unwrap(), "--output-file", out.to_str().unwrap()]);
    assert!(text(&o).1.contains("a String variable: metrics need numbers"), "{}", text(&o).1);
}

#[test]
fn a_string_start_value_with_a_nul_byte_is_refused_not_emptied() {
    // Regression: the FMI 2.0 path passed such a value to the FMU as "" without a word.
    let d = tmp("nul-string");
    let sys = d.join("nul.toml");
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.5\n[[instance]]\nname = \"plant\"\nfmu = \"{}\"\nstart = {{ \"hydro.tcraft.database\" = \
                \"a\\u0000b.json\" }}\n",
            fmu("ShipRampShip").display()
        ),
    )
    .unwrap();
    let o = rampsim(&[
        "run",
        sys.to_str().unwrap(),
        "--output-file",
        d.join("o.csv").to_str().unwrap(),
    ]);
    let err = text(&o).1;
    assert!(!o.status.success() && err.contains("contains a NUL byte"), "{err}");
}

#[test]
fn an_interrupt_while_an_fmu_unpacks_stops_it_and_leaves_no_folder() {
    // Regression: Ctrl-C was ignored while an archive unpacked.
    let d = tmp("unpack-interrupt");
    let mut entries = fmu_entries();
    for i in 0..3 {
        entries.push((format!("resources/zeros{i}.bin"), vec![0u8; 256 << 20]));
    }
    let p = d.join("big.fmu");
    write_zip(&p, &entries);
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_rampsim"))
        .args(["info", p.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let t0 = std::time::Instant::now();
    assert!(std::process::Command::new("kill")
        .args(["-INT", &pid.to_string()])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    let waited = t0.elapsed();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o).1);
    assert!(text(&o).1.contains("interrupted while unpacking"), "{}", text(&o).1);
    assert!(waited < std::time::Duration::from_secs(5), "the stop took {waited:?}");
    assert!(common::extraction_folders_left(pid).is_empty(), "extraction folder left behind");
}

/// Runs rampsim with a bound on its time: a door that blocks fails the test instead of
/// hanging the suite (the bound is far above what a refusal takes, however loaded).
fn rampsim_bounded(args: &[&str], tmpdir: &Path) -> (Option<i32>, String) {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_rampsim"))
        .args(args)
        .env("TMPDIR", tmpdir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while c.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            let _ = c.kill();
            let _ = c.wait();
            panic!("rampsim {args:?} did not return in 120 s: a door blocks");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let o = c.wait_with_output().unwrap();
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

#[test]
fn a_fifo_or_a_device_at_any_door_is_refused_without_blocking() {
    let d = tmp("fifo-doors");
    let tmpdir = d.join("tmp");
    std::fs::create_dir_all(&tmpdir).unwrap();
    let fifo = |name: &str| {
        let p = d.join(name);
        assert!(std::process::Command::new("mkfifo").arg(&p).status().unwrap().success());
        p.to_str().unwrap().to_string()
    };
    let (p_fmu, p_csv, p_toml, p_out) =
        (fifo("p.fmu"), fifo("p.csv"), fifo("p.toml"), fifo("p.out"));
    fifo("p.ssv"); // the parameter set the SSP file binds
    let gain = fmu("Modelica_Blocks_Math_Gain");
    let g = gain.to_str().unwrap();
    let trivial = fmu("Trivial");
    // Inputs that name the FIFO from inside a file.
    let sys_fifo_fmu = d.join("fifo-fmu.toml");
    std::fs::write(
        &sys_fifo_fmu,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \"{p_fmu}\"\n"
        ),
    )
    .unwrap();
    let sys = d.join("sys.toml");
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \"{}\"\n",
            trivial.display()
        ),
    )
    .unwrap();
    let metric = "[[metric]]\nname = \"m\"\nkind = \"max_abs\"\nvariable = \"a.y\"\n";
    let study_table = d.join("table.toml");
    std::fs::write(
        &study_table,
        format!(
            "system = \"sys.toml\"\n[[sweep]]\nvariables = [\"a.u\"]\ntable = \"p.csv\"\n{metric}"
        ),
    )
    .unwrap();
    let study_zero = d.join("zero.toml");
    std::fs::write(&study_zero, format!("system = \"/dev/zero\"\n{metric}")).unwrap();
    let study = d.join("ok.toml");
    std::fs::write(&study, format!("system = \"sys.toml\"\n{metric}")).unwrap();
    std::fs::copy(&trivial, d.join("Trivial.fmu")).unwrap();
    let ssd = d.join("fifo.ssd");
    std::fs::write(
        &ssd,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="t" version="1.0">
  <ssd:System name="t"><ssd:Elements>
    <ssd:Component name="a" source="Trivial.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="p.ssv"/></ssd:ParameterBindings></ssd:Component>
  </ssd:Elements></ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#,
    )
    .unwrap();
    let run_csv = d.join("run.csv");
    let o =
        rampsim(&["simulate", g, "--stop-time", "1", "--output-file", run_csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o).1);
    let plant_csv = d.join("plant.csv");
    let o = rampsim(&[
        "simulate",
        fmu("ShipRampShip").to_str().unwrap(),
        "--stop-time",
        "2",
        "--output-file",
        plant_csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let pc = plant_csv.to_str().unwrap();
    let (s, sy, st, sz, stt, sd, rc) = (
        study.to_str().unwrap(),
        sys.to_str().unwrap(),
        study_table.to_str().unwrap(),
        study_zero.to_str().unwrap(),
        sys_fifo_fmu.to_str().unwrap(),
        ssd.to_str().unwrap(),
        run_csv.to_str().unwrap(),
    );
    let fifo_msg = "is a FIFO (named pipe), not a regular file";
    let no_reader = "is a FIFO (named pipe) that no process reads";
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["info", &p_fmu], fifo_msg),
        (vec!["simulate", g, "--input-file", &p_csv], fifo_msg),
        (vec!["run", &p_toml], fifo_msg),
        (vec!["sweep", &p_toml, "--output-file", "/never/written.csv"], fifo_msg),
        (vec!["replay", &p_csv, "--output-file", "/never/written.html"], fifo_msg),
        (vec!["plot", &p_csv, "--output-file", "/never/written.png"], fifo_msg),
        (vec!["run", stt], fifo_msg),
        (vec!["sweep", st, "--output-file", "/never/written.csv"], fifo_msg),
        (vec!["run", sd, "--step-size", "0.1"], fifo_msg),
        (
            vec!["sweep", sz, "--output-file", "/never/written.csv"],
            "/dev/zero is a character device, not a regular file",
        ),
        // An output may be a stream (/dev/stdout into a pipe), but not one nobody reads.
        (vec!["simulate", g, "--stop-time", "1", "--output-file", &p_out], no_reader),
        (vec!["run", sy, "--output-file", &p_out], no_reader),
        (vec!["sweep", s, "--output-file", &p_out], fifo_msg),
        (vec!["sweep", s, "--bundle", &p_out], no_reader),
        (vec!["plot", rc, "--output-file", &p_out], no_reader),
        (vec!["replay", pc, "--output-file", &p_out], no_reader),
    ];
    for (args, want) in cases {
        let (code, err) = rampsim_bounded(&args, &tmpdir);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let left: Vec<_> = std::fs::read_dir(&tmpdir).unwrap().collect();
    assert!(left.is_empty(), "left in TMPDIR: {left:?}");
}

#[test]
fn an_output_that_is_one_of_the_inputs_is_refused() {
    let d = tmp("output-is-input");
    let gain = fmu("Modelica_Blocks_Math_Gain");
    let run_csv = d.join("run.csv");
    let rc = run_csv.to_str().unwrap();
    let o = rampsim(&["simulate", gain.to_str().unwrap(), "--stop-time", "1", "--output-file", rc]);
    assert!(o.status.success(), "{}", text(&o).1);
    let before = std::fs::read(&run_csv).unwrap();
    let study = d.join("s.toml");
    std::fs::write(
        &study,
        "system = \"sys.toml\"\n[[metric]]\nname = \"m\"\nkind = \"max_abs\"\nvariable = \"a.y\"\n",
    )
    .unwrap();
    let st = study.to_str().unwrap();
    let study_before = std::fs::read(&study).unwrap();
    for args in [
        vec!["replay", rc, "--output-file", rc],
        vec!["plot", rc, "--output-file", rc],
        vec!["simulate", gain.to_str().unwrap(), "--input-file", rc, "--output-file", rc],
        vec!["sweep", st, "--bundle", st],
        vec!["sweep", st, "--output-file", st],
    ] {
        let o = rampsim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o).1);
        assert!(
            text(&o).1.contains("is also an input of this command"),
            "{args:?}: {}",
            text(&o).1
        );
    }
    assert_eq!(std::fs::read(&run_csv).unwrap(), before);
    assert_eq!(std::fs::read(&study).unwrap(), study_before);
}

/// A signal while a phase that does not look for it runs (a model description of a
/// million variables being parsed) ends rampsim within its grace with exit code 130 and
/// the extraction folder removed, where it used to wait for the parse to end.
#[test]
fn a_signal_during_a_long_parse_ends_rampsim_without_leftovers() {
    let d = tmp("signal-parse");
    let tmpdir = d.join("tmp");
    std::fs::create_dir_all(&tmpdir).unwrap();
    let mut vars = String::with_capacity(100 << 20);
    for i in 0..1_000_000 {
        vars.push_str(&format!("<ScalarVariable name=\"v{i}\" valueReference=\"{i}\" causality=\"parameter\" variability=\"fixed\"><Real start=\"0\"/></ScalarVariable>\n"));
    }
    let md = format!(
        "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"big\" guid=\"{{0}}\"><CoSimulation modelIdentifier=\"big\"/><ModelVariables>{vars}</ModelVariables><ModelStructure/></fmiModelDescription>"
    );
    let big = d.join("big.fmu");
    write_zip(&big, &[("modelDescription.xml".into(), md.into_bytes())]);
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_rampsim"))
        .args(["info", big.to_str().unwrap()])
        .env("TMPDIR", &tmpdir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Once the extraction folder exists, the handler is installed and the description is
    // being read; the parse of 1e6 variables takes seconds more.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while std::fs::read_dir(&tmpdir).unwrap().next().is_none() {
        assert!(c.try_wait().unwrap().is_none(), "rampsim ended before it unpacked");
        assert!(std::time::Instant::now() < deadline, "no extraction folder in 120 s");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let ok = std::process::Command::new("kill")
        .args(["-INT", &c.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let o = c.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("rampsim: stopped"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&tmpdir).unwrap().collect();
    assert!(left.is_empty(), "left in TMPDIR: {left:?}");
}

#[test]
fn a_huge_name_in_a_file_is_not_echoed_whole_and_a_negative_cell_is_named() {
    let d = tmp("huge-name");
    let sys = d.join("sys.toml");
    let name = "x".repeat(10 << 20);
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \"{}\"\nstart = {{ \"{name}\" = 1.0 }}\n",
            fmu("Trivial").display()
        ),
    )
    .unwrap();
    let o = rampsim(&["run", sys.to_str().unwrap(), "--quiet"]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.len() < 20_000 && err.contains(" more characters)"),
        "{} bytes: {}",
        err.len(),
        &err[..err.len().min(300)]
    );
    let o = rampsim(&[
        "sweep",
        root().join("studies/smoke.toml").to_str().unwrap(),
        "--output-file",
        d.join("s.csv").to_str().unwrap(),
        "--cells",
        "-1",
    ]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("\"-1\" is not a cell: cells are numbered from 0") && !err.contains("-- -1"),
        "{err}"
    );
}

/// An FMU written on Windows names its entries with backslashes: they are folders, as for
/// fmpy, and a backslashed `..` is refused as a slashed one.
#[test]
fn backslashed_entry_names_are_folders() {
    let d = tmp("backslashes");
    let entries: Vec<(String, Vec<u8>)> =
        fmu_entries().into_iter().map(|(n, b)| (n.replace('/', "\\"), b)).collect();
    let p = d.join("win.fmu");
    write_zip(&p, &entries);
    let o = rampsim(&[
        "simulate",
        p.to_str().unwrap(),
        "--stop-time",
        "1",
        "--output-interval",
        "0.5",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let mut bad = entries.clone();
    bad.push(("..\\..\\escape.txt".into(), b"x".to_vec()));
    write_zip(&p, &bad);
    let o = rampsim(&["info", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).1.contains("would be written outside the extraction folder"),
        "{}",
        text(&o).1
    );
}

/// Outputs that are streams: /dev/null takes a run's CSV and a figure, and a FIFO that a
/// process reads gets the whole CSV.
#[test]
fn streams_take_outputs() {
    let d = tmp("stream-outputs");
    let gain = fmu("Modelica_Blocks_Math_Gain");
    let g = gain.to_str().unwrap();
    let o = rampsim(&["simulate", g, "--stop-time", "1", "--output-file", "/dev/null"]);
    assert!(o.status.success(), "{}", text(&o).1);
    let csv = d.join("run.csv");
    let o = rampsim(&["simulate", g, "--stop-time", "1", "--output-file", csv.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o).1);
    let o = rampsim(&["plot", csv.to_str().unwrap(), "--output-file", "/dev/null"]);
    assert!(o.status.success(), "{}", text(&o).1);
    let p = d.join("p");
    assert!(std::process::Command::new("mkfifo").arg(&p).status().unwrap().success());
    let reader = std::process::Command::new("cat")
        .arg(&p)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The reader is there once it has the FIFO open; until then the run is refused.
    let mut tries = 0;
    loop {
        let o = rampsim(&["simulate", g, "--stop-time", "1", "--output-file", p.to_str().unwrap()]);
        if o.status.success() {
            break;
        }
        assert!(text(&o).1.contains("no process reads"), "{}", text(&o).1);
        tries += 1;
        assert!(tries < 600, "cat never opened the FIFO");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let got = reader.wait_with_output().unwrap().stdout;
    assert_eq!(got, std::fs::read(&csv).unwrap());
}
