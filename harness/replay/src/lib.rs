//! A run's CSV as a 3-D replay in one HTML file (`rampsim replay`): the hulls at their
//! recorded poses, the ramp at its recorded attitude between the joint points, the joints,
//! and the sea surface at every frame, with three.js bundled in, so that the file opens
//! offline, from a file.
//!
//! The hulls' geometry and the sea's components come from the plant's own tables, built
//! from the start values the run was given (`ShipRampShip::plant_of`), so that the drawn
//! sea is the one the run had: the replay checks that it gives the run's recorded
//! elevations at both vessels, and refuses to draw another sea.

use anyhow::{bail, Context, Result};
use cosim::spec::StartValue;
use cosim::units::Plain;
use ship_ramp_ship::fmu::PlantStart;
use ship_ramp_ship::hull::G;
use ship_ramp_ship::waves::Sea;
use ship_ramp_ship::ShipRampShip;
use std::path::Path;

/// What a run must record for its replay (with or without an `instance.` prefix).
pub const NEEDED: [&str; 18] = [
    "ramp.pitch",
    "ramp.roll",
    "ramp.yaw",
    "ramp.length",
    "seabase.heave",
    "seabase.roll",
    "seabase.pitch",
    "seabase.yaw",
    "tcraft.heave",
    "tcraft.roll",
    "tcraft.pitch",
    "tcraft.yaw",
    "tcraft.surge",
    "tcraft.sway",
    "heading",
    "wave.elevation.sb",
    "wave.elevation.tc",
    "joint.tc.pitch",
];

/// Joint angles shown in the readout where the run has them.
const JOINTS: [&str; 6] = [
    "joint.tc.pitch",
    "joint.tc.roll",
    "joint.tc.yaw",
    "joint.sb.pitch",
    "joint.sb.roll",
    "joint.sb.yaw",
];

/// The largest difference \[m\] between the sea made from the start values and the run's
/// recorded elevation that still counts as the same sea (the CSV holds each number to its
/// last digit; what is left is the order of summing 128 components).
const SEA_TOLERANCE: f64 = 1e-6;

/// The width and thickness the ramp is drawn with \[m\] (the plant models it as a line).
const RAMP_WIDTH: f64 = 6.0;
const RAMP_THICKNESS: f64 = 0.5;

/// The most rows a replay runs the plant again over to find how the run ended (at 0.1 s
/// steps, 10 000 s of simulated time: a few seconds).
const RERUN_ROWS: usize = 100_000;

/// When the run ended in a fold-over, found by running the plant again: from the run's
/// start values and its recorded step, the plant steps to the last recorded time; if it
/// is then where the run recorded it (the ramp's attitude and the T-Craft's heave to
/// 1e-9), it is the run's plant, and the step after is the one that ended the run. None
/// when that step folds nothing over, and when the run is not the plant's alone with
/// constant inputs (a controller, an input table or a seakeeping database changes it).
fn fold_over_of(
    mut plant: ship_ramp_ship::plant::Plant,
    inp: &ship_ramp_ship::plant::Inputs,
    columns: &Columns,
) -> Option<f64> {
    let time = &columns["time"];
    let n = time.len();
    if !(2..=RERUN_ROWS).contains(&n) || time[0] != 0.0 {
        return None;
    }
    let h = time[1] - time[0];
    if !(h > 0.0)
        || time.iter().enumerate().any(|(k, t)| (t - k as f64 * h).abs() > 1e-9 * (1.0 + t.abs()))
    {
        return None;
    }
    for _ in 1..n {
        plant.step(h, inp).ok()?;
    }
    let r = plant.report(inp);
    let last = |name: &str| columns[name][n - 1];
    let same = [
        (r.ramp_attitude[1], "ramp.pitch"),
        (r.ramp_attitude[0], "ramp.roll"),
        (r.ramp_attitude[2], "ramp.yaw"),
        (r.vessel_heave[1], "tcraft.heave"),
    ]
    .iter()
    .all(|(ours, name)| (ours - last(name)).abs() <= 1e-9);
    if !same {
        return None;
    }
    match plant.step(h, inp) {
        Err(ship_ramp_ship::plant::Divergence::FoldOver { t, .. }) => Some(t),
        _ => None,
    }
}

/// The replay's columns by name.
type Columns<'a> = std::collections::BTreeMap<&'a str, Vec<f64>>;

/// The most frames a replay page holds (a run of 50 000 rows at 0.1 s is 83 minutes).
pub const MAX_FRAMES: usize = 50_000;

