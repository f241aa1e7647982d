//! Tools that give a nonlinear response its regime: where its power lies relative to the
//! forcing frequency, whether a run is still a transient, how fast neighbouring runs part
//! (a finite-time Lyapunov estimate), and the branches of a response swept slowly up and
//! down a parameter (a continuation sweep), with the jumps between them.
//!
//! They work on sampled series (uniform steps) so that studies, the report and users'
//! scripts compute them the same way; the study engine's `window_spread` and
//! `band_fraction` metrics use them.

/// The fraction of a signal's variance (mean removed) in each band, the bands given in
/// multiples of `omega` \[rad/s\] as (low, high), from its discrete Fourier transform
/// (one-sided, each bin counted in the band holding its frequency). The fractions of bands
/// that tile the spectrum add to 1.
pub fn band_fractions(x: &[f64], dt: f64, omega: f64, bands: &[(f64, f64)]) -> Vec<f64> {
    let n = x.len();
    let mut out = vec![0.0; bands.len()];
    if n < 4 || !(dt > 0.0) || !(omega > 0.0) {
        return vec![f64::NAN; bands.len()];
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let y: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let total: f64 = y.iter().map(|v| v * v).sum::<f64>() / n as f64;
    if !(total > 0.0) {
        return vec![0.0; bands.len()];
    }
    let dw = 2.0 * std::f64::consts::PI / (n as f64 * dt);
    let top = bands.iter().map(|b| b.1).fold(0.0, f64::max) * omega;
    let mut j = 1;
    while j <= n / 2 && (j as f64) * dw <= top {
        let w = j as f64 * dw;
        let (sd, cd) = (w * dt).sin_cos();
        let (mut s, mut c, mut re, mut im) = (0.0f64, 1.0f64, 0.0, 0.0);
        for v in &y {
            re += v * c;
            im -= v * s;
            (s, c) = (s * cd + c * sd, c * cd - s * sd);
        }
        // Parseval: the one-sided bins (and Nyquist once) hold the variance.
        let factor = if 2 * j == n { 1.0 } else { 2.0 };
        let p = factor * (re * re + im * im) / (n as f64 * n as f64);
        let r = w / omega;
        for (k, b) in bands.iter().enumerate() {
            if r >= b.0 && r < b.1 {
                out[k] += p / total;
            }
        }
        j += 1;
    }
    out
}

/// The standard bands of a response to forcing at ω: below 0.3ω, around ω/2, around ω,
/// around 2ω, and what is left above 2.5ω (multiples of ω).
pub const STANDARD_BANDS: [(&str, (f64, f64)); 5] = [
    ("below 0.3w", (0.0, 0.3)),
    ("w/2", (0.3, 0.75)),
    ("w", (0.75, 1.5)),
    ("2w", (1.5, 2.5)),
    ("above 2.5w", (2.5, 1e9)),
];

/// Window statistics of a long run: the half range (max − min)/2 in each of `windows`
/// equal windows, and their spread (max − min)/mean. A run whose windows disagree by more
/// than [`TRANSIENT_SPREAD`] is flagged a transient (or not stationary).
#[derive(Debug, Clone, PartialEq)]
pub struct Windows {
    /// The half range (max − min)/2 of each window, in time order.
    pub half_ranges: Vec<f64>,
    /// The half ranges' (max − min)/mean; 0 when their mean is not positive.
    pub spread: f64,
    /// Whether the spread exceeds [`TRANSIENT_SPREAD`] (or is NaN).
    pub transient: bool,
}

/// The spread of the windows' half ranges above which [`windows`] flags a run a transient (20 %).
pub const TRANSIENT_SPREAD: f64 = 0.2;

/// The statistics of `x` split into `windows` equal windows (at least one); samples after the last whole window are left out.
/// With fewer than two samples a window the spread is undefined: NaN, and the run counts as a transient (not shown steady).
pub fn windows(x: &[f64], windows: usize) -> Windows {
    let w = windows.max(1);
    let len = x.len() / w;
    let half_ranges: Vec<f64> = (0..w)
        .map(|k| {
            let s = &x[k * len..(k + 1) * len];
            let (lo, hi) = s
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
            if s.is_empty() {
                f64::NAN
            } else {
                (hi - lo) / 2.0
            }
        })
        .collect();
    let (lo, hi) = half_ranges
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let mean = half_ranges.iter().sum::<f64>() / w as f64;
    let spread = if len < 2 || !mean.is_finite() {
        f64::NAN
    } else if mean > 0.0 {
        (hi - lo) / mean
    } else {
        0.0
    };
    Windows { transient: !(spread <= TRANSIENT_SPREAD), half_ranges, spread }
}

/// A finite-time Lyapunov estimate from two runs that start 1e-9 apart: the e-folding time
/// \[s\] of their separation |a − b| while it grows from 1e-7 to 1e-2 of the signal's own
/// size (its standard deviation), fitted by least squares on ln|a − b|. None where the
/// separation never grows through that range (the runs do not part: not chaotic within
/// the run) or shrinks.
pub fn efold_time(a: &[f64], b: &[f64], dt: f64) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 3 {
        return None;
    }
    let mean = a[..n].iter().sum::<f64>() / n as f64;
    let size = (a[..n].iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    if !(size > 0.0) {
        return None;
    }
    let (lo, hi) = (1e-7 * size, 1e-2 * size);
    // From the first sample above lo to the first above hi.
    let start = (0..n).find(|&i| (a[i] - b[i]).abs() > lo)?;
    let end = (start..n).find(|&i| (a[i] - b[i]).abs() > hi)?;
    let pts: Vec<(f64, f64)> = (start..=end)
        .map(|i| (i as f64 * dt, (a[i] - b[i]).abs().max(f64::MIN_POSITIVE).ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(x, y), p| (x + p.0, y + p.1));
    let (mx, my) = (sx / m, sy / m);
    let (sxx, sxy) = pts
        .iter()
        .fold((0.0, 0.0), |(xx, xy), p| (xx + (p.0 - mx).powi(2), xy + (p.0 - mx) * (p.1 - my)));
    let slope = sxy / sxx;
    (slope > 0.0).then(|| 1.0 / slope)
}

/// One branch of a continuation sweep: consecutive levels without a jump between them,
/// with the response at each.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    /// "up" or "down": the direction of the sweep that found it.
    pub sweep: &'static str,
    /// (level, response) at each level of the branch, in the sweep's order.
    pub points: Vec<(f64, f64)>,
}

impl Branch {
    /// The lowest and the highest level of the branch (NaN for an empty one).
    pub fn levels(&self) -> (f64, f64) {
        let f = self.points.first().map_or(f64::NAN, |p| p.0);
        let l = self.points.last().map_or(f64::NAN, |p| p.0);
        (f.min(l), f.max(l))
    }
}

/// A jump: between two neighbouring levels the response changes by more than the rule of
/// [`branches`].
#[derive(Debug, Clone, PartialEq)]
pub struct Jump {
    /// "up" or "down": the direction of the sweep it happened in.
    pub sweep: &'static str,
    /// The level before the jump.
    pub from_level: f64,
    /// The level after the jump.
    pub to_level: f64,
    /// The response at `from_level`.
    pub from_value: f64,
    /// The response at `to_level`.
    pub to_value: f64,
}

/// What a continuation sweep found.
#[derive(Debug, Clone, PartialEq)]
pub struct Branches {
    /// The branches: those of the sweep up first, then those of the sweep down.
    pub branches: Vec<Branch>,
    /// The jumps, those of the sweep up first.
    pub jumps: Vec<Jump>,
    /// Levels where the up and the down sweep end on states that differ by more than the
    /// rule: two states coexist there, as (level, response up, response down).
    pub coexisting: Vec<(f64, f64, f64)>,
}

/// The branches of a sweep up (levels ascending) and back down (descending). Between
/// neighbouring levels a change of the response by more than `jump` times the larger of
/// the two is a jump; at one level, up and down values that differ by as much are two
/// coexisting states.
pub fn branches(up: &[(f64, f64)], down: &[(f64, f64)], jump: f64) -> Branches {
    let mut out = Branches { branches: vec![], jumps: vec![], coexisting: vec![] };
    let differ = |a: f64, b: f64| (a - b).abs() > jump * a.abs().max(b.abs());
    for (sweep, pts) in [("up", up), ("down", down)] {
        let mut cur = Branch { sweep, points: vec![] };
        for (i, &p) in pts.iter().enumerate() {
            if i > 0 && differ(pts[i - 1].1, p.1) {
                out.jumps.push(Jump {
                    sweep,
                    from_level: pts[i - 1].0,
                    to_level: p.0,
                    from_value: pts[i - 1].1,
                    to_value: p.1,
                });
                out.branches.push(std::mem::replace(&mut cur, Branch { sweep, points: vec![] }));
            }
            cur.points.push(p);
        }
        if !cur.points.is_empty() {
            out.branches.push(cur);
        }
    }
    for &(l, u) in up {
        if let Some(&(_, d)) = down.iter().find(|q| (q.0 - l).abs() <= 1e-9 * l.abs().max(1.0)) {
            if differ(u, d) {
                out.coexisting.push((l, u, d));
            }
        }
    }
    out
}

/// The levels of a continuation sweep: `levels` up, then back down without repeating the
/// top, and the input table that holds each for `hold` seconds (after a linear change
/// from the one before over 20 s, or a quarter of `hold` if that is shorter): (time,
/// value) rows.
pub fn continuation_table(levels: &[f64], hold: f64) -> (Vec<f64>, Vec<(f64, f64)>) {
    let mut seq: Vec<f64> = levels.to_vec();
    seq.extend(levels.iter().rev().skip(1));
    let ramp = 20.0f64.min(hold / 4.0);
    let mut rows = Vec::new();
    let mut t = 0.0;
    for (i, &l) in seq.iter().enumerate() {
        if i > 0 {
            t += ramp;
        }
        rows.push((t, l));
        t += hold - if i > 0 { ramp } else { 0.0 };
        rows.push((t, l));
    }
    (seq, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_too_short_for_its_windows_is_not_called_steady() {
        // Regression: fewer samples than windows gave spread 0 and transient false.
        let w = windows(&[1.0, 2.0, 3.0], 10);
        assert!(w.spread.is_nan() && w.transient, "{w:?}");
        let steady: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.3).sin()).collect();
        let w = windows(&steady, 4);
        assert!(w.spread < 0.01 && !w.transient, "{w:?}");
    }

    #[test]
    fn a_sine_has_its_power_at_its_frequency_and_a_subharmonic_shows() {
        let (dt, w) = (0.1, 0.7);
        let x: Vec<f64> = (0..20_000)
            .map(|i| (w * i as f64 * dt).sin() + 0.5 * (0.5 * w * i as f64 * dt).cos())
            .collect();
        let bands: Vec<(f64, f64)> = STANDARD_BANDS.iter().map(|b| b.1).collect();
        let f = band_fractions(&x, dt, w, &bands);
        // Variances 0.5 and 0.125: 80 % at w, 20 % at w/2.
        assert!((f[2] - 0.8).abs() < 0.01 && (f[1] - 0.2).abs() < 0.01, "{f:?}");
        assert!((f.iter().sum::<f64>() - 1.0).abs() < 0.01, "{f:?}");
    }

    #[test]
    fn a_decaying_run_is_a_transient_and_a_steady_one_is_not() {
        let steady: Vec<f64> = (0..6000).map(|i| (0.7 * i as f64 * 0.1).sin()).collect();
        let decaying: Vec<f64> = (0..6000)
            .map(|i| (-(i as f64) * 0.1 / 200.0).exp() * (0.7 * i as f64 * 0.1).sin())
            .collect();
        assert!(!windows(&steady, 4).transient);
        let w = windows(&decaying, 4);
        assert!(w.transient && w.half_ranges[0] > 2.0 * w.half_ranges[3], "{w:?}");
    }

    #[test]
    fn the_efolding_time_of_an_exponential_separation_is_found_and_none_for_a_stable_pair() {
        let dt = 0.1;
        let a: Vec<f64> = (0..3000).map(|i| (0.7 * i as f64 * dt).sin()).collect();
        let b: Vec<f64> =
            a.iter().enumerate().map(|(i, v)| v + 1e-9 * (i as f64 * dt / 5.0).exp()).collect();
        let t = efold_time(&a, &b, dt).unwrap();
        assert!((t / 5.0 - 1.0).abs() < 0.01, "{t}");
        let c: Vec<f64> = a.iter().map(|v| v + 1e-9).collect();
        assert_eq!(efold_time(&a, &c, dt), None);
    }

    #[test]
    fn a_hysteresis_loop_gives_two_branches_a_jump_each_way_and_coexisting_states() {
        let up = [(0.1, 1.0), (0.2, 1.1), (0.3, 1.2), (0.4, 5.0), (0.5, 5.2)];
        let down = [(0.5, 5.2), (0.4, 5.1), (0.3, 4.9), (0.2, 1.1), (0.1, 1.0)];
        let b = branches(&up, &down, 0.5);
        assert_eq!(b.jumps.len(), 2);
        assert_eq!((b.jumps[0].from_level, b.jumps[0].to_level), (0.3, 0.4));
        assert_eq!((b.jumps[1].from_level, b.jumps[1].to_level), (0.3, 0.2));
        assert_eq!(b.coexisting, vec![(0.3, 1.2, 4.9)]);
        assert_eq!(b.branches.len(), 4);
        let (seq, rows) = continuation_table(&[0.1, 0.2, 0.3], 100.0);
        assert_eq!(seq, vec![0.1, 0.2, 0.3, 0.2, 0.1]);
        assert_eq!(rows.last().unwrap().0, 500.0);
    }
}
