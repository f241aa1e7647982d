//! The two hulls solved together (`python -m rampcraft hydrodb --pair`, format
//! `rampcraft-hydrodb-pair`; fmu-src/ship-ramp-ship/hydro/README.md): read for the linear
//! model, where the difference between the pair and each hull alone is added as a
//! [`Coupling`] (the hulls' hydrodynamic interaction: the radiation of one hull's motion
//! onto the other, and the excitation with the other hull in the water). The time-domain
//! plant does not use it.

use crate::hull::G;
use crate::plant::frequency::Coupling;
use nalgebra::{Complex, DMatrix, DVector};
use serde::Deserialize;

pub const FORMAT: &str = "rampcraft-hydrodb-pair";

#[derive(Deserialize)]
struct RawAlone {
    added_mass: Vec<Vec<Vec<f64>>>,
    radiation_damping: Vec<Vec<Vec<f64>>>,
    excitation_re: Vec<Vec<Vec<f64>>>,
    excitation_im: Vec<Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
struct RawPair {
    ramp_length: f64,
    centres: Vec<Vec<f64>>,
    added_mass: Vec<Vec<Vec<f64>>>,
    radiation_damping: Vec<Vec<Vec<f64>>>,
    excitation_re: Vec<Vec<Vec<f64>>>,
    excitation_im: Vec<Vec<Vec<f64>>>,
}

#[derive(Deserialize)]
struct RawHull {
    omega_valid_max: f64,
}

#[derive(Deserialize)]
struct Raw {
    format: String,
    omega: Vec<f64>,
    heading: Vec<f64>,
    hulls: std::collections::BTreeMap<String, RawHull>,
    alone: std::collections::BTreeMap<String, RawAlone>,
    pairs: Vec<RawPair>,
}

/// Per frequency, the 12 × 12 difference of added mass and damping, and per frequency
/// and heading the 12 differences of excitation (each hull's referred to its own centre).
#[derive(Debug)]
pub struct Interaction {
    pub ramp_length: f64,
    pub omega: Vec<f64>,
    pub heading: Vec<f64>,
    /// Each hull's centre [x, y] \[m\].
    pub centres: [[f64; 2]; 2],
    /// Where the coarser mesh stops resolving the waves (eight panels a wavelength) [rad/s]:
    /// above it the coupling is left out.
    pub omega_valid: f64,
    d_added: Vec<DMatrix<f64>>,
    d_damping: Vec<DMatrix<f64>>,
    /// Per frequency × heading.
    d_excitation: Vec<DVector<Complex<f64>>>,
}

fn matrix(rows: &[Vec<f64>], n: usize, what: &str) -> Result<DMatrix<f64>, String> {
    if rows.len() != n || rows.iter().any(|r| r.len() != n) {
        return Err(format!("{what} must be {n} × {n}"));
    }
    let m = DMatrix::from_fn(n, n, |i, j| rows[i][j]);
    if m.iter().any(|x| !x.is_finite()) {
        return Err(format!("{what} has a number that is not finite"));
    }
    Ok(m)
}

impl Interaction {
    /// The pair of `ramp_length` in the file at `path`, checked; the error names what is
    /// wrong.
    pub fn load(path: &std::path::Path, ramp_length: f64) -> Result<Self, String> {
        let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
        if !meta.is_file() || meta.len() > crate::hydro::MAX_FILE_BYTES {
            return Err(format!(
                "{}: not a regular file of at most {} MiB",
                path.display(),
                crate::hydro::MAX_FILE_BYTES >> 20
            ));
        }
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let raw: Raw = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a pair database: {e}", path.display()))?;
        if raw.format != FORMAT {
            return Err(format!(
                "{}: format is \"{}\", expected \"{FORMAT}\"",
                path.display(),
                raw.format
            ));
        }
        let (nw, nb) = (raw.omega.len(), raw.heading.len());
        if nw < 2 || nb < 2 || raw.omega.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(format!(
                "{}: omega must increase, with 2 or more frequencies and headings",
                path.display()
            ));
        }
        let step = 2.0 * std::f64::consts::PI / nb as f64;
        if raw.heading.iter().enumerate().any(|(i, b)| !((b - i as f64 * step).abs() <= 1e-9)) {
            return Err(format!(
                "{}: headings must be uniform over the full circle from 0",
                path.display()
            ));
        }
        let omega_valid = ["sea-base", "t-craft"]
            .iter()
            .map(|n| raw.hulls.get(*n).map(|h| h.omega_valid_max))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| {
                format!("{}: hulls.sea-base and hulls.t-craft are needed", path.display())
            })?
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        if !(omega_valid > 0.0) {
            return Err(format!("{}: omega_valid_max must be positive", path.display()));
        }
        let lengths: Vec<f64> = raw.pairs.iter().map(|p| p.ramp_length).collect();
        let pair =
            raw.pairs.iter().find(|p| (p.ramp_length - ramp_length).abs() < 1e-9).ok_or_else(
                || {
                    format!(
                        "{}: no pair at a ramp of {ramp_length} m (it has {lengths:?})",
                        path.display()
                    )
                },
            )?;
        let names = ["sea-base", "t-craft"];
        let alone: Vec<&RawAlone> = names
            .iter()
            .map(|n| raw.alone.get(*n).ok_or_else(|| format!("{}: no alone.{n}", path.display())))
            .collect::<Result<_, _>>()?;
        let sizes = |t: &[Vec<Vec<f64>>]| t.len() == nw && t.iter().all(|r| r.len() == nb);
        if !sizes(&pair.excitation_re)
            || !sizes(&pair.excitation_im)
            || alone.iter().any(|a| !sizes(&a.excitation_re) || !sizes(&a.excitation_im))
            || pair.added_mass.len() != nw
            || pair.radiation_damping.len() != nw
        {
            return Err(format!(
                "{}: the tables must be {nw} frequencies (× {nb} headings)",
                path.display()
            ));
        }
        let mut d_added = Vec::with_capacity(nw);
        let mut d_damping = Vec::with_capacity(nw);
        let mut d_excitation = Vec::with_capacity(nw * nb);
        for w in 0..nw {
            let mut da =
                matrix(pair.added_mass.get(w).ok_or("added_mass is short")?, 12, "added_mass")?;
            let mut db = matrix(
                pair.radiation_damping.get(w).ok_or("radiation_damping is short")?,
                12,
                "radiation_damping",
            )?;
            for (h, a) in alone.iter().enumerate() {
                let am = matrix(
                    a.added_mass.get(w).ok_or("alone added_mass is short")?,
                    6,
                    "alone added_mass",
                )?;
                let bm = matrix(
                    a.radiation_damping.get(w).ok_or("alone radiation_damping is short")?,
                    6,
                    "alone radiation_damping",
                )?;
                for i in 0..6 {
                    for j in 0..6 {
                        da[(6 * h + i, 6 * h + j)] -= am[(i, j)];
                        db[(6 * h + i, 6 * h + j)] -= bm[(i, j)];
                    }
                }
            }
            d_added.push(da);
            d_damping.push(db);
            for b in 0..nb {
                let row = |t: &[Vec<Vec<f64>>], n: usize| -> Result<Vec<f64>, String> {
                    let r =
                        t.get(w).and_then(|x| x.get(b)).ok_or("an excitation table is short")?;
                    if r.len() != n || r.iter().any(|x| !x.is_finite()) {
                        return Err(format!("an excitation row must be {n} finite numbers"));
                    }
                    Ok(r.clone())
                };
                let (pr, pi) = (row(&pair.excitation_re, 12)?, row(&pair.excitation_im, 12)?);
                let mut x = DVector::from_fn(12, |m, _| Complex::new(pr[m], pi[m]));
                for (h, a) in alone.iter().enumerate() {
                    let (ar, ai) = (row(&a.excitation_re, 6)?, row(&a.excitation_im, 6)?);
                    for m in 0..6 {
                        x[6 * h + m] -= Complex::new(ar[m], ai[m]);
                    }
                }
                d_excitation.push(x);
            }
        }
        let centre = |i: usize| -> Result<[f64; 2], String> {
            let c =
                pair.centres.get(i).filter(|c| c.len() == 2).ok_or("centres must be two [x, y]")?;
            Ok([c[0], c[1]])
        };
        Ok(Interaction {
            ramp_length,
            omega: raw.omega,
            heading: raw.heading,
            centres: [centre(0)?, centre(1)?],
            omega_valid,
            d_added,
            d_damping,
            d_excitation,
        })
    }

    /// The coupling at frequency ω (linear between the grid's frequencies, the end held
    /// below it; none above [`Interaction::omega_valid`], where the meshes do not resolve
    /// the waves) for waves travelling toward each of `headings` (in the world: direction
    /// of travel from +x, the hulls at rest with yaw 0; each must be a grid heading).
    pub fn coupling(&self, omega: f64, headings: &[f64]) -> Result<Coupling, String> {
        let nw = self.omega.len();
        if omega > self.omega_valid.min(self.omega[nw - 1]) {
            return Ok(Coupling {
                impedance: DMatrix::zeros(12, 12),
                forcing: vec![DVector::zeros(12); headings.len()],
            });
        }
        let (i, f) = crate::hydro::grid_weight(&self.omega, omega);
        let lerp = |a: &DMatrix<f64>, b: &DMatrix<f64>| a + (b - a) * f;
        let (da, db) = (
            lerp(&self.d_added[i], &self.d_added[i + 1]),
            lerp(&self.d_damping[i], &self.d_damping[i + 1]),
        );
        let iw = Complex::new(0.0, omega);
        let impedance = DMatrix::from_fn(12, 12, |r, c| -(iw * da[(r, c)] + db[(r, c)]));
        let nb = self.heading.len();
        let k = omega * omega / G;
        let forcing = headings
            .iter()
            .map(|&beta| {
                let step = 2.0 * std::f64::consts::PI / nb as f64;
                let x = beta.rem_euclid(2.0 * std::f64::consts::PI) / step;
                let bi = x.round() as usize % nb;
                if (x - x.round()).abs() > 1e-6 {
                    return Err(format!("heading {beta} rad is not one of the pair database's"));
                }
                let (x0, x1) =
                    (&self.d_excitation[i * nb + bi], &self.d_excitation[(i + 1) * nb + bi]);
                Ok(DVector::from_fn(12, |m, _| {
                    let c = self.centres[m / 6];
                    // Each hull's excitation is referred to its own centre; the model's
                    // forcing to the world's origin.
                    let shift =
                        Complex::new(0.0, -k * (c[0] * beta.cos() + c[1] * beta.sin())).exp();
                    (x0[m] + (x1[m] - x0[m]) * f) * shift
                }))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Coupling { impedance, forcing })
    }
}

