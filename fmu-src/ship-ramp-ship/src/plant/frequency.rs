//! The plant's linear frequency-domain model (docs/model.md §9): the whole system (both
//! vessels, the ramp and its joints, station keeping, the radiation states of
//! `hydro.model = 2`) linearised about its state at rest, the wave loads per unit
//! amplitude at each frequency and heading, and from them the transfer functions from
//! the wave to each output and the response of any sea given as components.
//!
//! The state is, per body, its position, a rotation vector in body axes, u and ω (36),
//! then the radiation states. Its Jacobian is taken by central differences of the same
//! right-hand side the time-domain plant integrates; the waves enter only through the
//! forcing vector, computed from the loads of a regular wave held at two phases. The
//! radiation states are eliminated per frequency: each term is a resonator of its own,
//! so their block of the Jacobian is 2 × 2 blocks on the diagonal, which is checked.

use super::bodies::{Body, Deriv};
use super::{Divergence, Inputs, Plant, Stage, BODY, SEA_BASE, T_CRAFT};
use crate::hull::G;
use crate::waves::{Component, Field};
use nalgebra::{Complex, DMatrix, DVector, UnitQuaternion, Vector3};

/// The outputs the model gives, in the order of [`Linear::transfer`]: heave \[m\], roll,
/// pitch \[rad\], sway \[m\] and yaw \[rad\] of each vessel (Sea Base first), the ramp's
/// roll, pitch and yaw \[rad\] and the height of the T-Craft's attachment point over the
/// Sea Base's \[m\] (`attach.dz`).
pub const OUTPUTS: [&str; 14] = [
    "seabase.heave",
    "seabase.roll",
    "seabase.pitch",
    "seabase.sway",
    "seabase.yaw",
    "tcraft.heave",
    "tcraft.roll",
    "tcraft.pitch",
    "tcraft.sway",
    "tcraft.yaw",
    "ramp.roll",
    "ramp.pitch",
    "ramp.yaw",
    "attach.dz",
];

/// The outputs of a state, in the order of [`OUTPUTS`].
pub fn outputs(plant: &Plant, inp: &Inputs) -> [f64; 14] {
    let r = plant.report(inp);
    let mut y = [0.0; 14];
    for (i, v) in [SEA_BASE, T_CRAFT].into_iter().enumerate() {
        let a = r.vessel_attitude[v];
        y[5 * i] = r.vessel_heave[v];
        y[5 * i + 1] = a[0];
        y[5 * i + 2] = a[1];
        y[5 * i + 3] = plant.bodies[BODY[v]].p.y;
        y[5 * i + 4] = a[2];
    }
    y[10] = r.ramp_attitude[0];
    y[11] = r.ramp_attitude[1];
    y[12] = r.ramp_attitude[2];
    y[13] = r.attach_z[T_CRAFT] - r.attach_z[SEA_BASE];
    y
}

/// Further outputs of the linear model, for operability criteria, in the order of
/// [`Linear::criteria_transfer`]: the heights of the Sea Base's and the T-Craft's joint
/// points \[m\] and the joint angles (roll, pitch, yaw) of the T-Craft's and the Sea
/// Base's joint \[rad\].
pub const CRITERIA: [&str; 8] = [
    "attach.sb.z",
    "attach.tc.z",
    "joint.tc.roll",
    "joint.tc.pitch",
    "joint.tc.yaw",
    "joint.sb.roll",
    "joint.sb.pitch",
    "joint.sb.yaw",
];

/// Per metre of wave amplitude, the complex amplitudes of [`OUTPUTS`] and of [`CRITERIA`].
pub type Transfers = (Vec<Complex<f64>>, Vec<Complex<f64>>);

/// The values of [`CRITERIA`] at a state.
pub fn criteria_outputs(plant: &Plant, inp: &Inputs) -> [f64; 8] {
    let r = plant.report(inp);
    let (tc, sb) = (r.joints[T_CRAFT].angles, r.joints[SEA_BASE].angles);
    [r.attach_z[SEA_BASE], r.attach_z[T_CRAFT], tc[0], tc[1], tc[2], sb[0], sb[1], sb[2]]
}

