//! Extremum seeking on an oscillating signal, as a plain discrete-time algorithm.
//!
//! The cost is `J = amplitude(y) · penalty^p1`, with `amplitude = sqrt(2 · lowpass(y²))`
//! (for `y = A sin ωt` the low-passed square tends to A²/2). Mode 1 is the standard
//! dithered scheme of Ariyur & Krstic (2003, ch. 1): each channel adds a sinusoidal dither
//! of its own frequency, the high-passed cost is demodulated with the same sinusoid, and
//! an integrator drives the estimate down the gradient.
//!
//! Mode 2 is the paper's loop (Krstic et al., §3.1, fig. 5): nothing is added to the
//! command; the cost is demodulated with sin(ω₁t) for p1 and cos(ω₂t) for p2, low-passed
//! by a critically damped second-order filter and integrated. What perturbs the parameters
//! is the loop itself: the cost's own level r, demodulated, passes the second-order filter
//! (tuned to the channel's frequency, where it lags by 90°) and the integrator as an
//! excursion of the estimate a·sin(ω₁t) with a = gain·r/(2ω₁), in phase with the
//! demodulator; the cost's response to that excursion, demodulated again, is the gradient
//! (its mean is ½·a·∂r/∂p), and the integrator descends it. So the level must not be
//! removed: mode 2 divides the cost by its slow mean (the low-pass at the high-pass
//! corner) instead of subtracting it, which keeps r near 1 and makes the excursion and the
//! gains independent of the scale of `y`. The paper names the wave-induced oscillation of
//! the cost as its perturbation; the ripple of the amplitude at twice the wave frequency is
//! far above the demodulation frequencies and averages out, so in this loop it is the
//! cost's level that excites the estimate.
//!
//! The seeker works on `ln J` in mode 1 when `log_cost` is set: the minimum is the same,
//! and the gains become independent of the scale of `y`.
//!
//! A channel may work on the logarithm of its command (`log_scale`): the estimate, its
//! bounds and dither are then in decades, and the command is 10^(estimate + dither), for
//! parameters such as spring constants that span orders of magnitude.
//!
//! An optional second term penalises the amplitudes of two further signals z1, z2 (for the
//! absorbers, the joint spring torques): J = A(y) · P^p1 · (1 + (A(z1) + A(z2)) / z_ref).

use serde::{Deserialize, Serialize};

/// The smallest positive value of a parameter the seeker divides by (`z_reference`, a
/// channel's `dither_amplitude`): with signals within ±1e100, the FMU's input range, the
/// amplitudes they divide stay below 1.5e100, and the quotients below 1e201, far from the
/// overflow a subnormal divisor such as 5e-324 gives.
pub const SMALLEST_DIVISOR: f64 = 1e-100;

/// The dither phase \[rad\] up to which a sine takes the fast argument reduction of the C
/// library; beyond it each costs a few times more.
pub const FAST_PHASE: f64 = 1e8;
/// The cost of an update whose dither phases pass [`FAST_PHASE`], in updates below it
/// (measured by `es-work-bench`).
pub const WORK_FAR_PHASE: f64 = 2.5;