/// The headline outputs the interaction is shown on ([`crate::plant::frequency::OUTPUTS`]
/// index, name with its unit, whether it is an angle shown in degrees).
pub const HEADLINE: [(usize, &str, bool); 5] = [
    (13, "attach.dz [m]", false),
    (11, "ramp.pitch [deg]", true),
    (10, "ramp.roll [deg]", true),
    (5, "tcraft.heave [m]", false),
    (7, "tcraft.pitch [deg]", true),
];

/// σ of the [`HEADLINE`] outputs in the sea `sp` (long-crested, travelling toward
/// `heading` from +x), each hull alone and with `pair`'s interaction, in the linear model:
/// PRY with the minimum springs, the T-Craft on station keeping, `hydro.model = 2` with
/// `dbs`, the pair's ramp length.
pub fn headline_sigmas(
    dbs: &[crate::hydro::HydroDb; 2],
    pair: &Interaction,
    sp: &crate::waves::Spectrum,
    heading: f64,
) -> Result<[(f64, f64); 5], String> {
    use crate::joints::{JointCase, MINIMUM_SPRINGS};
    use crate::plant::{Inputs, Plant, PlantParams, StationKeeping};
    let length = pair.ramp_length;
    let params = PlantParams {
        case: JointCase::PitchRollYaw,
        initial_heading: heading,
        initial_length: length,
        station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
        ..PlantParams::default()
    };
    let inp = Inputs {
        joints: MINIMUM_SPRINGS,
        cmd_heading: heading,
        cmd_length: length,
        ..Inputs::default()
    };
    let p = Plant::with_hydro(params, crate::waves::Sea::Regular, 0.94, 0.0, Some(dbs.clone()))?;
    let lin = p.frequency_model(&inp).map_err(|e| e.to_string())?;
    let mut var = [[0.0; 2]; HEADLINE.len()];
    for &(w, a, _) in &sp.comps {
        let cp = pair.coupling(w, &[heading])?;
        let alone = lin.outputs_of(&lin.body_responses(w, &[0.0]).map_err(|e| e.to_string())?[0]).0;
        let with = lin
            .outputs_of(&lin.coupled_responses(w, &[0.0], Some(&cp)).map_err(|e| e.to_string())?[0])
            .0;
        for (k, (i, _, _)) in HEADLINE.iter().enumerate() {
            var[k][0] += alone[*i].norm_sqr() * a * a / 2.0;
            var[k][1] += with[*i].norm_sqr() * a * a / 2.0;
        }
    }
    Ok(std::array::from_fn(|k| {
        let f = |v: f64| if HEADLINE[k].2 { v.sqrt().to_degrees() } else { v.sqrt() };
        (f(var[k][0]), f(var[k][1]))
    }))
}
