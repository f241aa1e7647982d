//! The DP law in closed loop on a bare mass (the design's M + A) per axis: the measured
//! bandwidth, saturation and anti-windup, and the wave filter's attenuation
//! (docs/controller.md, "Dynamic positioning").

use dynamic_positioning::design::{Controller, Design, Params, AXES};
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Communication step of the loops here \[s\], as the examples run.
const H: f64 = 0.1;

/// A mass on one axis driven by the controller's thrust (held over each step, exact
/// integration) and a disturbance `d(t)`; records (t, position, thrust, saturated).
fn closed_loop(
    p: Params,
    axis: usize,
    x0: f64,
    t_end: f64,
    d: impl Fn(f64) -> f64,
) -> Vec<(f64, f64, f64, bool)> {
    let design = Design::new(p).unwrap_or_else(|e| panic!("{e}"));
    let m = p.mass[axis];
    let mut y = [0.0; 3];
    y[axis] = x0;
    let mut c = Controller::new(design, y);
    let (mut x, mut v) = (x0, 0.0);
    let mut out = Vec::new();
    let n = (t_end / H).round() as usize;
    for k in 0..n {
        let t = k as f64 * H;
        let (thrust, sat) = c.thrust();
        out.push((t, x, thrust[axis], sat));
        // The disturbance at the step's middle; the thrust held over it.
        let f = thrust[axis] + d(t + H / 2.0);
        x += v * H + 0.5 * f / m * H * H;
        v += f / m * H;
        y[axis] = x;
        c.step(y, H);
    }
    out
}

/// The amplitude at frequency `w` of a signal over whole periods ending at its last sample.
fn amplitude(t: &[f64], x: &[f64], w: f64, periods: usize) -> f64 {
    let n = (periods as f64 * 2.0 * PI / w / H).round() as usize;
    let start = t.len() - n;
    let (mut c, mut s) = (0.0, 0.0);
    for k in start..t.len() {
        c += x[k] * (w * t[k]).cos();
        s += x[k] * (w * t[k]).sin();
    }
    2.0 * (c * c + s * s).sqrt() / n as f64
}

/// |S(jω)| measured: the closed loop's motion under a sinusoidal load over the bare
/// mass's, X m ω² / D.
fn measured_sensitivity(p: Params, axis: usize, w: f64) -> f64 {
    let load = 0.2 * p.limits[axis];
    let periods = 6;
    // Slowest closed-loop pole about 0.0057 rad/s: 2400 s settle it to e^-13.
    let t_end = 2400.0 + periods as f64 * 2.0 * PI / w;
    let rows = closed_loop(p, axis, 0.0, t_end, |t| load * (w * t).sin());
    assert!(rows.iter().all(|r| !r.3), "a load of a fifth of the limit does not saturate");
    let t: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let x: Vec<f64> = rows.iter().map(|r| r.1).collect();
    amplitude(&t, &x, w, periods) * p.mass[axis] * w * w / load
}

#[test]
fn the_measured_bandwidth_is_the_stated_one_within_ten_percent_on_every_axis() {
    // |S| crosses -3 dB (1/√2) from below at the bandwidth: below at 0.9 ω_b, above at
    // 1.1 ω_b. The crossing interpolated in ln ω is printed.
    for bandwidth in [0.05, 0.03] {
        let p = Params { bandwidth, ..Params::default() };
        let d = Design::new(p).unwrap_or_else(|e| panic!("{e}"));
        let mut poles = d.closed_loop_poles();
        poles.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        println!(
            "dp.bandwidth {bandwidth} rad/s: omega_n {:.5} rad/s; slowest closed-loop poles {:?}",
            d.omega_n,
            &poles[..3].iter().map(|z| format!("{:.5}{:+.5}i", z.re, z.im)).collect::<Vec<_>>()
        );
        for (axis, name) in AXES.iter().enumerate() {
            let below = measured_sensitivity(p, axis, 0.9 * bandwidth);
            let above = measured_sensitivity(p, axis, 1.1 * bandwidth);
            let at = measured_sensitivity(p, axis, bandwidth);
            let crossing = 0.9
                * bandwidth
                * (1.1f64 / 0.9)
                    .powf((FRAC_1_SQRT_2.ln() - below.ln()) / (above.ln() - below.ln()));
            println!(
                "  {name}: |S| {below:.4} at 0.9 w_b, {at:.4} at w_b (design {:.4}), {above:.4} at 1.1 w_b; -3 dB at {crossing:.5} rad/s",
                d.sensitivity(bandwidth)
            );
            assert!(below < FRAC_1_SQRT_2 && above > FRAC_1_SQRT_2, "{name}: {below} {above}");
            assert!((at - d.sensitivity(bandwidth)).abs() < 0.01, "{name}: measured {at}");
        }
    }
}

/// Largest excursion past the station (opposite to the initial offset) after the thrust
/// leaves its limit, and how long it sat there.
fn release(p: Params, axis: usize, x0: f64) -> (f64, f64, f64) {
    let rows = closed_loop(p, axis, x0, 3000.0, |_| 0.0);
    let limit = p.limits[axis];
    let saturated = rows.iter().take_while(|r| r.3).count() as f64 * H;
    let at_limit =
        rows.iter().take_while(|r| r.3).all(|r| (r.2.abs() - limit).abs() < 1e-9 * limit);
    assert!(at_limit, "a saturated thrust is at its limit");
    let overshoot = rows.iter().map(|r| -r.1 * x0.signum()).fold(0.0f64, f64::max);
    let last = rows.last().map_or(f64::NAN, |r| r.1);
    (saturated, overshoot, last)
}

