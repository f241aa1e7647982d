//! modelDescription.xml: the one model-description type of `fmi-schema`, read from an FMU
//! of FMI 1.0, 2.0 or 3.0 (one parse of the text either way).

pub use fmi_schema::*;

/// Reads an FMI 1.0, 2.0 or 3.0 model description; for FMI 3.0 also the exact type of
/// each variable (see `md3`).
pub fn parse_any(text: &str) -> crate::Result<(ModelDescription, Option<crate::fmi3::TypeMap>)> {
    let read = parse_version(text)?;
    if let Some(msg) = undefined_unit(&read.0) {
        return Err(crate::Error::ModelDescription { line: None, msg });
    }
    Ok(read)
}

/// A unit or display unit a Real variable names that `<UnitDefinitions>` does not define
/// (fmpy's `validate_fmu` refuses such a description too): what the message says.
fn undefined_unit(md: &ModelDescription) -> Option<String> {
    let units = md.unit_definitions.as_ref().map_or(&[][..], |u| u.units.as_slice());
    for v in &md.model_variables.variables {
        let Some(r) = &v.real else { continue };
        let Some(name) = &r.unit else { continue };
        let Some(unit) = units.iter().find(|u| u.name == *name) else {
            return Some(format!(
                "variable \"{}\" has the unit \"{name}\", which <UnitDefinitions> does not define",
                v.name
            ));
        };
        if let Some(d) = &r.display_unit {
            if !unit.display_units.iter().any(|x| x.name == *d) {
                return Some(format!(
                    "variable \"{}\" has the display unit \"{d}\", which unit \"{name}\" does not define in <UnitDefinitions>",
                    v.name
                ));
            }
        }
    }
    None
}

fn parse_version(text: &str) -> crate::Result<(ModelDescription, Option<crate::fmi3::TypeMap>)> {
    let doc = fmi_schema::document(text)?;
    match fmi_schema::fmi_version(&doc) {
        Some(v) if v.split('.').next() == Some("3") => {
            crate::md3::from_document(&doc).map(|(md, t)| (md, Some(t)))
        }
        Some(v) if v.split('.').next() == Some("1") => {
            Ok((fmi_schema::fmi1::from_document(&doc)?, None))
        }
        Some("2.0") | None => Ok((ModelDescription::from_document(&doc)?, None)),
        Some(v) => {
            let line = doc.text_pos_at(doc.root_element().range().start).row as usize;
            Err(crate::Error::ModelDescription {
                line: Some(line),
                msg: format!(
                    "this is an FMU of fmiVersion \"{v}\"; rampsim runs FMI 1.0, 2.0 and 3.0 Co-Simulation FMUs"
                ),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_unit_or_display_unit_that_is_not_defined_is_refused() {
        let two = include_str!("../../../modelDescription/ExtremumSeeking.xml");
        assert!(two.contains(r#"unit="m""#));
        let odd = two.replacen(r#"unit="m""#, r#"unit="furlong""#, 1);
        let e = super::parse_any(&odd).unwrap_err().to_string();
        assert!(e.contains("the unit \"furlong\", which <UnitDefinitions> does not define"), "{e}");
        let (md, _) = super::parse_any(two).expect("defined");
        let d = md
            .model_variables
            .variables
            .iter()
            .find_map(|v| v.real.as_ref().and_then(|r| r.display_unit.clone()))
            .expect("a variable with a display unit");
        let odd = two.replace(&format!(r#"displayUnit="{d}""#), r#"displayUnit="furlong""#);
        let e = super::parse_any(&odd).unwrap_err().to_string();
        assert!(e.contains("the display unit \"furlong\""), "{e}");
    }

    #[test]
    fn either_version_is_read_and_another_is_named() {
        let two = include_str!("../../../modelDescription/ExtremumSeeking.xml");
        let (md, types) = super::parse_any(two).expect("FMI 2.0");
        assert!(types.is_none() && md.fmi_version == "2.0");
        // fmiVersion 1.0 goes to the FMI 1.0 reader, which wants its root's modelIdentifier.
        let one = two.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"", 1);
        let e = super::parse_any(&one).unwrap_err().to_string();
        assert!(e.contains("<fmiModelDescription> has no modelIdentifier attribute"), "{e}");
        let four = two.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"4.0\"", 1);
        let e = super::parse_any(&four).unwrap_err().to_string();
        assert!(
            e.contains("this is an FMU of fmiVersion \"4.0\"; rampsim runs FMI 1.0, 2.0 and 3.0")
                && e.contains("line 2"),
            "{e}"
        );
    }
}