/// The linear model of a plant about one state.
pub struct Linear {
    /// The state the model is taken about, and the inputs (no waves, no fin torque).
    rest: Plant,
    still: Inputs,
    /// ∂ẋ/∂x of the 36 body coordinates and the radiation states.
    a: DMatrix<f64>,
    /// ∂y/∂x of the outputs (they depend on the bodies only).
    c: DMatrix<f64>,
    /// ∂y/∂x of [`CRITERIA`].
    c_criteria: DMatrix<f64>,
    /// ∂ẋ/∂L of the body coordinates for a load L per vessel (force, moment in its body
    /// axes at its centre of gravity; 12 columns, Sea Base first), through the joints'
    /// constraint forces: what a hydrodynamic coupling of the two hulls adds acts here.
    g: DMatrix<f64>,
}

/// A hydrodynamic coupling of the two hulls added to the linear model at one frequency
/// (from a database of both hulls solved together, less each alone): the impedance Z, the
/// force Z ν for the vessels' velocities ν (12: the Sea Base's surge … yaw, then the
/// T-Craft's; Z = −(iω ΔA + ΔB)), and per wave direction the extra excitation (12, per
/// metre of wave amplitude at the world's origin).
pub struct Coupling {
    pub impedance: DMatrix<Complex<f64>>,
    pub forcing: Vec<DVector<Complex<f64>>>,
}

const BODY_STATES: usize = 36;

impl Plant {
    /// The linear model about the current state, with the joints, station keeping and
    /// actuators of `inp` and no waves, fin torque or thrust.
    pub fn frequency_model(&self, inp: &Inputs) -> Result<Linear, Divergence> {
        let still = Inputs {
            amplitude: 0.0,
            fin_torque: 0.0,
            thrust: [0.0; 3],
            cmd_length: self.length,
            cmd_heading: self.heading,
            ..*inp
        };
        let mut rest = self.clone();
        rest.sea = crate::waves::Sea::Regular;
        let n = BODY_STATES + self.rad.len();
        let eps = 1e-6;
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut c = DMatrix::<f64>::zeros(OUTPUTS.len(), n);
        let mut c_criteria = DMatrix::<f64>::zeros(CRITERIA.len(), n);
        let calm = Field { n: 1, ..Field::default() };
        for col in 0..n {
            let mut rates = [DVector::<f64>::zeros(n), DVector::<f64>::zeros(n)];
            let mut ys = [[0.0; 14]; 2];
            let mut zs = [[0.0; 8]; 2];
            for (si, sign) in [1.0, -1.0].into_iter().enumerate() {
                let (bodies, rad) = rest.perturbed(col, sign * eps);
                rates[si] = rest.rates(&bodies, &rad, &calm, &still)?;
                if col < BODY_STATES {
                    let mut p = rest.clone();
                    p.bodies = bodies;
                    ys[si] = outputs(&p, &still);
                    zs[si] = criteria_outputs(&p, &still);
                }
            }
            a.set_column(col, &((&rates[0] - &rates[1]) / (2.0 * eps)));
            for (i, (p, m)) in ys[0].iter().zip(&ys[1]).enumerate() {
                c[(i, col)] = (p - m) / (2.0 * eps);
            }
            for (i, (p, m)) in zs[0].iter().zip(&zs[1]).enumerate() {
                c_criteria[(i, col)] = (p - m) / (2.0 * eps);
            }
        }
        // The rates are linear in an applied load: a unit load each way.
        let mut g = DMatrix::<f64>::zeros(BODY_STATES, 12);
        for col in 0..12 {
            let mut rates = [DVector::<f64>::zeros(n), DVector::<f64>::zeros(n)];
            for (si, sign) in [1.0, -1.0].into_iter().enumerate() {
                let mut probe = [[0.0; 6]; 2];
                probe[col / 6][col % 6] = sign;
                let mut p = rest.clone();
                p.probe.0 = Some(probe);
                rates[si] = p.rates(&rest.bodies, &rest.rad, &calm, &still)?;
            }
            for r in 0..BODY_STATES {
                g[(r, col)] = (rates[0][r] - rates[1][r]) / 2.0;
            }
        }
        Ok(Linear { rest, still, a, c, c_criteria, g })
    }