/// The bundled three.js, embedded at build time from the pinned package (`npm ci` in
/// harness/replay; see build.rs).
fn three_js() -> Result<&'static str> {
    #[cfg(replay_three)]
    {
        Ok(include_str!(concat!(env!("OUT_DIR"), "/three.min.js")))
    }
    #[cfg(not(replay_three))]
    {
        let dir = env!("CARGO_MANIFEST_DIR");
        anyhow::bail!(
            "this rampsim was built without the replay's 3-D library: run `npm ci --prefix {dir}` and build it again (cargo xtask test and cargo \
             xtask fmus do)"
        )
    }
}

/// The template with each placeholder replaced by its value, in one pass over the
/// template alone: a value (the run's file name, the data) that holds a placeholder's
/// text is not read again. Each placeholder must stand in the template once.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut at: Vec<(usize, &str, &str)> = values
        .iter()
        .map(|&(k, v)| {
            let i = template.find(k).unwrap_or_else(|| panic!("the replay template has no {k}"));
            debug_assert!(
                template[i + k.len()..].find(k).is_none(),
                "{k} twice in the replay template"
            );
            (i, k, v)
        })
        .collect();
    at.sort_unstable_by_key(|a| a.0);
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut from = 0;
    for (i, k, v) in at {
        out.push_str(&template[from..i]);
        out.push_str(v);
        from = i + k.len();
    }
    out.push_str(&template[from..]);
    out
}

/// A replay's input: the run's CSV, the start values the run was given (the plant's,
/// `NAME=VALUE` with or without the instance), and the time the run ended in a fold-over
/// if it did.
pub struct Replay<'a> {
    pub table: &'a Path,
    pub start_values: &'a [String],
    pub folded_at: Option<f64>,
}

/// The plant's start values from `NAME=VALUE` texts: read with the plant's units (`30deg`),
/// an instance prefix dropped where the plant has no variable of the whole name.
/// `hydro.*` is left out: the seakeeping databases change neither the hulls' shape nor the
/// sea.
fn plant_starts(
    md: &fmi_import::md::ModelDescription,
    texts: &[String],
) -> Result<Vec<(String, PlantStart)>> {
    let mut out = Vec::new();
    for s in texts {
        let (name, value) = s
            .split_once('=')
            .with_context(|| format!("--start-value \"{s}\" is not NAME=VALUE"))?;
        let given = name.trim();
        // An instance prefix (plant.wave.seed) is dropped where the plant has a variable of
        // the rest; a name it has neither way is refused with the closest one.
        let name = match (md.variable(given), given.split_once('.')) {
            (Some(_), _) => given,
            (None, Some((_, rest))) if md.variable(rest).is_some() => rest,
            _ => {
                let names = md.model_variables.variables.iter().map(|v| v.name.as_str());
                bail!(
                    "--start-value {s}: the plant has no variable \"{given}\"{}",
                    cosim::spec::did_you_mean(given, names)
                );
            }
        };
        if name.starts_with("hydro.") {
            continue;
        }
        let v = cosim::units::plain_value(md, name, &StartValue::Text(value.trim().to_string()))
            .map_err(|e| anyhow::anyhow!("--start-value {s}: {e}"))?;
        out.push((name.to_string(), plain_number(v)));
    }
    Ok(out)
}

fn plain_number(v: Plain) -> PlantStart {
    match v {
        Plain::Number(x) => PlantStart::Number(x),
        Plain::Text(t) => PlantStart::Text(t),
    }
}

/// The sea as the page evaluates it, and the same evaluation here for the check: either
/// fixed components (ω, a, ε) scaled by `scale`, η = scale Σ a cos(ωt + ε − (ω²/g) p), or
/// one component per frame (k, c, s), η = c cos kp + s sin kp, with p = x cos β + y sin β.
enum SeaData {
    Components { comps: Vec<(f64, f64, f64)>, scale: f64 },
    PerFrame { k: Vec<f64>, c: Vec<f64>, s: Vec<f64> },
}

impl SeaData {
    fn elevation(&self, frame: usize, t: f64, p: f64) -> f64 {
        match self {
            SeaData::Components { comps, scale } => {
                scale
                    * comps
                        .iter()
                        .map(|&(w, a, e)| a * (w * t + e - w * w / G * p).cos())
                        .sum::<f64>()
            }
            SeaData::PerFrame { k, c, s } => {
                let (sp, cp) = (k[frame] * p).sin_cos();
                c[frame] * cp + s[frame] * sp
            }
        }
    }
    fn json(&self) -> serde_json::Value {
        match self {
            SeaData::Components { comps, scale } => {
                serde_json::json!({"g": G, "scale": scale, "components": comps.iter().map(|c| [c.0, c.1, c.2]).collect::<Vec<_>>()})
            }
            SeaData::PerFrame { k, c, s } => serde_json::json!({"g": G, "k": k, "c": c, "s": s}),
        }
    }
}

