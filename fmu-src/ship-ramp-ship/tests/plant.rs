//! Verification of the plant against closed forms and the checks of docs/model.md §3–6.

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

use nalgebra::Vector3;
use ship_ramp_ship::hull::Hull;
use ship_ramp_ship::joints::{JointCase, SpringDamper};
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, Report, StationKeeping, RAMP, SB, TC};
use ship_ramp_ship::waves::{Saelid, Sea};

const ENERGY_DRIFT_TOL: f64 = 1e-6; // relative over 1000 s (docs/model.md §6)
/// RK4's energy error falls as h⁶; the drift check runs at this internal step. At the
/// default 0.1 s the drift over 1000 s is about 2e-5 (P, PRY) and 2e-3 (PR).
const ENERGY_STEP: f64 = 0.02;
const CONSTRAINT_TOL: f64 = 1e-6; // m (docs/model.md §6)
const PERIOD_TOL: f64 = 0.005; // relative (issue: free decay within 0.5 %)
const REFINEMENT_TOL: f64 = 1e-3; // relative change of the ramp-pitch amplitude (docs/model.md §6)

const CASES: [JointCase; 3] = [JointCase::Pitch, JointCase::PitchRoll, JointCase::PitchRollYaw];

fn still() -> Inputs {
    Inputs { amplitude: 0.0, ..Inputs::default() }
}

fn plant(case: JointCase, f: impl FnOnce(&mut PlantParams)) -> Plant {
    let mut p = PlantParams { case, ..PlantParams::default() };
    f(&mut p);
    Plant::new(p, Sea::Regular, 0.94, 0.0)
}

fn kick(bodies: &mut [ship_ramp_ship::plant::Body; 3]) {
    bodies[SB].u.z = 0.3;
    bodies[SB].w = Vector3::new(0.004, 0.002, 0.001);
    bodies[TC].u.z = -0.4;
    bodies[TC].w = Vector3::new(0.02, 0.01, 0.003);
    bodies[RAMP].w.x = 0.03;
}

#[test]
fn undamped_unforced_energy_drift_and_constraints_in_every_joint_case() {
    for case in CASES {
        let mut pl = plant(case, |p| {
            p.damping = false;
            p.max_step = ENERGY_STEP;
        });
        // Joint springs keep the free axes of PR and PRY bounded.
        let springs = SpringDamper { k: [1e5, 1e6, 1e6], c: [0.0; 3] };
        let inp = Inputs { joints: [springs, springs], ..still() };
        let e_rest = pl.energy(&inp);
        pl.perturb(kick);
        let e0 = pl.energy(&inp);
        let scale = e0 - e_rest;
        assert!(scale > 0.0);
        let mut worst = 0.0f64;
        let mut worst_c = 0.0f64;
        for _ in 0..10_000 {
            pl.step(0.1, &inp).unwrap();
            worst = worst.max((pl.energy(&inp) - e0).abs() / scale);
            worst_c = worst_c.max(pl.constraint_error);
        }
        assert!(worst < ENERGY_DRIFT_TOL, "{}: relative energy drift {worst:e}", case.name());
        assert!(worst_c < CONSTRAINT_TOL, "{}: constraint error {worst_c:e}", case.name());
        assert!(
            pl.max_drift < CONSTRAINT_TOL,
            "{}: drift before projection {:e}",
            case.name(),
            pl.max_drift
        );
    }
}

#[test]
fn degrees_of_freedom_from_the_rank_of_the_constraint_jacobian() {
    for (case, dof) in
        [(JointCase::Pitch, 6), (JointCase::PitchRoll, 8), (JointCase::PitchRollYaw, 10)]
    {
        let mut pl = plant(case, |_| {});
        pl.perturb(|b| {
            b[SB].p.z += 0.2;
            b[TC].p.z -= 0.3;
        });
        assert_eq!(18 - pl.constraint_rank(), dof, "{}", case.name());
    }
}

