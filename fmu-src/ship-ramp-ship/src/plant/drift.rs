//! Wave drift from potential flow (`hydro.secondOrder = 1`, docs/model.md §3): the mean
//! and slowly varying second-order loads of the databases' drift forms
//! ([`crate::hydro::DriftForms`]) evaluated for the motions of the coupled system.
//!
//! The mean drift per unit amplitude squared D(ω, β) of a hull depends on how it moves.
//! Here the motions are the plant's own linear ones: the frequency-domain model
//! ([`super::frequency::Linear`]) about the rest state, with the joints and station keeping
//! of the inputs, gives each hull's six motions at every grid frequency and heading of its
//! database, and the forms turn them into D. These cells are computed the first time a
//! sea component needs them (at most once per grid frequency and run) and are part of the
//! state, so a restored state goes on with the same numbers.
//!
//! In a sea of components with complex elevations Z_j at the hull (Z_j = a_j e^{i(ω_j t + ε_j)}
//! there), the load is Newman's approximation (Newman 1974, "Second-order, slowly-varying
//! forces on vessels in irregular waves") of the difference-frequency quadratic transfer
//! function, T_jk ≈ √|D_j D_k| (s_j + s_k)/2 with s = sign D:
//!
//!   F(t) = Re(A conj(B)),  A = Σ_j √|D_j| Z_j,  B = Σ_j s_j √|D_j| Z_j,
//!
//! which has the mean Σ_j a_j² D_j (a regular wave's a² D) and only difference frequencies
//! (A conj(B) has no sum-frequency terms), at the cost of one pass over the components.

use super::frequency::Linear;
use super::{Divergence, Inputs, Plant, SecondOrder, BODY};
use crate::hull::G;
use crate::hydro::HydroDb;
use crate::waves::{Component, Sea, MAX_COMPONENTS};

/// Per vessel, per grid frequency of its database, D at every grid heading (surge, sway,
/// yaw per unit amplitude squared), where computed.
pub type DriftCells = [Vec<Option<Vec<[f64; 3]>>>; 2];

impl Plant {
    /// Computes the drift cells the sea's components need from now on, if any are missing.
    pub(super) fn ensure_drift(&mut self, inp: &Inputs) -> Result<(), Divergence> {
        if self.params.second_order != SecondOrder::Potential {
            return Ok(());
        }
        let Some(dbs) = &self.hydro else { return Ok(()) };
        let omegas: Vec<f64> = match &self.sea {
            Sea::Regular => vec![inp.omega],
            Sea::Spectrum(sp) => sp.comps.iter().take(MAX_COMPONENTS).map(|c| c.0).collect(),
            // The filter's component wanders in frequency: every cell of the grid.
            Sea::Saelid(_) => dbs[0].omega.iter().chain(&dbs[1].omega).copied().collect(),
        };
        let mut need: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
        for (vessel, db) in dbs.iter().enumerate() {
            let cells = &mut self.drift_cells[vessel];
            cells.resize(db.omega.len(), None);
            for &w in &omegas {
                let (i0, _) = db.frequency_weight(w);
                for i in [i0, i0 + 1] {
                    if cells[i].is_none() && !need[vessel].contains(&i) {
                        need[vessel].push(i);
                    }
                }
            }
        }
        if need.iter().all(Vec::is_empty) {
            return Ok(());
        }
        let dbs = dbs.clone();
        // The rest state of these parameters (not the current one): the cells do not depend
        // on when they are computed.
        let rest = Plant::with_hydro(
            self.params,
            Sea::Regular,
            self.design_amplitude,
            0.0,
            Some(*dbs.clone()),
        )
        .map_err(|_| Divergence::Singular { t: self.t })?;
        let linear = rest.frequency_model(inp)?;
        for (vessel, db) in dbs.iter().enumerate() {
            for &i in &need[vessel] {
                let cell = drift_cell(&linear, &rest, vessel, db, i)?;
                self.drift_cells[vessel][i] = Some(cell);
            }
        }
        Ok(())
    }