    /// The state with coordinate `col` moved by `h` (see the module's documentation).
    pub(super) fn perturbed(&self, col: usize, h: f64) -> ([Body; 3], Vec<f64>) {
        let mut y = self.bodies;
        let mut rad = self.rad.clone();
        if col >= BODY_STATES {
            rad[col - BODY_STATES] += h;
            return (y, rad);
        }
        let (b, k) = (col / 12, col % 12);
        match k / 3 {
            0 => y[b].p[k % 3] += h,
            1 => {
                let mut r = Vector3::zeros();
                r[k % 3] = h;
                y[b].q = (UnitQuaternion::new_normalize(y[b].q)
                    * UnitQuaternion::from_scaled_axis(r))
                .into_inner();
            }
            2 => y[b].u[k % 3] += h,
            _ => y[b].w[k % 3] += h,
        }
        (y, rad)
    }

    /// The state's rates in the model's coordinates with the sea `field` held.
    pub(super) fn rates(
        &self,
        bodies: &[Body; 3],
        rad: &[f64],
        field: &Field,
        inp: &Inputs,
    ) -> Result<DVector<f64>, Divergence> {
        let st = Stage {
            t: self.t,
            split_roll: false,
            field: Some(*field),
            expanded: None,
            length: self.length,
            length_rate: 0.0,
            length_acc: 0.0,
            heading: self.heading,
        };
        let mut drad = vec![0.0; rad.len()];
        let d: [Deriv; 3] = self.derivative(bodies, rad, &st, inp, &mut drad)?;
        let mut v = DVector::<f64>::zeros(BODY_STATES + rad.len());
        for b in 0..3 {
            for k in 0..3 {
                v[12 * b + k] = d[b].dp[k];
                v[12 * b + 3 + k] = bodies[b].w[k];
                v[12 * b + 6 + k] = d[b].du[k];
                v[12 * b + 9 + k] = d[b].dw[k];
            }
        }
        for (i, x) in drad.iter().enumerate() {
            v[BODY_STATES + i] = *x;
        }
        Ok(v)
    }
}

impl Linear {
    /// The wave's forcing of the state rates per metre of amplitude at frequency ω: the
    /// complex F with rates Re(F e^{iωt}) for the elevation a cos(ωt − k(x cos β + y sin β)).
    pub fn forcing(&self, omega: f64) -> Result<DVector<Complex<f64>>, Divergence> {
        self.forcing_at(omega, 0.0)
    }

    /// [`Linear::forcing`] of a wave travelling `dir` off the plant's heading.
    pub fn forcing_at(&self, omega: f64, dir: f64) -> Result<DVector<Complex<f64>>, Divergence> {
        let k = omega * omega / G;
        let field = |c: f64, s: f64| {
            let mut f = Field { n: 1, ..Field::default() };
            f.comps[0] = Component { k, c, s, dir };
            f
        };
        let rest = &self.rest;
        let base = rest.rates(&rest.bodies, &rest.rad, &field(0.0, 0.0), &self.still)?;
        // The loads are linear in the component's (c, s): c = a cos ωt, s = a sin ωt.
        let cos = rest.rates(&rest.bodies, &rest.rad, &field(1.0, 0.0), &self.still)? - &base;
        let sin = rest.rates(&rest.bodies, &rest.rad, &field(0.0, 1.0), &self.still)? - &base;
        Ok(cos.zip_map(&sin, |c, s| Complex::new(c, -s)))
    }

    /// The outputs' complex amplitudes per metre of wave amplitude at frequency ω (in the
    /// order of [`OUTPUTS`]).
    pub fn transfer(&self, omega: f64) -> Result<Vec<Complex<f64>>, Divergence> {
        Ok(self.transfers(omega)?.0)
    }

    /// [`Linear::transfer`] of [`CRITERIA`].
    pub fn criteria_transfer(&self, omega: f64) -> Result<Vec<Complex<f64>>, Divergence> {
        Ok(self.transfers(omega)?.1)
    }

    /// The transfers of [`OUTPUTS`] and of [`CRITERIA`] at ω, from one solve.
    pub fn transfers(&self, omega: f64) -> Result<Transfers, Divergence> {
        self.transfers_at(omega, 0.0)
    }

    /// [`Linear::transfers`] of a wave travelling `dir` off the plant's heading.
    pub fn transfers_at(&self, omega: f64, dir: f64) -> Result<Transfers, Divergence> {
        let x = self.body_responses(omega, &[dir])?.remove(0);
        Ok(self.outputs_of(&x))
    }

