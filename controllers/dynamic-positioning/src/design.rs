//! The dynamic-positioning law (docs/controller.md, "Dynamic positioning"): per axis a
//! wave filter on the measured deviation from the station, and a PID on the filtered
//! position and velocity, turned into the T-Craft's body axes and saturated at the
//! thrusters' limits with conditional integration against windup.
//!
//! The design places the PID's closed-loop poles on the axis's mass with added mass m at
//! (s² + 2ζω_n s + ω_n²)(s + r ω_n), and chooses ω_n so that the loop, wave filter
//! included, has its sensitivity bandwidth at the stated ω_b: |S(jω_b)| = 1/√2 with
//! S = 1/(1 + L), L(s) = C(s) F(s) / (m s²). Below ω_b the loop takes out more than 3 dB
//! of a slowly varying load's motion. The gains scale with m, so ω_n is the same on every
//! axis.

use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};

/// The axes in order: surge, sway, yaw.
pub const AXES: [&str; 3] = ["surge", "sway", "yaw"];

/// Longest internal step of the filter and integral states \[s\]; the filter's fastest
/// poles are near 1 rad/s, where RK4 at this step is exact to about 1e-9.
pub const MAX_DT: f64 = 0.05;

/// The most internal steps one communication step may take (about 0.2 s on one core).
pub const MAX_SUBSTEPS: f64 = 2e6;

/// The wave filter F(s): a notch at the wave peak ω₀ then a second-order Butterworth
/// low-pass at ω_f,
///
///   F(s) = (s² + 2 d ζ ω₀ s + ω₀²) / (s² + 2 ζ ω₀ s + ω₀²) · ω_f² / (s² + √2 ω_f s + ω_f²),
///
/// with d the notch's depth (|F(jω₀)| ≈ d) and ζ its width. F(0) = 1: a steady offset
/// passes unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaveFilter {
    /// Notch centre ω₀ \[rad/s\].
    pub frequency: f64,
    /// Depth d: the notch's gain at ω₀.
    pub depth: f64,
    /// Width ζ: the damping ratio of the notch's poles.
    pub width: f64,
    /// Corner of the low-pass ω_f \[rad/s\].
    pub lowpass: f64,
}

impl Default for WaveFilter {
    /// The notch at the modal frequency of the plant's design sea (0.714 rad/s), a
    /// tenth deep and as wide as critical damping; the low-pass at 1 rad/s.
    fn default() -> Self {
        WaveFilter { frequency: 0.714, depth: 0.1, width: 1.0, lowpass: 1.0 }
    }
}

impl WaveFilter {
    /// F(jω).
    pub fn response(&self, w: f64) -> Complex<f64> {
        let s = Complex::new(0.0, w);
        let (n, d) = self.polynomials();
        eval(&n, s) / eval(&d, s)
    }

    /// Numerator and denominator of F, coefficients in ascending powers of s.
    pub fn polynomials(&self) -> (Vec<f64>, Vec<f64>) {
        let (w0, wf) = (self.frequency, self.lowpass);
        let notch_num = [w0 * w0, 2.0 * self.depth * self.width * w0, 1.0];
        let notch_den = [w0 * w0, 2.0 * self.width * w0, 1.0];
        let low = [wf * wf, std::f64::consts::SQRT_2 * wf, 1.0];
        (mul(&notch_num, &[wf * wf]), mul(&notch_den, &low))
    }

    /// Derivatives of one axis's filter state [q, q̇, p, ṗ] for the input y: the notch
    /// q̈ + 2ζω₀ q̇ + ω₀² q = y with output w = y + 2(d − 1)ζω₀ q̇, then the low-pass
    /// p̈ + √2 ω_f ṗ + ω_f² p = ω_f² w. p is the filtered position, ṗ its rate.
    pub fn derivatives(&self, x: &[f64; 4], y: f64) -> [f64; 4] {
        let (w0, wf, z) = (self.frequency, self.lowpass, self.width);
        let qdd = y - 2.0 * z * w0 * x[1] - w0 * w0 * x[0];
        let w = y + 2.0 * (self.depth - 1.0) * z * w0 * x[1];
        let pdd = wf * wf * (w - x[2]) - std::f64::consts::SQRT_2 * wf * x[3];
        [x[1], qdd, x[3], pdd]
    }

    /// The state at rest with a constant input y: the output is y.
    pub fn steady(&self, y: f64) -> [f64; 4] {
        [y / (self.frequency * self.frequency), 0.0, y, 0.0]
    }
}