/// Period of a signal from its upward zero crossings about its mean [s].
fn period(t: &[f64], x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut crossings = Vec::new();
    for i in 1..x.len() {
        let (a, b) = (x[i - 1] - mean, x[i] - mean);
        if a < 0.0 && b >= 0.0 {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
        }
    }
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

#[test]
fn single_vessel_free_decay_periods() {
    let mut pl = plant(JointCase::Pitch, |p| {
        p.detached = true;
        p.damping = false;
        p.ramp_gravity = false;
    });
    pl.perturb(|b| {
        for v in [SB, TC] {
            b[v].p.z += 0.1;
            b[v].w = Vector3::new(0.002, 0.001, 0.0);
        }
    });
    let inp = still();
    let (mut t, mut sig) = (Vec::new(), vec![Vec::new(); 6]);
    for _ in 0..4000 {
        pl.step(0.05, &inp).unwrap();
        let r: Report = pl.report(&inp);
        t.push(pl.t);
        for (i, v) in [0usize, 1].iter().enumerate() {
            sig[3 * i].push(r.vessel_heave[*v]);
            sig[3 * i + 1].push(r.vessel_attitude[*v][0]);
            sig[3 * i + 2].push(r.vessel_attitude[*v][1]);
        }
    }
    for (i, hull) in [pl.sb, pl.tc].iter().enumerate() {
        let w = Hull::natural_frequencies(hull, true);
        for dof in 0..3 {
            let want = 2.0 * std::f64::consts::PI / w[dof];
            let got = period(&t, &sig[3 * i + dof]);
            assert!(
                (got / want - 1.0).abs() < PERIOD_TOL,
                "vessel {i} dof {dof}: {got} s vs {want} s"
            );
        }
    }
}

const STATION_PERIOD_TOL: f64 = 0.01; // relative (issue: the set period within 1 %)

#[test]
fn station_keeping_free_decay_gives_the_set_periods() {
    // The T-Craft alone (no ramp), hydrodynamic damping off, station keeping lightly
    // damped: each axis, kicked alone, rings at its damped period T / sqrt(1 - ζ²) and
    // decays with the logarithmic decrement 2πζ / sqrt(1 - ζ²). (Kicked together, surge
    // and sway couple into yaw through the Munk moment (M22 - M11) u v of Kirchhoff's
    // equations.)
    let zeta = 0.05;
    let sk = StationKeeping { enabled: true, period: [80.0, 120.0, 150.0], zeta: [zeta; 3] };
    let inp = still();
    for a in 0..3 {
        let mut pl = plant(JointCase::Pitch, |p| {
            p.detached = true;
            p.damping = false;
            p.ramp_gravity = false;
            p.station_keeping = sk;
        });
        pl.perturb(|b| match a {
            0 => b[TC].p.x += 2.0,
            1 => b[TC].p.y -= 1.5,
            _ => {
                b[TC].q = (nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, 0.05)
                    * nalgebra::UnitQuaternion::new_normalize(b[TC].q))
                .into_inner()
            }
        });
        let (mut t, mut sig) = (Vec::new(), Vec::new());
        for _ in 0..12_000 {
            pl.step(0.1, &inp).unwrap();
            let r = pl.report(&inp);
            t.push(pl.t);
            sig.push([r.tc_surge, r.tc_sway, r.vessel_attitude[1][2]][a]);
        }
        let want = sk.period[a] / (1.0 - zeta * zeta).sqrt();
        let got = period(&t, &sig);
        assert!(
            (got / want - 1.0).abs() < STATION_PERIOD_TOL,
            "axis {a}: damped period {got} s, want {want} s"
        );
        // Decay over four periods against the damping ratio.
        let n = (want / 0.1) as usize;
        let peak = |k: usize| sig[k * n..(k + 1) * n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let ratio = peak(0) / peak(4);
        let want_ratio =
            (2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt() * 4.0).exp();
        assert!(
            (ratio / want_ratio - 1.0).abs() < 0.05,
            "axis {a}: decay over 4 periods {ratio}, want {want_ratio}"
        );
    }
    // Off, the same kick drifts away without returning.
    let mut free = plant(JointCase::Pitch, |p| {
        p.detached = true;
        p.damping = false;
        p.ramp_gravity = false;
    });
    free.perturb(|b| b[TC].u.x = 0.01);
    for _ in 0..1000 {
        free.step(0.1, &inp).unwrap();
    }
    assert!(free.report(&inp).tc_surge > 0.9, "a free T-Craft keeps drifting");
}

#[test]
fn thrust_accelerates_the_free_t_craft_in_its_body_axes() {
    // The T-Craft alone, hydrodynamic damping off: a constant thrust F from rest moves it
    // by F t² / (2 (M + A)) along its own axis (turned by its yaw), and a yaw moment N turns
    // it by N t² / (2 I_z), I_z with added inertia.
    let tc = Hull::new(PlantParams::default().t_craft);
    let (m, i) = (tc.mass_total(), tc.inertia_total());
    let t_end = 100.0;
    for (a, load, yaw0) in
        [(0, 1e5, 0.0), (1, -2e5, 0.0), (2, 2e4, 0.0), (0, 1e5, 0.5), (1, 1e5, 0.5)]
    {
        let mut pl = plant(JointCase::Pitch, |p| {
            p.detached = true;
            p.damping = false;
            p.ramp_gravity = false;
        });
        pl.perturb(|b| {
            b[TC].q = (nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, yaw0)
                * nalgebra::UnitQuaternion::new_normalize(b[TC].q))
            .into_inner()
        });
        let mut thrust = [0.0; 3];
        thrust[a] = load;
        let inp = Inputs { thrust, ..still() };
        let before = pl.report(&inp);
        for _ in 0..(t_end / 0.1) as usize {
            pl.step(0.1, &inp).unwrap();
        }
        let r = pl.report(&inp);
        let moved = [
            r.tc_surge - before.tc_surge,
            r.tc_sway - before.tc_sway,
            r.vessel_attitude[1][2] - before.vessel_attitude[1][2],
        ];
        let inertia = [m[0], m[1], i[2]][a];
        let want = load * t_end * t_end / (2.0 * inertia);
        // The body's x and y axes in the world, turned by the initial yaw.
        let (s, c) = f64::sin_cos(yaw0);
        let expected = match a {
            0 => [want * c, want * s, 0.0],
            1 => [-want * s, want * c, 0.0],
            _ => [0.0, 0.0, want],
        };
        for k in 0..3 {
            assert!(
                (moved[k] - expected[k]).abs() < 1e-3 * want.abs(),
                "thrust {a} (yaw {yaw0}): moved {moved:?}, want {expected:?}"
            );
        }
    }
}

