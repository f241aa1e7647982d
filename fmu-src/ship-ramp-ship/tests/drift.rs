//! Wave drift from potential flow (`hydro.secondOrder = 1`): Newman's slowly varying load
//! against its closed forms in one and two components, and its variance in an irregular
//! sea against the spectral value; the drift cells do not depend on when they are made.

#![allow(clippy::unwrap_used)]

use ship_ramp_ship::hull::G;
use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, SecondOrder, StationKeeping, T_CRAFT};
use ship_ramp_ship::waves::{jonswap_shape, Sea, Spectrum};

const HEADING: f64 = std::f64::consts::FRAC_PI_4;

fn databases() -> [HydroDb; 2] {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro");
    [
        HydroDb::load(&dir.join("sea-base.json")).unwrap(),
        HydroDb::load(&dir.join("t-craft.json")).unwrap(),
    ]
}

fn plant(sea: Sea, a: f64) -> (Plant, Inputs) {
    plant_with(JointCase::PitchRollYaw, sea, a)
}

fn plant_with(case: JointCase, sea: Sea, a: f64) -> (Plant, Inputs) {
    let params = PlantParams {
        case,
        initial_heading: HEADING,
        station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
        second_order: SecondOrder::Potential,
        ..PlantParams::default()
    };
    let inp =
        Inputs { amplitude: a, joints: MINIMUM_SPRINGS, cmd_heading: HEADING, ..Inputs::default() };
    (Plant::with_hydro(params, sea, 0.94, 0.0, Some(databases())).unwrap(), inp)
}

/// The T-Craft's drift loads after each of `n` steps of `h`.
fn drift_every(p: &mut Plant, inp: &Inputs, n: usize, h: f64) -> Vec<[f64; 3]> {
    drift_and_yaw(p, inp, n, h).into_iter().map(|x| x.0).collect()
}

/// The T-Craft's drift loads and its yaw after each of `n` steps of `h`.
fn drift_and_yaw(p: &mut Plant, inp: &Inputs, n: usize, h: f64) -> Vec<([f64; 3], f64)> {
    (0..n)
        .map(|_| {
            p.step(h, inp).unwrap();
            let r = p.report(inp);
            (r.drift[T_CRAFT], r.vessel_attitude[T_CRAFT][2])
        })
        .collect()
}

/// D of the T-Craft at ω for waves at the plant's heading, interpolated in its cells as
/// the plant does (after a run that made them).
fn d_of(p: &Plant, w: f64) -> [f64; 3] {
    d_at(p, w, HEADING)
}

/// D of the T-Craft at ω for waves at `beta` relative to it.
fn d_at(p: &Plant, w: f64, beta: f64) -> [f64; 3] {
    let db = &p.hydro.as_ref().unwrap()[T_CRAFT];
    let cells = &p.drift_cells[T_CRAFT];
    let (i0, fw) = db.frequency_weight(w);
    let (j0, j1, fb) = db.heading_weight(beta);
    let (c0, c1) = (cells[i0].as_ref().unwrap(), cells[i0 + 1].as_ref().unwrap());
    std::array::from_fn(|l| {
        let at = |c: &[[f64; 3]]| c[j0][l] + fb * (c[j1][l] - c[j0][l]);
        at(c0) + fw * (at(c1) - at(c0))
    })
}

#[test]
fn in_a_regular_wave_the_drift_is_steady_and_goes_with_the_amplitude_squared() {
    let mut out = Vec::new();
    for a in [0.1, 0.2] {
        let (mut p, inp) = plant(Sea::Regular, a);
        let s = drift_and_yaw(&mut p, &inp, 50, 0.1);
        for (x, yaw) in &s {
            // No oscillation at 2ω (Newman's form has no sum frequencies): a² D exactly,
            // D at the heading the T-Craft meets the waves at.
            let d = d_at(&p, inp.omega, HEADING - yaw);
            for l in 0..3 {
                let want = a * a * d[l];
                assert!((x[l] - want).abs() <= 1e-9 * want.abs(), "{a} {l}: {x:?} {want}");
            }
        }
        out.push(s[0].0);
    }
    // The T-Craft has hardly turned after one step (its yaw is of order a², 1e-6 rad):
    // a² to 1e-4.
    for l in 0..3 {
        assert!((out[1][l] / out[0][l] - 4.0).abs() < 1e-4, "{out:?}");
    }
    // The moment is not a trace of round-off: the T-Craft has a yaw drift at 45°.
    assert!(out[1][2].abs() > 1e3, "{out:?}");
}

#[test]
fn two_components_beat_at_their_difference_frequency_as_newmans_approximation_says() {
    let (w1, w2, a1, a2, e1, e2) = (0.62, 0.71, 0.15, 0.2, 0.3, 1.9);
    let sea = Sea::Spectrum(Spectrum { comps: vec![(w1, a1, e1), (w2, a2, e2)], dirs: Vec::new() });
    let (mut p, inp) = plant(sea, 0.94);
    let s = drift_and_yaw(&mut p, &inp, 1500, 0.1);
    // The elevations at the T-Craft's rest centre: the phases there are the components'
    // less k x cos β.
    let x = p.tc_rest_x();
    let shift = |w: f64| -(w * w / G) * x * HEADING.cos();
    for (i, (f, yaw)) in s.iter().enumerate() {
        let t = 0.1 * (i + 1) as f64;
        let (d1, d2) = (d_at(&p, w1, HEADING - yaw), d_at(&p, w2, HEADING - yaw));
        let (t1, t2) = (w1 * t + e1 + shift(w1), w2 * t + e2 + shift(w2));
        for l in 0..3 {
            let (s1, s2) = (d1[l].signum(), d2[l].signum());
            let (r1, r2) = (d1[l].abs().sqrt(), d2[l].abs().sqrt());
            let want =
                a1 * a1 * d1[l] + a2 * a2 * d2[l] + a1 * a2 * r1 * r2 * (s1 + s2) * (t1 - t2).cos();
            let scale = a1 * a1 * d1[l].abs() + a2 * a2 * d2[l].abs();
            assert!(
                (f[l] - want).abs() <= 1e-9 * scale,
                "t = {t}, load {l}: {} against {want}",
                f[l]
            );
        }
    }
}