/// What the design is made from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Sensitivity bandwidth ω_b \[rad/s\].
    pub bandwidth: f64,
    /// Damping ratio ζ of the PID's pole pair.
    pub damping: f64,
    /// r: the integral pole at r ω_n (0: no integral action).
    pub integral_ratio: f64,
    /// Mass with added mass: surge, sway \[kg\], yaw \[kg m²\].
    pub mass: [f64; 3],
    /// Thrust limits: surge, sway \[N\], yaw \[N m\].
    pub limits: [f64; 3],
    pub filter: WaveFilter,
    /// Conditional integration on saturation (off only to show windup).
    pub anti_windup: bool,
}

impl Default for Params {
    /// The T-Craft of the plant's default hull (hydro.model = 1): M + A of surge
    /// (A11 = 0.05 M), sway (A22 = M) and yaw (I_z + A66, A66 = M L²/12), from
    /// `ship_ramp_ship::hull`. Limits: 250 kN in surge and sway, about 1.1 % of the
    /// T-Craft's weight (2 318 t), and 5 MN m in yaw, 125 kN at each end of its 40 m.
    fn default() -> Self {
        let tc = ship_ramp_ship::hull::Hull::new(ship_ramp_ship::hull::HullParams::t_craft());
        let (m, i) = (tc.mass_total(), tc.inertia_total());
        Params {
            bandwidth: 0.05,
            damping: 0.7,
            integral_ratio: 0.1,
            mass: [m[0], m[1], i[2]],
            limits: [2.5e5, 2.5e5, 5e6],
            filter: WaveFilter::default(),
            anti_windup: true,
        }
    }
}

/// One axis's PID gains: thrust = −(kp e + ki ∫e + kd ė).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
}

/// The designed law: its parameters, the natural frequency found and the gains per axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Design {
    pub params: Params,
    /// ω_n of the PID's pole pair \[rad/s\].
    pub omega_n: f64,
    pub gains: [Gains; 3],
}

/// Gains per unit mass for the pole pair ω_n, ζ and the integral pole r ω_n.
fn unit_gains(omega_n: f64, zeta: f64, r: f64) -> Gains {
    Gains {
        kd: (2.0 * zeta + r) * omega_n,
        kp: (1.0 + 2.0 * zeta * r) * omega_n * omega_n,
        ki: r * omega_n.powi(3),
    }
}

/// |S(jω)| of the loop of unit gains `g` on a unit mass behind `f`.
fn sensitivity_of(g: &Gains, f: &WaveFilter, w: f64) -> f64 {
    let s = Complex::new(0.0, w);
    let c = Complex::new(g.kp, 0.0) + Complex::new(g.ki, 0.0) / s + s * g.kd;
    let l = c * f.response(w) / (s * s);
    1.0 / (Complex::new(1.0, 0.0) + l).norm()
}

impl Design {
    /// Designs the law; `Err` names the parameters that do not make a stable loop.
    pub fn new(p: Params) -> Result<Self, String> {
        let f = &p.filter;
        let slowest = f.frequency.min(f.lowpass);
        if !(p.bandwidth * 3.0 <= slowest) {
            return Err(format!(
                "dp.bandwidth = {} rad/s must be at most a third of filter.frequency = {} and filter.lowpassFrequency = {} rad/s: the \
                    wave filter's lag would leave the loop without damping",
                p.bandwidth, f.frequency, f.lowpass
            ));
        }
        let target = std::f64::consts::FRAC_1_SQRT_2;
        let excess = |omega_n: f64| {
            sensitivity_of(&unit_gains(omega_n, p.damping, p.integral_ratio), f, p.bandwidth)
                - target
        };
        // |S(jω_b)| falls as ω_n rises: bisection on ln ω_n.
        let (mut lo, mut hi) = (p.bandwidth / 20.0, p.bandwidth * 20.0);
        if !(excess(lo) > 0.0 && excess(hi) < 0.0) {
            return Err(format!(
                "no natural frequency between {lo} and {hi} rad/s gives the loop the bandwidth dp.bandwidth = {} rad/s with \
                    dp.dampingRatio = {} and dp.integralRatio = {}",
                p.bandwidth, p.damping, p.integral_ratio
            ));
        }
        for _ in 0..200 {
            let mid = (lo * hi).sqrt();
            if excess(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi / lo - 1.0 < 1e-14 {
                break;
            }
        }
        let omega_n = (lo * hi).sqrt();
        let unit = unit_gains(omega_n, p.damping, p.integral_ratio);
        let gains = p.mass.map(|m| Gains { kp: unit.kp * m, ki: unit.ki * m, kd: unit.kd * m });
        let d = Design { params: p, omega_n, gains };
        let worst = d.closed_loop_poles().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        if !(worst < 0.0) {
            return Err(format!(
                "the loop with dp.bandwidth = {} rad/s, dp.dampingRatio = {} and the wave filter is unstable (a closed-loop pole at \
                    real part {worst:e}): lower the bandwidth or raise the filter's frequencies",
                p.bandwidth, p.damping
            ));
        }
        Ok(d)
    }

    /// |S(jω)| = |1/(1 + L(jω))| on the design mass (the same on every axis).
    pub fn sensitivity(&self, w: f64) -> f64 {
        let p = &self.params;
        sensitivity_of(&unit_gains(self.omega_n, p.damping, p.integral_ratio), &p.filter, w)
    }

    /// The closed loop's poles on the design mass, wave filter included: the roots of
    /// s³ F_d(s) + (k_d s² + k_p s + k_i) F_n(s) with unit-mass gains.
    pub fn closed_loop_poles(&self) -> Vec<Complex<f64>> {
        let p = &self.params;
        let g = unit_gains(self.omega_n, p.damping, p.integral_ratio);
        let (fnum, fden) = p.filter.polynomials();
        let c = add(&mul(&[0.0, 0.0, 0.0, 1.0], &fden), &mul(&[g.ki, g.kp, g.kd], &fnum));
        roots(&c)
    }

    /// The thrust before saturation for the filtered body-axis errors and rates and the
    /// integrals, per axis.
    pub fn demand(&self, e: &[f64; 3], v: &[f64; 3], z: &[f64; 3]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for a in 0..3 {
            let g = &self.gains[a];
            out[a] = -(g.kp * e[a] + g.kd * v[a] + g.ki * z[a]);
        }
        out
    }
}

/// The controller's state: the design, per axis the filter state [q, q̇, p, ṗ] of the
/// measured deviation (world x, world y, yaw), and the integrals of the body-axis errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    pub design: Design,
    pub filter: [[f64; 4]; 3],
    /// ∫ e dt per body axis \[m s, m s, rad s\].
    pub integral: [f64; 3],
}