/// One tuned parameter (for the ramp: p1 = ramp length in m, p2 = heading in rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    pub initial: f64,
    pub min: f64,
    pub max: f64,
    /// Integrator gain: with mode 1 the estimate moves at `-gain · ∂(ln)J/∂p` on average
    /// [unit of p² per unit of cost per s].
    pub gain: f64,
    /// Dither amplitude [unit of p] (mode 1).
    pub dither_amplitude: f64,
    /// Dither (mode 1) or demodulation (mode 2) frequency [rad/s].
    pub dither_frequency: f64,
    /// Largest rate of the estimate [unit of p per s].
    pub max_rate: f64,
    /// Work on log10 of the command: initial, min, max, dither amplitude and max_rate are
    /// then in decades, and the command is 10^(estimate + dither).
    pub log_scale: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Dithered,
    PaperLoop,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub channels: [Channel; 2],
    /// High-pass corner on the cost [rad/s]; below the dither frequencies.
    pub highpass_frequency: f64,
    /// Low-pass corner on the demodulated signal in mode 1, first order [rad/s] (it removes
    /// the products of the two dithers). Mode 2 filters at each channel's own frequency.
    pub lowpass_frequency: f64,
    /// Time constant of the amplitude detector's low-pass on y² \[s\]: two first-order stages
    /// of half this each, which reject the 2ω ripple of y² far better than one stage.
    pub amplitude_time_constant: f64,
    /// Ramp penalty base P in J = A · P^p1 (1 disables it).
    pub penalty: f64,
    pub mode: Mode,
    /// Hold the initial values this long while the cost settles \[s\].
    pub start_delay: f64,
    pub log_cost: bool,
    /// Internal update interval \[s\]; a communication step is cut into pieces of at most this.
    pub max_dt: f64,
    /// Time constant of the plant's response to p1 \[s\]: the amplitude of y follows a
    /// change of p1 with this lag, so the penalty is delayed alike; a lag seen by one
    /// term of J and not the other biases the optimum found. The default is the ramp
    /// actuator's time constant (docs/model.md §5), which dominates the plant's lag.
    pub response_lag: f64,
    /// Reference of the penalty on the amplitudes of z1 and z2 (0 = no such term) [unit
    /// of z].
    pub z_reference: f64,
}

impl Default for Params {
    /// Defaults suited to the ramp plant in sea state 4: p1 = ramp length in m (2–30),
    /// p2 = heading in rad (0–π/2), a wave period of about 8.8 s.
    fn default() -> Self {
        Params {
            channels: [
                Channel {
                    initial: 5.0,
                    min: 2.0,
                    max: 30.0,
                    gain: 0.1,
                    dither_amplitude: 0.5,
                    dither_frequency: 2.0 * std::f64::consts::PI / 200.0,
                    max_rate: 0.05,
                    log_scale: false,
                },
                Channel {
                    initial: 60f64.to_radians(),
                    min: 0.0,
                    max: std::f64::consts::FRAC_PI_2,
                    gain: 0.0003,
                    dither_amplitude: 3f64.to_radians(),
                    dither_frequency: 2.0 * std::f64::consts::PI / 500.0,
                    max_rate: 0.5f64.to_radians(),
                    log_scale: false,
                },
            ],
            highpass_frequency: 0.005,
            lowpass_frequency: 0.004,
            amplitude_time_constant: 20.0,
            penalty: 1.09,
            mode: Mode::Dithered,
            start_delay: 200.0,
            log_cost: true,
            max_dt: 0.1,
            response_lag: 5.0,
            z_reference: 0.0,
        }
    }
}

impl Params {
    /// Checks the parameter set as a whole; `Err` names the offending parameter.
    pub fn check(&self) -> Result<(), String> {
        for (k, c) in self.channels.iter().enumerate() {
            let n = k + 1;
            if !(c.min < c.max) {
                return Err(format!("p{n}.min = {} must be below p{n}.max = {}", c.min, c.max));
            }
            if c.initial < c.min || c.initial > c.max {
                return Err(format!(
                    "p{n}.initial = {} lies outside [p{n}.min, p{n}.max] = [{}, {}]",
                    c.initial, c.min, c.max
                ));
            }
            if self.mode == Mode::Dithered && !(c.dither_amplitude > 0.0) {
                return Err(format!("p{n}.ditherAmplitude must be positive in mode 1"));
            }
            divisor(&format!("p{n}.ditherAmplitude"), c.dither_amplitude)?;
        }
        divisor("z.reference", self.z_reference)?;
        let c = &self.channels[0];
        for (bound, p1) in [("p1.min", c.min), ("p1.max", c.max)] {
            let f = self.penalty.powf(p1);
            if !(f.is_finite() && f > 0.0) {
                return Err(format!(
                    "penalty^p1 = {}^{p1} at {bound} = {p1} is {f}: the cost J = A · penalty^p1 cannot be computed there; narrow p1's bounds \
                     or bring the penalty nearer 1",
                    self.penalty
                ));
            }
        }
        if self.mode == Mode::Dithered
            && self.channels[0].dither_frequency == self.channels[1].dither_frequency
        {
            return Err("p1.ditherFrequency and p2.ditherFrequency must differ in mode 1".into());
        }
        if self.mode == Mode::PaperLoop && !(self.highpass_frequency > 0.0) {
            return Err("highpass.frequency must be positive in mode 2 (the cost is divided by its slow mean)".into());
        }
        Ok(())
    }
}