/// Writes the replay of `r.table` (a run's CSV) to `out`.
pub fn write(r: &Replay, out: &Path) -> Result<()> {
    let table = r.table;
    let header = cosim::csv::ColumnTable::header(table)?;
    let (md, _) = fmi_import::md::parse_any(&ShipRampShip::model_description())?;
    // A column is the variable's name, with the instance in front in a system's run
    // (instance.variable) and its unit after it in a run written in display units
    // (`ramp.pitch [deg]`), whose values are read back into the variable's own unit.
    let (names, units): (Vec<&str>, Vec<Option<&str>>) = header
        .iter()
        .map(|c| match c.trim_end().strip_suffix(']').and_then(|c| c.rsplit_once(" [")) {
            Some((n, u)) => (n, Some(u)),
            None => (c.as_str(), None),
        })
        .unzip();
    let find = |name: &str| -> Option<usize> {
        names.iter().position(|c| *c == name).or_else(|| {
            names.iter().position(|c| c.split_once('.').is_some_and(|(_, v)| v == name))
        })
    };
    let missing: Vec<&str> =
        std::iter::once("time").chain(NEEDED).filter(|n| find(n).is_none()).collect();
    if !missing.is_empty() {
        // A system's run: the columns named as its record list and --output take them.
        let instance = names.iter().find_map(|c| {
            c.split_once('.')
                .filter(|(_, v)| md.variable(v).is_some() && md.variable(c).is_none())
                .map(|p| p.0)
        });
        let listed: Vec<String> = missing
            .iter()
            .map(|n| {
                if *n == "time" {
                    n.to_string()
                } else {
                    instance.map_or(n.to_string(), |i| format!("{i}.{n}"))
                }
            })
            .collect();
        bail!(
            "{}: a replay needs the column(s) {} (record them: rampsim simulate records every output by default; a system needs them in its \
             record list or --output)",
            table.display(),
            listed.join(",")
        );
    }
    let joints: Vec<&str> = JOINTS.iter().copied().filter(|j| find(j).is_some()).collect();
    let wanted: Vec<(&str, usize)> = std::iter::once("time")
        .chain(NEEDED)
        .chain(joints.iter().copied())
        .map(|n| (n, find(n).unwrap_or(0)))
        .collect();
    // Only the columns the page draws, read as a stream.
    let t = cosim::csv::ColumnTable::read(table, |i, _| wanted.iter().any(|w| w.1 == i))?;
    if t.rows == 0 {
        bail!("{}: no rows to replay", table.display());
    }
    let mut columns = Columns::new();
    for &(name, c) in &wanted {
        let (factor, offset) = match (units[c], md.variable(name)) {
            (Some(u), Some(var)) => cosim::units::unit_map(&md, var, u)
                .map_err(|e| anyhow::anyhow!("{}: column {}: {e}", table.display(), header[c]))?,
            _ => (1.0, 0.0),
        };
        let mut v = t.columns[c].clone().unwrap_or_default();
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            bail!("{}: row {}: {name} is not a finite number", table.display(), i + 2);
        }
        for x in &mut v {
            *x = (*x - offset) / factor;
        }
        columns.insert(name, v);
    }
    // The plant the run had: its hulls, joint points and sea.
    let starts = plant_starts(&md, r.start_values)?;
    let starts: Vec<(&str, PlantStart)> =
        starts.iter().map(|(n, v)| (n.as_str(), v.clone())).collect();
    let (plant, inp) = ShipRampShip::plant_of(&starts, None)
        .map_err(|e| anyhow::anyhow!("the run's start values: {e}"))?;
    // A run that ended in a fold-over, where the caller did not say so: found by running
    // the plant again over every recorded row.
    let found_fold =
        if r.folded_at.is_none() { fold_over_of(plant.clone(), &inp, &columns) } else { None };
    // A page draws at most MAX_FRAMES frames: a longer run keeps every stride-th row and its
    // last (said here and in the page's data), so that its size and the memory of the
    // browser that opens it stay bounded.
    let rows = columns["time"].len();
    let stride = rows.div_ceil(MAX_FRAMES);
    if stride > 1 {
        for v in columns.values_mut() {
            let last = v[v.len() - 1];
            let mut kept: Vec<f64> = v.iter().copied().step_by(stride).collect();
            if !(rows - 1).is_multiple_of(stride) {
                kept.push(last);
            }
            *v = kept;
        }
        eprintln!(
            "rampsim replay: {rows} rows; one in {stride} is drawn, and the last ({} frames: a replay shows at most {MAX_FRAMES})",
            columns["time"].len()
        );
    }
    let time = &columns["time"];
    let sea = match &plant.sea {
        Sea::Regular => {
            SeaData::Components { comps: vec![(inp.omega, inp.amplitude, 0.0)], scale: 1.0 }
        }
        Sea::Spectrum(sp) => {
            SeaData::Components { comps: sp.comps.clone(), scale: plant.sea_scale(&inp) }
        }
        Sea::Saelid(m) => {
            let (mut m, scale) = (m.clone(), plant.sea_scale(&inp));
            let (mut k, mut c, mut s) = (Vec::new(), Vec::new(), Vec::new());
            for &tk in time {
                m.advance(tk);
                let q = m.component(tk);
                k.push(q.k);
                c.push(scale * q.c);
                s.push(scale * q.s);
            }
            SeaData::PerFrame { k, c, s }
        }
    };
    // The check: the sea drawn is the sea the run had, at both vessels and every frame.
    let x_tc = plant.tc_rest_x();
    let (surge, sway, heading) =
        (&columns["tcraft.surge"], &columns["tcraft.sway"], &columns["heading"]);
    let sb_agrees = |upto: usize| {
        (0..=upto).all(|k| {
            (sea.elevation(k, time[k], 0.0) - columns["wave.elevation.sb"][k]).abs()
                <= SEA_TOLERANCE
        })
    };
    for (i, &tk) in time.iter().enumerate() {
        let (sb, cb) = heading[i].sin_cos();
        // Along the wave: the Sea Base is held at the origin, the T-Craft at its rest x plus surge.
        for (p, name) in [
            (0.0, "wave.elevation.sb"),
            ((x_tc + surge[i]) * cb + sway[i] * sb, "wave.elevation.tc"),
        ] {
            let (ours, theirs) = (sea.elevation(i, tk, p), columns[name][i]);
            if (ours - theirs).abs() > SEA_TOLERANCE {
                // At the Sea Base (held at the origin) only the sea can differ; at the T-Craft
                // also where it lies.
                let which = if name.ends_with(".tc") && sb_agrees(i) {
                    "the T-Craft's place: ramp.initialLength, seabase.length, tcraft.length (the sea agrees at the Sea Base)"
                } else {
                    "wave.model, wave.seed, wave.amplitude and the sea's other parameters"
                };
                bail!(
                    "{}: the sea made from the start values given ({}) is not the run's: at t = {tk} s it gives {name} = {ours:.6} m, the run \
                     recorded {theirs:.6} m. Give `rampsim replay` the start values the run was given (--start-value NAME=VALUE, as for \
                     simulate; here likely {which})",
                    table.display(),
                    if r.start_values.is_empty() { "none: the plant's defaults".to_string() } else { r.start_values.join(" ") }
                );
            }
        }
    }
    if let Some(at) = r.folded_at {
        let last = time[time.len() - 1];
        if !(at >= last - 1e-9) {
            bail!("--folded-at {at}: the run recorded frames up to t = {last} s, after that; a fold-over ends the run");
        }
    }
    let folded_at = r.folded_at.or(found_fold);
    let [s_sb, s_tc] = plant.joint_points();
    let hull = |h: &ship_ramp_ship::hull::Hull, z_rest: f64, joint: [f64; 3]| serde_json::json!({"length": h.p.length, "radius": h.p.radius, "freeboard": h.p.freeboard, "kb": h.kb, "z_rest": z_rest, "joint": joint});
    let data = serde_json::json!({
        "columns": columns,
        "joints": joints,
        "folded_at": folded_at,
        "rows": rows,
        "stride": stride.max(1),
        "geometry": {
            "seabase": hull(&plant.sb, plant.z_rest[0], s_sb),
            "tcraft": hull(&plant.tc, plant.z_rest[1], s_tc),
            "tcraft_rest_x": x_tc,
            "ramp_width": RAMP_WIDTH,
            "ramp_thickness": RAMP_THICKNESS,
        },
        "sea": sea.json(),
    });
    let template = include_str!("../replay.html");
    let title = table
        .file_name()
        .map(|n| n.to_string_lossy().replace(['<', '>', '&'], ""))
        .unwrap_or_default();
    // The data is JSON inside a script: a "</" in it must not end the script.
    let json = serde_json::to_string(&data)?.replace("</", "<\\/");
    let html =
        fill(template, &[("__TITLE__", &title), ("__THREE__", three_js()?), ("__DATA__", &json)]);
    fmi_import::files::write(out, html, "replay page")
        .with_context(|| format!("writing {}", out.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn md() -> fmi_import::md::ModelDescription {
        fmi_import::md::parse_any(&ShipRampShip::model_description()).expect("the plant's").0
    }

    #[test]
    fn start_values_are_read_in_the_plant_s_units_with_or_without_the_instance() {
        let texts =
            ["plant.heading.initial=30deg", "wave.seed = 7", "hydro.model=2"].map(String::from);
        let got = plant_starts(&md(), &texts).expect("read");
        // hydro.* is left out: it changes neither the hulls nor the sea.
        assert_eq!(got.len(), 2, "{got:?}");
        assert_eq!(got[0].0, "heading.initial");
        match &got[0].1 {
            PlantStart::Number(x) => assert!((x - 30f64.to_radians()).abs() < 1e-15, "{x}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(got[1].0, "wave.seed");
        assert!(matches!(got[1].1, PlantStart::Number(x) if x == 7.0));
    }

    #[test]
    fn a_start_value_the_plant_has_not_is_refused_with_the_closest_name() {
        for (text, says) in [
            ("wave.amplitud=1", "no variable \"wave.amplitud\""),
            ("wave.amplitude", "is not NAME=VALUE"),
            ("wave.amplitude=1parsec", "wave.amplitude=1parsec"),
        ] {
            let e = plant_starts(&md(), &[text.to_string()]).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
        let e = plant_starts(&md(), &["wave.amplitud=1".into()]).unwrap_err().to_string();
        assert!(e.contains("wave.amplitude"), "the closest name: {e}");
    }

    #[test]
    fn the_drawn_sea_is_the_sum_of_its_components_travelling_along_the_heading() {
        // One deep-water component: eta = scale a cos(w t + e - k p), k = w^2 / g.
        let (w, a, e, scale) = (0.8, 0.5, 0.3, 2.0);
        let sea = SeaData::Components { comps: vec![(w, a, e)], scale };
        let k = w * w / G;
        for (t, p) in [(0.0, 0.0), (3.7, 12.0), (10.0, -40.0)] {
            let want = scale * a * (w * t + e - k * p).cos();
            assert!((sea.elevation(0, t, p) - want).abs() < 1e-12, "t = {t}, p = {p}");
        }
        // A crest moves at the phase speed g / w.
        let c = G / w;
        let at = |t: f64| sea.elevation(0, t, c * t);
        assert!((at(0.0) - at(5.0)).abs() < 1e-12);
        // Frame by frame: c cos kp + s sin kp.
        let per = SeaData::PerFrame { k: vec![0.1, 0.2], c: vec![1.0, 0.0], s: vec![0.0, 2.0] };
        assert!((per.elevation(1, 99.0, 5.0) - 2.0 * (0.2f64 * 5.0).sin()).abs() < 1e-12);
        assert!(per.json()["k"].as_array().is_some_and(|k| k.len() == 2));
    }

    #[test]
    fn no_fold_over_is_looked_for_in_a_run_of_uneven_steps_or_of_another_plant() {
        let starts: Vec<(&str, PlantStart)> = vec![];
        let (plant, inp) = ShipRampShip::plant_of(&starts, None).expect("the default plant");
        let uneven: Columns = [("time", vec![0.0, 0.1, 0.3])].into_iter().collect();
        assert_eq!(fold_over_of(plant.clone(), &inp, &uneven), None);
        // Even steps, but not where this plant is after them: not the run's plant.
        let mut other: Columns = [("time", vec![0.0, 0.1, 0.2])].into_iter().collect();
        for n in ["ramp.pitch", "ramp.roll", "ramp.yaw", "tcraft.heave"] {
            other.insert(n, vec![0.0, 0.0, 1.0]);
        }
        assert_eq!(fold_over_of(plant, &inp, &other), None);
    }

    #[test]
    fn values_that_hold_placeholders_are_not_substituted_again() {
        let t = "<title>__TITLE__</title><script>__THREE__</script><script>const d = __DATA__;</script>";
        let out = fill(
            t,
            &[
                ("__TITLE__", "run__DATA__.csv"),
                ("__THREE__", "lib __TITLE__"),
                ("__DATA__", "{\"x\": 1}"),
            ],
        );
        assert_eq!(out, "<title>run__DATA__.csv</title><script>lib __TITLE__</script><script>const d = {\"x\": 1};</script>");
    }

    #[test]
    fn the_template_has_each_placeholder_once() {
        let t = include_str!("../replay.html");
        for k in ["__TITLE__", "__THREE__", "__DATA__"] {
            assert_eq!(t.matches(k).count(), 1, "{k}");
        }
    }
}
