//! Tests of the SSP reader and writer.

use super::*;
use crate::spec::StartValue;
use std::path::{Path, PathBuf};

fn folder(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("cosim-ssp-{name}-")).tempdir().expect("tempdir")
}

const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" name="t" version="1.0">"#;

#[test]
fn a_system_reads_into_instances_connections_and_start_values() {
    let d = folder("read");
    let ssd = d.path().join("s.ssd");
    let body = format!(
        r#"{HEAD}
  <ssd:System name="t">
<ssd:Elements>
  <ssd:Component name="plant" source="fmus/Plant.fmu">
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
      <ssv:Parameter name="k"><ssv:Real value="2.5"/></ssv:Parameter>
      <ssv:Parameter name="n"><ssv:Integer value="3"/></ssv:Parameter>
    </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
  </ssd:Component>
  <ssd:Component name="ctrl" source="fmus/Ctrl.fmu"/>
</ssd:Elements>
<ssd:Connections>
  <ssd:Connection startElement="plant" startConnector="y" endElement="ctrl" endConnector="u"/>
</ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="10"/>
</ssd:SystemStructureDescription>
"#
    );
    std::fs::write(&ssd, body).expect("write");
    let l = read_ssd(&ssd).expect("read");
    assert_eq!(l.fmus, [d.path().join("fmus/Plant.fmu"), d.path().join("fmus/Ctrl.fmu")]);
    let names: Vec<&str> = l.spec.instances.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names, ["plant", "ctrl"]);
    assert_eq!((l.spec.instances[0].fmu, l.spec.instances[1].fmu), (0, 1));
    assert!(
        matches!(l.spec.instances[0].start.as_slice(), [(k, StartValue::Real(x)), (n, StartValue::Int(3))] if k == "k" && *x == 2.5 && n == "n")
    );
    let c = &l.spec.connections[0];
    assert_eq!(
        (c.from.clone(), c.to.clone(), c.factor, c.offset),
        (("plant".into(), "y".into()), ("ctrl".into(), "u".into()), 1.0, 0.0)
    );
    assert_eq!(l.stop, Some(10.0));
}

#[test]
fn refusals_name_the_file_and_the_line() {
    let d = folder("refuse");
    let ssd = d.path().join("s.ssd");
    let body = format!(
        "{HEAD}\n  <ssd:System name=\"t\">\n    <ssd:Elements>\n      <ssd:Component name=\"a\" source=\"http://host/a.fmu\"/>\n    </ssd:Elements>\n  </ssd:System>\n</ssd:SystemStructureDescription>\n"
    );
    std::fs::write(&ssd, body).expect("write");
    let e = read_ssd(&ssd).err().expect("a URI source is refused").to_string();
    assert!(e.contains(&ssd.display().to_string()) && e.contains("http://host/a.fmu"), "{e}");
    std::fs::write(&ssd, "<ssd:SystemStructureDescription").expect("write");
    let e = read_ssd(&ssd).err().expect("not XML").to_string();
    assert!(e.contains("s.ssd"), "{e}");
}

#[test]
fn file_values_resolve_against_their_file_and_stay_in_an_archive() {
    let base = Path::new("/data/study");
    assert_eq!(resolve_file_value("db.json", base, None).expect("plain"), "/data/study/db.json");
    assert_eq!(
        resolve_file_value("file:db.json", base, None).expect("file:"),
        "/data/study/db.json"
    );
    assert_eq!(resolve_file_value("", base, None).expect("empty"), "");
    assert!(resolve_file_value("https://x/db.json", base, None)
        .unwrap_err()
        .contains("only paths"));
    let jail = Path::new("/tmp/unpacked");
    assert_eq!(
        resolve_file_value("resources/db.json", jail, Some(jail)).expect("inside"),
        "/tmp/unpacked/resources/db.json"
    );
    assert!(resolve_file_value("../../etc/passwd", jail, Some(jail))
        .unwrap_err()
        .contains("points outside the archive"));
}

#[test]
fn numbers_are_written_so_that_they_read_back_exactly() {
    for x in [0.1, 1.0 / 3.0, 1e-300, -2.5e17, 5e-324] {
        assert_eq!(num(x).parse::<f64>().expect("a number"), x, "{}", num(x));
    }
}

/// A system file of `elements` and `connections` inside the root system, whose own
/// connectors and bindings are `system`.
fn system_file(d: &tempfile::TempDir, system: &str, elements: &str, connections: &str) -> PathBuf {
    let ssd = d.path().join("s.ssd");
    let body = format!(
        r#"{HEAD}
  <ssd:System name="t">
    {system}
    <ssd:Elements>
{elements}
    </ssd:Elements>
    <ssd:Connections>
{connections}
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"#
    )
    .replace(
        "<ssd:SystemStructureDescription ",
        r#"<ssd:SystemStructureDescription xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" "#,
    );
    std::fs::write(&ssd, body).expect("write");
    ssd
}