/// The filtered errors and their rates turned into the body axes by the filtered yaw:
/// (e, ė) per axis.
fn body_errors(x: &[[f64; 4]; 3]) -> ([f64; 3], [f64; 3]) {
    let (s, c) = x[2][2].sin_cos();
    let turn = |px: f64, py: f64| [c * px + s * py, -s * px + c * py];
    let [ex, ey] = turn(x[0][2], x[1][2]);
    let [vx, vy] = turn(x[0][3], x[1][3]);
    ([ex, ey, x[2][2]], [vx, vy, x[2][3]])
}

impl Controller {
    /// At rest on the measurement `y` (surge, sway, yaw), no integral.
    pub fn new(design: Design, y: [f64; 3]) -> Self {
        let f = design.params.filter;
        Controller { filter: y.map(|y| f.steady(y)), integral: [0.0; 3], design }
    }

    /// The thrust demand before saturation (body axes).
    pub fn demand(&self) -> [f64; 3] {
        let (e, v) = body_errors(&self.filter);
        self.design.demand(&e, &v, &self.integral)
    }

    /// The thrust saturated at the limits, and whether any axis is saturated.
    pub fn thrust(&self) -> ([f64; 3], bool) {
        let d = self.demand();
        let l = &self.design.params.limits;
        let mut out = [0.0; 3];
        let mut saturated = false;
        for a in 0..3 {
            out[a] = d[a].clamp(-l[a], l[a]);
            saturated |= d[a].abs() > l[a];
        }
        (out, saturated)
    }

    /// Derivatives of the filter states and the integrals for the held measurement y.
    fn derivatives(
        &self,
        x: &[[f64; 4]; 3],
        z: &[f64; 3],
        y: &[f64; 3],
    ) -> ([[f64; 4]; 3], [f64; 3]) {
        let f = &self.design.params.filter;
        let dx = [0, 1, 2].map(|a| f.derivatives(&x[a], y[a]));
        let (e, v) = body_errors(x);
        let demand = self.design.demand(&e, &v, z);
        let l = &self.design.params.limits;
        let mut dz = e;
        if self.design.params.anti_windup {
            for a in 0..3 {
                // The integral stops where it would drive a saturated demand further out.
                if demand[a].abs() > l[a] && demand[a] * e[a] < 0.0 {
                    dz[a] = 0.0;
                }
            }
        }
        (dx, dz)
    }

    /// Internal steps for a communication step of `h`.
    pub fn substeps(h: f64) -> f64 {
        (h / MAX_DT).ceil().max(1.0)
    }