#[test]
fn station_keeping_conserves_energy_undamped() {
    let mut pl = plant(JointCase::PitchRollYaw, |p| {
        p.damping = false;
        p.max_step = ENERGY_STEP;
        p.station_keeping = StationKeeping { enabled: true, period: [60.0; 3], zeta: [0.0; 3] };
    });
    let springs = SpringDamper { k: [1e5, 1e6, 1e6], c: [0.0; 3] };
    let inp = Inputs { joints: [springs, springs], ..still() };
    let e_rest = pl.energy(&inp);
    pl.perturb(|b| {
        kick(b);
        b[TC].u.x = 0.2;
        b[TC].u.y = 0.1;
    });
    let e0 = pl.energy(&inp);
    let mut worst = 0.0f64;
    for _ in 0..5000 {
        pl.step(0.1, &inp).unwrap();
        worst = worst.max((pl.energy(&inp) - e0).abs() / (e0 - e_rest));
    }
    assert!(worst < ENERGY_DRIFT_TOL, "relative energy drift {worst:e}");
}

fn amplitude(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max)
}

fn run(
    case: JointCase,
    inp: &Inputs,
    t_end: f64,
    settle: f64,
    f: impl FnOnce(&mut PlantParams),
) -> (Plant, Vec<Report>) {
    let mut pl = plant(case, f);
    let mut out = Vec::new();
    while pl.t < t_end - 1e-9 {
        pl.step(0.1, inp).unwrap();
        if pl.t > settle {
            out.push(pl.report(inp));
        }
    }
    (pl, out)
}

