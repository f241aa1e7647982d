"""hydro.model = 2 in fmpy: the FMU reads the databases packed in its resources, and a
database that `python -m rampcraft hydrodb` computes from scratch (a coarse one) drives it;
a bad database file is refused with the parameter named."""
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu


def tcraft_rao(db, w, beta_index, zeta_roll=0.1, drift_time=100.0, rho=1025.0, g=9.81, length=40.0, radius=6.0):
    """Heave and pitch amplitudes per metre of wave of the T-Craft alone from its database:
    (C - w^2 (M + A(w)) + i w (B(w) + D)) x = X(w), with the plant's rigid body (box radii
    of gyration), hydrostatics and the damping it keeps (viscous roll, drift)."""
    om = np.array(db["omega"])
    lerp = lambda key: np.array([np.interp(w, om, np.array(db[key])[(slice(None),) + ij]) for ij in np.ndindex(*np.array(db[key]).shape[1:])]).reshape(np.array(db[key]).shape[1:])
    a, b = lerp("added_mass"), lerp("radiation_damping")
    x = lerp("excitation_re") + 1j * lerp("excitation_im")
    a_inf = np.array(db["added_mass_inf"])
    m = rho * np.pi * radius**2 * length / 2
    inertia = m * np.array([(2 * radius) ** 2, length**2, length**2 + 4 * radius**2]) / 12
    m6 = np.array([m, m, m, *inertia])
    c44 = rho * g * (np.pi * radius**2 * length / 2) * 4 * radius / (3 * np.pi)
    c55 = rho * g * (np.pi * radius**2 * length / 2) * length**2 / (3 * np.pi * radius)
    c = np.diag([0, 0, rho * g * 2 * radius * length, c44, c55, 0])
    d = np.zeros(6)
    for i in (0, 1, 5):
        d[i] = (m6[i] + a_inf[i, i]) / drift_time
    d[3] = 2 * zeta_roll * np.sqrt(c44 * (m6[3] + a_inf[3, 3]))
    z = c - w**2 * (np.diag(m6) + a) + 1j * w * (b + np.diag(d))
    r = np.linalg.solve(z, x[beta_index])
    return abs(r[2]), abs(r[4])


def test_the_fmu_alone_in_waves_follows_the_rao_of_its_packed_database(fmu_dir, root):
    # The T-Craft alone (ramp.detached) in a 0.1 m regular following sea at the sea-state-4
    # peak, in fmpy: heave and pitch against the RAO of the database packed in the FMU.
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    w, a = 0.714, 0.1
    start = {"wave.amplitude": a, "wave.frequency": w, "heading.initial": 0.0, "cmd.heading": 0.0, "hydro.model": 2, "ramp.detached": True}
    res = simulate_fmu(fmu, stop_time=720.0, output_interval=0.05, start_values=start)
    for name in res.dtype.names:
        assert np.all(np.isfinite(res[name])), name
    db = json.loads((root / "fmu-src/ship-ramp-ship/hydro/t-craft.json").read_text())
    heave, pitch = tcraft_rao(db, w, 0)
    period = 2 * np.pi / w
    tail = res["time"] > 720.0 - 14 * period
    for name, want in (("tcraft.heave", heave * a), ("tcraft.pitch", pitch * a)):
        got = np.sqrt(2 * np.mean(res[name][tail] ** 2))
        assert abs(got / want - 1) < 0.03, (name, got, want)


COARSE = ["--omega-min", "0.1", "--omega-max", "2.0", "--omega-step", "0.1", "--heading-step", "45", "--quiet"]
KB_TC = 4 * 6.0 / (3 * np.pi)


def hydrodb(*args):
    subprocess.run([sys.executable, "-m", "rampcraft", "hydrodb", *args, *COARSE], check=True, timeout=600)


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    """A coarse T-Craft (the default hull's dimensions, so the FMU accepts it) on a coarse
    grid, computed from scratch."""
    out = tmp_path_factory.mktemp("hydrodb") / "coarse.json"
    hydrodb("--length", "40", "--radius", "6", "--resolution", "2", "24", "16", "--output", str(out))
    return out


