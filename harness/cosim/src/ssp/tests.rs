//! Tests of the SSP reader and writer.

use super::*;
use crate::spec::StartValue;
use std::path::Path;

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
