//! Seakeeping hydrodynamics from a database (`hydro.model = 2`, docs/model.md §3): the
//! infinite-frequency added mass, the wave excitation (Froude–Krylov plus diffraction)
//! per frequency and heading, and the radiation memory as passive resonators, all
//! computed by a boundary-element solver (`python -m rampcraft hydrodb`, Capytaine).
//!
//! The file's conventions are the project's (the tool converts them once): body axes x
//! forward, y to port, z up, modes surge, sway, heave, roll, pitch, yaw about G; time
//! factor e^{+iωt}, so a wave of complex elevation Z at the hull's centre
//! (η = Re Z = a cos(ωt − k(x cos β + y sin β))) loads the hull with Re(X(ω, β_r) Z).
//!
//! Radiation (Cummins): F = −A∞ ν̇ − ∫ K(t − s) ν(s) ds with
//! K(s) ≈ Σ_n d_n d_nᵀ s / (s² + 2 ζ_n ω_n s + ω_n²). Each term is a damped resonator
//! x'' + 2 ζ ω x' + ω² x = d·ν whose rate x' gives the force −d x'. Its stored energy
//! ½(x'² + ω² x²) changes by d·ν x' − 2 ζ ω x'², so the radiation states can only take
//! energy from the vessel's motion and dissipate it.

// Mode-indexed 6 × 6 algebra reads best with the indices written out.
#![allow(clippy::needless_range_loop)]

use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "rampcraft-hydrodb";
pub const VERSION: u32 = 1;

/// One resonator of the radiation memory.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Term {
    /// Natural frequency ω_n [rad/s].
    pub omega: f64,
    /// Damping ratio ζ_n.
    pub zeta: f64,
    /// Direction d_n in the velocity space (surge … yaw), with the term's weight in it.
    pub d: [f64; 6],
}

/// A hull's database, checked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HydroDb {
    pub name: String,
    /// Frequency grid [rad/s], increasing.
    pub omega: Vec<f64>,
    /// Heading grid \[rad\], uniform over the full circle from 0.
    pub heading: Vec<f64>,
    /// Added mass at infinite frequency, about G [kg, kg m, kg m²].
    pub a_inf: [[f64; 6]; 6],
    /// Excitation per (frequency, heading), per mode: real parts then imaginary parts.
    pub excitation: Vec<[f64; 12]>,
    pub terms: Vec<Term>,
    /// Water density and gravity the database was computed with.
    pub rho: f64,
    pub g: f64,
    /// The half cylinder's length and radius, where the database is of one \[m\].
    pub cylinder: Option<(f64, f64)>,
    /// The mean drift's quadratic forms, where the file has them.
    #[serde(default)]
    pub drift: Option<DriftForms>,
}

#[derive(Deserialize)]
struct RawHull {
    length: Option<f64>,
    radius: Option<f64>,
}

/// A list read with a bound on its length, refused as soon as it passes it: a crafted
/// file's list of 1e8 numbers would otherwise be held whole (1 GB) before its length is
/// checked. `N` is one more than the largest length the checks accept, so that they, not
/// this, name the limit of a list that is just too long.
struct Bounded<T, const N: usize>(Vec<T>);

impl<T, const N: usize> std::ops::Deref for Bounded<T, N> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.0
    }
}

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Bounded<T, N> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{Error, SeqAccess, Visitor};
        struct V<T, const N: usize>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for V<T, N> {
            type Value = Bounded<T, N>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "a list of fewer than {N} elements")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<Bounded<T, N>, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = a.next_element::<T>()? {
                    if v.len() == N {
                        return Err(A::Error::custom(format!(
                            "a list longer than {N} elements, more than a database may have"
                        )));
                    }
                    v.push(x);
                }
                Ok(Bounded(v))
            }
        }
        d.deserialize_seq(V::<T, N>(std::marker::PhantomData))
    }
}

#[derive(Deserialize)]
struct RawTerm {
    omega: f64,
    zeta: f64,
    direction: Bounded<f64, 7>,
}

#[derive(Deserialize)]
struct RawDb {
    format: String,
    version: u32,
    name: String,
    rho: f64,
    g: f64,
    hull: RawHull,
    modes: Bounded<String, 7>,
    omega: Bounded<f64, { MAX_FREQUENCIES + 1 }>,
    heading: Bounded<f64, { MAX_HEADINGS + 1 }>,
    added_mass_inf: Bounded<Bounded<f64, 7>, 7>,
    excitation_re: Table,
    excitation_im: Table,
    radiation_terms: Bounded<RawTerm, { MAX_TERMS + 1 }>,
    mean_drift: Option<RawDrift>,
}