/// A component with declared connectors `(name, kind)` of type Real.
fn component(name: &str, connectors: &[(&str, &str)]) -> String {
    let c: String = connectors
        .iter()
        .map(|(n, k)| {
            format!(r#"<ssd:Connector name="{n}" kind="{k}"><ssc:Real/></ssd:Connector>"#)
        })
        .collect();
    format!(
        r#"      <ssd:Component name="{name}" source="{name}.fmu"><ssd:Connectors>{c}</ssd:Connectors></ssd:Component>"#
    )
}

fn real_start(l: &Loaded, inst: &str, var: &str) -> Vec<f64> {
    let i = l.spec.instances.iter().find(|i| i.name == inst).expect("instance");
    i.start
        .iter()
        .filter(|(n, _)| n == var)
        .map(|(_, v)| match v {
            StartValue::Real(x) => *x,
            other => panic!("{other:?}"),
        })
        .collect()
}

const SET: &str = r#"<ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
          <ssv:Parameter name="L"><ssv:Real value="3"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>"#;

#[test]
fn one_mapped_parameter_feeds_every_target_its_entries_name() {
    let d = folder("map-many");
    let bindings = format!(
        r#"<ssd:ParameterBindings><ssd:ParameterBinding>{SET}
        <ssd:ParameterMapping><ssm:ParameterMapping version="1.0">
          <ssm:MappingEntry source="L" target="pipeA.L"/>
          <ssm:MappingEntry source="L" target="pipeB.L"><ssc:LinearTransformation factor="2" offset="1"/></ssm:MappingEntry>
          <ssm:MappingEntry source="nothing" target="pipeB.x"/>
        </ssm:ParameterMapping></ssd:ParameterMapping>
      </ssd:ParameterBinding></ssd:ParameterBindings>"#
    );
    let elements =
        [component("pipeA", &[("L", "parameter")]), component("pipeB", &[("L", "parameter")])]
            .join("\n");
    let l = read_ssd(&system_file(&d, &bindings, &elements, "")).expect("read");
    assert_eq!(real_start(&l, "pipeA", "L"), [3.0]);
    assert_eq!(real_start(&l, "pipeB", "L"), [7.0]);
    // The entry whose source is in no set maps nothing, and says so.
    assert!(
        l.warnings.iter().any(|w| w.contains("\"nothing\"") && w.contains("ignored")),
        "{:?}",
        l.warnings
    );
}

#[test]
fn a_name_the_set_gives_twice_is_mapped_from_its_later_value_and_only_by_its_targets() {
    let d = folder("map-twice");
    let bindings = r#"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
          <ssv:Parameter name="L"><ssv:Real value="3"/></ssv:Parameter>
          <ssv:Parameter name="L"><ssv:Real value="5"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>
        <ssd:ParameterMapping><ssm:ParameterMapping version="1.0">
          <ssm:MappingEntry source="L" target="pipeA.L"/>
        </ssm:ParameterMapping></ssd:ParameterMapping>
      </ssd:ParameterBinding></ssd:ParameterBindings>"#;
    let elements = component("pipeA", &[("L", "parameter")]);
    let l = read_ssd(&system_file(&d, bindings, &elements, "")).expect("read");
    assert_eq!(real_start(&l, "pipeA", "L"), [5.0]);
    // The unmapped name "L" is not also bound to the system as itself.
    assert!(l.warnings.iter().all(|w| !w.contains("\"L\"")), "{:?}", l.warnings);
}

#[test]
fn a_connection_written_from_input_to_output_runs_from_the_output() {
    let d = folder("reversed");
    let elements =
        [component("a", &[("y", "output")]), component("b", &[("u", "input")])].join("\n");
    let conn = r#"      <ssd:Connection startElement="b" startConnector="u" endElement="a" endConnector="y">
        <ssc:LinearTransformation factor="2" offset="0.5"/>
      </ssd:Connection>"#;
    let l = read_ssd(&system_file(&d, "", &elements, conn)).expect("read");
    let c = &l.spec.connections[0];
    assert_eq!(
        (c.from.clone(), c.to.clone(), c.factor, c.offset),
        (("a".into(), "y".into()), ("b".into(), "u".into()), 2.0, 0.5)
    );
    // Two inputs, or two outputs, cannot be joined: the message names both ends.
    let both = r#"      <ssd:Connection startElement="b" startConnector="u" endElement="b2" endConnector="u"/>"#;
    let elements =
        [component("b", &[("u", "input")]), component("b2", &[("u", "input")])].join("\n");
    let e = read_ssd(&system_file(&d, "", &elements, both)).err().expect("refused").to_string();
    assert!(
        e.contains("both ends of the connection are inputs")
            && e.contains("\"b2\"")
            && e.contains("line "),
        "{e}"
    );
}

#[test]
fn a_system_input_feeds_a_component_whichever_end_is_written_first() {
    let d = folder("system-input");
    let system = r#"<ssd:Connectors><ssd:Connector name="x" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
    <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
      <ssv:Parameter name="x"><ssv:Real value="4"/></ssv:Parameter>
    </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"#;
    let elements = component("a", &[("u", "input")]);
    // Written from the component's input to the system's connector, with an empty
    // endElement (the same as none: the system's own connector).
    let conn = r#"      <ssd:Connection startElement="a" startConnector="u" endElement="" endConnector="x"/>"#;
    let l = read_ssd(&system_file(&d, system, &elements, conn)).expect("read");
    assert_eq!(real_start(&l, "a", "u"), [4.0]);
    assert!(l.spec.connections.is_empty());
    // Inside a nested system, a component that declares no connectors feeds the
    // system's output, written output-connector first: the system's kind alone says
    // which way the value flows, and c outside reads b's output through it.
    let elements = r#"      <ssd:System name="sub">
        <ssd:Connectors><ssd:Connector name="out" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors>
        <ssd:Elements><ssd:Component name="b" source="b.fmu"/></ssd:Elements>
        <ssd:Connections><ssd:Connection startConnector="out" endElement="b" endConnector="y"/></ssd:Connections>
      </ssd:System>
      <ssd:Component name="c" source="c.fmu"/>"#;
    let conn = r#"      <ssd:Connection startElement="sub" startConnector="out" endElement="c" endConnector="u"/>"#;
    let l = read_ssd(&system_file(&d, "", elements, conn)).expect("read");
    let c = &l.spec.connections[0];
    assert_eq!(
        (c.from.clone(), c.to.clone()),
        (("sub/b".into(), "y".into()), ("c".into(), "u".into()))
    );
}

#[test]
fn a_later_binding_counts_and_a_name_that_matches_nothing_is_ignored_with_a_warning() {
    let d = folder("bindings");
    let set = |v: &str| {
        format!(
            r#"<ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
          <ssv:Parameter name="k"><ssv:Real value="{v}"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"#
        )
    };
    let elements = format!(
        r#"      <ssd:Component name="a" source="a.fmu"><ssd:ParameterBindings>{}{}</ssd:ParameterBindings></ssd:Component>"#,
        set("1"),
        set("2")
    );
    let system = r#"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
      <ssv:Parameter name="nobody.k"><ssv:Real value="9"/></ssv:Parameter>
    </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"#;
    let l = read_ssd(&system_file(&d, system, &elements, "")).expect("read");
    assert_eq!(real_start(&l, "a", "k"), [2.0]);
    assert_eq!(l.warnings.len(), 2, "{:?}", l.warnings);
    assert!(l.warnings[0].contains("again") && l.warnings[0].contains("later value counts"));
    assert!(l.warnings[1].contains("\"nobody.k\"") && l.warnings[1].contains("ignored"));
    assert!(l.ignore_unknown_starts, "names the FMU lacks are dropped when it is loaded");
}

#[test]
fn a_system_connector_bound_twice_takes_the_later_value_and_an_undeclared_one_is_refused() {
    let d = folder("system-bound");
    let bind = |v: &str| {
        format!(
            r#"<ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
      <ssv:Parameter name="x"><ssv:Real value="{v}"/></ssv:Parameter>
    </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"#
        )
    };
    let system = format!(
        r#"<ssd:Connectors><ssd:Connector name="x" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
    <ssd:ParameterBindings>{}{}</ssd:ParameterBindings>"#,
        bind("1"),
        bind("2")
    );
    let elements = component("a", &[("u", "input")]);
    let conn = r#"      <ssd:Connection startConnector="x" endElement="a" endConnector="u"/>"#;
    let l = read_ssd(&system_file(&d, &system, &elements, conn)).expect("read");
    assert_eq!(real_start(&l, "a", "u"), [2.0]);
    assert!(
        l.warnings.iter().any(|w| w.contains("bound again") && w.contains("later value counts")),
        "{:?}",
        l.warnings
    );
    // A connector the system does not declare carries nothing: refused, with the line.
    let typo = r#"      <ssd:Connection startElement="a" startConnector="u" endConnector="typo"/>"#;
    let e =
        read_ssd(&system_file(&d, &system, &elements, typo)).err().expect("refused").to_string();
    assert!(
        e.contains("the system's connector \"typo\", which it does not declare")
            && e.contains("line "),
        "{e}"
    );
}

#[test]
fn an_empty_binding_source_is_inline_and_a_source_inside_the_component_is_refused() {
    let d = folder("binding-source");
    let binding = |attrs: &str| {
        format!(
            r#"      <ssd:Component name="a" source="a.fmu"><ssd:ParameterBindings><ssd:ParameterBinding{attrs}><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
          <ssv:Parameter name="k"><ssv:Real value="3"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>"#
        )
    };
    let l = read_ssd(&system_file(&d, "", &binding(r#" source="""#), "")).expect("read");
    assert_eq!(real_start(&l, "a", "k"), [3.0]);
    let e =
        read_ssd(&system_file(&d, "", &binding(r#" source="p.ssv" sourceBase="component""#), ""))
            .err()
            .expect("refused")
            .to_string();
    assert!(e.contains("sourceBase=\"component\"") && e.contains("line "), "{e}");
}