    /// The drift loads on `vessel` (body axes: surge, sway force, yaw moment) for the
    /// components `comps` whose phases at the hull have the cosines and sines `phase`,
    /// travelling at `beta` + their own direction relative to the hull.
    pub(super) fn drift_loads(
        &self,
        vessel: usize,
        db: &HydroDb,
        comps: &[Component],
        phase: (&[f64], &[f64]),
        beta: f64,
    ) -> [f64; 3] {
        let cells = &self.drift_cells[vessel];
        let (mut a, mut b) = ([(0.0, 0.0); 3], [(0.0, 0.0); 3]);
        for ((q, &cp), &sp) in comps.iter().zip(phase.0).zip(phase.1) {
            // The component's complex elevation at the hull, as the excitation takes it.
            let (zr, zi) = (q.c * cp + q.s * sp, q.s * cp - q.c * sp);
            let (i0, fw) = db.frequency_weight((G * q.k).sqrt());
            let (Some(Some(c0)), Some(Some(c1))) = (cells.get(i0), cells.get(i0 + 1)) else {
                continue;
            };
            let (j0, j1, fb) = db.heading_weight(beta + q.dir);
            for l in 0..3 {
                let at = |c: &[[f64; 3]]| c[j0][l] + fb * (c[j1][l] - c[j0][l]);
                let d = at(c0) + fw * (at(c1) - at(c0));
                let s = d.abs().sqrt();
                a[l].0 += s * zr;
                a[l].1 += s * zi;
                let s = s.copysign(d);
                b[l].0 += s * zr;
                b[l].1 += s * zi;
            }
        }
        std::array::from_fn(|l| a[l].0 * b[l].0 + a[l].1 * b[l].1)
    }

    /// The restored drift cells must fit the databases and be finite.
    pub(super) fn check_drift_cells(&self) -> Result<(), String> {
        let nw = |v: usize| self.hydro.as_ref().map_or(0, |d| d[v].omega.len());
        let nb = |v: usize| self.hydro.as_ref().map_or(0, |d| d[v].heading.len());
        for (v, cells) in self.drift_cells.iter().enumerate() {
            if cells.len() > nw(v) {
                return Err("the restored drift cells do not fit the databases".into());
            }
            for c in cells.iter().flatten() {
                if c.len() != nb(v) || c.iter().flatten().any(|x| !x.is_finite()) {
                    return Err("a restored drift cell is malformed or not finite".into());
                }
            }
        }
        Ok(())
    }
}

/// D at every grid heading of `vessel`'s database at its grid frequency `i`, for the
/// linear motions of the coupled system about `rest`.
fn drift_cell(
    linear: &Linear,
    rest: &Plant,
    vessel: usize,
    db: &HydroDb,
    i: usize,
) -> Result<Vec<[f64; 3]>, Divergence> {
    let Some(forms) = &db.drift else { return Ok(vec![[0.0; 3]; db.heading.len()]) };
    let w = db.omega[i];
    let k = w * w / G;
    let nb = db.heading.len();
    // The hull at rest has yaw 0, so a heading relative to it is a direction in the world.
    let dirs: Vec<f64> = db.heading.iter().map(|b| b - rest.heading).collect();
    let xs = linear.body_responses(w, &dirs)?;
    let body = BODY[vessel];
    let p = rest.bodies[body].p;
    Ok((0..nb)
        .map(|bi| {
            let beta = db.heading[bi];
            // Relative to the elevation at the hull's centre, not at the world's origin.
            let (s, c) = (k * (p.x * beta.cos() + p.y * beta.sin())).sin_cos();
            let xi: [(f64, f64); 6] = std::array::from_fn(|m| {
                let x = xs[bi][12 * body + m];
                (x.re * c - x.im * s, x.re * s + x.im * c)
            });
            forms.value(nb, i, bi, &xi)
        })
        .collect())
}
