//! `rampsim operability`: a small scatter study end to end (the screen, the time domain, the
//! outputs, a resume), and the refusals that name the bad input.

#![allow(clippy::unwrap_used)]

mod common;
use common::{rampsim, root, stderr, tmp};
use std::path::Path;

const SCATTER: &str = "sea_state,wave.Hs,wave.Tp,wave.amplitude,probability\n\
                       3,1.0,7.0,0.5,0.6\n\
                       5,3.0,9.0,1.5,0.4\n";

/// A scatter study of two seas, two headings and two seeds of 60 s on the plant alone,
/// every cell of the diagram sampled (run in the time domain too), in `dir`.
fn write_study(dir: &Path, operability: &str) -> std::path::PathBuf {
    std::fs::write(dir.join("scatter.csv"), SCATTER).unwrap();
    let system = root().join("harness/systems/plant.toml");
    let limit = |name: &str, v: &str, x: f64| {
        format!(
            "[[metric]]\nname = \"{name}\"\nkind = \"within\"\nsettle = 10.0\nlimits = [{{ variable = \"{v}\", max_abs = {x} }}]\n"
        )
    };
    let study = format!(
        "[[configuration]]\nname = \"none\"\nsystem = {system:?}\n\
         start = {{ \"plant.wave.model\" = 3, \"plant.wave.gamma\" = 3.3, \"plant.wave.components\" = 16, \"plant.ramp.initialLength\" = 10.0, \"plant.cmd.rampLength\" = 10.0 }}\n\
         [experiment]\nstop = 60.0\n\
         [[sweep]]\nvariables = [\"plant.wave.Hs\", \"plant.wave.Tp\", \"plant.wave.amplitude\"]\ntable = \"scatter.csv\"\n\
         [[sweep]]\nvariables = [\"plant.heading.initial\", \"plant.cmd.heading\"]\nlinspace = [0.0, 90.0, 2]\nunit = \"deg\"\n\
         [[sweep]]\nvariables = [\"plant.wave.seed\"]\nseeds = 2\n\
         [[metric]]\nname = \"usable\"\nkind = \"within\"\nsettle = 10.0\n\
         limits = [{{ variable = \"plant.ramp.pitch\", max_abs = 0.05 }}, {{ variable = \"plant.attach.dzRate\", max_abs = 0.5 }}]\n\
         {}{}{operability}",
        limit("ok_pitch", "plant.ramp.pitch", 0.05),
        limit("ok_rate", "plant.attach.dzRate", 0.5),
    );
    let path = dir.join("study.toml");
    std::fs::write(&path, study).unwrap();
    path
}

const OPERABILITY: &str = "[tool.operability]\nscatter = \"scatter.csv\"\nmetric = \"usable\"\n\
    criteria = [\"ok_pitch\", \"ok_rate\"]\ncriteria_names = [\"ramp pitch\", \"end-height rate\"]\n\
    usable_not_run = 0.0\nunusable_not_run = 0.0\ngamma = 3.3\n\
    screen = { usable_above = 0.99, unusable_below = 0.01, sample_every = 1, tolerance = 0.05, budget = 100 }\n";

fn run(study: &Path, out: &Path) -> std::process::Output {
    rampsim(&[
        "operability",
        study.to_str().unwrap(),
        "--output-dir",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ])
}