    /// Advances the states by `h` with the measurement `y` held (RK4 at steps of at most
    /// [`MAX_DT`]); with anti-windup the integral term stays within the limits.
    pub fn step(&mut self, y: [f64; 3], h: f64) {
        if !(h > 0.0) {
            return;
        }
        let n = Self::substeps(h) as usize;
        let dt = h / n as f64;
        type State = ([[f64; 4]; 3], [f64; 3]);
        // x + c k, and the sum of terms c k.
        let axpy = |x: &State, k: &State, c: f64| {
            let mut out = *x;
            for (xa, ka) in out.0.iter_mut().zip(&k.0) {
                for (xi, ki) in xa.iter_mut().zip(ka) {
                    *xi += c * ki;
                }
            }
            for (za, ka) in out.1.iter_mut().zip(&k.1) {
                *za += c * ka;
            }
            out
        };
        for _ in 0..n {
            let x: State = (self.filter, self.integral);
            let k1 = self.derivatives(&x.0, &x.1, &y);
            let s2 = axpy(&x, &k1, dt / 2.0);
            let k2 = self.derivatives(&s2.0, &s2.1, &y);
            let s3 = axpy(&x, &k2, dt / 2.0);
            let k3 = self.derivatives(&s3.0, &s3.1, &y);
            let s4 = axpy(&x, &k3, dt);
            let k4 = self.derivatives(&s4.0, &s4.1, &y);
            let mut next = axpy(&x, &k1, dt / 6.0);
            next = axpy(&next, &k2, dt / 3.0);
            next = axpy(&next, &k3, dt / 3.0);
            next = axpy(&next, &k4, dt / 6.0);
            (self.filter, self.integral) = next;
            self.clamp_integral();
        }
    }

    /// With anti-windup, |k_i ∫e| is at most the axis's limit.
    fn clamp_integral(&mut self) {
        let p = &self.design.params;
        if !p.anti_windup {
            return;
        }
        for a in 0..3 {
            let ki = self.design.gains[a].ki;
            if ki > 0.0 {
                let most = p.limits[a] / ki;
                self.integral[a] = self.integral[a].clamp(-most, most);
            }
        }
    }
}

/// p(s) for coefficients in ascending powers.
fn eval(p: &[f64], s: Complex<f64>) -> Complex<f64> {
    p.iter().rev().fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
}

fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len().max(b.len())];
    for (i, x) in a.iter().enumerate() {
        out[i] += x;
    }
    for (i, x) in b.iter().enumerate() {
        out[i] += x;
    }
    out
}

/// The roots of a polynomial (ascending coefficients, the last not zero): the
/// eigenvalues of its companion matrix.
fn roots(p: &[f64]) -> Vec<Complex<f64>> {
    let n = p.len() - 1;
    let lead = p[n];
    let c = DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -p[n - 1 - j] / lead
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    c.complex_eigenvalues().iter().copied().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_a_filter_the_poles_are_the_placed_ones() {
        // A filter far above the bandwidth leaves the placed poles: ω_n ≈ ω_b (the pole
        // pair's sensitivity bandwidth at ζ = 0.7 is its natural frequency within 1 %).
        let p = Params {
            filter: WaveFilter { frequency: 1e3, depth: 1.0, width: 1.0, lowpass: 1e3 },
            ..Params::default()
        };
        let d = Design::new(p).unwrap_or_else(|e| panic!("{e}"));
        assert!((d.omega_n / p.bandwidth - 1.0).abs() < 0.01, "{}", d.omega_n);
        let mut slow: Vec<_> =
            d.closed_loop_poles().into_iter().filter(|z| z.norm() < 1.0).collect();
        slow.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        assert_eq!(slow.len(), 3, "{slow:?}");
        assert!((slow[0].re + 0.1 * d.omega_n).abs() < 1e-4 * d.omega_n, "{slow:?}");
        for z in &slow[1..] {
            assert!((z.norm() / d.omega_n - 1.0).abs() < 1e-4, "{z}");
            assert!((-z.re / z.norm() - 0.7).abs() < 1e-4, "{z}");
        }
    }

    #[test]
    fn the_filter_passes_a_steady_offset_and_notches_the_wave_peak() {
        let f = WaveFilter::default();
        assert!((f.response(0.0) - Complex::new(1.0, 0.0)).norm() < 1e-12);
        assert!(f.response(0.714).norm() < 0.1);
        // The state at rest stays at rest, its output the input.
        let x = f.steady(3.0);
        assert!(f.derivatives(&x, 3.0).iter().all(|d| d.abs() < 1e-12));
    }

    #[test]
    fn a_bandwidth_too_close_to_the_filter_is_refused_by_name() {
        let p = Params { bandwidth: 0.5, ..Params::default() };
        assert!(Design::new(p)
            .is_err_and(|e| e.contains("dp.bandwidth") && e.contains("filter.frequency")));
    }
}