def test_a_database_computed_from_scratch_drives_the_fmu(fmu_dir, coarse):
    db = json.loads(coarse.read_text())
    assert db["format"] == "rampcraft-hydrodb" and db["version"] == 1
    assert len(db["omega"]) == 20 and len(db["heading"]) == 8
    assert db["radiation_terms"], "no radiation terms"
    # Every fitted term is a passive resonator.
    assert all(t["omega"] > 0 and t["zeta"] > 0 for t in db["radiation_terms"])
    # The mean drift tables (tests/python/test_drift.py checks their values).
    for case in ("fixed", "free"):
        assert np.array(db["mean_drift"][case]).shape == (20, 8, 3)
        assert np.all(np.isfinite(db["mean_drift"][case]))
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    res = simulate_fmu(fmu, stop_time=120.0, output_interval=0.1,
                       start_values={"wave.amplitude": 0.1, "hydro.model": 2, "hydro.tcraft.database": str(coarse)})
    assert np.all(np.isfinite(res["ramp.pitch"]))
    # Heave near 1 m per m of wave at 0.714 rad/s (long waves against a 40 m hull).
    heave = np.ptp(res["tcraft.heave"][res["time"] > 60.0]) / 2 / 0.1
    assert 0.5 < heave < 1.5, heave


def test_a_users_mesh_file_gives_the_same_hull(fmu_dir, coarse, tmp_path):
    # The coarse half cylinder written as a HydroStar mesh file, read back as a user's
    # hull: the same panels, so the same added mass and excitation (the lid sits where
    # Capytaine puts it for a mesh of unknown shape, so not to the bit).
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python"))
    from rampcraft.hydrodb import half_cylinder

    mesh, _, _ = half_cylinder(40.0, 6.0, (2, 24, 16))
    hst = tmp_path / "tcraft.hst"
    with open(hst, "w") as f:
        f.write("COORDINATES\n")
        for i, x in enumerate(mesh.vertices):
            f.write(f"{i + 1} {float(x[0])!r} {float(x[1])!r} {float(x[2])!r}\n")
        f.write("ENDCOORDINATES\nPANEL TYPE 0\n")
        for q in mesh.faces:
            f.write(" ".join(str(int(i) + 1) for i in q) + "\n")
        f.write("ENDPANEL\n")
    out = tmp_path / "mesh.json"
    hydrodb("--mesh", str(hst), "--cog", "0", "0", repr(-KB_TC), "--output", str(out))
    a, b = json.loads(coarse.read_text()), json.loads(out.read_text())
    assert "length" not in b["hull"] and b["hull"]["panels"] == a["hull"]["panels"]
    for i in (2, 4):
        ai, bi = a["added_mass_inf"][i][i], b["added_mass_inf"][i][i]
        assert abs(bi / ai - 1) < 0.02, (i, ai, bi)
    xa = np.array(a["excitation_re"]) + 1j * np.array(a["excitation_im"])
    xb = np.array(b["excitation_re"]) + 1j * np.array(b["excitation_im"])
    # Within the frequencies the coarse panels resolve (an eighth of a wavelength).
    ok = np.array(a["omega"]) <= a["hull"]["omega_valid_max"]
    assert ok.sum() >= 5
    assert np.max(np.abs(xb - xa)[ok][:, :, 2]) < 0.02 * np.max(np.abs(xa[ok][:, :, 2]))
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    res = simulate_fmu(fmu, stop_time=60.0, output_interval=0.1, start_values={"hydro.model": 2, "hydro.tcraft.database": str(out)})
    assert np.all(np.isfinite(res["tcraft.pitch"]))


def test_a_bad_database_is_refused_with_its_parameter_named(fmu_dir, tmp_path):
    from fmpy.fmi1 import FMICallException
    from test_hardening import open_fmu

    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "rampcraft-hydrodb", "version": 7}')
    messages = []
    s, vr = open_fmu(str(fmu_dir / "ShipRampShip.fmu"), tmp_path, "ShipRampShip", messages)
    s.setInteger([vr["hydro.model"]], [2])
    s.setString([vr["hydro.seabase.database"]], [str(bad)])
    with pytest.raises(FMICallException):
        s.enterInitializationMode()
        s.exitInitializationMode()
    assert any("hydro.seabase.database" in m and "bad.json" in m for m in messages), messages
    s.freeInstance()