#[test]
fn a_scatter_study_writes_its_assessment_and_resumes() {
    let dir = tmp("operability-scatter");
    let study = write_study(&dir, OPERABILITY);
    let out = dir.join("out");
    let o = run(&study, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("operability: none: "), "{stdout}");

    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let op = v.pointer("/configurations/none/operability").and_then(|x| x.as_f64()).unwrap();
    assert!((0.0..=1.0).contains(&op), "operability {op}");
    // Two seas × two headings, each in the sample: every cell ran, both seeds.
    assert_eq!(v.pointer("/screen/cells").and_then(|x| x.as_u64()), Some(4), "{text}");
    assert_eq!(v.pointer("/screen/time_domain_runs").and_then(|x| x.as_u64()), Some(8), "{text}");
    let headings = v.pointer("/configurations/none/by_heading").and_then(|x| x.as_array()).unwrap();
    assert_eq!(headings.len(), 2);

    let diagram = std::fs::read_to_string(out.join("diagram.csv")).unwrap();
    assert_eq!(diagram.lines().count(), 5, "{diagram}");
    let cells = std::fs::read_to_string(out.join("cells.csv")).unwrap();
    assert_eq!(cells.lines().count(), 9, "{cells}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("`rampsim operability`"), "{report}");
    assert!(report.contains("| ramp pitch | `plant.ramp.pitch` |"), "{report}");
    let png = std::fs::read(out.join("operability-polar.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));

    // Again into the same folder: the cells are taken from cells.csv, the result the same.
    let o = run(&study, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("0 cells run"), "{}", stderr(&o));
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(again.pointer("/configurations/none"), v.pointer("/configurations/none"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_study_without_an_operability_table_is_refused_by_name() {
    let dir = tmp("operability-none");
    let study = write_study(&dir, "");
    let o = run(&study, &dir.join("out"));
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("study.toml") && e.contains("no [tool.operability] table"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_scatter_table_or_setting_is_named() {
    let dir = tmp("operability-bad");
    // The table lacks the peak period.
    let study = write_study(&dir, OPERABILITY);
    std::fs::write(dir.join("scatter.csv"), SCATTER.replace("wave.Tp", "period")).unwrap();
    let o = run(&study, &dir.join("out"));
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("scatter.csv") && e.contains("wave.Tp"), "{e}");

    // A screen whose bounds are the wrong way round.
    let study =
        write_study(&dir, &OPERABILITY.replace("unusable_below = 0.01", "unusable_below = 1.5"));
    let o = run(&study, &dir.join("out"));
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("[tool.operability] screen") && e.contains("1.5"), "{e}");

    // An output folder that is a file.
    let study = write_study(&dir, OPERABILITY);
    let file = dir.join("taken");
    std::fs::write(&file, "x").unwrap();
    let o = run(&study, &file);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--output-dir") && stderr(&o).contains("not a folder"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn go_no_go_takes_the_expected_maxima_over_the_operation() {
    // The same study with max_abs metrics per criterion (the time domain's maxima) and a
    // one-hour operation, then a 100-hour one: the longer operation is never more workable,
    // and each screened cell's verdict is its expected maxima against the limits.
    let dir = tmp("operability-go");
    let maxima = "[[metric]]\nname = \"max_pitch\"\nkind = \"max_abs\"\nvariable = \"plant.ramp.pitch\"\nsettle = 10.0\n\
                  [[metric]]\nname = \"max_rate\"\nkind = \"max_abs\"\nvariable = \"plant.attach.dzRate\"\nsettle = 10.0\n";
    let go = |duration: &str, out: &str| {
        let op = format!(
            "{maxima}{OPERABILITY}maxima = [\"max_pitch\", \"max_rate\"]\noperation = {{ duration = \"{duration}\" }}\n"
        );
        let study = write_study(&dir, &op);
        let out = dir.join(out);
        let o = run(&study, &out);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let diagram = std::fs::read_to_string(out.join("diagram.csv")).unwrap();
        (v, diagram)
    };
    let (short, diagram) = go("1h", "short");
    let (long, _) = go("100h", "long");
    let g = |v: &serde_json::Value, k: &str| {
        v.pointer(&format!("/configurations/none/go_no_go/{k}")).and_then(|x| x.as_f64()).unwrap()
    };
    assert!(g(&long, "operability") <= g(&short, "operability"));
    assert!(g(&long, "operability_screen") <= g(&short, "operability_screen"));
    assert_eq!(short.pointer("/operation/duration_h").and_then(|x| x.as_f64()), Some(1.0));
    // Every cell ran in the time domain (sample_every = 1).
    assert_eq!(
        short.pointer("/configurations/none/go_no_go/time_domain_cells").and_then(|x| x.as_u64()),
        Some(4)
    );
    // The screen's verdict from diagram.csv: σ (√(2 ln νT) + 0.5772/√(2 ln νT)) ≤ limit.
    let mut lines = diagram.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let limits = [("plant.ramp.pitch", 0.05), ("plant.attach.dzRate", 0.5)];
    let mut screen_prob = 0.0;
    // The interval over seeds from the cells' own workable fractions: each seed workable or
    // not, the variance of the mean w (1 − w)/(n − 1), weighted by the cell's probability.
    let mut var = 0.0;
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let num = |n: &str| f[col(n)].parse::<f64>().unwrap();
        let (w, n) = (num("workable"), num("time_domain_runs"));
        var += (num("probability") * 0.5).powi(2) * w * (1.0 - w) / (n - 1.0);
        let ok = limits.iter().all(|(v, lim)| {
            let (s, nu) = (num(&format!("sigma:{v}")), num(&format!("nu:{v}")));
            let x = (2.0 * (nu * 3600.0).max(1.0).ln()).sqrt();
            s * (x + 0.5772 / x) <= *lim
        });
        screen_prob += num("probability") * 0.5 * if ok { 1.0 } else { 0.0 };
        let w = num("workable");
        assert!([0.0, 0.5, 1.0].contains(&w), "{l}");
    }
    assert!((screen_prob - g(&short, "operability_screen")).abs() < 1e-12, "{screen_prob}");
    assert!((1.96 * var.sqrt() - g(&short, "ci95")).abs() < 1e-12, "{var}");
    let report = std::fs::read_to_string(dir.join("short/report.md")).unwrap();
    assert!(report.contains("## Go/no-go for an operation of 1.0 h"), "{report}");
    // A bad duration is named.
    let study = write_study(&dir, &format!("{OPERABILITY}operation = {{ duration = \"soon\" }}\n"));
    let o = run(&study, &dir.join("bad"));
    assert!(
        stderr(&o).contains("operation.duration: \"soon\" is not a duration"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fatigue_and_waiting_on_weather_come_with_the_assessment() {
    // A joint-torque criterion with fatigue on it, and a hand-made series: 3 h samples,
    // workable (the calm sea of the diagram) for 6 samples, then the rough one for 4, then
    // calm for 2: a 3 h operation with contingency 2 needs 2 samples of window.
    let dir = tmp("operability-fatigue");
    let torque = "[[metric]]\nname = \"ok_torque\"\nkind = \"within\"\nsettle = 10.0\n\
                  limits = [{ variable = \"plant.joint.tc.pitch.torque\", max_abs = 1e7 }]\n";
    let mut series = String::from("time_h,hs,tp,dir_deg\n");
    for (i, hs) in [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 9.0, 9.0, 9.0, 9.0, 1.0, 1.0].iter().enumerate() {
        series.push_str(&format!("{},{hs},7.0,0\n", 3 * i));
    }
    std::fs::write(dir.join("series.csv"), &series).unwrap();
    let op = OPERABILITY
        .replace(
            "criteria = [\"ok_pitch\", \"ok_rate\"]",
            "criteria = [\"ok_pitch\", \"ok_rate\", \"ok_torque\"]",
        )
        .replace(
            "criteria_names = [\"ramp pitch\", \"end-height rate\"]",
            "criteria_names = [\"ramp pitch\", \"end-height rate\", \"joint torque\"]",
        );
    let op = format!(
        "{torque}{op}fatigue = {{ criteria = [\"joint torque\"], section_modulus = 0.064, curve = \"F\" }}\n\
         weather = {{ series = \"series.csv\", contingency = 2.0, deadline = \"12h\" }}\noperation = {{ duration = \"3h\" }}\n"
    );
    let study = write_study(&dir, &op);
    // The usable metric needs the torque limit too, in the criteria's order; a pitch
    // absorber at the T-Craft makes the torque.
    let text = std::fs::read_to_string(&study)
        .unwrap()
        .replace("\"plant.cmd.rampLength\" = 10.0 }", "\"plant.cmd.rampLength\" = 10.0, \"plant.joint.tc.pitch.k\" = 5e8, \"plant.joint.tc.pitch.c\" = 100.0 }")
        .replace(
        "{ variable = \"plant.attach.dzRate\", max_abs = 0.5 }]",
        "{ variable = \"plant.attach.dzRate\", max_abs = 0.5 }, { variable = \"plant.joint.tc.pitch.torque\", max_abs = 1e7 }]",
    );
    std::fs::write(&study, text).unwrap();
    let out = dir.join("out");
    let o = run(&study, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let f = v.pointer("/configurations/none/fatigue/by_criterion/joint torque").unwrap();
    let always = f["damage_per_year_connected_always"].as_f64().unwrap();
    let when = f["damage_per_year_connected_when_workable"].as_f64().unwrap();
    assert!(always > 0.0 && when <= always, "{f}");
    // The damage is the narrow-band one of the diagram's σ and ν: recomputed from diagram.csv.
    let diagram = std::fs::read_to_string(out.join("diagram.csv")).unwrap();
    let mut lines = diagram.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let v_t = "plant.joint.tc.pitch.torque";
    let mut want = 0.0;
    for l in lines {
        let x: Vec<f64> = l.split(',').map(|c| c.parse::<f64>().unwrap_or(f64::NAN)).collect();
        let sigma = x[col(&format!("sigma:{v_t}"))] / 0.064 * 1e-6;
        let nu = x[col(&format!("nu:{v_t}"))];
        // Rayleigh ranges on the two-slope class F curve by quadrature.
        let (la1, la2, knee) = (11.855f64, 15.091f64, 10f64.powf((11.855 - 7.0) / 3.0));
        let n = 20_000;
        let top = 12.0 * 2.0 * 2f64.sqrt() * sigma;
        let h = top / n as f64;
        let mut per_cycle = 0.0;
        for j in 0..n {
            let s = (j as f64 + 0.5) * h;
            let q = 2.0 * 2f64.sqrt() * sigma;
            let pdf = 2.0 * s / (q * q) * (-(s / q).powi(2)).exp();
            let inv_n =
                if s >= knee { s.powi(3) / 10f64.powf(la1) } else { s.powi(5) / 10f64.powf(la2) };
            per_cycle += pdf * inv_n * h;
        }
        want += x[col("probability")] * 0.5 * nu * 365.25 * 86_400.0 * per_cycle;
    }
    assert!((always / want - 1.0).abs() < 1e-3, "{always} against {want}");
    // Waiting on weather: the calm sea (Hs 1 m) decides its samples, the 9 m ones are above
    // the diagram (not workable).
    let w = v.pointer("/configurations/none/waiting_on_weather").unwrap();
    assert_eq!(w["samples"].as_u64(), Some(12), "{w}");
    assert_eq!(w["reference_period_h"].as_f64(), Some(6.0), "{w}");
    let calm_ok = diagram.lines().skip(1).any(|l| {
        let f: Vec<&str> = l.split(',').collect();
        f[col("hs")] == "1" && f[col("workable")].parse::<f64>().unwrap() >= 0.5
    });
    if calm_ok {
        // Two windows (6 and 2 samples), 8 of 12 samples workable.
        assert_eq!(w["windows"].as_u64(), Some(2), "{w}");
        assert!((w["fraction_workable"].as_f64().unwrap() - 8.0 / 12.0).abs() < 1e-12, "{w}");
    } else {
        assert_eq!(w["windows"].as_u64(), Some(0), "{w}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("## Fatigue of the joints") && report.contains("## Waiting on weather"),
        "{report}"
    );
    // A fatigue criterion that is not among the criteria is named.
    let bad = std::fs::read_to_string(&study)
        .unwrap()
        .replace("criteria = [\"joint torque\"]", "criteria = [\"torque\"]");
    std::fs::write(&study, bad).unwrap();
    let o = run(&study, &dir.join("bad"));
    assert!(
        stderr(&o).contains("fatigue: criterion \"torque\" is not one of criteria_names"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_screen_takes_a_short_crested_sea_over_its_directions() {
    // The same plant long-crested and spread (s = 2) at headings 0 and 90°: at heading 0
    // the long-crested screen sees no ramp roll, the spread one does; and the spread
    // screen's largest values agree with its own time-domain runs.
    let dir = tmp("operability-spread");
    let roll = "[[metric]]\nname = \"ok_roll\"\nkind = \"within\"\nsettle = 10.0\n\
                limits = [{ variable = \"plant.ramp.roll\", max_abs = 0.05 }]\n\
                [[metric]]\nname = \"max_roll\"\nkind = \"max_abs\"\nvariable = \"plant.ramp.roll\"\nsettle = 10.0\n";
    let op = OPERABILITY
        .replace("criteria = [\"ok_pitch\", \"ok_rate\"]", "criteria = [\"ok_roll\"]")
        .replace(
            "criteria_names = [\"ramp pitch\", \"end-height rate\"]",
            "criteria_names = [\"ramp roll\"]",
        );
    let study = write_study(&dir, &format!("{roll}{op}maxima = [\"max_roll\"]\n"));
    let text = std::fs::read_to_string(&study).unwrap();
    let start = text.lines().find(|l| l.starts_with("start = ")).unwrap().to_string();
    let spread = start.replace(
        "\"plant.wave.components\" = 16",
        "\"plant.wave.components\" = 16, \"plant.wave.spreading\" = 2.0, \"plant.jointCase\" = 2",
    );
    let long = start.replace(
        "\"plant.wave.components\" = 16",
        "\"plant.wave.components\" = 16, \"plant.jointCase\" = 2",
    );
    let system = text.lines().find(|l| l.starts_with("system = ")).unwrap().to_string();
    let text = text
        .replacen(&format!("name = \"none\"\n{system}\n{start}"), &format!("name = \"long\"\n{system}\n{long}\n[[configuration]]\nname = \"spread\"\n{system}\n{spread}"), 1)
        .replace(
            "limits = [{ variable = \"plant.ramp.pitch\", max_abs = 0.05 }, { variable = \"plant.attach.dzRate\", max_abs = 0.5 }]",
            "limits = [{ variable = \"plant.ramp.roll\", max_abs = 0.05 }]",
        );
    std::fs::write(&study, &text).unwrap();
    let out = dir.join("out");
    let o = run(&study, &out);
    assert!(o.status.success(), "{}\n{text}", stderr(&o));
    let diagram = std::fs::read_to_string(out.join("diagram.csv")).unwrap();
    let mut lines = diagram.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let sigma = |conf: &str, heading: &str| -> f64 {
        diagram
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|f| {
                f[col("configuration")] == conf
                    && f[col("heading_deg")] == heading
                    && f[col("hs")] == "3"
            })
            .map(|f| f[col("sigma:plant.ramp.roll")].parse::<f64>().unwrap())
            .next()
            .unwrap()
    };
    let (long0, spread0) = (sigma("long", "0"), sigma("spread", "0"));
    assert!(long0 < 1e-6 * spread0 && spread0 > 1e-4, "{long0} {spread0}");
    let ratio = |c: &str| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        v.pointer(&format!(
            "/configurations/{c}/go_no_go/time_domain_max_over_screen_expected_max/median"
        ))
        .and_then(|x| x.as_f64())
        .unwrap()
    };
    let r = ratio("spread");
    assert!((0.5..2.0).contains(&r), "the spread time domain's maxima against the screen's: {r}");
    let _ = lines.next();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fins_without_flow_are_the_plant_alone() {
    // On station the fins see no flow (fin.flowSpeed = 0): no lift, so the configuration
    // with the FinLqr in the loop gives the plant alone's operability, both readings, to
    // the last bit, in the screen and in the time domain.
    let dir = tmp("operability-no-flow");
    let study = write_study(&dir, OPERABILITY);
    let text = std::fs::read_to_string(&study).unwrap();
    let start = text.lines().find(|l| l.starts_with("start = ")).unwrap().to_string();
    let system = text.lines().find(|l| l.starts_with("system = ")).unwrap().to_string();
    let fins_system = system.replace("plant.toml", "plant-fins.toml");
    let fins_start = start.replace(
        "\"plant.wave.model\" = 3",
        "\"plant.wave.model\" = 3, \"plant.fin.flowSpeed\" = 0.0",
    );
    let text = text.replacen(
        &format!("name = \"none\"\n{system}\n{start}"),
        &format!("name = \"none\"\n{system}\n{start}\n[[configuration]]\nname = \"fins\"\n{fins_system}\n{fins_start}"),
        1,
    );
    std::fs::write(&study, &text).unwrap();
    let out = dir.join("out");
    let o = run(&study, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in [
        "operability",
        "go_no_go/operability",
        "go_no_go/operability_screen",
        "operability_screen_uncorrected",
    ] {
        let g = |c: &str| {
            v.pointer(&format!("/configurations/{c}/{k}")).and_then(|x| x.as_f64()).unwrap()
        };
        assert_eq!(g("none"), g("fins"), "{k}");
    }
    // Every cell ran in the time domain, both seeds, and the runs are the same.
    assert_eq!(v.pointer("/screen/time_domain_runs").and_then(|x| x.as_u64()), Some(16));
    let _ = std::fs::remove_dir_all(&dir);
}
