//! SSP and OSP system files through the rampsim binary: a round trip from TOML gives the
//! same rows, and what rampsim does not support, or an archive that points outside
//! itself, is refused with an error naming the element.

#![allow(clippy::unwrap_used)]

use std::io::Write;
use std::path::{Path, PathBuf};
mod common;
use common::{rampsim, root, stderr, tmp};

fn trivial() -> PathBuf {
    let p = root().join("target/test-fmu/Trivial.fmu");
    assert!(p.exists(), "{} is missing: run `cargo xtask fmus` first", p.display());
    p
}

/// Two trivial FMUs in a ring with a linear transformation, start values of two types.
fn ring_toml(d: &Path) -> PathBuf {
    let p = d.join("ring.toml");
    std::fs::write(
        &p,
        format!(
            r#"record = ["a.y", "b.y", "a.steps"]
connections = ["a.y -> b.u", {{ from = "b.y", to = "a.u", factor = 0.5, offset = 1.25 }}]
[experiment]
stop = 3.0
step = 0.25
[[instance]]
name = "a"
fmu = "{f}"
start = {{ "u" = 2.0 }}
[[instance]]
name = "b"
fmu = "{f}"
start = {{ "stopAt" = 100 }}
"#,
            f = trivial().display()
        ),
    )
    .unwrap();
    p
}