def _open_seakeeping(fmu, tmp_path, name):
    from fmpy import read_model_description
    from test_hardening import open_fmu

    s, vr = open_fmu(fmu, tmp_path, name, [])
    s.setInteger([vr["hydro.model"], vr["wave.model"]], [2, 3])
    s.enterInitializationMode()
    s.exitInitializationMode()
    outs = [v.valueReference for v in read_model_description(fmu).modelVariables if v.causality == "output" and v.type == "Real"]
    return s, outs


def test_a_seakeeping_state_restores_bit_identically_here_and_in_another_instance(fmu_dir, tmp_path):
    # The radiation states and the databases travel in the state; the per-component
    # excitation tables are rebuilt on restore and give the same numbers.
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    s, outs = _open_seakeeping(fmu, tmp_path, "a")
    h = 0.1
    for i in range(100):
        s.doStep(i * h, h)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    run = lambda x: [x.doStep(i * h, h) or x.getReal(outs) for i in range(100, 150)]
    first = run(s)
    s.setFMUstate(state)
    assert run(s) == first
    s2, _ = _open_seakeeping(fmu, tmp_path, "b")
    s2.setFMUstate(s2.deSerializeFMUstate(blob))
    assert run(s2) == first
    s.freeFMUstate(state)
    for x in (s, s2):
        x.terminate()
        x.freeInstance()


def test_hydrodb_names_a_wrong_argument_and_leaves_nothing_behind(tmp_path):
    bad = tmp_path / "notdb.json"
    bad.write_text('{"a": 1}')
    out = tmp_path / "out.json"
    for args, needle in [
        (["--mesh", str(tmp_path / "hull.stl"), "--output", str(out)], "--cog"),
        (["--mesh", str(tmp_path / "hull.stl"), "--cog", "0", "0", "-1", "--output", str(out)], "no such file"),
        (["--refit", str(bad), "--output", str(out)], "not a rampcraft-hydrodb database"),
        (["--hull", "t-craft", "--output", str(tmp_path / "missing" / "out.json")], "no such folder"),
    ]:
        r = subprocess.run([sys.executable, "-m", "rampcraft", "hydrodb", *args], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2, (args, r.stderr)
        assert needle in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notdb.json"]


def test_update_drift_recomputes_the_drift_and_keeps_the_rest(coarse, tmp_path):
    # The drift of a database computed again on its own grids and mesh: the same tables
    # (the same solver), every other field as it was; the drift removed first is back.
    db = json.loads(coarse.read_text())
    stripped = dict(db)
    stripped["mean_drift"] = {}
    src, out = tmp_path / "stripped.json", tmp_path / "updated.json"
    src.write_text(json.dumps(stripped))
    subprocess.run([sys.executable, "-m", "rampcraft", "hydrodb", "--update-drift", str(src), "--output", str(out), "--quiet"], check=True, timeout=600)
    new = json.loads(out.read_text())
    assert {k: v for k, v in new.items() if k != "mean_drift"} == {k: v for k, v in stripped.items() if k != "mean_drift"}
    for case in ("fixed", "free"):
        np.testing.assert_allclose(new["mean_drift"][case], db["mean_drift"][case], rtol=1e-9, atol=1e-9 * np.max(np.abs(db["mean_drift"][case])))
    assert set(new["mean_drift"]["quadratic"]) >= {"dd", "dr_re", "dr_im", "rr_re", "rr_im"}
    # Not a database, or not a default hull's: refused by name, nothing written.
    other = dict(db)
    other["hull"] = dict(db["hull"], length=41.0)
    bad = tmp_path / "other.json"
    bad.write_text(json.dumps(other))
    r = subprocess.run([sys.executable, "-m", "rampcraft", "hydrodb", "--update-drift", str(bad), "--output", str(tmp_path / "no.json")], capture_output=True, text=True, timeout=600)
    assert r.returncode != 0 and "not one of the default hulls" in r.stderr, r.stderr
    assert not (tmp_path / "no.json").exists()
