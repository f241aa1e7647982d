//! modelDescription.xml: the one model-description type of `fmi-schema`, read from an FMU
//! of FMI 2.0 or FMI 3.0 (one parse of the text either way).

pub use fmi_schema::*;

/// Reads an FMI 2.0 or FMI 3.0 model description; for FMI 3.0 also the exact type of
/// each variable (see `md3`).
pub fn parse_any(text: &str) -> crate::Result<(ModelDescription, Option<crate::fmi3::TypeMap>)> {
    let doc = fmi_schema::document(text)?;
    match fmi_schema::fmi_version(&doc) {
        Some(v) if v.split('.').next() == Some("3") => {
            crate::md3::from_document(&doc).map(|(md, t)| (md, Some(t)))
        }
        Some("2.0") | None => Ok((ModelDescription::from_document(&doc)?, None)),
        Some(v) => {
            let which = match v.split('.').next() {
                Some("1") => format!("an FMI 1.0 FMU (fmiVersion \"{v}\")"),
                _ => format!("an FMU of fmiVersion \"{v}\""),
            };
            let line = doc.text_pos_at(doc.root_element().range().start).row as usize;
            Err(crate::Error::ModelDescription {
                line: Some(line),
                msg: format!(
                    "this is {which}; rampsim runs FMI 2.0 and FMI 3.0 Co-Simulation FMUs"
                ),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn either_version_is_read_and_another_is_named() {
        let two = include_str!("../../../modelDescription/ExtremumSeeking.xml");
        let (md, types) = super::parse_any(two).expect("FMI 2.0");
        assert!(types.is_none() && md.fmi_version == "2.0");
        let one = two.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"", 1);
        let e = super::parse_any(&one).unwrap_err().to_string();
        assert!(
            e.contains(
                "this is an FMI 1.0 FMU (fmiVersion \"1.0\"); rampsim runs FMI 2.0 and FMI 3.0"
            ) && e.contains("line 2"),
            "{e}"
        );
    }
}
