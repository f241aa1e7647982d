//! The time-domain plant against its linear frequency-domain model (the plant's
//! `frequency` module; docs/model.md §9), for the report: PRY at 45°, both hydrodynamic
//! models, in the JONSWAP sea, the Saelid sea as its spectrum, and the Saelid sea as the
//! paper's white noise on one component (the realisation of earlier versions), each in
//! the design sea scaled to a = 0.02 m. The full set is `frequency-check`.

use anyhow::{Context, Result};
use plots::bars;
use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::JointCase;
use ship_ramp_ship::plant::frequency::{compare_in_small_sea, Comparison, OUTPUTS, SMALL_SEA as A};
use ship_ramp_ship::waves::{Saelid, Sea, Spectrum};
use std::path::Path;

/// One comparison: what it is, and its outcome.
pub struct Row {
    pub hydro: i64,
    pub sea: &'static str,
    pub c: Comparison,
}

pub struct FrequencyStudy {
    pub rows: Vec<Row>,
    /// The hulls' interaction in the linear model (a ramp of [`INTERACTION_RAMP`] m): per
    /// sea and heading \[deg\], σ of the `pair::HEADLINE` outputs alone and with it.
    pub interaction: Vec<InteractionRow>,
}

/// A sea, a heading \[deg\], and σ of the `pair::HEADLINE` outputs (alone, with).
pub type InteractionRow = (&'static str, f64, [(f64, f64); 5]);

/// The ramp length of the interaction's table \[m\] (one of the pair database's).
pub const INTERACTION_RAMP: f64 = 8.0;

/// The pair database the report reads (docs/model.md §11).
fn pair_file() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fmu-src/ship-ramp-ship/hydro/pair-medium.json")
}

pub fn study(fmu_dir: &Path) -> Result<FrequencyStudy> {
    // The databases the plant FMU carries.
    let dbs = databases(&fmu_dir.join("ShipRampShip.fmu"))?;
    let jonswap = Spectrum::jonswap(1.88, 8.8, 3.3, 64, 1);
    let saelid = Spectrum::saelid(0.714, 0.257, 0.6655, 64, 1);
    let white = Sea::Saelid(Saelid::new(0.714, 0.257, 0.6655, 0.05, 1, 0.0));
    let mut rows = Vec::new();
    for hydro in [1, 2] {
        for (name, sea, sp) in [
            ("JONSWAP", Sea::Spectrum(jonswap.clone()), &jonswap),
            ("Saelid spectrum", Sea::Spectrum(saelid.clone()), &saelid),
            ("Saelid white noise", white.clone(), &saelid),
        ] {
            let h = if hydro == 2 { Some(dbs.clone()) } else { None };
            let c = compare_in_small_sea(JointCase::PitchRollYaw, 45f64.to_radians(), h, sea, sp)
                .map_err(|e| {
                anyhow::anyhow!("frequency check ({name}, hydro.model {hydro}): {e}")
            })?;
            rows.push(Row { hydro, sea: name, c });
        }
    }
    let pair = ship_ramp_ship::pair::Interaction::load(&pair_file(), INTERACTION_RAMP)
        .map_err(anyhow::Error::msg)?;
    let mut interaction = Vec::new();
    for (name, sp) in [("JONSWAP", &jonswap), ("Saelid spectrum", &saelid)] {
        for deg in [0.0f64, 45.0, 90.0, 135.0, 180.0] {
            let s = ship_ramp_ship::pair::headline_sigmas(&dbs, &pair, sp, deg.to_radians())
                .map_err(anyhow::Error::msg)?;
            interaction.push((name, deg, s));
        }
    }
    Ok(FrequencyStudy { rows, interaction })
}