    /// The complex amplitudes of the 36 body coordinates (per body: position, rotation
    /// vector in body axes, u, ω) per metre of wave amplitude at ω, for waves travelling
    /// each of `dirs` off the plant's heading: one elimination of the radiation states and
    /// one factorisation for all of them.
    pub fn body_responses(
        &self,
        omega: f64,
        dirs: &[f64],
    ) -> Result<Vec<DVector<Complex<f64>>>, Divergence> {
        self.coupled_responses(omega, dirs, None)
    }

    /// [`Linear::body_responses`] with a hydrodynamic coupling of the hulls added (its
    /// forcing per direction of `dirs`).
    pub fn coupled_responses(
        &self,
        omega: f64,
        dirs: &[f64],
        coupling: Option<&Coupling>,
    ) -> Result<Vec<DVector<Complex<f64>>>, Divergence> {
        let forcings =
            dirs.iter().map(|&d| self.forcing_at(omega, d)).collect::<Result<Vec<_>, _>>()?;
        let nr = self.a.nrows() - BODY_STATES;
        let iw = Complex::new(0.0, omega);
        // Eliminate the radiation states: each term's 2 × 2 block stands alone.
        let abb = self.a.view((0, 0), (BODY_STATES, BODY_STATES)).map(|x| Complex::new(x, 0.0));
        let mut s = DMatrix::<Complex<f64>>::identity(BODY_STATES, BODY_STATES) * iw - abb;
        let mut rhs = DMatrix::<Complex<f64>>::zeros(BODY_STATES, forcings.len());
        for (i, f) in forcings.iter().enumerate() {
            rhs.set_column(i, &f.rows(0, BODY_STATES));
        }
        for j in (0..nr).step_by(2) {
            let r = BODY_STATES + j;
            let blk = |i: usize, k: usize| Complex::new(self.a[(r + i, r + k)], 0.0);
            // (iω − A_jj)⁻¹ for the 2 × 2 block.
            let (m00, m01, m10, m11) = (iw - blk(0, 0), -blk(0, 1), -blk(1, 0), iw - blk(1, 1));
            let det = m00 * m11 - m01 * m10;
            let inv = [[m11 / det, -m01 / det], [-m10 / det, m00 / det]];
            // x_r = inv (A_rb x_b + F_r); its effect on the bodies A_br x_r.
            for p in 0..BODY_STATES {
                let abr = [self.a[(p, r)], self.a[(p, r + 1)]];
                if abr == [0.0, 0.0] {
                    continue;
                }
                for q in 0..BODY_STATES {
                    let arb = [self.a[(r, q)], self.a[(r + 1, q)]];
                    let x0 = inv[0][0] * arb[0] + inv[0][1] * arb[1];
                    let x1 = inv[1][0] * arb[0] + inv[1][1] * arb[1];
                    s[(p, q)] -= x0 * abr[0] + x1 * abr[1];
                }
                for (i, f) in forcings.iter().enumerate() {
                    let fr = [f[r], f[r + 1]];
                    let x0 = inv[0][0] * fr[0] + inv[0][1] * fr[1];
                    let x1 = inv[1][0] * fr[0] + inv[1][1] * fr[1];
                    rhs[(p, i)] += x0 * abr[0] + x1 * abr[1];
                }
            }
        }
        if let Some(cp) = coupling {
            // The vessels' velocities in the body coordinates: u then ω of the Sea Base
            // (body 0) and of the T-Craft (body 2).
            let vel: Vec<usize> = (6..12).chain(30..36).collect();
            let g = self.g.map(|v| Complex::new(v, 0.0));
            let gz = &g * &cp.impedance;
            for (k, &q) in vel.iter().enumerate() {
                for p in 0..BODY_STATES {
                    s[(p, q)] -= gz[(p, k)];
                }
            }
            for (i, f) in cp.forcing.iter().enumerate() {
                let add = &g * f;
                for p in 0..BODY_STATES {
                    rhs[(p, i)] += add[p];
                }
            }
        }
        let x = s.lu().solve(&rhs).ok_or(Divergence::Singular { t: self.rest.t })?;
        Ok((0..forcings.len()).map(|i| x.column(i).into_owned()).collect())
    }