/// Refuses a divisor `name = x` between 0 and [`SMALLEST_DIVISOR`] (0 itself is allowed: it
/// disables the term that divides by it, or is refused where it must be positive).
pub fn divisor(name: &str, x: f64) -> Result<(), String> {
    if x != 0.0 && x.abs() < SMALLEST_DIVISOR {
        return Err(format!(
            "{name} = {x:e} refused: the seeker divides by it, and a value between 0 and {SMALLEST_DIVISOR:e} makes the quotient overflow for \
             signals within their range (±1e100); use 0 to switch the term off or a value of at least {SMALLEST_DIVISOR:e}"
        ));
    }
    Ok(())
}

impl Channel {
    /// The mode-2 gain that gives an excursion of the estimate of `excursion` (unit of p)
    /// at a relative cost level of 1: a = gain / (2ω), since the second-order filter at ω
    /// halves the demodulated level and the integrator divides it by ω.
    pub fn paper_loop_gain(excursion: f64, frequency: f64) -> f64 {
        2.0 * frequency * excursion
    }
}

/// The running state; plain data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seeker {
    pub p: Params,
    pub t: f64,
    /// Time the search starts (start time + delay).
    t_search: f64,
    /// Low-passed y²: first stage and output stage.
    ms_stage: f64,
    mean_square: f64,
    /// Low-passed z1², z2²: (first stage, output stage) each.
    z_ms: [[f64; 2]; 2],
    /// p1 through the plant's response lag and the same two-stage low-pass as the
    /// amplitude, for the penalty: both terms of J then lag the dither alike, and the
    /// seeker finds the true optimum instead of one biased by the lags.
    p1_filtered: [f64; 3],
    /// High-pass filter state (the slow part of the cost).
    hp_state: f64,
    hp_ready: bool,
    /// Estimates p̂.
    pub estimate: [f64; 2],
    /// Mode-2 low-pass states (value, rate) per channel.
    lp: [[f64; 2]; 2],
    /// Latest gradient estimates.
    pub gradient: [f64; 2],
}

impl Seeker {
    pub fn new(p: Params, t0: f64) -> Self {
        Seeker {
            p,
            t: t0,
            t_search: t0 + p.start_delay,
            ms_stage: 0.0,
            mean_square: 0.0,
            z_ms: [[0.0; 2]; 2],
            p1_filtered: [p.channels[0].initial; 3],
            hp_state: 0.0,
            hp_ready: false,
            estimate: [p.channels[0].initial, p.channels[1].initial],
            lp: [[0.0; 2]; 2],
            gradient: [0.0; 2],
        }
    }

    pub fn amplitude(&self) -> f64 {
        (2.0 * self.mean_square.max(0.0)).sqrt()
    }

    /// The first part of the state that is not finite, if any (a huge input overflows the
    /// squared-amplitude filters; then nothing the seeker outputs is meaningful).
    pub fn non_finite(&self) -> Option<&'static str> {
        // Runs after every step: slices of the state, no allocation.
        let amplitude = [self.ms_stage, self.mean_square];
        let parts: [(&'static str, &[f64]); 6] = [
            ("amplitude filter", &amplitude),
            ("penalty filter", self.z_ms.as_flattened()),
            ("delayed p1", &self.p1_filtered),
            ("high-pass", std::slice::from_ref(&self.hp_state)),
            ("estimate", &self.estimate),
            ("low-pass", self.lp.as_flattened()),
        ];
        for (name, values) in parts {
            if values.iter().any(|x| !x.is_finite()) {
                return Some(name);
            }
        }
        None
    }

    /// The amplitude of z1 or z2, as that of y.
    pub fn z_amplitude(&self, k: usize) -> f64 {
        (2.0 * self.z_ms[k][1].max(0.0)).sqrt()
    }