/// A frequencies × headings × modes table read straight into one flat array (8 bytes a
/// number, not a vector per innermost triple), its sizes checked while it is read: no
/// more than [`MAX_FREQUENCIES`] × [`MAX_HEADINGS`] rows of 6 numbers, so a crafted file
/// cannot cost more memory than the largest database before it is refused.
///
/// `W` numbers a row (6 modes for the excitation) and at most `R` rows a frequency (the
/// headings, or the rows of a drift form).
struct Table<const W: usize = 6, const R: usize = MAX_HEADINGS> {
    values: Vec<f64>,
    /// Per frequency, the number of rows it has.
    rows: Vec<usize>,
}

impl<'de, const W: usize, const R: usize> Deserialize<'de> for Table<W, R> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{Error, SeqAccess, Visitor};
        struct Modes<'a, const W: usize>(&'a mut Vec<f64>);
        impl<'de, const W: usize> serde::de::DeserializeSeed<'de> for Modes<'_, W> {
            type Value = ();
            fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
                d.deserialize_seq(self)
            }
        }
        impl<'de, const W: usize> Visitor<'de> for Modes<'_, W> {
            type Value = ();
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "{W} numbers (a row)")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<(), A::Error> {
                let mut n = 0;
                while let Some(x) = a.next_element::<f64>()? {
                    n += 1;
                    if n > W {
                        return Err(A::Error::custom(format!("a row has more than {W} numbers")));
                    }
                    self.0.push(x);
                }
                if n != W {
                    return Err(A::Error::custom(format!("a row has {n} numbers, not {W}")));
                }
                Ok(())
            }
        }
        struct Headings<'a, const W: usize, const R: usize>(&'a mut Vec<f64>);
        impl<'de, const W: usize, const R: usize> serde::de::DeserializeSeed<'de> for Headings<'_, W, R> {
            type Value = usize;
            fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
                d.deserialize_seq(self)
            }
        }
        impl<'de, const W: usize, const R: usize> Visitor<'de> for Headings<'_, W, R> {
            type Value = usize;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of rows")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<usize, A::Error> {
                let mut n = 0;
                while a.next_element_seed(Modes::<W>(&mut *self.0))?.is_some() {
                    n += 1;
                    if n > R {
                        return Err(A::Error::custom(format!(
                            "a frequency has more than {R} rows"
                        )));
                    }
                }
                Ok(n)
            }
        }
        struct Frequencies<const W: usize, const R: usize>;
        impl<'de, const W: usize, const R: usize> Visitor<'de> for Frequencies<W, R> {
            type Value = Table<W, R>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a frequencies × rows × numbers table")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> Result<Table<W, R>, A::Error> {
                let mut t = Table { values: Vec::new(), rows: Vec::new() };
                while let Some(n) = a.next_element_seed(Headings::<W, R>(&mut t.values))? {
                    t.rows.push(n);
                    if t.rows.len() > MAX_FREQUENCIES {
                        return Err(A::Error::custom(format!(
                            "more than {MAX_FREQUENCIES} frequencies"
                        )));
                    }
                }
                Ok(t)
            }
        }
        d.deserialize_seq(Frequencies::<W, R>)
    }
}

impl<const W: usize, const R: usize> Table<W, R> {
    /// The table's numbers, checked to be `nw` frequencies × `rows` rows of `W`, finite.
    fn checked(&self, name: &str, nw: usize, rows: usize) -> Result<&[f64], String> {
        if self.rows.len() != nw || self.rows.iter().any(|&r| r != rows) {
            return Err(format!("{name} must be {nw} × {rows} × {W}"));
        }
        if let Some(i) = self.values.iter().position(|x| !x.is_finite()) {
            let (w, r, m) = (i / (W * rows), (i / W) % rows, i % W);
            return Err(format!("{name}[{w}][{r}][{m}] is {}", self.values[i]));
        }
        Ok(&self.values)
    }
}

/// The `mean_drift` field of a database: only its quadratic forms are read.
#[derive(Deserialize)]
struct RawDrift {
    quadratic: Option<RawForms>,
}

#[derive(Deserialize)]
struct RawForms {
    dd: Table<3, MAX_HEADINGS>,
    dr_re: Table<6, { 3 * MAX_HEADINGS }>,
    dr_im: Table<6, { 3 * MAX_HEADINGS }>,
    rr_re: Table<6, 18>,
    rr_im: Table<6, 18>,
}

/// A 6 × 6 complex matrix, (re, im) per entry.
pub type Form6 = [[(f64, f64); 6]; 6];