    /// The outputs ([`OUTPUTS`]) and criteria ([`CRITERIA`]) of body responses.
    pub fn outputs_of(&self, x: &DVector<Complex<f64>>) -> Transfers {
        let of = |c: &DMatrix<f64>| -> Vec<Complex<f64>> {
            let c = c.view((0, 0), (c.nrows(), BODY_STATES)).map(|v| Complex::new(v, 0.0));
            (c * x).iter().copied().collect()
        };
        (of(&self.c), of(&self.c_criteria))
    }

    /// How far the radiation states' block is from 2 × 2 blocks on the diagonal (largest
    /// off-block entry over the largest entry; 0 when each term stands alone).
    pub fn radiation_coupling(&self) -> f64 {
        let n = self.a.nrows();
        let (mut off, mut all) = (0.0f64, 0.0f64);
        for i in BODY_STATES..n {
            for j in BODY_STATES..n {
                let x = self.a[(i, j)].abs();
                all = all.max(x);
                if (i - BODY_STATES) / 2 != (j - BODY_STATES) / 2 {
                    off = off.max(x);
                }
            }
        }
        if all > 0.0 {
            off / all
        } else {
            0.0
        }
    }

    /// σ of each output in a sea of components (ω, amplitude, direction off the plant's
    /// heading), such as a short-crested sea's realisation: √(Σ |H(ω, θ)|² a²/2).
    pub fn sigma_directed(&self, comps: &[(f64, f64, f64)]) -> Result<[f64; 14], Divergence> {
        let mut var = [0.0; 14];
        for &(w, amp, dir) in comps {
            let h = self.transfers_at(w, dir)?.0;
            for (v, z) in var.iter_mut().zip(&h) {
                *v += z.norm_sqr() * amp * amp / 2.0;
            }
        }
        Ok(var.map(f64::sqrt))
    }

    /// σ of each output in the directional spectrum S(ω) D(θ) of the components
    /// (ω, amplitude) spread by cos-2s of spreading `s`: √(Σ_j a_j²/2 ∫ D(θ) |H(ω_j, θ)|²
    /// dθ), the integral by the midpoint rule in probability over `n` equal bands of D.
    pub fn sigma_spread(
        &self,
        comps: &[(f64, f64)],
        s: f64,
        n: usize,
    ) -> Result<[f64; 14], Divergence> {
        let dirs = crate::waves::spreading_quantiles(s, n);
        let mut var = [0.0; 14];
        for &(w, amp) in comps {
            for &d in &dirs {
                let h = self.transfers_at(w, d)?.0;
                for (v, z) in var.iter_mut().zip(&h) {
                    *v += z.norm_sqr() * amp * amp / 2.0 / n as f64;
                }
            }
        }
        Ok(var.map(f64::sqrt))
    }

    /// σ of each output in a sea of components (ω, amplitude) (long-crested, at the
    /// plant's heading): the square root of Σ |H(ω)|² a²/2.
    pub fn sigma(&self, comps: &[(f64, f64)]) -> Result<[f64; 14], Divergence> {
        let mut var = [0.0; 14];
        for &(w, amp) in comps {
            let h = self.transfer(w)?;
            for (v, z) in var.iter_mut().zip(&h) {
                *v += z.norm_sqr() * amp * amp / 2.0;
            }
        }
        Ok(var.map(f64::sqrt))
    }
}

/// What a time-domain run gives for the comparison with the frequency domain.
pub struct TimeDomain {
    /// σ of each output (about its mean) after the settling time.
    pub sigma: [f64; 14],
    /// The wave elevation at each vessel's centre, sampled every `dt` after settling.
    pub elevation: [Vec<f64>; 2],
    pub dt: f64,
}