#[test]
fn following_seas_keep_the_motion_symmetric() {
    let inp = Inputs { cmd_heading: 0.0, ..Inputs::default() };
    for case in CASES {
        let (_, reps) = run(case, &inp, 300.0, 0.0, |p| p.initial_heading = 0.0);
        for r in &reps {
            for v in 0..2 {
                assert!(
                    r.vessel_attitude[v][0].abs() < 1e-12 && r.vessel_attitude[v][2].abs() < 1e-12,
                    "{}: roll/yaw",
                    case.name()
                );
            }
            assert!(r.tc_sway.abs() < 1e-12 && r.ramp_attitude[0].abs() < 1e-12);
        }
        assert!(amplitude(&reps.iter().map(|r| r.ramp_attitude[1]).collect::<Vec<_>>()) > 1e-3);
    }
}

#[test]
fn long_waves_lift_the_craft_with_the_sea_and_short_waves_hardly_move_it() {
    for (w, lo, hi) in [(0.15, 0.9, 1.1), (2.5, 0.0, 0.05)] {
        let inp = Inputs { omega: w, cmd_heading: 0.0, ..Inputs::default() };
        let period = 2.0 * std::f64::consts::PI / w;
        let (_, reps) =
            run(JointCase::Pitch, &inp, 400.0 + 3.0 * period, 400.0, |p| p.initial_heading = 0.0);
        let heave = amplitude(&reps.iter().map(|r| r.vessel_heave[1]).collect::<Vec<_>>());
        let eta = amplitude(&reps.iter().map(|r| r.elevation[1]).collect::<Vec<_>>());
        let rao = heave / eta;
        assert!(rao > lo && rao < hi, "w = {w}: T-Craft heave RAO {rao}");
    }
}

#[test]
fn halving_the_step_changes_the_ramp_pitch_amplitude_by_less_than_a_tenth_of_a_percent() {
    for case in CASES {
        // In the PR case at the full sea-state-4 amplitude the response is not periodic:
        // the T-Craft's roll about the ramp axis and its pitch about the bow hinge (both
        // near 1 rad/s) exchange energy, and the ramp-pitch amplitude wanders by several
        // per cent with any change of the step, as a chaotic response does. At 0.3 m the
        // response is periodic and the check applies.
        let wave_amplitude = if case == JointCase::PitchRoll { 0.3 } else { 0.94 };
        let inp = Inputs { amplitude: wave_amplitude, ..Inputs::default() };
        let springs = SpringDamper { k: [1e5, 0.0, 1e6], c: [1e4, 0.0, 1e5] };
        let inp = Inputs { joints: [springs, springs], ..inp };
        let amp = |h: f64| {
            let (_, reps) = run(case, &inp, 400.0, 200.0, |p| p.max_step = h);
            amplitude(&reps.iter().map(|r| r.ramp_attitude[1]).collect::<Vec<_>>())
        };
        let (a, b) =
            (amp(PlantParams::default().max_step), amp(PlantParams::default().max_step / 2.0));
        assert!(((a - b) / b).abs() < REFINEMENT_TOL, "{}: {a} vs {b}", case.name());
    }
}

#[test]
fn reruns_are_bit_identical() {
    // PRY with the paper's minimum springs (docs/model.md §5).
    let mins = [
        SpringDamper { k: [1e5, 0.0, 1e6], c: [0.0; 3] },
        SpringDamper { k: [1e2, 0.0, 1e6], c: [0.0; 3] },
    ];
    let inp = Inputs { joints: mins, ..Inputs::default() };
    let (a, ra) = run(JointCase::PitchRollYaw, &inp, 100.0, 0.0, |_| {});
    let (b, rb) = run(JointCase::PitchRollYaw, &inp, 100.0, 0.0, |_| {});
    assert_eq!(a, b);
    assert_eq!(ra, rb);
    let mut sa = Plant::new(
        PlantParams::default(),
        Sea::Saelid(Saelid::new(0.714, 0.257, 0.6655, 0.05, 11, 0.0)),
        0.94,
        0.0,
    );
    let mut sb = sa.clone();
    for _ in 0..500 {
        sa.step(0.1, &inp).unwrap();
        sb.step(0.1, &inp).unwrap();
    }
    assert_eq!(sa, sb);
}