    /// J = amplitude · penalty^p1 · (1 + (A(z1) + A(z2))/z_ref), with p1 (in its channel
    /// coordinate: decades on a log scale) delayed as the amplitude is.
    pub fn cost(&self) -> f64 {
        let z = if self.p.z_reference > 0.0 {
            1.0 + (self.z_amplitude(0) + self.z_amplitude(1)) / self.p.z_reference
        } else {
            1.0
        };
        self.amplitude() * self.p.penalty.powf(self.p1_filtered[2]) * z
    }

    fn dither(&self, k: usize, t: f64) -> f64 {
        let c = &self.p.channels[k];
        if self.p.mode == Mode::Dithered && t >= self.t_search {
            c.dither_amplitude * (c.dither_frequency * (t - self.t_search)).sin()
        } else {
            0.0
        }
    }

    /// Channel k's coordinate: estimate plus dither, within bounds (decades on a log scale).
    pub fn coordinate(&self, k: usize) -> f64 {
        let c = &self.p.channels[k];
        (self.estimate[k] + self.dither(k, self.t)).clamp(c.min, c.max)
    }

    /// The command for channel k: its coordinate, or 10^coordinate on a log scale.
    pub fn command(&self, k: usize) -> f64 {
        let x = self.coordinate(k);
        if self.p.channels[k].log_scale {
            10f64.powf(x)
        } else {
            x
        }
    }

    /// The estimate of channel k as a command (10^estimate on a log scale).
    pub fn estimate_value(&self, k: usize) -> f64 {
        if self.p.channels[k].log_scale {
            10f64.powf(self.estimate[k])
        } else {
            self.estimate[k]
        }
    }

    /// Advances by `h` with the measured signal `y` held constant over the step.
    pub fn step(&mut self, y: f64, h: f64) {
        self.step_with(y, [0.0, 0.0], h);
    }

    /// The updates one step of `h` takes: `h` cut into intervals of at most `max_dt`. A
    /// step a few ULP longer than a whole number of intervals (h = t(n+1) − t(n) from a
    /// master) still takes that number.
    pub fn updates(&self, h: f64) -> f64 {
        (h / self.p.max_dt * (1.0 - 1e-12)).ceil().max(1.0)
    }

    /// The work a step of `h` takes, in updates of the search with dither phases below
    /// [`FAST_PHASE`]: its updates, each weighted [`WORK_FAR_PHASE`] when a phase of the
    /// search (ω·(t − t_search), mode 1 and 2 alike) passes [`FAST_PHASE`] by the step's
    /// end. Updates in the start delay, which cost less, count as searching ones.
    pub fn work(&self, h: f64) -> f64 {
        let span = self.t + h - self.t_search;
        let far = self.p.channels.iter().any(|c| !(c.dither_frequency * span <= FAST_PHASE));
        self.updates(h) * if far { WORK_FAR_PHASE } else { 1.0 }
    }

    /// Advances by `h` with `y` and the penalised signals `z` held constant over the step.
    pub fn step_with(&mut self, y: f64, z: [f64; 2], h: f64) {
        let n = self.updates(h);
        let dt = h / n;
        // The filters' factors depend on dt alone: computed once per step, not per update.
        let k = Factors::new(&self.p, dt);
        // The squares of the held signals, once per step (a square below the smallest
        // normal number, as zero: see `flush`).
        let squares = (flush(y * y), z.map(|x| flush(x * x)));
        let t0 = self.t;
        for i in 0..n as u64 {
            self.substep(squares, dt, &k);
            self.t = t0 + (i + 1) as f64 * dt;
        }
    }

