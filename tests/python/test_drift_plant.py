"""The plant's wave drift (hydro.secondOrder = 1) in fmpy against the database's
potential-flow drift for the same motions: the T-Craft's motions are read from the time
domain, and the drift forms packed with the FMU (mean_drift.quadratic, evaluated here in
numpy) turn them into the mean drift the plant should apply. The plant computes its own
from its frequency-domain motions, so the two agree only where the time domain moves as
the linear model says and the conventions (time factor, phase reference, axes) match. The
forms themselves are the same on both sides; test_drift.py checks them against the
far-field drift computed directly from the Kochin functions."""
import json

import numpy as np
import pytest
from fmpy import simulate_fmu

W, BETA, A = 0.714, np.radians(45.0), 0.2
# PRY joints with the minimum springs (roll, pitch, yaw), the T-Craft on station keeping.
START = {
    "wave.amplitude": A, "wave.frequency": W, "heading.initial": BETA, "cmd.heading": BETA, "jointCase": 3,
    "hydro.model": 2, "tcraft.stationKeeping": True,
    "joint.sb.roll.k": 1e5, "joint.sb.yaw.k": 1e6, "joint.tc.roll.k": 1e2, "joint.tc.yaw.k": 1e6,
}
MOTIONS = ["tcraft.surge", "tcraft.sway", "tcraft.heave", "tcraft.roll", "tcraft.pitch", "tcraft.yaw"]
LOADS = ["tcraft.drift.surge", "tcraft.drift.sway", "tcraft.drift.yaw"]


def amplitude(t, x, w):
    """The complex amplitude X of x(t) = m + Re(X e^{iwt}) by least squares."""
    m = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    c = np.linalg.lstsq(m, x, rcond=None)[0]
    return c[1] - 1j * c[2]


def forms_at(db, w, beta):
    """The drift forms of a database linear in frequency between its grid points, at a grid
    heading."""
    q = db["mean_drift"]["quadratic"]
    om, hd = np.array(db["omega"]), np.array(db["heading"])
    nb = len(hd)
    b = int(np.argmin(np.abs(hd - beta)))
    assert abs(hd[b] - beta) < 1e-9
    i = int(np.searchsorted(om, w)) - 1
    f = (w - om[i]) / (om[i + 1] - om[i])
    lerp = lambda x: (1 - f) * x[i] + f * x[i + 1]
    dd = lerp(np.array(q["dd"]))[b]
    dr = lerp((np.array(q["dr_re"]) + 1j * np.array(q["dr_im"])).reshape(len(om), nb, 3, 6))[b]
    rr = lerp((np.array(q["rr_re"]) + 1j * np.array(q["rr_im"])).reshape(len(om), 3, 6, 6))
    return dd, dr, rr


@pytest.fixture(scope="module")
def runs(fmu_dir):
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    return {order: simulate_fmu(fmu, stop_time=900.0, output_interval=0.1, start_values={**START, "hydro.secondOrder": order})
            for order in (0, 1, 2)}


def test_the_plants_drift_is_the_databases_for_the_motions_it_makes(runs, root):
    res = runs[1]
    t = res["time"]
    tail = t >= 600.0
    # The motions per metre of wave, relative to the elevation at the T-Craft's centre.
    eta = amplitude(t[tail], res["wave.elevation.tc"][tail], W)
    assert abs(abs(eta) - A) < 0.01 * A, eta
    xi = np.array([amplitude(t[tail], res[name][tail], W) / eta for name in MOTIONS])
    db = json.loads((root / "fmu-src/ship-ramp-ship/hydro/t-craft.json").read_text())
    dd, dr, rr = forms_at(db, W, BETA)
    want = dd + 2 * np.real(dr @ xi) + np.real(np.einsum("i,lij,j->l", np.conj(xi), rr, xi))
    got = np.array([np.mean(res[name][tail]) for name in LOADS]) / A**2
    # The plant's load has no 2w ripple in a regular wave: Newman's form has no sum
    # frequencies, where a square of the elevation would ripple at 2w by as much as its
    # mean. It follows the T-Craft's yaw, which moves it by about 1 % at w (and by a
    # little at 2w through the yaw's own harmonics).
    for name in LOADS:
        x = res[name][tail]
        ripple = abs(amplitude(t[tail], x, 2 * W))
        print(f"{name}: mean {np.mean(x):.4g}, at w {abs(amplitude(t[tail], x, W)):.3g}, at 2w {ripple:.3g}")
        assert ripple <= 1e-2 * abs(np.mean(x)), name
    # Yaw moment and sway force within 20 %, sign included; the surge force of a hull in
    # oblique seas is a near cancellation, checked against the largest load.
    for l, name in ((1, "sway"), (2, "yaw")):
        assert np.sign(got[l]) == np.sign(want[l]) and abs(got[l] / want[l] - 1) < 0.2, (name, got, want)
    assert abs(got[0] - want[0]) < 0.2 * abs(want[1]), (got, want)
    print(f"drift per a^2: plant {got}, database for the time domain's motions {want}")


def test_the_models_own_terms_make_next_to_none_of_the_mean_yaw_and_the_drift_turns_it(runs):
    # hydro.secondOrder = 2 is 1 without the drift: first-order loads at the rest pose in
    # axes that do not turn, no Munk terms. Its mean yaw is that of 0 (loads at the current
    # pose in body axes, Munk terms) within 5 %: those terms make next to none of the
    # T-Craft's mean yaw, which comes from the rigid bodies' own second order (the
    # gyroscopic and tilted hydrostatic terms; `cargo run --release -p ship-ramp-ship --bin
    # second-order` switches them off: then 0.0037 deg is left of 0.23). The drift's yaw
    # moment is positive here, and it turns the T-Craft that way.
    mean = {k: np.mean(r["tcraft.yaw"][r["time"] >= 600.0]) for k, r in runs.items()}
    assert abs(mean[0] / mean[2] - 1) < 0.05, mean
    moment = np.mean(runs[1]["tcraft.drift.yaw"][runs[1]["time"] >= 600.0])
    assert moment > 0 and mean[1] - mean[2] > 0.5 * abs(mean[2]), (moment, mean)
    for r in runs.values():
        for name in MOTIONS:
            assert np.all(np.isfinite(r[name])), name
