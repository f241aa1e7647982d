//! The units a variable may name: their SI base-unit exponents for the `<BaseUnit>` of
//! either version's model description.

/// SI base-unit exponents (kg, m, s, rad) of every unit a variable may name.
/// A unit missing here is a programming error caught by the layer's tests.
pub const UNITS: &[(&str, [i32; 4])] = &[
    ("m", [0, 1, 0, 0]),
    ("m2", [0, 2, 0, 0]),
    ("m3", [0, 3, 0, 0]),
    ("s", [0, 0, 1, 0]),
    ("kg", [1, 0, 0, 0]),
    ("kg/m", [1, -1, 0, 0]),
    ("kg/m3", [1, -3, 0, 0]),
    ("kg.m2", [1, 2, 0, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("N", [1, 1, -2, 0]),
    ("N/m", [1, 0, -2, 0]),
    ("N.s/m", [1, 0, -1, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("N.m/rad", [1, 2, -2, -1]),
    ("N.m.s/rad", [1, 2, -1, -1]),
    ("J", [1, 2, -2, 0]),
    ("1/s", [0, 0, -1, 0]),
    ("m2.s", [0, 2, 1, 0]),
    // Quadratic damping: force per (m/s)², moment per (rad/s)²; a lift slope per radian.
    ("N.s2/m2", [1, -1, 0, 0]),
    ("N.m.s2/rad2", [1, 2, 0, -2]),
    ("1/rad", [0, 0, 0, -1]),
];

/// Degrees per radian: the factor of the display units `deg` and `deg/s`.
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// The SI base-unit exponents (kg, m, s, rad) of a unit this writer knows, for its `<BaseUnit>`.
pub fn unit_exponents(unit: &str) -> Option<[i32; 4]> {
    UNITS.iter().find(|(n, _)| *n == unit).map(|(_, e)| *e)
}

/// A unit as either version's `<UnitDefinitions>` declares it: its SI base units (none
/// for a unit without exponents or outside the catalogue) and, for an angle or an angular
/// rate, degrees as its display unit.
pub fn schema_unit(name: &str) -> fmi_schema::Unit {
    let e = unit_exponents(name).unwrap_or([0; 4]);
    // kg, m, s and rad in the schema's order of eight (kg m s A K mol cd rad).
    let exponents = [e[0], e[1], e[2], 0, 0, 0, 0, e[3]];
    let display = match name {
        "rad" => Some("deg"),
        "rad/s" => Some("deg/s"),
        _ => None,
    };
    fmi_schema::Unit {
        name: name.to_string(),
        base_unit: (exponents != [0; 8])
            .then_some(fmi_schema::BaseUnit { exponents, ..Default::default() }),
        display_units: display
            .map(|d| fmi_schema::DisplayUnit {
                name: d.into(),
                factor: Some(DEG_PER_RAD),
                offset: None,
            })
            .into_iter()
            .collect(),
    }
}