    fn substep(&mut self, (y2, z2): (f64, [f64; 2]), dt: f64, k: &Factors) {
        let alpha = k.alpha;
        self.ms_stage = flush(self.ms_stage + alpha * (y2 - self.ms_stage));
        self.mean_square = flush(self.mean_square + alpha * (self.ms_stage - self.mean_square));
        for (m, zk2) in self.z_ms.iter_mut().zip(z2) {
            m[0] = flush(m[0] + alpha * (zk2 - m[0]));
            m[1] = flush(m[1] + alpha * (m[0] - m[1]));
        }
        // Channel 1's dither phase, once for its dither and its demodulation in mode 1.
        let ts = self.t - self.t_search;
        let dithered = self.p.mode == Mode::Dithered && self.t >= self.t_search;
        let sine0 = if dithered { (self.p.channels[0].dither_frequency * ts).sin() } else { 0.0 };
        let p1 = {
            let c = &self.p.channels[0];
            let dither = if dithered { c.dither_amplitude * sine0 } else { 0.0 };
            (self.estimate[0] + dither).clamp(c.min, c.max)
        };
        let f = &mut self.p1_filtered;
        f[0] = flush(f[0] + k.lag * (p1 - f[0]));
        f[1] = flush(f[1] + alpha * (f[0] - f[1]));
        f[2] = flush(f[2] + alpha * (f[1] - f[2]));
        if self.t < self.t_search {
            return;
        }
        let j = self.cost();
        let signal =
            if self.p.log_cost && self.p.mode == Mode::Dithered { j.max(1e-300).ln() } else { j };
        if !self.hp_ready {
            // The high-pass starts from the settled cost, so the search starts without a jolt.
            self.hp_state = signal;
            self.hp_ready = true;
        }
        self.hp_state = flush(self.hp_state + k.beta * (signal - self.hp_state));
        // Mode 1 removes the slow part of the cost; mode 2 divides by it and keeps the level.
        let xi = match self.p.mode {
            Mode::Dithered => signal - self.hp_state,
            Mode::PaperLoop => signal / self.hp_state.max(1e-300),
        };
        for k_ch in 0..2 {
            let c = self.p.channels[k_ch];
            let g = match self.p.mode {
                Mode::Dithered => {
                    let sine = if k_ch == 0 { sine0 } else { (c.dither_frequency * ts).sin() };
                    let demod = 2.0 / c.dither_amplitude * xi * sine;
                    let lp = &mut self.lp[k_ch][0];
                    *lp = flush(*lp + k.lowpass * (demod - *lp));
                    *lp
                }
                Mode::PaperLoop => {
                    // Demodulation with sin for p1 and cos for p2 (the paper's fig. 5), then a
                    // critically damped second-order low-pass at the channel's own frequency
                    // (a 90° lag there), integrated semi-implicitly.
                    let demod = if k_ch == 0 {
                        (c.dither_frequency * ts).sin()
                    } else {
                        (c.dither_frequency * ts).cos()
                    };
                    let wl = c.dither_frequency;
                    let [x, v] = self.lp[k_ch];
                    let a = wl * wl * (xi * demod - x) - 2.0 * wl * v;
                    let v = flush(v + dt * a);
                    let x = flush(x + dt * v);
                    self.lp[k_ch] = [x, v];
                    x
                }
            };
            self.gradient[k_ch] = g;
            let rate = (-c.gain * g).clamp(-c.max_rate, c.max_rate);
            self.estimate[k_ch] = flush(self.estimate[k_ch] + rate * dt).clamp(c.min, c.max);
        }
    }
}

/// The filters' factors for an update interval `dt`, the same in every update of a step.
struct Factors {
    /// The amplitude detector's stages (and the penalty's delay alike).
    alpha: f64,
    /// The plant's response lag on p1.
    lag: f64,
    /// The high-pass on the cost.
    beta: f64,
    /// Mode 1's low-pass on the demodulated signal.
    lowpass: f64,
}

impl Factors {
    fn new(p: &Params, dt: f64) -> Self {
        Factors {
            alpha: 1.0 - (-2.0 * dt / p.amplitude_time_constant).exp(),
            lag: if p.response_lag > 0.0 { 1.0 - (-dt / p.response_lag).exp() } else { 1.0 },
            beta: 1.0 - (-dt * p.highpass_frequency).exp(),
            lowpass: 1.0 - (-dt * p.lowpass_frequency).exp(),
        }
    }
}

