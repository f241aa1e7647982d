//! The two hulls' hydrodynamic interaction in the linear model: a coupling enters the
//! model as the load it is (checked against a damping the plant has of its own), and the
//! pair database's coupling shields the T-Craft in the Sea Base's lee.

#![allow(clippy::unwrap_used)]

use nalgebra::{Complex, DMatrix, DVector};
use ship_ramp_ship::hydro::HydroDb;
use ship_ramp_ship::joints::{JointCase, MINIMUM_SPRINGS};
use ship_ramp_ship::pair::Interaction;
use ship_ramp_ship::plant::frequency::Coupling;
use ship_ramp_ship::plant::{Inputs, Plant, PlantParams, StationKeeping};
use ship_ramp_ship::waves::Sea;

fn dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("hydro")
}

fn plant(length: f64, heading: f64, zeta_heave: f64) -> (Plant, Inputs) {
    let dbs = [
        HydroDb::load(&dir().join("sea-base.json")).unwrap(),
        HydroDb::load(&dir().join("t-craft.json")).unwrap(),
    ];
    let mut params = PlantParams {
        case: JointCase::PitchRollYaw,
        initial_heading: heading,
        initial_length: length,
        station_keeping: StationKeeping { enabled: true, ..StationKeeping::default() },
        ..PlantParams::default()
    };
    params.t_craft.viscous_zeta_heave = zeta_heave;
    let inp = Inputs {
        joints: MINIMUM_SPRINGS,
        cmd_heading: heading,
        cmd_length: length,
        ..Inputs::default()
    };
    (Plant::with_hydro(params, Sea::Regular, 0.94, 0.0, Some(dbs)).unwrap(), inp)
}

#[test]
fn a_coupling_acts_as_the_load_it_is() {
    // The T-Craft's viscous heave damping c (a force −c u_z in the plant) against the same
    // damping given as a coupling: ΔB = c on the T-Craft's heave, Z = −ΔB.
    let h = 45f64.to_radians();
    let (damped, inp) = plant(5.0, h, 0.3);
    let c = damped.tc.damping[2];
    assert!(c > 0.0);
    let (plain, _) = plant(5.0, h, 0.0);
    let (ld, lp) = (damped.frequency_model(&inp).unwrap(), plain.frequency_model(&inp).unwrap());
    let mut z = DMatrix::<Complex<f64>>::zeros(12, 12);
    z[(8, 8)] = Complex::new(-c, 0.0);
    let cp = Coupling { impedance: z, forcing: vec![DVector::zeros(12)] };
    for w in [0.4, 0.714, 1.1] {
        let want = ld.outputs_of(&ld.body_responses(w, &[0.0]).unwrap()[0]).0;
        let got = lp.outputs_of(&lp.coupled_responses(w, &[0.0], Some(&cp)).unwrap()[0]).0;
        let bare = lp.outputs_of(&lp.body_responses(w, &[0.0]).unwrap()[0]).0;
        let scale = want.iter().map(|x| x.norm()).fold(0.0, f64::max);
        for (i, (g, x)) in got.iter().zip(&want).enumerate() {
            assert!((g - x).norm() < 1e-6 * scale, "ω {w}, output {i}: {g} against {x}");
        }
        // The damping matters here (the check is not of a null change).
        assert!((bare[5] - want[5]).norm() > 1e-3 * want[5].norm(), "ω {w}: {bare:?}");
    }
}

#[test]
fn the_sea_base_shields_the_t_craft_in_its_lee() {
    // Waves travelling toward −x (heading 180°) meet the Sea Base first; the T-Craft lies
    // 8 m of ramp behind it. With the pair database's coupling its heave RAO falls over
    // 0.7–1.0 rad/s (the shielding factor of its heave excitation is 0.57–0.67 there).
    let h = std::f64::consts::PI;
    let (p, inp) = plant(8.0, h, 0.0);
    let lin = p.frequency_model(&inp).unwrap();
    let pair = Interaction::load(&dir().join("pair-medium.json"), 8.0).unwrap();
    for w in [0.7, 0.8, 0.9, 1.0] {
        let cp = pair.coupling(w, &[h]).unwrap();
        let with = lin.outputs_of(&lin.coupled_responses(w, &[0.0], Some(&cp)).unwrap()[0]).0;
        let alone = lin.outputs_of(&lin.body_responses(w, &[0.0]).unwrap()[0]).0;
        // Output 5: the T-Craft's heave.
        let r = with[5].norm() / alone[5].norm();
        assert!(r < 0.9, "ω {w}: T-Craft heave with the interaction {r:.3} of alone");
    }
    assert!(Interaction::load(&dir().join("pair-medium.json"), 7.0)
        .unwrap_err()
        .contains("no pair at a ramp of 7 m"));
    assert!(pair.coupling(0.7, &[0.1]).is_err());
}

#[test]
fn a_coupling_forcing_as_large_as_the_hulls_own_doubles_the_response() {
    // The forcing of a coupling is the excitation per metre of wave at the world's origin:
    // each hull's own (its database's, referred to its centre) shifted by e^{−ik x cos β}.
    // Given as the coupling's forcing it doubles every response, which fixes the forcing's
    // phase reference and its order of modes and hulls (to 1e-5 of the largest response; a
    // wrong phase or order is off by the response itself).
    let h = 45f64.to_radians();
    let (p, inp) = plant(8.0, h, 0.0);
    let lin = p.frequency_model(&inp).unwrap();
    let dbs = p.hydro.as_ref().unwrap();
    // Where the hulls are in the state the model is taken about (the T-Craft a few mm off
    // its nominal rest x after the projection onto the joints).
    let centres = [p.bodies[0].p.x, p.bodies[2].p.x];
    for w in [0.5, 0.714, 1.0] {
        let k = w * w / ship_ramp_ship::hull::G;
        let forcing = DVector::from_fn(12, |m, _| {
            let (re, im) = dbs[m / 6].excitation(w, h);
            let shift = Complex::new(0.0, -k * centres[m / 6] * h.cos()).exp();
            Complex::new(re[m % 6], im[m % 6]) * shift
        });
        let cp = Coupling { impedance: DMatrix::zeros(12, 12), forcing: vec![forcing] };
        let twice = lin.outputs_of(&lin.coupled_responses(w, &[0.0], Some(&cp)).unwrap()[0]).0;
        let once = lin.outputs_of(&lin.body_responses(w, &[0.0]).unwrap()[0]).0;
        let scale = once.iter().map(|x| x.norm()).fold(0.0, f64::max);
        for (i, (a, b)) in twice.iter().zip(&once).enumerate() {
            assert!((a - b * 2.0).norm() < 1e-5 * scale, "ω {w}, output {i}: {a} against 2 × {b}");
        }
    }
}