fn run(system: &Path, d: &Path, extra: &[&str]) -> String {
    let out = d.join(format!("{}.csv", system.file_name().unwrap().to_string_lossy()));
    let mut args =
        vec!["run", system.to_str().unwrap(), "--output-file", out.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let o = rampsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn ssp_and_osp_round_trips_give_the_rows_of_the_toml() {
    let d = tmp("roundtrip");
    let toml = ring_toml(&d);
    let want = run(&toml, &d, &[]);
    assert!(want.lines().count() == 14, "{want}");
    let ssp = d.join("ring.ssp");
    let o = rampsim(&["export-ssp", toml.to_str().unwrap(), ssp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(run(&ssp, &d, &[]), want);
    let osp = d.join("osp");
    let o = rampsim(&["export-osp", toml.to_str().unwrap(), osp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // An OSP structure carries no record list: name the columns.
    assert_eq!(
        run(&osp.join("OspSystemStructure.xml"), &d, &["--output", "a.y,b.y,a.steps"]),
        want
    );
    // The unpacked archive runs as the archive does, and the command line overrides the
    // experiment (a negative start time is a value, not an option).
    let unpacked = d.join("unpacked");
    std::fs::create_dir_all(&unpacked).unwrap();
    let mut z = zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap();
    z.extract(&unpacked).unwrap();
    assert_eq!(run(&unpacked.join("SystemStructure.ssd"), &d, &[]), want);
    // Gauss-Seidel in a chosen order survives the round trip through SSP.
    let gs = d.join("gs.toml");
    std::fs::write(
        &gs,
        std::fs::read_to_string(&toml).unwrap().replace(
            "step = 0.25",
            "step = 0.25\nalgorithm = \"gauss-seidel\"\norder = [\"b\", \"a\"]",
        ),
    )
    .unwrap();
    let gs_rows = run(&gs, &d, &[]);
    assert_ne!(gs_rows, want);
    let gs_ssp = d.join("gs.ssp");
    assert!(rampsim(&["export-ssp", gs.to_str().unwrap(), gs_ssp.to_str().unwrap()])
        .status
        .success());
    assert_eq!(run(&gs_ssp, &d, &[]), gs_rows);
    let shifted =
        run(&ssp, &d, &["--start-time", "-1", "--stop-time", "0.5", "--step-size", "0.5"]);
    assert_eq!(shifted.lines().nth(1).unwrap().split(',').next(), Some("-1.0"));
    assert_eq!(shifted.lines().count(), 5);
}

/// An ssd with one trivial component and `extra` inside its system (or replacing parts).
fn ssd(d: &Path, name: &str, elements: &str, rest: &str) -> PathBuf {
    std::fs::copy(trivial(), d.join("Trivial.fmu")).unwrap();
    let p = d.join(name);
    std::fs::write(
        &p,
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="t" version="1.0">
  <ssd:System name="t">
    <ssd:Elements>
      <ssd:Component name="a" source="Trivial.fmu"/>
      {elements}
    </ssd:Elements>
    {rest}
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#
        ),
    )
    .unwrap();
    p
}

fn refused(system: &Path, expect: &[&str]) {
    let o = rampsim(&["run", system.to_str().unwrap(), "--step-size", "0.1", "--quiet"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for e in expect {
        assert!(err.contains(e), "expected \"{e}\" in: {err}");
    }
}

#[test]
fn unsupported_ssp_elements_are_named() {
    let d = tmp("unsupported");
    refused(
        &ssd(&d, "dict.ssd", r#"<ssd:SignalDictionaryReference name="s" dictionary="d"/>"#, ""),
        &["signal dictionaries"],
    );
    refused(
        &ssd(
            &d,
            "sysconn.ssd",
            "",
            r#"<ssd:Connectors><ssd:Connector name="x" kind="input"/></ssd:Connectors><ssd:Connections><ssd:Connection startConnector="x" endElement="a" endConnector="u"/></ssd:Connections>"#,
        ),
        &["line 8", "the system's connector \"x\" feeds a.u but is connected to nothing"],
    );
    refused(
        &ssd(
            &d,
            "undeclared-sysconn.ssd",
            "",
            r#"<ssd:Connections><ssd:Connection startConnector="x" endElement="a" endConnector="u"/></ssd:Connections>"#,
        ),
        &["line 8", "the connection names the system's connector \"x\", which it does not declare"],
    );
    refused(
        &ssd(
            &d,
            "boolmap.ssd",
            r#"<ssd:Component name="b" source="Trivial.fmu"/>"#,
            r#"<ssd:Connections><ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"><ssc:BooleanMappingTransformation/></ssd:Connection></ssd:Connections>"#,
        ),
        &["BooleanMappingTransformation", "only linear transformations"],
    );
    let prefixed = ssd(&d, "prefix.ssd", "", "");
    let text = std::fs::read_to_string(&prefixed).unwrap().replace(
        r#"<ssd:Component name="a" source="Trivial.fmu"/>"#,
        r#"<ssd:Component name="a" source="Trivial.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="p.ssv" prefix="x."/></ssd:ParameterBindings></ssd:Component>"#,
    );
    std::fs::write(&prefixed, text).unwrap();
    refused(&prefixed, &["a parameter binding with a prefix"]);
    // No stop time anywhere: the command line must give one.
    let nostop = ssd(&d, "nostop.ssd", "", "");
    let text = std::fs::read_to_string(&nostop).unwrap().replace(r#"stopTime="1""#, "");
    std::fs::write(&nostop, text).unwrap();
    refused(&nostop, &["no stop time", "--stop-time"]);
}

#[test]
fn parameter_sets_from_ssv_files_set_start_values() {
    let d = tmp("ssv");
    let p = ssd(&d, "ssv.ssd", "", "");
    let text = std::fs::read_to_string(&p).unwrap().replace(
        r#"<ssd:Component name="a" source="Trivial.fmu"/>"#,
        r#"<ssd:Component name="a" source="Trivial.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="p.ssv"/></ssd:ParameterBindings></ssd:Component>"#,
    );
    std::fs::write(&p, text).unwrap();
    std::fs::write(
        d.join("p.ssv"),
        r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters>
  <ssv:Parameter name="u"><ssv:Real value="3.5"/></ssv:Parameter>
  <ssv:Parameter name="stopAt"><ssv:Real value="0.5"/></ssv:Parameter>
</ssv:Parameters></ssv:ParameterSet>"#,
    )
    .unwrap();
    let rows = run(&p, &d, &["--step-size", "0.25", "--output", "a.y,a.steps"]);
    // y = u = 3.5 and the FMU ends the run at stopAt = 0.5.
    assert_eq!(rows, "time,a.y,a.steps\n0.0,3.5,0\n0.25,3.5,1\n0.5,3.5,2\n");
}

#[test]
fn an_ssp_archive_cannot_point_outside_itself() {
    let d = tmp("escape");
    let ssp = d.join("evil.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
    let o = zip::write::SimpleFileOptions::default();
    z.start_file("SystemStructure.ssd", o).unwrap();
    z.write_all(
        br#"<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" name="t" version="1.0">
<ssd:System name="t"><ssd:Elements><ssd:Component name="a" source="../../Trivial.fmu"/></ssd:Elements></ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="1"/></ssd:SystemStructureDescription>"#,
    )
    .unwrap();
    z.finish().unwrap();
    refused(&ssp, &["points outside the archive"]);
    // And an archive without its ssd says so.
    let empty = d.join("empty.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&empty).unwrap());
    z.start_file("readme.txt", o).unwrap();
    z.finish().unwrap();
    refused(&empty, &["no SystemStructure.ssd"]);
}

#[test]
fn osp_structures_take_functions_either_order_and_name_what_groups_need() {
    let d = tmp("osp");
    std::fs::copy(trivial(), d.join("Trivial.fmu")).unwrap();
    let write = |name: &str, connections: &str, functions: &str| {
        let p = d.join(name);
        std::fs::write(
            &p,
            format!(
                r#"<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <BaseStepSize>0.25</BaseStepSize>
  <Simulators>
    <Simulator name="a" source="Trivial.fmu"><InitialValues><InitialValue variable="u"><Real value="2"/></InitialValue></InitialValues></Simulator>
    <Simulator name="b" source="Trivial.fmu"/>
  </Simulators>
  {functions}
  <Connections>{connections}</Connections>
</OspSystemStructure>"#
            ),
        )
        .unwrap();
        p
    };
    // Input named first, and a linear transformation through a function.
    let p = write(
        "OspSystemStructure.xml",
        r#"<VariableConnection><Variable simulator="b" name="u"/><Variable simulator="a" name="y"/></VariableConnection>
<SignalConnection><Variable simulator="b" name="y"/><Signal function="f" name="in"/></SignalConnection>
<SignalConnection><Signal function="f" name="out"/><Variable simulator="a" name="u"/></SignalConnection>"#,
        r#"<Functions><LinearTransformation name="f" factor="0.5" offset="1.25"/></Functions>"#,
    );
    let rows = run(&p, &d, &["--stop-time", "3", "--output", "a.y,b.y,a.steps"]);
    assert_eq!(rows, run(&ring_toml(&d), &d, &[]));
    // A sum: a.u = b.y + a.y (each term read at the step's start, as any connection).
    let sum = r#"<Functions><Sum name="s" inputCount="2"/></Functions>"#;
    let terms = r#"<SignalConnection><Variable simulator="b" name="y"/><Signal function="s" name="in[0]"/></SignalConnection>
<SignalConnection><Variable simulator="a" name="y"/><Signal function="s" name="in[1]"/></SignalConnection>
<SignalConnection><Signal function="s" name="out"/><Variable simulator="a" name="u"/></SignalConnection>
<VariableConnection><Variable simulator="a" name="y"/><Variable simulator="b" name="u"/></VariableConnection>"#;
    let rows = run(&write("sum.xml", terms, sum), &d, &["--stop-time", "2", "--output", "a.y,b.y"]);
    // y = u in both: from a.u = 2 at the start (so b.y = 2 after initialization),
    // a.y(n+1) = a.y(n) + b.y(n) and b.y(n+1) = a.y(n).
    let (mut a, mut b) = (2.0, 2.0);
    let values: Vec<Vec<f64>> =
        rows.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(values.len(), 9, "{rows}");
    assert_eq!((values[0][1], values[0][2]), (2.0, 2.0), "{rows}");
    for r in values.iter().skip(1) {
        (a, b) = (a + b, a);
        assert_eq!((r[1], r[2]), (a, b), "{rows}");
    }
    refused(
        &write("sum1.xml", &terms.replacen("in[1]", "in[2]", 1), sum),
        &["the sum \"s\" has signals \"in[0]\" to \"in[1]\" and \"out\", not a signal \"in[2]\""],
    );
    refused(
        &write("sum2.xml", &terms.replacen("in[1]", "in[0]", 1), sum),
        &["function \"s\" has a second \"in[0]\" signal"],
    );
    let one_term = terms.replacen(r#"<SignalConnection><Variable simulator="a" name="y"/><Signal function="s" name="in[1]"/></SignalConnection>"#, "", 1);
    refused(
        &write("sum3.xml", &one_term, sum),
        &["the sum \"s\" has no connection to its signal \"in[1]\""],
    );
    // A term of a sum and a plain connection into one input: refused when planned.
    let twice = write("sum4.xml", &terms.replace("<Variable simulator=\"a\" name=\"u\"/></SignalConnection>\n<VariableConnection>", "<Variable simulator=\"a\" name=\"u\"/></SignalConnection>\n<VariableConnection><Variable simulator=\"b\" name=\"y\"/><Variable simulator=\"a\" name=\"u\"/></VariableConnection><VariableConnection>"), sum);
    let o = rampsim(&["run", twice.to_str().unwrap(), "--stop-time", "1", "--quiet"]);
    assert!(stderr(&o).contains("input \"a.u\" is connected twice"), "{}", stderr(&o));
    refused(
        &write("sum5.xml", terms, r#"<Functions><Sum name="s" inputCount="0"/></Functions>"#),
        &["inputCount \"0\" is not a whole number from 1 to"],
    );
    // Conflicting or dangling definitions are refused with their lines, not resolved.
    let f2 = r#"<Functions><LinearTransformation name="f" factor="0.5"/><LinearTransformation name="f" factor="2"/></Functions>"#;
    refused(&write("twofn.xml", "", f2), &["function \"f\" is defined twice (first at line"]);
    let f1 = r#"<Functions><LinearTransformation name="f" factor="0.5"/></Functions>"#;
    let two_in = r#"<SignalConnection><Variable simulator="a" name="y"/><Signal function="f" name="in"/></SignalConnection>
<SignalConnection><Variable simulator="b" name="y"/><Signal function="f" name="in"/></SignalConnection>
<SignalConnection><Signal function="f" name="out"/><Variable simulator="a" name="u"/></SignalConnection>"#;
    refused(&write("twoin.xml", two_in, f1), &["function \"f\" has a second \"in\" signal"]);
    let no_out = r#"<SignalConnection><Variable simulator="a" name="y"/><Signal function="f" name="in"/></SignalConnection>"#;
    refused(
        &write("noout.xml", no_out, f1),
        &["function \"f\" has an input but no \"out\" signal"],
    );
    let text = std::fs::read_to_string(write("iv.xml", "", "")).unwrap().replace(
        r#"<InitialValue variable="u"><Real value="2"/></InitialValue>"#,
        r#"<InitialValue variable="u"><Real value="2"/></InitialValue><InitialValue variable="u"><Real value="3"/></InitialValue>"#,
    );
    std::fs::write(d.join("iv.xml"), text).unwrap();
    refused(&d.join("iv.xml"), &["gives \"u\" an initial value twice"]);
    let text = std::fs::read_to_string(write("sim2.xml", "", ""))
        .unwrap()
        .replace(r#"<Simulator name="b""#, r#"<Simulator name="a""#);
    std::fs::write(d.join("sim2.xml"), text).unwrap();
    refused(&d.join("sim2.xml"), &["simulator \"a\" is declared twice"]);
    // A variable group needs its simulator's OspModelDescription, found as libcosim finds
    // it.
    let groups = write(
        "groups.xml",
        r#"<VariableGroupConnection><VariableGroup simulator="a" name="g"/><VariableGroup simulator="b" name="g"/></VariableGroupConnection>"#,
        "",
    );
    let o = rampsim(&["run", groups.to_str().unwrap(), "--stop-time", "1", "--quiet"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("groups.xml, line 8: the variable group a:g needs")
            && err.contains("Trivial_OspModelDescription.xml"),
        "{err}"
    );
    // Signal groups join vector sums, and signals the other functions.
    refused(
        &write(
            "signals.xml",
            r#"<SignalGroupConnection><SignalGroup function="f" name="in"/><VariableGroup simulator="b" name="g"/></SignalGroupConnection>"#,
            r#"<Functions><LinearTransformation name="f"/></Functions>"#,
        ),
        &["function \"f\" is the linear transformation, which a SignalConnection joins"],
    );
    refused(
        &write(
            "vsum.xml",
            r#"<SignalConnection><Variable simulator="b" name="y"/><Signal function="v" name="in[0]"/></SignalConnection>"#,
            r#"<Functions><VectorSum name="v" inputCount="2" dimension="2"/></Functions>"#,
        ),
        &["function \"v\" is the vector sum, which a SignalGroupConnection joins"],
    );
    refused(&write("nostop.xml", "", ""), &["no stop time"]);
}

fn typed() -> PathBuf {
    let p = root().join("target/test-fmu/Typed.fmu");
    assert!(p.exists(), "{} is missing: run `cargo xtask fmus` first", p.display());
    p
}

#[test]
fn input_files_of_every_type_are_checked_against_their_inputs() {
    let d = tmp("typed-inputs");
    let go = |name: &str, table: &str| {
        let p = d.join(name);
        std::fs::write(&p, table).unwrap();
        rampsim(&[
            "simulate",
            typed().to_str().unwrap(),
            "--stop-time",
            "1",
            "--input-file",
            p.to_str().unwrap(),
            "--quiet",
        ])
    };
    let o = go("ok.csv", "time,ui,ub,ud\n0,1,true,0.5\n1,2,FALSE,1.5\n");
    assert!(o.status.success(), "{}", stderr(&o));
    let o = go("frac.csv", "time,ui\n0,1\n1,2.5\n");
    assert!(
        !o.status.success()
            && stderr(&o).contains("column \"ui\" feeds Integer input \"ui\", but holds 2.5"),
        "{}",
        stderr(&o)
    );
    let o = go("bool.csv", "time,ub\n0,2\n");
    assert!(
        !o.status.success() && stderr(&o).contains("not 0, 1, true or false"),
        "{}",
        stderr(&o)
    );
    let o = go("out.csv", "time,yi\n0,2\n");
    assert!(
        !o.status.success() && stderr(&o).contains("is Output, not an input"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn fmi_1_model_exchange_and_other_versions_are_named_and_fmi_3_archives_read() {
    let d = tmp("versions");
    for (v, want) in [
        ("1.0", "this is an FMI 1.0 Model Exchange FMU (it has no <Implementation>)"),
        ("4.0", "this is an FMU of fmiVersion \"4.0\"; rampsim runs FMI 1.0, 2.0 and 3.0"),
        ("3.0", "the FMU has no <CoSimulation> element"),
        ("3.0-beta.2", "the FMU has no <CoSimulation> element"),
    ] {
        let p = d.join(format!("v{v}.fmu"));
        let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
        z.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
        // FMI 1.0 names the model identifier and the GUID at the root.
        let root = if v == "1.0" {
            r#"modelIdentifier="m" guid="x""#
        } else {
            r#"instantiationToken="x""#
        };
        write!(
            z,
            r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="{v}" modelName="m" {root}><ModelVariables/></fmiModelDescription>"#
        )
        .unwrap();
        z.finish().unwrap();
        let o = rampsim(&["info", p.to_str().unwrap()]);
        let err = stderr(&o);
        assert!(!o.status.success() && err.contains(want), "{v}: {err}");
        assert!(!err.contains("missing field"), "{err}");
    }
}

const SSD_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" name="s" version="1.0">"#;

/// A gain FMU (y = k u) as `Gain.fmu` in `d`.
fn gain(d: &Path) {
    std::fs::copy(root().join("target/test-fmu/Modelica_Blocks_Math_Gain.fmu"), d.join("Gain.fmu"))
        .unwrap();
}

fn inline_set(params: &str) -> String {
    format!(
        r#"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>{params}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"#
    )
}

fn real(name: &str, v: f64) -> String {
    format!(r#"<ssv:Parameter name="{name}"><ssv:Real value="{v}"/></ssv:Parameter>"#)
}

#[test]
fn a_nested_system_with_system_parameters_runs_as_the_flat_system_it_stands_for() {
    let d = tmp("nested");
    gain(&d);
    // Flat: a (k = 3, u = 1.5) -> b (k = 0.5) through y = 2 x + 1, and c (k = 4) fed by b.
    let flat = d.join("flat.ssd");
    std::fs::write(
        &flat,
        format!(
            r#"{SSD_HEAD}
  <ssd:System name="flat">
    <ssd:Elements>
      <ssd:Component name="a" source="Gain.fmu">{a}</ssd:Component>
      <ssd:Component name="b" source="Gain.fmu">{b}</ssd:Component>
      <ssd:Component name="c" source="Gain.fmu">{c}</ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"><ssc:LinearTransformation factor="2" offset="1"/></ssd:Connection>
      <ssd:Connection startElement="b" startConnector="y" endElement="c" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>"#,
            a = inline_set(&(real("k", 3.0) + &real("u", 1.5))),
            b = inline_set(&real("k", 0.5)),
            c = inline_set(&real("k", 4.0)),
        ),
    )
    .unwrap();
    // Nested: b and c in a system "sub" reached through its connectors; the root binds
    // its own parameter connector "gain" (connected to a.k), "a.u" by element name and
    // "sub.b.k" two levels down; "sub" binds c.k itself through a parameter mapping
    // (kc = 2, mapped to k with factor 2).
    let nested = d.join("nested.ssd");
    std::fs::write(
        &nested,
        format!(
            r#"{SSD_HEAD}
  <ssd:System name="root">
    <ssd:Connectors>
      <ssd:Connector name="gain" kind="parameter"><ssc:Real/></ssd:Connector>
      <ssd:Connector name="result" kind="output"><ssc:Real/></ssd:Connector>
    </ssd:Connectors>
    {root_params}
    <ssd:Elements>
      <ssd:Component name="a" source="Gain.fmu"/>
      <ssd:System name="sub">
        <ssd:Connectors>
          <ssd:Connector name="in" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="out" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="m"><ssv:Parameters>{kc}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>
          <ssd:ParameterMapping><ssm:ParameterMapping><ssm:MappingEntry source="kc" target="c.k"><ssc:LinearTransformation factor="2"/></ssm:MappingEntry></ssm:ParameterMapping></ssd:ParameterMapping>
        </ssd:ParameterBinding></ssd:ParameterBindings>
        <ssd:Elements>
          <ssd:Component name="b" source="Gain.fmu"/>
          <ssd:Component name="c" source="Gain.fmu"/>
        </ssd:Elements>
        <ssd:Connections>
          <ssd:Connection startConnector="in" endElement="b" endConnector="u"/>
          <ssd:Connection startElement="b" startConnector="y" endConnector="out"/>
          <ssd:Connection startElement="b" startConnector="y" endElement="c" endConnector="u"/>
        </ssd:Connections>
      </ssd:System>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="gain" endElement="a" endConnector="k"/>
      <ssd:Connection startElement="a" startConnector="y" endElement="sub" endConnector="in"><ssc:LinearTransformation factor="2" offset="1"/></ssd:Connection>
      <ssd:Connection startElement="sub" startConnector="out" endConnector="result"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>"#,
            root_params = inline_set(&(real("gain", 3.0) + &real("a.u", 1.5) + &real("sub.b.k", 0.5))),
            kc = real("kc", 2.0),
        ),
    )
    .unwrap();
    let f = run(&flat, &d, &["--step-size", "0.25", "--output", "a.y,b.y,c.y"]);
    let n = run(&nested, &d, &["--step-size", "0.25", "--output", "a.y,sub/b.y,sub/c.y"]);
    // a.y = 4.5; b.u = 2 a.y + 1 = 10, b.y = 5; c.y = 4 b.y = 20 (one step later each).
    assert!(f.lines().last().unwrap() == "1.0,4.5,5.0,20.0", "{f}");
    let mut nl = n.lines();
    assert_eq!(nl.next().unwrap(), "time,a.y,sub/b.y,sub/c.y");
    assert_eq!(
        nl.collect::<Vec<_>>(),
        f.lines().skip(1).collect::<Vec<_>>(),
        "nested:\n{n}\nflat:\n{f}"
    );
    // A name in a system's binding that matches nothing is ignored, as SSP says, with a
    // warning that names it and its line; so is one that names a component's variable
    // its FMU does not have. The run goes on with the FMU's own value there.
    for (name, said) in [
        ("sub.x.k", "the system's parameter \"sub.x.k\" names none of its connectors"),
        ("sub.b.kk", "instance \"sub/b\": parameter \"kk\" names no variable"),
    ] {
        let odd = d.join("odd.ssd");
        std::fs::write(&odd, std::fs::read_to_string(&nested).unwrap().replace("sub.b.k", name))
            .unwrap();
        let out = d.join("odd.csv");
        let (odd, out) = (odd.to_str().unwrap(), out.to_str().unwrap());
        let o = rampsim(&["run", odd, "--step-size", "0.25", "--output-file", out]);
        let err = stderr(&o);
        assert!(o.status.success(), "{err}");
        assert!(err.contains("warning") && err.contains(said) && err.contains("ignored"), "{err}");
    }
}

#[test]
fn enumeration_parameters_are_given_by_item_name_or_value() {
    let d = tmp("enum-ssp");
    std::fs::copy(root().join("target/test-fmu/Enumerations.fmu"), d.join("E.fmu")).unwrap();
    let write = |name: &str, value: &str| {
        let p = d.join(name);
        std::fs::write(
            &p,
            format!(
                r#"{SSD_HEAD}
  <ssd:System name="e"><ssd:Elements><ssd:Component name="e" source="E.fmu">{}</ssd:Component></ssd:Elements></ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>"#,
                inline_set(&format!(r#"<ssv:Parameter name="shape">{value}</ssv:Parameter>{}"#, real("u", 3.0)))
            ),
        )
        .unwrap();
        p
    };
    let by_name = run(
        &write("n.ssd", r#"<ssv:Enumeration value="square"/>"#),
        &d,
        &["--step-size", "0.5", "--output", "e.y,e.region"],
    );
    let by_value = run(
        &write("v.ssd", r#"<ssv:Integer value="2"/>"#),
        &d,
        &["--step-size", "0.5", "--output", "e.y,e.region"],
    );
    assert_eq!(by_name, "time,e.y,e.region\n0.0,18.0,2\n0.5,18.0,2\n1.0,18.0,2\n");
    assert_eq!(by_name, by_value);
    refused(
        &write("x.ssd", r#"<ssv:Enumeration value="cubic"/>"#),
        &["has no item \"cubic\" (its items: linear = 1, square = 2)"],
    );
}

#[test]
fn conflicting_ssp_definitions_are_refused_with_their_lines() {
    let d = tmp("ssp-conflicts");
    let conn = |name: &str, kind: &str, ty: &str| {
        format!(r#"<ssd:Connector name="{name}" kind="{kind}"><ssc:{ty}/></ssd:Connector>"#)
    };
    let b = |connectors: &str| {
        format!(
            r#"<ssd:Component name="b" source="Trivial.fmu"><ssd:Connectors>{connectors}</ssd:Connectors></ssd:Component>"#
        )
    };
    let link = r#"<ssd:Connections><ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/></ssd:Connections>"#;
    // A connection to a connector b does not declare (where b declares its connectors).
    refused(
        &ssd(&d, "undeclared.ssd", &b(&conn("y", "output", "Real")), link),
        &["names connector \"u\" of component \"b\", which it does not declare"],
    );
    // A connector declared twice, of the wrong kind, of the wrong type, or of no variable.
    refused(
        &ssd(
            &d,
            "twice.ssd",
            &b(&(conn("u", "input", "Real") + &conn("u", "input", "Real"))),
            link,
        ),
        &["component \"b\" declares connector \"u\" twice"],
    );
    refused(
        &ssd(&d, "kind.ssd", &b(&conn("u", "output", "Real")), link),
        &["line 6: connector \"u\" of component \"b\" is declared of kind \"output\" but the variable is input"],
    );
    refused(
        &ssd(&d, "type.ssd", &b(&conn("u", "input", "Integer")), link),
        &["connector \"u\" of component \"b\" is declared Integer but the variable is Real"],
    );
    refused(
        &ssd(
            &d,
            "novar.ssd",
            &b(&(conn("u", "input", "Real") + &conn("v", "input", "Real"))),
            link,
        ),
        &["connector \"v\" of component \"b\" names no variable of Trivial"],
    );
    // Declared right, it runs; so does SSP's "inout", which fits an input or an output.
    let ok = ssd(&d, "ok.ssd", &b(&conn("u", "input", "Real")), link);
    let rows = run(&ok, &d, &["--step-size", "0.5"]);
    let inout = ssd(&d, "inout.ssd", &b(&conn("u", "inout", "Real")), link);
    assert_eq!(run(&inout, &d, &["--step-size", "0.5"]), rows);
    // A parameter given twice to one component: the later value counts (SSP), with a
    // warning; a variable recorded twice is refused.
    std::fs::write(
        d.join("p.ssv"),
        r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters>
  <ssv:Parameter name="stopAt"><ssv:Real value="0.5"/></ssv:Parameter>
  <ssv:Parameter name="stopAt"><ssv:Real value="0.7"/></ssv:Parameter>
</ssv:Parameters></ssv:ParameterSet>"#,
    )
    .unwrap();
    let p = ssd(&d, "param2.ssd", "", "");
    let text = std::fs::read_to_string(&p).unwrap().replace(
        r#"<ssd:Component name="a" source="Trivial.fmu"/>"#,
        r#"<ssd:Component name="a" source="Trivial.fmu"><ssd:ParameterBindings><ssd:ParameterBinding source="p.ssv"/></ssd:ParameterBindings></ssd:Component>"#,
    );
    std::fs::write(&p, text).unwrap();
    let o = rampsim(&["run", p.to_str().unwrap(), "--step-size", "0.1", "--quiet"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning") && err.contains("is given parameter \"stopAt\" again"),
        "{err}"
    );
    // The model stops at stopAt: the later value's time, not the earlier one's.
    assert!(err.contains("stopAt = 0.7 reached") && !err.contains("0.5 reached"), "{err}");
    let r = ssd(&d, "rec2.ssd", "", "");
    let text = std::fs::read_to_string(&r).unwrap().replace(
        r#"<ssd:DefaultExperiment startTime="0" stopTime="1"/>"#,
        r#"<ssd:DefaultExperiment startTime="0" stopTime="1"><ssd:Annotations><ssc:Annotation type="org.rampcraft.rampsim"><r:Rampsim xmlns:r="https://github.com/rampcraft/rampsim/ssp-annotation"><r:Record variable="a.y"/><r:Record variable="a.y"/></r:Rampsim></ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment>"#,
    );
    std::fs::write(&r, text).unwrap();
    refused(&r, &["\"a.y\" is recorded twice"]);
}

/// Two trivial FMUs (y = u) whose outputs are summed into a third's input, written as TOML
/// with `sum` tables: `extra` goes into b's instance table.
fn summed_toml(d: &Path, name: &str, extra: &str) -> PathBuf {
    let p = d.join(name);
    std::fs::write(
        &p,
        format!(
            r#"record = ["c.y"]
connections = [{{ from = "a.y", to = "c.u", sum = "s" }}, {{ from = "b.y", to = "c.u", sum = "s", factor = 2.0 }}]
[experiment]
stop = 1.0
step = 0.25
[[instance]]
name = "a"
fmu = "{f}"
start = {{ u = 1.5 }}
[[instance]]
name = "b"
fmu = "{f}"
start = {{ u = -4.0 }}
{extra}
[[instance]]
name = "c"
fmu = "{f}"
"#,
            f = trivial().display()
        ),
    )
    .unwrap();
    p
}

#[test]
fn toml_sums_add_their_terms_and_terms_at_other_rates_are_refused() {
    let d = tmp("sums");
    let rows = run(&summed_toml(&d, "sum.toml", ""), &d, &[]);
    // c.y = a.y + 2 b.y = 1.5 - 8, from initialization on.
    let last: Vec<&str> = rows.lines().skip(1).map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(last, ["-6.5"; 5], "{rows}");
    let o =
        rampsim(&["run", summed_toml(&d, "rates.toml", "step = 0.5").to_str().unwrap(), "--quiet"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("the sum function \"s\" adds b.y and an output of an instance that steps at another rate"),
        "{err}"
    );
}