/// The section on the hulls' interaction.
pub fn interaction_text(f: &FrequencyStudy) -> String {
    use ship_ramp_ship::pair::HEADLINE;
    let mut t = String::from("## The hulls' hydrodynamic interaction (linear model)\n\n");
    t.push_str(&format!(
        "Each hull's database is solved alone. Solved together (`python -m rampcraft hydrodb --pair`, \
         fmu-src/ship-ramp-ship/hydro/pair-medium.json; docs/model.md §11), the Sea Base shields the T-Craft in its lee and reflects the \
         waves back onto it from its stern. The linear model of the whole system takes the difference (12 × 12 added mass and damping, \
         the excitation with the other hull in the water) as a load on both hulls through the joints. σ in the design seas (64 \
         components), PRY with the minimum springs, the T-Craft on station keeping, `hydro.model = 2`, a ramp of {INTERACTION_RAMP} m, \
         alone → with the interaction. The time-domain studies above are of the hulls alone.\n\n| sea | heading [deg] |"
    ));
    for (_, name, _) in HEADLINE {
        t.push_str(&format!(" {name} |"));
    }
    t.push_str("\n|---|---|");
    t.push_str(&"---|".repeat(HEADLINE.len()));
    t.push('\n');
    for (sea, deg, s) in &f.interaction {
        t.push_str(&format!("| {sea} | {deg:.0} |"));
        for (a, w) in s {
            t.push_str(&format!(" {a:.3} → {w:.3} |"));
        }
        t.push('\n');
    }
    t.push('\n');
    t
}

pub fn interaction_json(f: &FrequencyStudy) -> serde_json::Value {
    use ship_ramp_ship::pair::HEADLINE;
    serde_json::json!({
        "ramp_length_m": INTERACTION_RAMP,
        "rows": f.interaction.iter().map(|(sea, deg, s)| serde_json::json!({
            "sea": sea, "heading_deg": deg,
            "sigma": HEADLINE.iter().zip(s).map(|((_, n, _), (a, w))| (n.to_string(), serde_json::json!({"alone": a, "with": w})))
                .collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
    })
}

/// The two databases inside the plant FMU's resources.
fn databases(fmu: &Path) -> Result<[HydroDb; 2]> {
    let f = fmi_import::Fmu::load(fmu).with_context(|| format!("loading {}", fmu.display()))?;
    let res = f.unpacked().join("resources");
    let load = |n: &str| HydroDb::load(&res.join(n)).map_err(anyhow::Error::msg);
    Ok([load("sea-base.json")?, load("t-craft.json")?])
}

/// Short names of the outputs, for the figure's axis.
fn short(name: &str) -> String {
    name.replace("seabase.", "SB ")
        .replace("tcraft.", "TC ")
        .replace("ramp.", "ramp ")
        .replace("attach.dz", "dz")
}

pub fn figure(f: &FrequencyStudy, out: &Path) -> Result<()> {
    let groups: Vec<String> = OUTPUTS.iter().map(|n| short(n)).collect();
    for hydro in [1, 2] {
        let series: Vec<(&str, Vec<f64>)> = f
            .rows
            .iter()
            .filter(|r| r.hydro == hydro)
            .map(|r| {
                (
                    r.sea,
                    r.c.outputs
                        .iter()
                        .map(
                            |(td, fd, checked)| if *checked { (td / fd).log10() } else { f64::NAN },
                        )
                        .collect(),
                )
            })
            .collect();
        bars(
            &out.join(format!("frequency_check_h{hydro}.png")),
            &format!("log10(σ time domain / σ frequency domain), PRY, 45°, hydro.model {hydro}, a = {A} m (blank: negligible)"),
            &groups,
            &series,
            "log10 of the ratio",
        )?;
    }
    Ok(())
}

pub fn text(f: &FrequencyStudy) -> String {
    let mut t = String::from("## Time domain against frequency domain\n\n");
    t.push_str(&format!(
        "The plant linearised about rest (the `frequency` module of the plant crate: the Jacobian of the right-hand side the time domain \
         integrates, the radiation states eliminated per frequency) against 2400 s of the time-domain plant (the first 600 s discarded), \
         PRY with the minimum springs, the T-Craft on station keeping, 45°, the design seas scaled to a = {A} m. σ of each output within 10 % \
         and the elevation's variance at each vessel within 5 % per band pass; an output under 1 % of the largest σ of its kind is negligible \
         and not checked. The full set (three joint cases, 0/45/90°) is `cargo run --release -p ship-ramp-ship --bin frequency-check`.\n\n"
    ));
    t.push_str("| hydro.model | sea | checks failed | largest σ ratio off 1 (output) |\n|---|---|---|---|\n");
    for r in &f.rows {
        let worst =
            r.c.outputs
                .iter()
                .enumerate()
                .filter(|(_, o)| o.2)
                .map(|(i, o)| (i, o.0 / o.1))
                .max_by(|a, b| (a.1.ln().abs()).total_cmp(&b.1.ln().abs()));
        let w = worst.map(|(i, x)| format!("{x:.3} ({})", OUTPUTS[i])).unwrap_or_default();
        t.push_str(&format!("| {} | {} | {} | {} |\n", r.hydro, r.sea, r.c.failures().len(), w));
    }
    t.push_str(
        "\nThe paper's white-noise realisation is one sea component at ω₀ whose quadrature part is ω₀ times the integral of the elevation: \
         it carries low-frequency content that the loads excite at ω₀'s strength, and gives every frequency ω₀'s phase delay between the \
         vessels. It fails the checks: surge, sway and yaw far above what the sea's spectrum drives, and the T-Craft's elevation not the \
         sea's. The Saelid sea is therefore made as the filter's spectrum (`wave.saelid.realisation = 1`, the default).\n\n\
         ![frequency check, hydro.model 1](frequency_check_h1.png)\n\n![frequency check, hydro.model 2](frequency_check_h2.png)\n\n",
    );
    t
}

pub fn json(f: &FrequencyStudy) -> serde_json::Value {
    serde_json::Value::Array(
        f.rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "hydro_model": r.hydro,
                    "sea": r.sea,
                    "failures": r.c.failures(),
                    "sigma": OUTPUTS.iter().zip(&r.c.outputs).map(|(n, o)| (n.to_string(), serde_json::json!({"td": o.0, "fd": o.1,
                        "checked": o.2}))).collect::<serde_json::Map<_, _>>(),
                })
            })
            .collect(),
    )
}

