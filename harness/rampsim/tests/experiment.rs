//! What an FMU's own description asks of the master: the DefaultExperiment's tolerance
//! passed to fmi2SetupExperiment (as fmpy passes it, overridable with
//! `--relative-tolerance`), and, for an FMU that cannot vary its communication step, no
//! short last step: the run stops at its last full step and says so.
//! With the gain test FMU of tests/fmus/exporter2.c, repacked with an edited description.

#![allow(clippy::unwrap_used)]

mod common;
use common::{repacked, stderr, tmp};

fn gain_with(d: &std::path::Path, name: &str, edit: impl Fn(&str) -> String) -> String {
    let p = d.join(name);
    repacked("Modelica_Blocks_Math_Gain", &p, edit);
    p.to_string_lossy().into_owned()
}

fn simulate(args: &[&str]) -> (std::process::Output, String) {
    let o = common::rampsim(&[&["simulate"], args].concat());
    let e = stderr(&o);
    (o, e)
}

#[test]
fn the_default_experiments_tolerance_reaches_the_fmu_unless_another_is_given() {
    let d = tmp("tolerance");
    let with = gain_with(&d, "with.fmu", |md| {
        md.replace(r#"<DefaultExperiment "#, r#"<DefaultExperiment tolerance="1e-07" "#)
    });
    let without = gain_with(&d, "without.fmu", |md| md.to_string());
    let (o, e) = simulate(&[&with, "--debug-logging", "--quiet"]);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("toleranceDefined = 1, tolerance = 1e-07"), "{e}");
    let (o, e) = simulate(&[&with, "--debug-logging", "--quiet", "--relative-tolerance", "1e-5"]);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("toleranceDefined = 1, tolerance = 1e-05"), "{e}");
    let (o, e) = simulate(&[&without, "--debug-logging", "--quiet"]);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("toleranceDefined = 0"), "{e}");
    for bad in ["0", "-0.001", "1", "nan"] {
        let (o, e) = simulate(&[&with, "--quiet", "--relative-tolerance", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {e}");
        assert!(e.contains("--relative-tolerance"), "{bad}: {e}");
    }
}

#[test]
fn an_fmu_that_cannot_vary_its_step_stops_at_the_last_full_step() {
    let d = tmp("fixed-step");
    let fixed = gain_with(&d, "fixed.fmu", |md| {
        let md = md.replace(
            r#"canHandleVariableCommunicationStepSize="true""#,
            r#"canHandleVariableCommunicationStepSize="false""#,
        );
        assert!(md.contains(r#"canHandleVariableCommunicationStepSize="false""#));
        md
    });
    // 1 s in steps of 0.3 s: three full steps, to t = 0.9; no step of 0.1 s.
    let out = d.join("fixed.csv");
    let out = out.to_str().unwrap();
    let args = [&fixed, "--stop-time", "1", "--output-interval", "0.3", "--output-file", out];
    let (o, e) = simulate(&args);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("cannot vary its communication step") && e.contains("t = 0.9"), "{e}");
    let rows: Vec<String> =
        std::fs::read_to_string(out).unwrap().lines().map(String::from).collect();
    let times: Vec<&str> = rows[1..].iter().map(|r| r.split(',').next().unwrap()).collect();
    assert_eq!(times.len(), 4, "{rows:?}");
    let last: f64 = times.last().unwrap().parse().unwrap();
    assert!((last - 0.9).abs() < 1e-12, "{rows:?}");
    // Where the steps fit, nothing is said.
    let (o, e) = simulate(&[&fixed, "--stop-time", "1.2", "--output-interval", "0.3", "--quiet"]);
    assert!(o.status.success() && !e.contains("cannot vary"), "{e}");
    // A run shorter than one step cannot be made of full steps.
    let (o, e) = simulate(&[&fixed, "--stop-time", "0.2", "--output-interval", "0.3"]);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("shorter than one step"), "{e}");
    // Two such instances with steps of their own, 2 and 3 base steps of 1 s: the run ends
    // at a whole step of both, 6 s (of 9.5), not at 8 s where the slower would be cut.
    let sys = d.join("two-fixed.toml");
    std::fs::write(
        &sys,
        format!(
            "[experiment]\nstop = 9.5\nstep = 1.0\n[[instance]]\nname = \"a\"\nfmu = {fixed:?}\nstep = 2.0\n\
             [[instance]]\nname = \"b\"\nfmu = {fixed:?}\nstep = 3.0\n"
        ),
    )
    .unwrap();
    let out = d.join("two-fixed.csv");
    let o =
        common::rampsim(&["run", sys.to_str().unwrap(), "--output-file", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("the run stops at t = 6,"), "{e}");
    let last = std::fs::read_to_string(&out).unwrap().lines().last().unwrap().to_string();
    assert!(last.starts_with("6.0,"), "{last}");
}

/// Two Trivial instances fed by each other's y (y = u), with their FMU declaring y's direct
/// dependence on u (`dependencies`) or not.
fn loop_system(d: &std::path::Path, declared: bool, algorithm: &str, link: &str) -> String {
    let fmu = d.join(if declared { "declared.fmu" } else { "plain.fmu" });
    repacked("Trivial", &fmu, |md| {
        if declared {
            md.replacen(r#"<Unknown index="4"/>"#, r#"<Unknown index="4" dependencies="1"/>"#, 1)
        } else {
            md.to_string()
        }
    });
    let sys = d.join(format!("loop-{declared}-{algorithm}-{link}.toml"));
    let order = if algorithm == "gauss-seidel" { "order = [\"a\", \"b\"]\n" } else { "" };
    std::fs::write(
        &sys,
        format!(
            "connections = [\"a.{link} -> b.u\", \"b.y -> a.u\"]\n[experiment]\nstop = 1.0\nstep = 0.5\n\
             algorithm = \"{algorithm}\"\n{order}\
             [[instance]]\nname = \"a\"\nfmu = {fmu:?}\n[[instance]]\nname = \"b\"\nfmu = {fmu:?}\n"
        ),
    )
    .unwrap();
    sys.to_string_lossy().into_owned()
}

#[test]
fn an_algebraic_loop_is_named_with_where_the_exchange_breaks_it() {
    let d = tmp("loops");
    let run = |sys: &str| {
        let out = d.join("loop.csv");
        let o = common::rampsim(&["run", sys, "--output-file", out.to_str().unwrap(), "--quiet"]);
        let e = stderr(&o);
        assert!(o.status.success(), "{e}");
        e
    };
    let e = run(&loop_system(&d, true, "jacobi", "y"));
    assert!(
        e.contains("warning: algebraic loop: a.u -> a.y -> b.u -> b.y -> a.u")
            && e.contains("Jacobi breaks it by the step delay"),
        "{e}"
    );
    let e = run(&loop_system(&d, true, "gauss-seidel", "y"));
    assert!(e.contains("Gauss-Seidel breaks it at b.y -> a.u: \"a\" steps first"), "{e}");
    // FMI 3.0 gives the dependencies by value reference: y (2) on u (1).
    let fmu3 = d.join("declared3.fmu");
    repacked("Fmi3Types", &fmu3, |md| {
        md.replacen(
            r#"<Output valueReference="2"/>"#,
            r#"<Output valueReference="2" dependencies="1"/>"#,
            1,
        )
    });
    let sys3 = d.join("loop3.toml");
    std::fs::write(
        &sys3,
        format!(
            "connections = [\"a.y -> b.u\", \"b.y -> a.u\"]\n[experiment]\nstop = 0.2\nstep = 0.1\n\
             [[instance]]\nname = \"a\"\nfmu = {fmu3:?}\n[[instance]]\nname = \"b\"\nfmu = {fmu3:?}\n"
        ),
    )
    .unwrap();
    let e = run(sys3.to_str().unwrap());
    assert!(e.contains("warning: algebraic loop: a.u -> a.y -> b.u -> b.y -> a.u"), "{e}");
    // No loop where the FMU declares nothing, or where the cycle runs through an output
    // that does not depend on the input (clock).
    for sys in [loop_system(&d, false, "jacobi", "y"), loop_system(&d, true, "jacobi", "clock")] {
        let e = run(&sys);
        assert!(!e.contains("algebraic loop"), "{e}");
    }
}