/// The mean wave drift of any motions, as quadratic forms (`mean_drift.quadratic`,
/// fmu-src/ship-ramp-ship/hydro/README.md): for motions ξ per metre of wave amplitude
/// (about G in body axes, time factor e^{+iωt}, relative to the elevation at the hull's
/// centre), the drift per unit amplitude squared of each load l (surge, sway, yaw) is
/// D_l = dd_l + 2 Re(Σ_j dr_lj ξ_j) + Σ_ij conj(ξ_i) rr_lij ξ_j.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriftForms {
    /// Per (frequency, heading), per load.
    pub dd: Vec<[f64; 3]>,
    /// Per (frequency, heading), per load, per mode: (re, im).
    pub dr: Vec<[[(f64, f64); 6]; 3]>,
    /// Per frequency, per load, 6 × 6: (re, im).
    pub rr: Vec<[Form6; 3]>,
}

impl DriftForms {
    fn from_raw(raw: &RawForms, nw: usize, nb: usize) -> Result<Self, String> {
        let dd = raw.dd.checked("mean_drift.quadratic.dd", nw, nb)?;
        let dr_re = raw.dr_re.checked("mean_drift.quadratic.dr_re", nw, 3 * nb)?;
        let dr_im = raw.dr_im.checked("mean_drift.quadratic.dr_im", nw, 3 * nb)?;
        let rr_re = raw.rr_re.checked("mean_drift.quadratic.rr_re", nw, 18)?;
        let rr_im = raw.rr_im.checked("mean_drift.quadratic.rr_im", nw, 18)?;
        let forms = DriftForms {
            dd: dd.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            dr: (0..nw * nb)
                .map(|wb| {
                    std::array::from_fn(|l| {
                        std::array::from_fn(|j| {
                            let i = (wb * 3 + l) * 6 + j;
                            (dr_re[i], dr_im[i])
                        })
                    })
                })
                .collect(),
            rr: (0..nw)
                .map(|w| {
                    std::array::from_fn(|l| {
                        std::array::from_fn(|i| {
                            std::array::from_fn(|j| {
                                let k = ((w * 3 + l) * 6 + i) * 6 + j;
                                (rr_re[k], rr_im[k])
                            })
                        })
                    })
                })
                .collect(),
        };
        forms.check(nw, nb)?;
        Ok(forms)
    }

