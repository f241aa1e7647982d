//! rampsim with FMUs that behave as other exporters' FMUs do (tests/fmus, built by
//! `cargo xtask fmus`): memory callbacks, the calling order, dotted model names, clear
//! messages on missing binaries and non-finite outputs, Enumerations.

#![allow(clippy::unwrap_used)]

use std::io::Write;
mod common;
use common::{fmu, rampsim, text, tmp};

fn simulate(name: &str, extra: &[&str]) -> (std::process::Output, String) {
    let d = tmp(&format!("exp-{name}"));
    let csv = d.join("out.csv");
    let f = fmu(name);
    let mut args =
        vec!["simulate", f.to_str().unwrap(), "--output-file", csv.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let o = rampsim(&args);
    let t = std::fs::read_to_string(&csv).unwrap_or_default();
    (o, t)
}

/// The column `col` of a CSV text as numbers.
fn column(csv: &str, col: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == col)
        .unwrap_or_else(|| panic!("no column {col} in {header:?}"));
    lines.map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect()
}

#[test]
fn an_fmu_that_needs_the_memory_callbacks_runs() {
    // It refuses to instantiate ("Missing callback function") without allocateMemory and
    // freeMemory, as OpenModelica's FMUs do; before, rampsim passed NULL.
    let (o, csv) = simulate("MemoryCallbacks", &["--start-value", "u=1.5"]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(column(&csv, "y").iter().all(|y| *y == 3.0), "{csv}");
}

#[test]
fn start_values_are_set_after_setup_experiment_and_again_in_initialization_mode() {
    // This FMU sets its parameters to 0 in fmi2SetupExperiment: set before it, k = 69 was lost.
    let (o, csv) = simulate("ResetInSetup", &["--start-value", "k=69", "--start-value", "u=1.5"]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(column(&csv, "y").iter().all(|y| *y == 69.0 * 1.5), "{csv}");
    // The order of the calls, from the FMU's own log of them.
    let f = fmu("ResetInSetup");
    let o = rampsim(&[
        "simulate",
        f.to_str().unwrap(),
        "--start-value",
        "k=69",
        "--stop-time",
        "0.2",
        "--output-interval",
        "0.1",
        "--debug-logging",
    ]);
    let err = text(&o).1;
    let calls: Vec<&str> = err.lines().filter_map(|l| l.split("logCalls: ").nth(1)).collect();
    assert_eq!(
        calls,
        [
            "fmi2Instantiate",
            "fmi2SetupExperiment(toleranceDefined = 0, tolerance = 0)",
            "fmi2SetReal 2 = 69",
            "fmi2EnterInitializationMode",
            "fmi2SetReal 2 = 69",
            "fmi2ExitInitializationMode",
            "fmi2DoStep 0 0.10000000000000001",
            "fmi2DoStep 0.10000000000000001 0.10000000000000001",
        ],
        "{err}"
    );
}

#[test]
fn a_dotted_model_name_runs_and_a_dotted_instance_name_is_told_how_to_name_it() {
    let (o, csv) = simulate("Modelica_Blocks_Math_Gain", &["--start-value", "u=2"]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(column(&csv, "y").iter().all(|y| *y == 4.0), "{csv}");
    let d = tmp("dotted-instance");
    let sys = d.join("s.toml");
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 1.0\nstep = 0.1\n[[instance]]\nname = \"Modelica.Blocks.Math.Gain\"\nfmu = \"{}\"\n",
            fmu("Modelica_Blocks_Math_Gain").display()
        ),
    )
    .unwrap();
    let o = rampsim(&["run", sys.to_str().unwrap(), "--quiet"]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("instance name \"Modelica.Blocks.Math.Gain\" contains a dot")
            && err.contains("name it \"Modelica_Blocks_Math_Gain\""),
        "{err}"
    );
}

#[test]
fn a_missing_binary_lists_only_folders_that_hold_a_library() {
    let d = tmp("bins");
    let path = d.join("NoLinux.fmu");
    {
        let md = std::fs::read(fmu("Modelica_Blocks_Math_Gain")).unwrap();
        let mut src = zip::ZipArchive::new(std::io::Cursor::new(md)).unwrap();
        let mut xml = String::new();
        std::io::Read::read_to_string(&mut src.by_name("modelDescription.xml").unwrap(), &mut xml)
            .unwrap();
        let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let o = zip::write::SimpleFileOptions::default();
        z.start_file("modelDescription.xml", o).unwrap();
        z.write_all(xml.as_bytes()).unwrap();
        z.add_directory("binaries/linux64/", o).unwrap();
        z.add_directory("binaries/linux32/", o).unwrap();
        z.start_file("binaries/win64/Modelica_Blocks_Math_Gain.dll", o).unwrap();
        z.write_all(b"MZ").unwrap();
        z.finish().unwrap();
    }
    let o = rampsim(&["simulate", path.to_str().unwrap()]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("the archive has libraries for: win64 (binaries/linux32/, binaries/linux64/ hold no library)"), "{err}");
}

#[test]
fn a_non_finite_output_stops_the_run_naming_it_and_keeps_the_rows() {
    let (o, csv) = simulate("NanOutput", &["--start-value", "u=1", "--output-interval", "0.1"]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("instance \"NanOutput\": y is NaN at t = 0.5"), "{err}");
    assert_eq!(column(&csv, "t"), [0.0, 0.1, 0.2, 0.30000000000000004, 0.4], "{csv}");
    let (o, csv) = simulate(
        "NanOutput",
        &["--start-value", "u=1", "--output-interval", "0.1", "--allow-nonfinite"],
    );
    let err = text(&o).1;
    assert!(o.status.success(), "{err}");
    assert_eq!(
        err.matches("warning: instance \"NanOutput\": y is NaN at t = 0.5").count(),
        1,
        "{err}"
    );
    let y = column(&csv, "y");
    assert_eq!(y.len(), 11);
    assert!(y[..5].iter().all(|v| *v == 2.0) && y[5..].iter().all(|v| v.is_nan()), "{csv}");
}

#[test]
fn enumerations_are_integers_by_value() {
    let (o, csv) = simulate("Enumerations", &["--start-value", "shape=2", "--start-value", "u=3"]);
    assert!(o.status.success(), "{}", text(&o).1);
    assert!(column(&csv, "y").iter().all(|y| *y == 18.0), "{csv}");
    assert!(column(&csv, "region").iter().all(|r| *r == 2.0), "{csv}");
    let o = rampsim(&["info", fmu("Enumerations").to_str().unwrap()]);
    let out = text(&o).0;
    assert!(out.contains("1 = linear, 2 = square"), "{out}");
}

#[test]
fn fmi3_co_simulation_runs_alone_and_beside_fmi2() {
    // Every scalar type through a start value; y = k u, i8_out wraps at 127.
    let (o, csv) = simulate(
        "Fmi3Types",
        &[
            "--start-value",
            "u=1.5",
            "--start-value",
            "k=3",
            "--start-value",
            "i8_in=127",
            "--start-value",
            "u64_in=9007199254740993",
        ],
    );
    let err = text(&o).1;
    assert!(
        !o.status.success() && err.contains("beyond 2^53"),
        "a UInt64 past 2^53 is refused, not rounded: {err}"
    );
    let (o, csv2) = simulate(
        "Fmi3Types",
        &[
            "--start-value",
            "u=1.5",
            "--start-value",
            "k=3",
            "--start-value",
            "i8_in=127",
            "--start-value",
            "u64_in=41",
            "--start-value",
            "label=sea",
        ],
    );
    assert!(o.status.success(), "{}", text(&o).1);
    let last = csv2.lines().last().unwrap();
    assert_eq!(
        csv2.lines().next().unwrap(),
        "time,y,x,f32_out,i8_out,u16_out,i32_out,i64_out,u64_out,b_out,label_out,counter"
    );
    assert_eq!(last, "1.0,4.5,1.4999999999999998,0.0,-128,0,0,1,42,1,\"sea\",10", "{csv}");
    // Out of a type's range (checked before instantiation), or an array: refused by name.
    let (o, _) = simulate("Fmi3Types", &["--start-value", "i8_in=300"]);
    assert!(
        text(&o).1.contains(
            "start value: \"Fmi3Types.i8_in\" = 300 is outside the range of Int8 (-128 to 127)"
        ),
        "{}",
        text(&o).1
    );
    let (o, _) = simulate("Fmi3Types", &["--output", "vec"]);
    assert!(text(&o).1.contains("\"Fmi3Types.vec\" is an array (1 dimension)"), "{}", text(&o).1);
    // A system of an FMI 3.0 and an FMI 2.0 FMU in a ring: gain.u = f3.y = k u,
    // f3.f32_in = gain.y = 2 gain.u.
    let d = tmp("mixed");
    let sys = d.join("mixed.toml");
    std::fs::write(
        &sys,
        format!(
            r#"record = ["f3.y", "gain.y", "f3.f32_out", "f3.counter"]
connections = ["f3.y -> gain.u", "gain.y -> f3.f32_in"]
[experiment]
stop = 0.3
step = 0.1
[[instance]]
name = "f3"
fmu = "{}"
start = {{ "u" = 0.25, "k" = 4.0 }}
[[instance]]
name = "gain"
fmu = "{}"
"#,
            fmu("Fmi3Types").display(),
            fmu("Modelica_Blocks_Math_Gain").display()
        ),
    )
    .unwrap();
    let out = d.join("mixed.csv");
    let o =
        rampsim(&["run", sys.to_str().unwrap(), "--output-file", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", text(&o).1);
    let rows = std::fs::read_to_string(&out).unwrap();
    // The FMI 3.0 FMU computes its outputs on leaving initialization mode, so gain.u is
    // still 0 at t = 0; Jacobi exchange then carries f3.y = 1 into gain (gain.y = 2 after
    // the first step) and gain.y into f3 a step later (f32_out = 2 f32_in = 4).
    assert_eq!(
        rows,
        "time,f3.y,gain.y,f3.f32_out,f3.counter\n0.0,1.0,0.0,0.0,0\n0.1,1.0,2.0,0.0,1\n0.2,1.0,2.0,4.0,2\n0.30000000000000004,1.0,2.0,4.0,3\n"
    );
}