/// Runs `plant` for `span` seconds at communication steps `dt` with inputs `inp` and
/// measures, after `settle` seconds, σ of the outputs and the elevation at each vessel.
pub fn time_domain(
    mut plant: Plant,
    inp: &Inputs,
    span: f64,
    settle: f64,
    dt: f64,
) -> Result<TimeDomain, Divergence> {
    let n = (span / dt).round() as usize;
    let skip = (settle / dt).round() as usize;
    let (mut sum, mut sum2) = ([0.0; 14], [0.0; 14]);
    let mut elevation = [Vec::with_capacity(n - skip), Vec::with_capacity(n - skip)];
    for i in 0..n {
        plant.step(dt, inp)?;
        if i + 1 > skip {
            let y = outputs(&plant, inp);
            for k in 0..14 {
                sum[k] += y[k];
                sum2[k] += y[k] * y[k];
            }
            let r = plant.report(inp);
            elevation[0].push(r.elevation[SEA_BASE]);
            elevation[1].push(r.elevation[T_CRAFT]);
        }
    }
    let m = (n - skip) as f64;
    let sigma = std::array::from_fn(|k| (sum2[k] / m - (sum[k] / m).powi(2)).max(0.0).sqrt());
    Ok(TimeDomain { sigma, elevation, dt })
}

/// The variance of a sampled signal (mean removed) within each frequency band
/// [`bands`(i)`, `bands`(i+1)) \[rad/s\], from its discrete Fourier transform with a
/// Hann window (normalised to keep the variance; it keeps a strong band from leaking into
/// its neighbours).
pub fn band_variance(x: &[f64], dt: f64, bands: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let hann: Vec<f64> =
        (0..n).map(|i| (std::f64::consts::PI * i as f64 / n as f64).sin().powi(2)).collect();
    let power = hann.iter().map(|w| w * w).sum::<f64>() / n as f64;
    let x: Vec<f64> = x.iter().zip(&hann).map(|(v, w)| (v - mean) * w).collect();
    let mean = 0.0;
    let dw = 2.0 * std::f64::consts::PI / (n as f64 * dt);
    let mut out = vec![0.0; bands.len().saturating_sub(1)];
    let top = bands.last().copied().unwrap_or(0.0);
    let mut j = 1;
    while (j as f64) * dw < top && j < n / 2 {
        let w = j as f64 * dw;
        let (mut re, mut im) = (0.0, 0.0);
        let (sd, cd) = (w * dt).sin_cos();
        let (mut s, mut c) = (0.0f64, 1.0f64);
        for v in &x {
            re += (v - mean) * c;
            im -= (v - mean) * s;
            (s, c) = (s * cd + c * sd, c * cd - s * sd);
        }
        // One-sided: 2 |X_j|² / n² per bin, over the window's mean power.
        let p = 2.0 * (re * re + im * im) / (n as f64 * n as f64) / power;
        if let Some(b) = (0..out.len()).find(|&b| w >= bands[b] && w < bands[b + 1]) {
            out[b] += p;
        }
        j += 1;
    }
    out
}

/// The checks of the time domain against the frequency domain for one plant and sea.
pub struct Comparison {
    /// Per output: (time-domain σ, frequency-domain σ, checked: above the floor).
    pub outputs: [(f64, f64, bool); 14],
    /// Per vessel and band: (time-domain variance / the sea's, checked: the band holds at
    /// least 1 % of the sea's variance).
    pub elevation: [Vec<(f64, bool)>; 2],
}

/// Relative tolerance on σ of an output and on the elevation's variance per band.
pub const SIGMA_TOLERANCE: f64 = 0.10;
pub const BAND_TOLERANCE: f64 = 0.05;
/// An output is checked where its σ (either domain's) exceeds this fraction of the
/// largest σ of its kind (lengths, angles) in the same run; below it, the response is
/// negligible and second-order effects (the mean yaw ∝ a², for one) dominate it.
pub const FLOOR: f64 = 0.01;
/// The bands of the elevation check \[rad/s\].
pub const BANDS: [f64; 7] = [0.1, 0.3, 0.5, 0.7, 0.9, 1.2, 2.0];