#[test]
fn divergence_is_detected_and_reported_not_returned_as_nan() {
    // PRY with no roll or yaw springs, driven hard in beam seas: the ramp spins about its
    // own axis without restoring.
    let inp = Inputs {
        amplitude: 3.0,
        omega: 1.0,
        cmd_heading: std::f64::consts::FRAC_PI_2,
        ..Inputs::default()
    };
    let mut pl =
        plant(JointCase::PitchRollYaw, |p| p.initial_heading = std::f64::consts::FRAC_PI_2);
    let mut err = None;
    for _ in 0..20_000 {
        if let Err(e) = pl.step(0.1, &inp) {
            err = Some(e);
            break;
        }
        let r = pl.report(&inp);
        assert!(r.ramp_attitude.iter().all(|x| x.is_finite()));
    }
    let e = err.expect("the unrestrained ramp should be reported as diverging");
    let e = e.to_string();
    assert!(e.contains(" at t = "), "{}", e);
}

#[test]
fn a_step_a_few_ulp_long_is_not_cut_in_two() {
    // Regression: h = t(n+1) − t(n) from a master exceeds 0.1 s by an ULP on about a
    // third of the steps; with the default 0.1 s internal step those were taken as two.
    use ship_ramp_ship::plant::substeps;
    let long = 3.0f64 * 0.1 - 2.0 * 0.1;
    assert!(long > 0.1);
    assert_eq!(substeps(long, 0.1), 1);
    assert_eq!(substeps(0.1, 0.1), 1);
    assert_eq!(substeps(0.1 * (1.0 + 1e-9), 0.1), 2);
    assert_eq!(substeps(0.25, 0.1), 3);
    let (mut a, mut b) = (plant(JointCase::Pitch, |_| {}), plant(JointCase::Pitch, |_| {}));
    let inp = Inputs::default();
    for n in 0..200u32 {
        a.step(0.1, &inp).unwrap();
        b.step(f64::from(n + 1) * 0.1 - f64::from(n) * 0.1, &inp).unwrap();
    }
    let (ra, rb) = (a.report(&inp), b.report(&inp));
    assert!(
        (ra.ramp_attitude[1] - rb.ramp_attitude[1]).abs() < 1e-12,
        "{} vs {}",
        ra.ramp_attitude[1],
        rb.ramp_attitude[1]
    );
}

#[test]
fn expanded_spectral_loads_follow_the_exact_ones_in_every_joint_case() {
    // One JONSWAP sea of sea state 4 at 45°, 64 components, the paper's minimum springs:
    // the expansion of the wave loads about each step's start against their evaluation at
    // every right-hand side, over 300 s of motion. The PR case at the full amplitude
    // responds chaotically (see the step-refinement test): any change of the last bits
    // grows there, so it is compared at 0.3 m, where its response is periodic; at the
    // full amplitude the expansion (whose loads are within 1e-8 of the exact ones at its
    // bounds, see `loads`) moves it less than a change of 1e-8 of the exact run's sea does.
    use ship_ramp_ship::plant::WaveLoads;
    use ship_ramp_ship::waves::Spectrum;
    let mins = [
        SpringDamper { k: [1e5, 0.0, 1e6], c: [0.0; 3] },
        SpringDamper { k: [1e2, 0.0, 1e6], c: [0.0; 3] },
    ];
    let run = |case: JointCase, loads: WaveLoads, amplitude: f64| {
        let inp = Inputs { joints: mins, amplitude, ..Inputs::default() };
        let p = PlantParams { case, wave_loads: loads, ..PlantParams::default() };
        let mut pl =
            Plant::new(p, Sea::Spectrum(Spectrum::jonswap(1.88, 8.8, 3.3, 64, 2)), 0.94, 0.0);
        (0..3000)
            .map(|_| {
                pl.step(0.1, &inp).unwrap();
                let r = pl.report(&inp);
                [r.ramp_attitude[1], r.vessel_heave[1], r.elevation[1]]
            })
            .collect::<Vec<_>>()
    };
    let difference = |a: &[[f64; 3]], b: &[[f64; 3]], m: usize| {
        let scale = a.iter().fold(0.0f64, |x, r| x.max(r[m].abs()));
        a.iter().zip(b).fold(0.0f64, |x, (p, q)| x.max((p[m] - q[m]).abs())) / scale
    };
    for case in CASES {
        let amplitude = if case == JointCase::PitchRoll { 0.3 } else { 0.94 };
        let (exact, expanded) =
            (run(case, WaveLoads::Exact, amplitude), run(case, WaveLoads::Expanded, amplitude));
        for m in 0..3 {
            let d = difference(&exact, &expanded, m);
            assert!(d < 1e-6, "{}: output {m} differs by {d:e} of its largest value", case.name());
        }
    }
    let pr = |loads, a| run(JointCase::PitchRoll, loads, a);
    let sensitivity =
        difference(&pr(WaveLoads::Exact, 0.94), &pr(WaveLoads::Exact, 0.94 * (1.0 + 1e-8)), 0);
    let expansion = difference(&pr(WaveLoads::Exact, 0.94), &pr(WaveLoads::Expanded, 0.94), 0);
    eprintln!("PR at 0.94 m: ramp pitch moves by {sensitivity:e} for a 1e-8 change of the sea, by {expansion:e} with the expansion");
    assert!(expansion < sensitivity, "{sensitivity:e} {expansion:e}");
}