#[test]
fn a_large_offset_saturates_the_thrust_and_anti_windup_bounds_the_overshoot() {
    // Offsets that hold each axis's thrust at its limit for 35-70 s at first (200 m in
    // surge and sway; 1 rad in yaw against a limit of 0.4 MN m, since the default 5 MN m
    // holds any yaw below 2 rad unsaturated): with anti-windup the craft comes back
    // with an overshoot past the station of at most 35 % of the offset; without it the
    // integral winds up during the saturated approach and the overshoot is more than
    // twice as large. (The unsaturated design overshoots a small offset by about 17 %:
    // the integral builds up on the way back.)
    for (axis, x0, limit) in [(0, 200.0, 2.5e5), (1, -200.0, 2.5e5), (2, 1.0, 4e5)] {
        let mut p = Params::default();
        p.limits[axis] = limit;
        let (sat, over, last) = release(p, axis, x0);
        let (sat_w, over_w, _) = release(Params { anti_windup: false, ..p }, axis, x0);
        let (_, small, _) = release(p, axis, x0 * 1e-3);
        println!(
            "{}: offset {x0}, limit {limit}: saturated {sat:.1} s; overshoot {:.2} % with anti-windup, {:.2} % without (saturated {sat_w:.1} s); \
             {:.2} % unsaturated; at 3000 s {last:.2e}",
            AXES[axis],
            100.0 * over / x0.abs(),
            100.0 * over_w / x0.abs(),
            100.0 * small / (x0.abs() * 1e-3)
        );
        assert!(sat > 30.0, "the thrust sits at its limit at first: {sat} s");
        assert!(over < 0.35 * x0.abs(), "overshoot {over} of {x0}");
        assert!(over_w > 2.0 * over, "without anti-windup {over_w}, with {over}");
        assert!(last.abs() < 1e-3 * x0.abs(), "back on station: {last}");
    }
}

#[test]
fn the_wave_filter_attenuates_wave_frequency_motion_in_the_thrust() {
    // The measurement a sine of 1 m (0.01 rad in yaw), the controller alone: its thrust
    // amplitude against the unfiltered PID's |kp + ki/(jω) + kd jω| on the same sine. At
    // least 10x at 0.7 rad/s, 2.5x over 0.5-1.5 rad/s; at the bandwidth within 2 % of 1.
    let p = Params::default();
    let d = Design::new(p).unwrap_or_else(|e| panic!("{e}"));
    for (axis, name) in AXES.iter().enumerate() {
        let a = if axis == 2 { 0.01 } else { 1.0 };
        for (w, most) in [(0.7, 0.1), (0.5, 0.4), (1.0, 0.4), (1.5, 0.4), (0.05, 1.02)] {
            let mut c = Controller::new(d.clone(), [0.0; 3]);
            let periods = if w < 0.1 { 4 } else { 20 };
            let t_end = 600.0 + periods as f64 * 2.0 * PI / w;
            let (mut t, mut u) = (Vec::new(), Vec::new());
            let n = (t_end / H).round() as usize;
            for k in 0..n {
                let tk = k as f64 * H;
                t.push(tk);
                u.push(c.demand()[axis]);
                let mut y = [0.0; 3];
                // The sine at the step's middle: held over the step.
                y[axis] = a * (w * (tk + H / 2.0)).sin();
                c.step(y, H);
            }
            let g = &d.gains[axis];
            let pid = ((g.kp) * (g.kp) + (g.kd * w - g.ki / w).powi(2)).sqrt() * a;
            let ratio = amplitude(&t, &u, w, periods) / pid;
            println!(
                "{name} at {w} rad/s: thrust / unfiltered PID's = {ratio:.4} (filter |F| = {:.4})",
                p.filter.response(w).norm()
            );
            assert!(ratio < most, "{name} at {w}: {ratio}");
            if w < 0.1 {
                assert!(ratio > 0.98, "{name} at {w}: {ratio}");
            }
        }
    }
}

#[test]
fn a_world_offset_is_pushed_back_in_the_craft_s_own_axes() {
    // The craft turned 90° to port (its x along the world's y, its y along the world's −x)
    // and 1 m ahead of its station along the world's x: that is 1 m to its starboard
    // (body y = −1), so the thrust pushes it to port (body sway > 0) with no surge. Held
    // there, the filter settles and the demand is the law's on the body-axis error.
    let design = Design::new(Params::default()).unwrap();
    let y = [1.0, 0.0, std::f64::consts::FRAC_PI_2];
    let mut c = Controller::new(design, y);
    for _ in 0..10 {
        c.step(y, H);
    }
    let d = c.demand();
    assert!(d[1] > 0.0, "{d:?}");
    assert!(d[0].abs() < 1e-9 * d[1].abs(), "{d:?}");
    // Turned the other way, the same offset is to port: pushed to starboard.
    let y = [1.0, 0.0, -std::f64::consts::FRAC_PI_2];
    let mut c = Controller::new(Design::new(Params::default()).unwrap(), y);
    for _ in 0..10 {
        c.step(y, H);
    }
    assert!(c.demand()[1] < 0.0, "{:?}", c.demand());
}