/// The PR T-Craft joint roll per metre of wave amplitude in the plant's linear model about
/// rest: R = 5 m, heading 45°, the T-Craft free, the minimum joint springs (the PR sweep's
/// plant), ω from 0.30 to 1.50 rad/s every 0.01: (ω, |H| \[deg/m\]). The joint roll is the
/// ramp's roll less the T-Craft's (the relative roll to first order).
/// `tc_roll_k` replaces the T-Craft joint's roll spring (None: the minimum 1e2 N m/rad).
pub fn pr_roll_response(tc_roll_k: Option<f64>) -> Result<Vec<(f64, f64)>> {
    use ship_ramp_ship::plant::{Inputs, Plant, PlantParams};
    let heading = 45f64.to_radians();
    let params = PlantParams {
        case: JointCase::PitchRoll,
        initial_heading: heading,
        ..PlantParams::default()
    };
    let mut joints = ship_ramp_ship::joints::MINIMUM_SPRINGS;
    if let Some(k) = tc_roll_k {
        joints[1].k[0] = k;
    }
    let inp = Inputs { joints, cmd_heading: heading, ..Inputs::default() };
    let plant = Plant::new(params, Sea::Regular, 1.0, 0.0);
    let lin =
        plant.frequency_model(&inp).map_err(|e| anyhow::anyhow!("the PR linear model: {e}"))?;
    let (tc_roll, ramp_roll) = (index("tcraft.roll")?, index("ramp.roll")?);
    (0..=120)
        .map(|i| {
            let w = 0.3 + 0.01 * i as f64;
            let h = lin
                .transfer(w)
                .map_err(|e| anyhow::anyhow!("the PR linear model at {w} rad/s: {e}"))?;
            Ok((w, (h[ramp_roll] - h[tc_roll]).norm().to_degrees()))
        })
        .collect()
}

fn index(name: &str) -> Result<usize> {
    OUTPUTS
        .iter()
        .position(|o| *o == name)
        .with_context(|| format!("the linear model has no output {name}"))
}

/// The local maxima of a response (ω, value), in order of ω.
pub fn peaks(r: &[(f64, f64)]) -> Vec<(f64, f64)> {
    (1..r.len().saturating_sub(1))
        .filter(|&i| r[i].1 > r[i - 1].1 && r[i].1 > r[i + 1].1)
        .map(|i| r[i])
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_pr_roll_response_of_the_linear_model_is_finite_and_its_peaks_are_maxima() {
        let r = super::pr_roll_response(None).unwrap();
        assert_eq!(r.len(), 121);
        assert!(r.iter().all(|p| p.1.is_finite() && p.1 >= 0.0));
        let stiff = super::pr_roll_response(Some(1e6)).unwrap();
        // A stiff roll spring makes the T-Craft roll with the ramp: less relative roll.
        assert!(
            stiff.iter().zip(&r).all(|(s, f)| s.1 < f.1),
            "the spring must reduce the joint roll at every frequency"
        );
        for p in super::peaks(&r) {
            assert!(r.iter().filter(|q| (q.0 - p.0).abs() <= 0.011).all(|q| q.1 <= p.1));
        }
    }
}