#[test]
fn the_internal_step_resolves_the_fastest_linearised_mode_and_is_no_shorter() {
    // The step's rule (ω h ≤ 0.25 on each free axis's effective inertia) against the
    // fastest eigenvalue of the linearised plant, for stiff springs on every free axis.
    // The effective inertias are estimates (the yaw mode's pivot is taken at the Sea
    // Base), within 25 % in frequency: ω h stays below 0.35, where RK4's phase error is
    // below 1.3e-4 per step, and above 0.15 where the rule shortens the step.
    use ship_ramp_ship::joints::MINIMUM_SPRINGS;
    let stiff = |k: [f64; 3], c: [f64; 3]| [SpringDamper { k, c }; 2];
    for (case, joints) in [
        (JointCase::Pitch, stiff([0.0, 5e8, 0.0], [0.0; 3])),
        (JointCase::PitchRoll, stiff([1e6, 0.0, 0.0], [1e4, 0.0, 0.0])),
        (JointCase::PitchRoll, stiff([1e7, 1e8, 0.0], [0.0; 3])),
        (JointCase::PitchRollYaw, MINIMUM_SPRINGS),
        (JointCase::PitchRollYaw, stiff([1e5, 0.0, 1e6], [1e4, 0.0, 1e5])),
        (JointCase::PitchRollYaw, stiff([1e2, 0.0, 1e9], [0.0; 3])),
    ] {
        // The explicit rule alone (with the roll springs split off, the roll mode is
        // solved exactly: see the split test below).
        let pl = plant(case, |p| p.split_roll = false);
        let inp = Inputs { joints, ..Inputs::default() };
        let fastest = pl
            .linearize(&inp)
            .unwrap()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        let h = pl.internal_step(&inp);
        let wh = fastest * h;
        assert!(
            wh <= 0.35,
            "{} {:?}: ω h = {wh} (ω = {fastest}, h = {h})",
            case.name(),
            joints[0].k
        );
        if h < PlantParams::default().max_step {
            assert!(
                wh >= 0.15,
                "{} {:?}: the step {h} is shorter than the fastest mode ω = {fastest} needs",
                case.name(),
                joints[0].k
            );
        }
    }
}