/// A filter state with a subnormal magnitude as zero. A first-order filter decaying
/// towards zero can stall at the smallest subnormal numbers (x·(1 − α) rounds back to x),
/// where every operation is many times slower: an update's cost must not depend on it.
/// Values this small (below 2.2e-308) carry nothing the seeker uses.
#[inline]
fn flush(x: f64) -> f64 {
    if x.abs() < f64::MIN_POSITIVE {
        0.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AMPLITUDE_TOL: f64 = 0.01; // relative, issue requirement
    const W_WAVE: f64 = 0.714; // sea state 4 modal frequency [rad/s] (docs/model.md §4)

    /// A static map with its minimum at (11.5 m, 0.5 rad): amplitude × penalty^R has
    /// d/dR ln J = 0 at R = 1/ln(P) when amplitude ∝ 1/R; the heading term is quadratic.
    fn synthetic_amplitude(r: f64, b: f64, penalty: f64) -> f64 {
        let r_opt = 1.0 / penalty.ln();
        let scale = 0.1 * r_opt;
        (scale / r) * (1.0 + 2.0 * (b - 0.5).powi(2))
    }

    fn run(params: Params, t_end: f64) -> Seeker {
        let mut s = Seeker::new(params, 0.0);
        let h = 0.1;
        let mut t = 0.0;
        while t < t_end {
            // The map sees the commands currently sent.
            let a = synthetic_amplitude(s.command(0), s.command(1), params.penalty);
            let y = a * (W_WAVE * t).sin();
            s.step(y, h);
            t += h;
        }
        s
    }

    #[test]
    fn amplitude_detector_returns_a_for_a_sine() {
        let p = Params::default();
        let mut s = Seeker::new(p, 0.0);
        let a = 0.07;
        let h = 0.05;
        let mut worst: f64 = 0.0;
        for i in 0..40_000 {
            let t = i as f64 * h;
            s.step(a * (W_WAVE * t).sin(), h);
            if t > 10.0 * p.amplitude_time_constant {
                worst = worst.max((s.amplitude() / a - 1.0).abs());
            }
        }
        assert!(worst < AMPLITUDE_TOL, "worst relative amplitude error {worst}");
    }

    #[test]
    fn dithered_es_converges_to_the_known_minimum_from_far_away() {
        // P = exp(1/11.5) puts the optimum of amplitude ∝ 1/R times P^R at R = 11.5 m.
        // A static map responds without lag.
        let p = Params { penalty: (1.0f64 / 11.5).exp(), response_lag: 0.0, ..Params::default() };
        let s = run(p, 12_000.0);
        let r_opt = 11.5;
        // Start 6.5 m (13 dither amplitudes) and 0.55 rad (8 dither amplitudes) away.
        assert!((s.estimate[0] - r_opt).abs() < 0.5, "R = {}", s.estimate[0]);
        assert!((s.estimate[1] - 0.5).abs() < 0.05, "beta = {}", s.estimate[1]);
    }

    #[test]
    fn bounds_and_rate_limits_hold() {
        // Without a penalty the amplitude ∝ 1/R falls for ever, so p1 runs into its bound;
        // ten times the default gains make the rate limits bite.
        let mut p = Params { penalty: 1.0, ..Params::default() };
        p.channels[0].gain *= 10.0;
        p.channels[1].gain *= 10.0;
        p.channels[0].max_rate = 0.005;
        p.channels[0].max = 8.0;
        p.start_delay = 0.0;
        let mut s = Seeker::new(p, 0.0);
        let h = 0.1;
        let mut prev = s.estimate;
        let mut highest = f64::MIN;
        for i in 0..40_000 {
            let t = i as f64 * h;
            let a = 1.0 / s.command(0) * (1.0 + 2.0 * (s.command(1) - 0.5).powi(2));
            s.step(a * (W_WAVE * t).sin(), h);
            for (k, (c, prev_k)) in p.channels.iter().zip(prev).enumerate() {
                let rate = (s.estimate[k] - prev_k).abs() / h;
                assert!(rate <= c.max_rate * (1.0 + 1e-9), "channel {k} rate {rate}");
                assert!(s.estimate[k] >= c.min && s.estimate[k] <= c.max);
                let cmd = s.command(k);
                assert!(cmd >= c.min && cmd <= c.max);
            }
            prev = s.estimate;
            highest = highest.max(s.estimate[0]);
        }
        assert_eq!(highest, 8.0, "p1 should run into its upper bound and stop there");
    }

    #[test]
    fn start_delay_holds_the_initial_values() {
        let p = Params::default();
        let mut s = Seeker::new(p, 0.0);
        for i in 0..((p.start_delay / 0.1) as usize - 1) {
            s.step(0.05 * (W_WAVE * i as f64 * 0.1).sin(), 0.1);
            assert_eq!(s.command(0), p.channels[0].initial);
            assert_eq!(s.command(1), p.channels[1].initial);
        }
    }

    /// Mode-2 parameters for the static map, those of the paper study (`cargo xtask
    /// paper`): demodulation periods 200 s and 1000 s, excursions of 2 m and 0.12 rad.
    fn paper_loop_params() -> Params {
        let mut p = Params {
            mode: Mode::PaperLoop,
            penalty: (1.0f64 / 11.5).exp(),
            response_lag: 0.0,
            highpass_frequency: 0.0005,
            ..Params::default()
        };
        p.channels[0].dither_frequency = 2.0 * std::f64::consts::PI / 200.0;
        p.channels[1].dither_frequency = 2.0 * std::f64::consts::PI / 1000.0;
        p.channels[0].gain = Channel::paper_loop_gain(2.0, p.channels[0].dither_frequency);
        p.channels[1].gain = Channel::paper_loop_gain(0.12, p.channels[1].dither_frequency);
        // The 2 m excursion at 200 s moves at up to 0.063 m/s.
        p.channels[0].max_rate = 0.1;
        p
    }

    #[test]
    fn paper_loop_converges_to_the_known_minimum_within_the_tolerance_of_the_dithered_loop() {
        // The same map, start point and tolerances as the dithered test above; the paper's
        // loop descends the shallow heading term more slowly (its speed is ω a² per unit
        // gradient, with the heading's 1000 s period), so it runs twice as long.
        let s = run(paper_loop_params(), 24_000.0);
        assert!((s.estimate[0] - 11.5).abs() < 0.5, "R = {}", s.estimate[0]);
        assert!((s.estimate[1] - 0.5).abs() < 0.05, "beta = {}", s.estimate[1]);
    }

    #[test]
    fn paper_loop_excursion_follows_its_gain() {
        // Flat map: J = const, so r = 1 and only the excursion a = gain/(2ω) remains.
        let mut p = paper_loop_params();
        p.penalty = 1.0;
        let mut s = Seeker::new(p, 0.0);
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for i in 0..30_000 {
            s.step(0.1 * (W_WAVE * i as f64 * 0.1).sin(), 0.1);
            if i > 20_000 {
                lo = lo.min(s.estimate[0]);
                hi = hi.max(s.estimate[0]);
            }
        }
        let a = (hi - lo) / 2.0;
        assert!((a / 2.0 - 1.0).abs() < 0.05, "excursion {a} m, set 2 m");
    }

    #[test]
    fn log_scale_channel_commands_powers_of_ten_and_penalises_z() {
        let mut p =
            Params { penalty: 1.0, z_reference: 2.0, start_delay: 1e9, ..Params::default() };
        p.channels[0] =
            Channel { initial: 6.0, min: 4.0, max: 9.0, log_scale: true, ..p.channels[0] };
        let mut s = Seeker::new(p, 0.0);
        for i in 0..20_000 {
            let t = i as f64 * 0.05;
            s.step_with((W_WAVE * t).sin(), [3.0 * (W_WAVE * t).sin(), (W_WAVE * t).cos()], 0.05);
        }
        assert!((s.command(0) / 1e6 - 1.0).abs() < 1e-12);
        assert!((s.estimate_value(0) / 1e6 - 1.0).abs() < 1e-12);
        // A(y) = 1, A(z1) = 3, A(z2) = 1: J = 1 · (1 + 4/2).
        assert!((s.cost() / 3.0 - 1.0).abs() < 0.02, "cost {}", s.cost());
    }

    #[test]
    fn paper_loop_sends_the_estimate_without_dither() {
        let p = Params { mode: Mode::PaperLoop, ..Params::default() };
        let mut s = Seeker::new(p, 0.0);
        for i in 0..50_000 {
            let t = i as f64 * 0.1;
            let a = synthetic_amplitude(s.command(0), s.command(1), p.penalty);
            s.step(a * (W_WAVE * t).sin(), 0.1);
            // No dither: the command is the estimate.
            assert_eq!(s.command(0), s.estimate[0].clamp(2.0, 30.0));
        }
        assert!(s.estimate.iter().all(|x| x.is_finite()));
    }
}