#[test]
fn the_slow_drift_variance_in_an_irregular_sea_is_the_spectral_one() {
    // JONSWAP Hs 1.88 m, Tp 8.8 s (the design sea) in 128 components; σ² of the T-Craft's
    // drift loads over 3 h against 4 ∫∫ S(ω₁) S(ω₂) T(ω₁, ω₂)² dω₁ dω₂ with Newman's
    // T = √|D₁ D₂| (s₁ + s₂)/2, on the continuous spectrum. The loads are taken at the
    // hulls' rest poses, so the motions do not change them: the sea is scaled to 0.3 of
    // its height, which the plant rides out for 3 h (in the full sea the ramp folds over
    // within the hour, with PRY at the Sea Base's roll joint, with P at the T-Craft's
    // pitch: docs/model.md §5), and the variance goes with the fourth power of it.
    let (hs, tp, gamma, scale) = (1.88, 8.8, 3.3, 0.3);
    let sea = Sea::Spectrum(Spectrum::jonswap(hs, tp, gamma, 128, 3));
    let (mut p, inp) = plant_with(JointCase::Pitch, sea, 0.94 * scale);
    let s = drift_every(&mut p, &inp, 10_800, 1.0);
    let wp = 2.0 * std::f64::consts::PI / tp;
    let (lo, hi, n) = (0.5 * wp, 3.0 * wp, 800);
    let h = (hi - lo) / n as f64;
    let grid: Vec<f64> = (0..=n).map(|i| lo + i as f64 * h).collect();
    let m0: f64 = grid.iter().map(|&w| jonswap_shape(w, wp, gamma)).sum::<f64>() * h;
    let spec: Vec<f64> = grid
        .iter()
        .map(|&w| jonswap_shape(w, wp, gamma) * (scale * hs / 4.0).powi(2) / m0)
        .collect();
    let ds: Vec<[f64; 3]> = grid.iter().map(|&w| d_of(&p, w)).collect();
    for l in 0..3 {
        let mut var = 0.0;
        for i in 0..=n {
            for j in 0..=n {
                let (a, b) = (ds[i][l], ds[j][l]);
                let t = (a * b).abs().sqrt() * (a.signum() + b.signum()) / 2.0;
                var += 4.0 * spec[i] * spec[j] * t * t * h * h;
            }
        }
        let xs: Vec<f64> = s.iter().map(|x| x[l]).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let td = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        let mean_spectral: f64 = (0..=n).map(|i| 2.0 * spec[i] * ds[i][l] * h).sum();
        eprintln!(
            "load {l}: σ² {td:.4e} (time domain) against {var:.4e} (spectral); mean {mean:.4e} against {mean_spectral:.4e}"
        );
        assert!((td / var - 1.0).abs() < 0.15, "load {l}: σ² {td:e} against {var:e}");
        assert!(
            (mean / mean_spectral - 1.0).abs() < 0.15,
            "load {l}: mean {mean:e} against {mean_spectral:e}"
        );
    }
}

#[test]
fn the_drift_cells_do_not_depend_on_when_they_are_made() {
    // Cells made at the start of a run are those a plant made later makes, and a plant
    // restored from a serialized state keeps them.
    let (mut p, inp) = plant(Sea::Regular, 0.2);
    p.step(0.1, &inp).unwrap();
    let (mut q, _) = plant(Sea::Regular, 0.2);
    let still = Inputs { amplitude: 0.0, ..inp };
    for _ in 0..20 {
        q.step(0.1, &Inputs { omega: 0.9, ..still }).unwrap();
    }
    q.step(0.1, &inp).unwrap();
    let w = p.hydro.as_ref().unwrap()[T_CRAFT].frequency_weight(inp.omega).0;
    for v in 0..2 {
        assert_eq!(p.drift_cells[v][w], q.drift_cells[v][w], "vessel {v}");
        assert!(p.drift_cells[v][w].is_some());
    }
    let restored: Plant = postcard::from_bytes(&postcard::to_stdvec(&p).unwrap()).unwrap();
    assert_eq!(restored.drift_cells, p.drift_cells);
}

#[test]
fn the_drift_asks_for_what_it_needs_by_name() {
    // Without databases, or with one that has no drift forms: refused, saying how to fix it.
    let params = PlantParams { second_order: SecondOrder::Potential, ..PlantParams::default() };
    let e = Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, None).unwrap_err();
    assert!(e.contains("hydro.secondOrder") && e.contains("hydro.model = 2"), "{e}");
    let mut dbs = databases();
    dbs[1].drift = None;
    let e = Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, Some(dbs.clone())).unwrap_err();
    assert!(e.contains(&dbs[1].name) && e.contains("--update-drift"), "{e}");
    // The diagnostic without the drift does not need the forms.
    let first = PlantParams { second_order: SecondOrder::FirstOrder, ..params };
    assert!(Plant::with_hydro(first, Sea::Regular, 0.94, 0.0, Some(dbs)).is_ok());
}