    /// Sizes, finite numbers and Hermitian `rr` (a form whose value is real), as read.
    fn check(&self, nw: usize, nb: usize) -> Result<(), String> {
        if self.dd.len() != nw * nb || self.dr.len() != nw * nb || self.rr.len() != nw {
            return Err(
                "mean_drift.quadratic does not match the frequency and heading grids".into()
            );
        }
        let finite = self.dd.iter().flatten().all(|x| x.is_finite())
            && self.dr.iter().flatten().flatten().all(|(a, b)| a.is_finite() && b.is_finite())
            && self
                .rr
                .iter()
                .flatten()
                .flatten()
                .flatten()
                .all(|(a, b)| a.is_finite() && b.is_finite());
        if !finite {
            return Err("mean_drift.quadratic has a number that is not finite".into());
        }
        for (w, r) in self.rr.iter().enumerate() {
            for (l, m) in r.iter().enumerate() {
                let scale =
                    m.iter().flatten().map(|(a, b)| a.abs().max(b.abs())).fold(0.0, f64::max);
                for i in 0..6 {
                    for j in 0..6 {
                        let (a, b) = (m[i][j], m[j][i]);
                        if (a.0 - b.0).abs() > 1e-6 * scale || (a.1 + b.1).abs() > 1e-6 * scale {
                            return Err(format!(
                                "mean_drift.quadratic.rr[{w}][{l}] is not Hermitian at [{i}][{j}]"
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// D per load at grid frequency `wi` and grid heading `bi` for motions `xi`.
    pub fn value(&self, nb: usize, wi: usize, bi: usize, xi: &[(f64, f64); 6]) -> [f64; 3] {
        let (dd, dr, rr) = (&self.dd[wi * nb + bi], &self.dr[wi * nb + bi], &self.rr[wi]);
        std::array::from_fn(|l| {
            let mut d = dd[l];
            for j in 0..6 {
                let (a, b) = dr[l][j];
                d += 2.0 * (a * xi[j].0 - b * xi[j].1);
            }
            for i in 0..6 {
                for j in 0..6 {
                    // Re(conj(x_i) q x_j)
                    let (qr, qi) = rr[l][i][j];
                    let (pr, pi) = (qr * xi[j].0 - qi * xi[j].1, qr * xi[j].1 + qi * xi[j].0);
                    d += xi[i].0 * pr + xi[i].1 * pi;
                }
            }
            d
        })
    }
}

const MODES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
/// Largest sizes a database may have (the checks keep a crafted file from costing
/// unbounded memory or time per step).
pub const MAX_FREQUENCIES: usize = 2000;
pub const MAX_HEADINGS: usize = 720;
pub const MAX_TERMS: usize = 2000;
pub const MAX_FILE_BYTES: u64 = 256 << 20;

impl HydroDb {
    /// Reads and checks a database file's text; the error names what is wrong.
    pub fn parse(text: &str) -> Result<Self, String> {
        let raw: RawDb =
            serde_json::from_str(text).map_err(|e| format!("not a hydrodynamic database: {e}"))?;
        if raw.format != FORMAT {
            return Err(format!("format is \"{}\", expected \"{FORMAT}\"", raw.format));
        }
        if raw.version != VERSION {
            return Err(format!(
                "version {} is not supported (this plant reads version {VERSION})",
                raw.version
            ));
        }
        if *raw.modes != MODES {
            return Err(format!("modes must be {MODES:?}"));
        }
        let (nw, nb) = (raw.omega.len(), raw.heading.len());
        if !(2..=MAX_FREQUENCIES).contains(&nw) {
            return Err(format!("{nw} frequencies: between 2 and {MAX_FREQUENCIES} are needed"));
        }
        if !(2..=MAX_HEADINGS).contains(&nb) {
            return Err(format!("{nb} headings: between 2 and {MAX_HEADINGS} are needed"));
        }
        if raw.radiation_terms.len() > MAX_TERMS {
            return Err(format!(
                "{} radiation terms: at most {MAX_TERMS}",
                raw.radiation_terms.len()
            ));
        }
        let finite =
            |x: f64, what: &str| if x.is_finite() { Ok(x) } else { Err(format!("{what} is {x}")) };
        if !(raw.omega[0] > 0.0)
            || raw.omega.windows(2).any(|w| !(w[1] > w[0]))
            || !raw.omega[nw - 1].is_finite()
        {
            return Err("omega must be positive, finite and increasing".into());
        }
        let step = 2.0 * std::f64::consts::PI / nb as f64;
        for (i, b) in raw.heading.iter().enumerate() {
            if !((b - i as f64 * step).abs() <= 1e-9) {
                return Err(format!("heading[{i}] = {b}: headings must be uniform over the full circle from 0 ({nb} of {step} rad)"));
            }
        }
        let mut a_inf = [[0.0; 6]; 6];
        if raw.added_mass_inf.len() != 6 || raw.added_mass_inf.iter().any(|r| r.len() != 6) {
            return Err("added_mass_inf must be 6 × 6".into());
        }
        for i in 0..6 {
            for j in 0..6 {
                a_inf[i][j] =
                    finite(raw.added_mass_inf[i][j], &format!("added_mass_inf[{i}][{j}]"))?;
            }
        }
        for i in 0..6 {
            for j in 0..i {
                let (a, b) = (a_inf[i][j], a_inf[j][i]);
                let scale = (a_inf[i][i].abs() * a_inf[j][j].abs()).sqrt();
                if (a - b).abs() > 1e-3 * scale {
                    return Err(format!(
                        "added_mass_inf is not symmetric: [{i}][{j}] = {a}, [{j}][{i}] = {b}"
                    ));
                }
            }
        }
        let mut excitation = vec![[0.0; 12]; nw * nb];
        for (part, table) in [(0usize, &raw.excitation_re), (6usize, &raw.excitation_im)] {
            let name = if part == 0 { "excitation_re" } else { "excitation_im" };
            if table.rows.len() != nw || table.rows.iter().any(|&r| r != nb) {
                return Err(format!(
                    "{name} must be {nw} × {nb} × 6 (frequencies × headings × modes)"
                ));
            }
            for (i, x) in table.values.iter().enumerate() {
                let (w, b, m) = (i / (6 * nb), (i / 6) % nb, i % 6);
                excitation[w * nb + b][part + m] = finite(*x, &format!("{name}[{w}][{b}][{m}]"))?;
            }
        }
        let mut terms = Vec::with_capacity(raw.radiation_terms.len());
        for (n, t) in raw.radiation_terms.iter().enumerate() {
            if !(t.omega > 0.0 && t.omega.is_finite() && t.zeta > 0.0 && t.zeta.is_finite()) {
                return Err(format!(
                    "radiation_terms[{n}]: omega = {} and zeta = {} must be positive and finite",
                    t.omega, t.zeta
                ));
            }
            let d: [f64; 6] = t
                .direction
                .as_slice()
                .try_into()
                .map_err(|_| format!("radiation_terms[{n}].direction must have 6 entries"))?;
            for (m, x) in d.iter().enumerate() {
                finite(*x, &format!("radiation_terms[{n}].direction[{m}]"))?;
            }
            terms.push(Term { omega: t.omega, zeta: t.zeta, d });
        }
        for (x, what) in [(raw.rho, "rho"), (raw.g, "g")] {
            if !(x > 0.0 && x.is_finite()) {
                return Err(format!("{what} = {x} must be positive"));
            }
        }
        let cylinder = match (raw.hull.length, raw.hull.radius) {
            (Some(l), Some(r)) => Some((l, r)),
            _ => None,
        };
        let drift = match raw.mean_drift.as_ref().and_then(|d| d.quadratic.as_ref()) {
            Some(forms) => Some(DriftForms::from_raw(forms, nw, nb)?),
            None => None,
        };
        Ok(HydroDb {
            drift,
            name: raw.name,
            omega: raw.omega.0,
            heading: raw.heading.0,
            a_inf,
            excitation,
            terms,
            rho: raw.rho,
            g: raw.g,
            cylinder,
        })
    }

    /// Reads a database file.
    pub fn load(path: &std::path::Path) -> Result<Self, String> {
        use std::io::Read;
        let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
        // A regular file only: a device or a pipe could be read for ever.
        if !meta.is_file() {
            return Err(format!("{}: not a regular file", path.display()));
        }
        let mut text = String::new();
        let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        file.take(MAX_FILE_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(format!(
                "{}: more than a database may have ({} MiB)",
                path.display(),
                MAX_FILE_BYTES >> 20
            ));
        }
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The checks of `parse` on a database that came another way (a restored state).
    pub fn check(&self) -> Result<(), String> {
        let nb = self.heading.len();
        let ok = self.omega.len() >= 2
            && self.omega.len() <= MAX_FREQUENCIES
            && (2..=MAX_HEADINGS).contains(&nb)
            && self.terms.len() <= MAX_TERMS
            && self.excitation.len() == self.omega.len() * nb
            && self.omega[0] > 0.0
            && self.omega.windows(2).all(|w| w[1] > w[0])
            && self.omega.iter().chain(&self.heading).all(|x| x.is_finite())
            && self.a_inf.iter().flatten().all(|x| x.is_finite())
            && self.excitation.iter().flatten().all(|x| x.is_finite())
            && self.terms.iter().all(|t| {
                t.omega > 0.0
                    && t.zeta > 0.0
                    && t.omega.is_finite()
                    && t.zeta.is_finite()
                    && t.d.iter().all(|x| x.is_finite())
            });
        if !ok {
            return Err(format!("the hydrodynamic database {} is malformed", self.name));
        }
        match &self.drift {
            Some(d) => d.check(self.omega.len(), nb).map_err(|e| format!("{}: {e}", self.name)),
            None => Ok(()),
        }
    }

    /// Number of radiation states (two per term).
    pub fn states(&self) -> usize {
        2 * self.terms.len()
    }

    /// The largest |eigenvalue| of the radiation states [1/s] (for the step rule).
    pub fn fastest_rate(&self) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                if t.zeta <= 1.0 {
                    t.omega
                } else {
                    t.omega * (t.zeta + (t.zeta * t.zeta - 1.0).sqrt())
                }
            })
            .fold(0.0, f64::max)
    }

    /// The excitation per unit complex elevation at frequency `w` and relative heading
    /// `beta` (linear in frequency, then in heading; constant beyond the frequency grid):
    /// (real parts, imaginary parts) per mode.
    pub fn excitation(&self, w: f64, beta: f64) -> ([f64; 6], [f64; 6]) {
        let e = self.at(w, beta);
        (std::array::from_fn(|m| e[m]), std::array::from_fn(|m| e[6 + m]))
    }

    /// As [`HydroDb::excitation`], real parts then imaginary parts in one array.
    pub fn at(&self, w: f64, beta: f64) -> [f64; 12] {
        let (i0, fw) = self.frequency_weight(w);
        let (j0, j1, fb) = self.heading_weight(beta);
        blend(&self.row(i0, fw, j0), &self.row(i0, fw, j1), fb)
    }

    /// The excitation at frequency `w` for every heading of the grid (what
    /// [`HydroDb::excitation`] interpolates between, for a component whose frequency
    /// does not change).
    pub fn at_frequency(&self, w: f64) -> Vec<[f64; 12]> {
        let (i0, fw) = self.frequency_weight(w);
        (0..self.heading.len()).map(|b| self.row(i0, fw, b)).collect()
    }

    /// `table` (from [`HydroDb::at_frequency`]) at relative heading `beta`: the same
    /// numbers as [`HydroDb::excitation`], bit for bit.
    pub fn at_heading(&self, table: &[[f64; 12]], beta: f64) -> [f64; 12] {
        let (j0, j1, fb) = self.heading_weight(beta);
        blend(&table[j0], &table[j1], fb)
    }

    /// The grid interval of frequency `w` and its weight in it (constant beyond the grid).
    pub fn frequency_weight(&self, w: f64) -> (usize, f64) {
        grid_weight(&self.omega, w)
    }

    /// The grid headings either side of `beta` and its weight between them.
    pub fn heading_weight(&self, beta: f64) -> (usize, usize, f64) {
        let nb = self.heading.len();
        let step = 2.0 * std::f64::consts::PI / nb as f64;
        let x = beta.rem_euclid(2.0 * std::f64::consts::PI) / step;
        let j0 = (x.floor() as usize).min(nb - 1);
        (j0, (j0 + 1) % nb, x - j0 as f64)
    }

    fn row(&self, i0: usize, fw: f64, b: usize) -> [f64; 12] {
        let nb = self.heading.len();
        blend(&self.excitation[i0 * nb + b], &self.excitation[(i0 + 1) * nb + b], fw)
    }

    /// The radiation force on the vessel from its states `x` (x_n, x_n' per term), in body
    /// axes (force, moment).
    pub fn radiation_force(&self, x: &[f64]) -> [f64; 6] {
        let mut f = [0.0; 6];
        for (t, s) in self.terms.iter().zip(x.chunks_exact(2)) {
            for m in 0..6 {
                f[m] -= t.d[m] * s[1];
            }
        }
        f
    }

    /// The states' rates for vessel velocity `nu` (u, ω in body axes).
    pub fn radiation_rates(&self, x: &[f64], nu: &[f64; 6], out: &mut [f64]) {
        for ((t, s), o) in self.terms.iter().zip(x.chunks_exact(2)).zip(out.chunks_exact_mut(2)) {
            let u: f64 = (0..6).map(|m| t.d[m] * nu[m]).sum();
            o[0] = s[1];
            o[1] = u - 2.0 * t.zeta * t.omega * s[1] - t.omega * t.omega * s[0];
        }
    }

    /// Energy held by the radiation states \[J\].
    pub fn stored_energy(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .zip(x.chunks_exact(2))
            .map(|(t, s)| 0.5 * (s[1] * s[1] + t.omega * t.omega * s[0] * s[0]))
            .sum()
    }

    /// K(iω) of the fitted radiation (for checks against the database).
    pub fn fitted_kernel(&self, w: f64) -> [[(f64, f64); 6]; 6] {
        let mut k = [[(0.0, 0.0); 6]; 6];
        for t in &self.terms {
            // g = iω / (ω_n² − ω² + 2iζω_nω)
            let (dr, di) = (t.omega * t.omega - w * w, 2.0 * t.zeta * t.omega * w);
            let den = dr * dr + di * di;
            let (gr, gi) = (w * di / den, w * dr / den);
            for i in 0..6 {
                for j in 0..6 {
                    let c = t.d[i] * t.d[j];
                    k[i][j].0 += c * gr;
                    k[i][j].1 += c * gi;
                }
            }
        }
        k
    }
}

/// The interval of an increasing grid (two or more points) that `w` falls in and its
/// weight in it: the first interval's start below the grid, the last one's end above it.
pub fn grid_weight(grid: &[f64], w: f64) -> (usize, f64) {
    let n = grid.len();
    if w <= grid[0] {
        (0, 0.0)
    } else if w >= grid[n - 1] {
        (n - 2, 1.0)
    } else {
        let i = (grid.partition_point(|&x| x <= w) - 1).min(n - 2);
        (i, (w - grid[i]) / (grid[i + 1] - grid[i]))
    }
}

/// a + f (b − a), per entry.
fn blend(a: &[f64; 12], b: &[f64; 12], f: f64) -> [f64; 12] {
    std::array::from_fn(|m| a[m] + f * (b[m] - a[m]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> String {
        let exc = |v: f64| {
            format!(
                "[[{}],[{}]]",
                [v; 6].map(|x| x.to_string()).join(","),
                [v; 6].map(|x| x.to_string()).join(",")
            )
        };
        let table = |v: f64| format!("[{},{}]", exc(v), exc(2.0 * v));
        format!(
            r#"{{"format":"rampcraft-hydrodb","version":1,"name":"tiny","rho":1025,"g":9.81,"hull":{{}},"modes":["surge","sway","heave","roll","pitch","yaw"],
            "omega":[0.5,1.0],"heading":[0,3.141592653589793],"added_mass_inf":[[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]],
            "excitation_re":{},"excitation_im":{},"radiation_terms":[{{"omega":1.0,"zeta":0.5,"direction":[0,0,2,0,0,0]}}]}}"#,
            table(1.0),
            table(3.0)
        )
    }

    #[test]
    fn parses_and_interpolates() {
        let db = HydroDb::parse(&tiny()).unwrap();
        db.check().unwrap();
        // Halfway in frequency: between 1 and 2; heading π/2: between the two headings'
        // equal values; beyond the grid: the end value.
        let (re, im) = db.excitation(0.75, 0.5 * std::f64::consts::PI);
        assert!((re[2] - 1.5).abs() < 1e-12 && (im[2] - 4.5).abs() < 1e-12, "{re:?} {im:?}");
        assert_eq!(db.excitation(5.0, 0.0).0[0], 2.0);
        assert_eq!(db.excitation(0.1, -2.0 * std::f64::consts::PI).0[0], 1.0);
        // K(iω) of one term at its natural frequency: d² / (2 ζ ω_n), real.
        let k = db.fitted_kernel(1.0);
        assert!((k[2][2].0 - 4.0).abs() < 1e-12 && k[2][2].1.abs() < 1e-12);
    }

    #[test]
    fn malformed_databases_are_named() {
        let good = tiny();
        for (from, to, needle) in [
            ("\"version\":1", "\"version\":7", "version 7"),
            ("\"omega\":[0.5,1.0]", "\"omega\":[1.0,0.5]", "increasing"),
            ("\"zeta\":0.5", "\"zeta\":-0.5", "radiation_terms[0]"),
            ("[0,0,2,0,0,0]", "[0,0,2,0,0]", "6 entries"),
            ("\"heading\":[0,3.141592653589793]", "\"heading\":[0,3]", "heading[1]"),
            ("[[1,0,0,0,0,0],[0,1", "[[1,0,5,0,0,0],[0,1", "not symmetric"),
            ("rampcraft-hydrodb", "other", "format"),
        ] {
            assert!(good.contains(from), "{from}");
            let e = HydroDb::parse(&good.replacen(from, to, 1)).unwrap_err();
            assert!(e.contains(needle), "{e} should name {needle}");
        }
        // A list far longer than a database may have is refused while it is read (at its
        // 2002nd frequency), not held whole first.
        let long = format!("\"omega\":[{}]", vec!["0.5"; 1_000_000].join(","));
        let e = HydroDb::parse(&good.replacen("\"omega\":[0.5,1.0]", &long, 1)).unwrap_err();
        assert!(e.contains("a list longer than 2001 elements"), "{e}");
        let e = HydroDb::parse(&good.replacen(
            "[0,0,2,0,0,0]",
            &format!("[{}]", vec!["0"; 100].join(",")),
            1,
        ))
        .unwrap_err();
        assert!(e.contains("a list longer than 7 elements"), "{e}");
        let e =
            HydroDb::parse(&good.replacen("[[1,1,1,1,1,1]", "[[1,1,1,1,1,1e999]", 1)).unwrap_err();
        assert!(
            e.contains("excitation_re[0][0][5]") || e.contains("not a hydrodynamic database"),
            "{e}"
        );
    }

    #[test]
    fn an_oversized_table_is_refused_while_it_is_read() {
        // Regression: a 240 MB file was read whole into nested vectors (2 GB) before its
        // shape was checked. Now each table is counted as it is read.
        let good = tiny();
        let modes = "[1,1,1,1,1,1]";
        let many_frequencies =
            format!("[{}]", vec![format!("[{modes}]"); MAX_FREQUENCIES + 1].join(","));
        let many_headings = format!("[[{}]]", vec![modes; MAX_HEADINGS + 1].join(","));
        for (table, needle) in [
            (many_frequencies, format!("more than {MAX_FREQUENCIES} frequencies")),
            (many_headings, format!("more than {MAX_HEADINGS} rows")),
            ("[[[1,1,1,1,1,1,1]]]".to_string(), "more than 6 numbers".to_string()),
            ("[[[1,1,1]]]".to_string(), "3 numbers, not 6".to_string()),
        ] {
            let start = good.find("\"excitation_re\":").unwrap() + "\"excitation_re\":".len();
            let end = good.find(",\"excitation_im\"").unwrap();
            let text = format!("{}{table}{}", &good[..start], &good[end..]);
            let e = HydroDb::parse(&text).unwrap_err();
            assert!(e.contains(&needle), "{e} should say {needle}");
        }
    }

    /// `tiny()` with drift forms: `rr` at frequency 0, load 2, entry [0][1] replaced.
    fn with_forms(rr01: &str) -> String {
        let rows = |n: usize, w: usize| {
            format!("[{}]", vec![format!("[{}]", vec!["0"; w].join(",")); n].join(","))
        };
        let table = |n: usize, w: usize| format!("[{},{}]", rows(n, w), rows(n, w));
        let mut rr: Vec<Vec<String>> = vec![vec!["0".to_string(); 6]; 18];
        rr[12][1] = rr01.to_string();
        rr[12][0] = "1".to_string();
        let rr0 = format!(
            "[{}]",
            rr.iter().map(|r| format!("[{}]", r.join(","))).collect::<Vec<_>>().join(",")
        );
        let forms = format!(
            r#""mean_drift":{{"quadratic":{{"dd":{},"dr_re":{},"dr_im":{},"rr_re":[{rr0},{}],"rr_im":{}}}}}"#,
            table(2, 3),
            table(6, 6),
            table(6, 6),
            rows(18, 6),
            table(18, 6)
        );
        let t = tiny();
        format!("{},{forms}}}", &t[..t.rfind('}').unwrap()])
    }

    #[test]
    fn drift_forms_are_read_and_checked() {
        // A Hermitian rr (real symmetric here) is read; the form's value is the entry
        // times the motions.
        let db = HydroDb::parse(&with_forms("0")).unwrap();
        let forms = db.drift.as_ref().unwrap();
        let xi = [(2.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0)];
        assert_eq!(forms.value(2, 0, 0, &xi), [0.0, 0.0, 4.0]);
        db.check().unwrap();
        // Not Hermitian (rr[0][1] without rr[1][0]), or not finite: refused, named.
        let e = HydroDb::parse(&with_forms("0.5")).unwrap_err();
        assert!(e.contains("mean_drift.quadratic.rr[0][2] is not Hermitian at [0][1]"), "{e}");
        let e = HydroDb::parse(&with_forms("1e999")).unwrap_err();
        assert!(e.contains("not a hydrodynamic database") || e.contains("inf"), "{e}");
        // Forms of another grid are refused.
        let e = HydroDb::parse(
            &with_forms("0").replace(r#""dd":[[[0,0,0],[0,0,0]],"#, r#""dd":[[[0,0,0]],"#),
        )
        .unwrap_err();
        assert!(e.contains("mean_drift.quadratic.dd must be 2 × 2 × 3"), "{e}");
        // A restored database whose forms went wrong is refused too.
        let mut bad = db.clone();
        bad.drift.as_mut().unwrap().rr[0][2][0][1] = (f64::NAN, 0.0);
        assert!(bad.check().unwrap_err().contains("not finite"));
    }

    #[test]
    fn only_regular_files_are_read() {
        let e = HydroDb::load(std::path::Path::new("/dev/zero")).unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
        let e = HydroDb::load(std::path::Path::new("/nonexistent/db.json")).unwrap_err();
        assert!(e.contains("/nonexistent/db.json"), "{e}");
    }

    #[test]
    fn radiation_states_only_dissipate() {
        let db = HydroDb::parse(&tiny()).unwrap();
        // Driven at changing velocities, the energy taken from the motion, ∫ d·ν x' dt, is
        // never less than what the states hold (the rest is dissipated), and the
        // dissipation is real: at the end the states hold less than was taken.
        // RK4 on the states with the work W' = −F·ν as one more state.
        let n = db.states();
        let h = 1e-3;
        let nu_at = |t: f64| [0.0, 0.0, (12.3 * t).sin() + (7.1 * t).cos(), 0.0, 0.0, 0.0];
        let rhs = |t: f64, y: &[f64]| {
            let nu = nu_at(t);
            let mut d = vec![0.0; n + 1];
            db.radiation_rates(&y[..n], &nu, &mut d[..n]);
            d[n] = -(0..6).map(|m| db.radiation_force(&y[..n])[m] * nu[m]).sum::<f64>();
            d
        };
        let mut y = vec![0.0; n + 1];
        for i in 0..20_000 {
            let t = i as f64 * h;
            let k1 = rhs(t, &y);
            let y2: Vec<f64> = y.iter().zip(&k1).map(|(a, b)| a + 0.5 * h * b).collect();
            let k2 = rhs(t + 0.5 * h, &y2);
            let y3: Vec<f64> = y.iter().zip(&k2).map(|(a, b)| a + 0.5 * h * b).collect();
            let k3 = rhs(t + 0.5 * h, &y3);
            let y4: Vec<f64> = y.iter().zip(&k3).map(|(a, b)| a + h * b).collect();
            let k4 = rhs(t + h, &y4);
            for j in 0..=n {
                y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
            }
            let stored = db.stored_energy(&y[..n]);
            assert!(y[n] >= stored - 1e-9 * (1.0 + stored), "{} < {stored} at t = {t}", y[n]);
        }
        let (x, work) = (&y[..n], y[n]);
        assert!(db.stored_energy(x) < 0.5 * work, "{} of {work} stored", db.stored_energy(x));
    }
}
