//! Units on the way in and out: start values and input-file columns in display units,
//! output columns converted and named by their units, and input values out of range
//! named by their row.

#![allow(clippy::unwrap_used)]

use std::path::Path;
mod common;
use common::{fmu, rampsim, text, tmp};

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