/// Runs `plant` in the sea `comps` (ω, amplitude as the plant sees it, direction off its
/// heading) for `span` seconds (the first `settle` discarded) and compares with its linear
/// model.
pub fn compare(
    plant: Plant,
    inp: &Inputs,
    comps: &[(f64, f64, f64)],
    span: f64,
    settle: f64,
) -> Result<Comparison, Divergence> {
    let lin = plant.frequency_model(inp)?;
    let fd = if comps.iter().all(|c| c.2 == 0.0) {
        lin.sigma(&comps.iter().map(|c| (c.0, c.1)).collect::<Vec<_>>())?
    } else {
        lin.sigma_directed(comps)?
    };
    let td = time_domain(plant, inp, span, settle, 0.1)?;
    let length = |i: usize| {
        OUTPUTS[i].ends_with("heave") || OUTPUTS[i].ends_with("sway") || OUTPUTS[i] == "attach.dz"
    };
    let largest =
        |len: bool| (0..14).filter(|&i| length(i) == len).map(|i| fd[i]).fold(0.0, f64::max);
    let (big_len, big_ang) = (largest(true), largest(false));
    let outputs = std::array::from_fn(|i| {
        let floor = FLOOR * if length(i) { big_len } else { big_ang };
        (td.sigma[i], fd[i], td.sigma[i].max(fd[i]) > floor)
    });
    let total: f64 = comps.iter().map(|c| c.1 * c.1 / 2.0).sum();
    let want: Vec<f64> = (0..BANDS.len() - 1)
        .map(|b| {
            comps
                .iter()
                .filter(|c| c.0 >= BANDS[b] && c.0 < BANDS[b + 1])
                .map(|c| c.1 * c.1 / 2.0)
                .sum()
        })
        .collect();
    let elevation = [0, 1].map(|v| {
        let got = band_variance(&td.elevation[v], td.dt, &BANDS);
        got.iter()
            .zip(&want)
            .map(|(g, w)| (if *w > 0.0 { g / w } else { f64::NAN }, *w >= 0.01 * total))
            .collect()
    });
    Ok(Comparison { outputs, elevation })
}

impl Comparison {
    /// The checks that fail, as text (empty: all pass).
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (i, &(td, fd, checked)) in self.outputs.iter().enumerate() {
            if checked && !((td / fd - 1.0).abs() <= SIGMA_TOLERANCE) {
                out.push(format!(
                    "{}: σ {td:.4e} in the time domain, {fd:.4e} in the frequency domain",
                    OUTPUTS[i]
                ));
            }
        }
        for (v, bands) in self.elevation.iter().enumerate() {
            for (b, &(r, checked)) in bands.iter().enumerate() {
                if checked && !((r - 1.0).abs() <= BAND_TOLERANCE) {
                    out.push(format!(
                        "the elevation at the {} in {}–{} rad/s: {r:.3} of the sea's variance",
                        ["Sea Base", "T-Craft"][v],
                        BANDS[b],
                        BANDS[b + 1]
                    ));
                }
            }
        }
        out
    }
}

/// The wave amplitude input of the small seas the checks run in \[m\] (the design sea,
/// of Hs/2 = [`DESIGN_AMPLITUDE`], scaled to it).
pub const SMALL_SEA: f64 = 0.02;
pub const DESIGN_AMPLITUDE: f64 = 0.94;

/// One check as `frequency-check`, its test and the report make it: `case` at `heading`
/// \[rad\], the T-Craft on station keeping, the minimum joint springs, the databases of
/// `hydro` (None: the paper's hydrodynamics); the plant runs in `sea` for 2400 s (the
/// first 600 s discarded) and the frequency domain takes `spectrum`'s components, both
/// scaled to [`SMALL_SEA`].
pub fn compare_in_small_sea(
    case: crate::joints::JointCase,
    heading: f64,
    hydro: Option<[crate::hydro::HydroDb; 2]>,
    sea: crate::waves::Sea,
    spectrum: &crate::waves::Spectrum,
) -> Result<Comparison, String> {
    let params = super::PlantParams {
        case,
        initial_heading: heading,
        station_keeping: super::StationKeeping {
            enabled: true,
            ..super::StationKeeping::default()
        },
        ..super::PlantParams::default()
    };
    let inp = Inputs {
        amplitude: SMALL_SEA,
        joints: crate::joints::MINIMUM_SPRINGS,
        cmd_heading: heading,
        ..Inputs::default()
    };
    let plant = Plant::with_hydro(params, sea, DESIGN_AMPLITUDE, 0.0, hydro)?;
    let comps: Vec<(f64, f64, f64)> = spectrum
        .comps
        .iter()
        .enumerate()
        .map(|(j, c)| (c.0, c.1 * SMALL_SEA / DESIGN_AMPLITUDE, spectrum.dir(j)))
        .collect();
    compare(plant, &inp, &comps, 2400.0, 600.0).map_err(|e| e.to_string())
}