/// Amplitude √2·σ of a record about its mean.
fn swing(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (2.0 * x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn stiff_roll_springs_as_kicks_follow_a_fine_explicit_run_at_the_step_of_p() {
    // PR with roll absorbers of 1e6 N m/rad (the light ramp rolling alone is an 8 rad/s
    // mode) at 0.3 m, where the response is periodic, and PRY with the paper's roll
    // absorbers and minimum yaw springs: the kicks at the step the other axes allow
    // (P's) against explicit RK4 at 0.01 s.
    let roll = SpringDamper { k: [1e6, 0.0, 0.0], c: [1e4, 0.0, 0.0] };
    let absorbers = SpringDamper { k: [1e6, 0.0, 1e6], c: [100.0, 0.0, 0.0] };
    for (case, joints, a, tol) in
        [(JointCase::PitchRoll, roll, 0.3, 5e-4), (JointCase::PitchRollYaw, absorbers, 0.94, 1e-5)]
    {
        let inp = Inputs { joints: [joints; 2], amplitude: a, ..Inputs::default() };
        let amps = |split: bool, max_step: f64| {
            let mut pl = plant(case, |p| {
                p.split_roll = split;
                p.max_step = max_step;
            });
            let plan = pl.step_plan(&inp);
            let (mut pitch, mut roll) = (vec![], vec![]);
            for i in 0..4000 {
                pl.step(0.1, &inp).unwrap();
                if i >= 2000 {
                    let r = pl.report(&inp);
                    pitch.push(r.ramp_attitude[1]);
                    roll.push(r.ramp_attitude[0]);
                }
            }
            (swing(&pitch), swing(&roll), plan)
        };
        let (p, r, (h, split)) = amps(true, 0.1);
        let (pf, rf, _) = amps(false, 0.01);
        assert!(split, "{}: the kicks are not used", case.name());
        // As many internal steps as P.
        let p_case = plant(JointCase::Pitch, |_| {});
        let p_h = p_case.internal_step(&Inputs { joints: [SpringDamper::default(); 2], ..inp });
        assert_eq!(
            ship_ramp_ship::plant::substeps(0.1, h),
            ship_ramp_ship::plant::substeps(0.1, p_h),
            "{}: {h} s against P's {p_h} s",
            case.name()
        );
        assert!(((p - pf) / pf).abs() < tol, "{}: pitch {p} vs {pf}", case.name());
        assert!(((r - rf) / rf).abs() < tol, "{}: roll {r} vs {rf}", case.name());
    }
}

#[test]
fn the_kicks_energy_error_is_second_order_in_the_step() {
    // Undamped, unforced PR with stiff roll springs: the energy error of the impulse
    // method falls as h² (the explicit path at its own step keeps the 1e-6 of the energy
    // check above).
    let springs = SpringDamper { k: [1e6, 0.0, 0.0], c: [0.0; 3] };
    let inp = Inputs { joints: [springs; 2], ..still() };
    let drift = |h: f64| {
        let mut pl = plant(JointCase::PitchRoll, |p| {
            p.damping = false;
            p.max_step = h;
        });
        assert!(pl.step_plan(&inp).1);
        let e_rest = pl.energy(&inp);
        pl.perturb(kick);
        let e0 = pl.energy(&inp);
        let mut worst = 0.0f64;
        for _ in 0..10_000 {
            pl.step(0.1, &inp).unwrap();
            worst = worst.max((pl.energy(&inp) - e0).abs() / (e0 - e_rest));
        }
        worst
    };
    // Where the kicks apply with these springs (the roll mode's explicit step is 0.031 s):
    // steps of 0.12 and 0.065 s, whose ratio squared is 3.4 (first order would give 1.8).
    let (a, b) = (drift(0.12), drift(0.065));
    assert!(a / b > 2.5 && b < 5e-3, "relative energy drift {a:e} at 0.12 s, {b:e} at 0.065 s");
}

#[test]
fn the_crash_gap_is_measured_along_the_sea_base_so_a_yawed_system_is_no_crash() {
    use nalgebra::{Rotation3, UnitQuaternion};
    use ship_ramp_ship::plant::Divergence;
    // The whole system turned 20° about the Sea Base's centre: the gap along the Sea Base
    // is still the ramp's 5 m (measured along world x it would be negative).
    let turn = |b: &mut [ship_ramp_ship::plant::Body; 3]| {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 20f64.to_radians());
        let q = UnitQuaternion::from_rotation_matrix(&r);
        let c = b[SB].p;
        for body in b.iter_mut() {
            body.p = c + r * (body.p - c);
            body.q = (q * UnitQuaternion::new_normalize(body.q)).into_inner();
        }
    };
    let mut pl = plant(JointCase::Pitch, |_| {});
    pl.perturb(turn);
    pl.step(0.1, &still()).unwrap();
    // A minimum gap above the ramp's length is a crash at once, turned or not.
    for turned in [false, true] {
        let mut pl = plant(JointCase::Pitch, |p| p.tolerances.min_gap = 6.0);
        if turned {
            pl.perturb(turn);
        }
        match pl.step(0.1, &still()) {
            Err(Divergence::Crash { gap, .. }) => assert!((gap - 5.0).abs() < 0.05, "gap {gap}"),
            other => panic!("expected a crash, got {other:?}"),
        }
    }
}

#[test]
fn joint_point_velocity_and_acceleration_are_the_rates_of_height_and_velocity() {
    // Oblique regular waves in every joint case: each joint point's vertical velocity is
    // the rate of its height, its acceleration the rate of its velocity (central
    // differences over 0.01 s steps), and attach.dzRate the difference of the two rates.
    let inp = Inputs { amplitude: 0.2, ..Inputs::default() };
    for case in CASES {
        let mut pl = plant(case, |_| {});
        let h = 0.01;
        let mut reps = Vec::new();
        while pl.t < 60.0 - 1e-9 {
            pl.step(h, &inp).unwrap();
            if pl.t > 40.0 {
                reps.push(pl.report(&inp));
            }
        }
        for v in 0..2 {
            let (mut worst_v, mut worst_a, mut scale_v, mut scale_a) =
                (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for k in 1..reps.len() - 1 {
                let dz = (reps[k + 1].attach_z[v] - reps[k - 1].attach_z[v]) / (2.0 * h);
                let dv = (reps[k + 1].attach_rate[v] - reps[k - 1].attach_rate[v]) / (2.0 * h);
                worst_v = worst_v.max((dz - reps[k].attach_rate[v]).abs());
                worst_a = worst_a.max((dv - reps[k].attach_acc[v]).abs());
                scale_v = scale_v.max(reps[k].attach_rate[v].abs());
                scale_a = scale_a.max(reps[k].attach_acc[v].abs());
            }
            assert!(
                scale_v > 1e-3 && scale_a > 1e-3,
                "{} vessel {v}: the points must move",
                case.name()
            );
            assert!(
                worst_v < 1e-3 * scale_v,
                "{} vessel {v}: velocity off its height's rate by {worst_v:e} of {scale_v:e}",
                case.name()
            );
            assert!(
                worst_a < 1e-3 * scale_a,
                "{} vessel {v}: acceleration off its velocity's rate by {worst_a:e} of {scale_a:e}",
                case.name()
            );
        }
        for r in &reps {
            assert!((r.attach_dz_rate - (r.attach_rate[1] - r.attach_rate[0])).abs() < 1e-12);
        }
    }
}

#[test]
fn the_steps_joint_point_accelerations_are_those_of_an_exact_evaluation() {
    // In a spectral sea the step leaves the accelerations it evaluated with its own
    // expanded wave loads; a plant without them (as after a restored state) evaluates the
    // loads exactly. The two agree as the expanded loads do (within 1e-6).
    let sea = Sea::Spectrum(ship_ramp_ship::waves::Spectrum::jonswap(1.88, 8.8, 3.3, 64, 1));
    for case in CASES {
        let mut pl =
            Plant::new(PlantParams { case, ..PlantParams::default() }, sea.clone(), 0.94, 0.0);
        let inp = Inputs {
            amplitude: 0.94,
            joints: ship_ramp_ship::joints::MINIMUM_SPRINGS,
            ..Inputs::default()
        };
        let mut worst = 0.0f64;
        while pl.t < 100.0 - 1e-9 {
            pl.step(0.1, &inp).unwrap();
            let stepped = pl.report(&inp).attach_acc;
            let mut fresh = pl.clone();
            fresh.point_acc = None;
            let exact = fresh.report(&inp).attach_acc;
            for v in 0..2 {
                worst = worst.max((stepped[v] - exact[v]).abs() / exact[v].abs().max(0.05));
            }
        }
        assert!(
            worst < 1e-5,
            "{}: the step's accelerations differ from the exact ones by {worst:e}",
            case.name()
        );
    }
}
