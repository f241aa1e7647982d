"""The two hulls solved together (`python -m rampcraft hydrodb --pair`): the 12 x 12
radiation coefficients are symmetric (reciprocity) and dissipative, the damping agrees with
the excitation over all headings (the energy form of Haskind's relation), and far apart
each hull is itself again. One coarse database (two frequencies, a ramp of 8 m and one of
1000 m) computed from scratch serves all the checks."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from rampcraft import pair
from rampcraft.hydrodb import G, RHO

FAR = 1000.0
# Coarse meshes (panels about 10 m along the Sea Base, 4 m along the T-Craft): valid to
# about 1.2 rad/s by the eighth-of-a-wavelength rule. The default 15-degree headings resolve
# the heading integral of the energy relation up to 0.7 rad/s (its integrand holds harmonics
# of the heading up to about twice k times the pair's half span, 125 m: 12 of 24 here).
ARGS = ["--omega-min", "0.4", "--omega-max", "0.7", "--omega-step", "0.3"]
MESH = ["--resolution-sb", "2", "24", "20", "--resolution-tc", "3", "24", "10"]


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    out = tmp_path_factory.mktemp("pair") / "pair.json"
    cmd = [sys.executable, "-m", "rampcraft", "hydrodb", "--pair", "--ramp-length", "8", str(FAR), *ARGS, *MESH, "--quiet", "--output", str(out)]
    subprocess.run(cmd, check=True, timeout=300)
    return json.loads(out.read_text())


def relative(m):
    """Entries over sqrt(|M_ii M_jj|), the bound a positive semi-definite matrix keeps."""
    d = np.sqrt(np.abs(np.diag(m)))
    s = np.outer(d, d)
    return np.where(s > 0, 1 / np.where(s > 0, s, 1), 0.0)


def test_the_file_has_the_documented_shape(db):
    assert db["format"] == "rampcraft-hydrodb-pair" and db["version"] == 1
    nw, nb = len(db["omega"]), len(db["heading"])
    assert (nw, nb) == (2, 24)
    assert [p["ramp_length"] for p in db["pairs"]] == [8.0, FAR]
    # The plant's rest pose: the T-Craft's centre 100 + 8 + 20 m astern of the Sea Base's.
    assert db["pairs"][0]["centres"] == [[0.0, 0.0], [-128.0, 0.0]]
    assert db["pairs"][0]["gap_centre"] == [-104.0, 0.0]
    for p in db["pairs"]:
        assert np.array(p["added_mass"]).shape == (nw, 12, 12) and np.array(p["radiation_damping"]).shape == (nw, 12, 12)
        assert np.array(p["added_mass_inf"]).shape == (12, 12)
        assert np.array(p["excitation_re"]).shape == (nw, nb, 12)
        assert np.array(p["gap_elevation_re"]).shape == (nw, nb) and np.array(p["gap_radiation_im"]).shape == (nw, 12)
    for name in pair.NAMES:
        assert np.array(db["alone"][name]["added_mass"]).shape == (nw, 6, 6)
        assert np.array(db["alone"][name]["excitation_im"]).shape == (nw, nb, 6)


def test_added_mass_and_damping_are_symmetric_and_the_damping_dissipates(db):
    # The solver's asymmetry on these coarse panels is largest within the T-Craft (surge
    # and pitch, 10 % of sqrt(B_ii B_jj)); 2-5 % on the default meshes.
    for p in db["pairs"]:
        for key in ("added_mass", "radiation_damping"):
            for wi, m in enumerate(np.array(p[key])):
                err = np.max(np.abs(m - m.T) * relative(m))
                assert err < 0.12, (p["ramp_length"], key, db["omega"][wi], err)
        for m in np.array(p["radiation_damping"]):
            ev = np.linalg.eigvalsh((m + m.T) / 2)
            # Zero is an eigenvalue: a half cylinder rolling about its axis moves no water.
            assert ev.min() > -1e-6 * ev.max(), ev


def test_the_hulls_reciprocity(db):
    # The force on one hull from the other's motion equals the reverse: A_12 = A_21^T and
    # B_12 = B_21^T (Green's theorem on the two radiation potentials; Newman 1976), to
    # 6 % of sqrt(M_ii M_jj) on these panels; and the interaction is there to be checked
    # (the blocks are a sizeable fraction of that bound at the 8 m ramp).
    for p in db["pairs"]:
        for key in ("added_mass", "radiation_damping"):
            for m in np.array(p[key]):
                r = relative(m)
                err = np.abs(m[:6, 6:] - m[6:, :6].T) * r[:6, 6:]
                assert np.max(err) < 0.06, (p["ramp_length"], key, np.max(err))
    near = np.array(db["pairs"][0]["radiation_damping"])
    assert min(np.max(np.abs(m[:6, 6:]) * relative(m)[:6, 6:]) for m in near) > 0.3


def test_the_damping_is_the_excitation_over_all_headings(db):
    # The energy form of Haskind's relation in deep water (Newman 1962, 1976): with X per
    # unit wave amplitude, all modes' phases referred to one point,
    #     B_ij = k / (8 pi rho g c_g) int_0^{2 pi} X_i(b) X_j(b)^* db = w^3 / (4 pi rho g^3) int X_i X_j^* db
    # (c_g = g / (2w)), the integral's imaginary part zero. Checked at the 8 m ramp over
    # all 12 x 12 entries to 12 % of sqrt(B_ii B_jj) (the panels' error here: surge, whose
    # radiation comes from the hulls' ends alone, is worst; 2-4 % on the default meshes).
    p = db["pairs"][0]
    where = dict(zip(pair.NAMES, map(tuple, p["centres"])))
    b_all = np.array(p["radiation_damping"])
    x_all = np.array(p["excitation_re"]) + 1j * np.array(p["excitation_im"])
    beta = np.array(db["heading"])
    for wi, w in enumerate(db["omega"]):
        b = b_all[wi]
        x = pair.to_origin(w, beta, x_all[wi], where)
        h = w**3 / (4 * math.pi * RHO * G**3) * (2 * math.pi / len(beta)) * np.einsum("bi,bj->ij", x, np.conj(x))
        r = relative(b)
        err = np.abs(h.real - b) * r
        assert np.max(err) < 0.12, (w, np.max(err), np.unravel_index(np.argmax(err), err.shape))
        assert np.max(np.abs(h.imag) * r) < 0.01, w
        # Without the phase reference the cross terms between the hulls fail.
        wrong = w**3 / (4 * math.pi * RHO * G**3) * (2 * math.pi / len(beta)) * np.einsum("bi,bj->ij", x_all[wi], np.conj(x_all[wi]))
        assert np.max(np.abs(wrong.real - b)[:6, 6:] * r[:6, 6:]) > 0.2


def test_far_apart_each_hull_is_itself_again(db):
    # At a 1000 m gap the diagonal blocks are the hulls alone to 2 % (the waves one hull
    # sends the other come back weakened twice by their spreading, (kR)^-1 each way), the
    # Sea Base's excitation to 5 %. The cross blocks fall off only as (kR)^-1/2 (one hull's
    # radiated wave spreading to the other, R between the centres): below 0.15 of
    # sqrt(M_ii M_jj) for A, and below twice sqrt(2 / (pi k R)) for B.
    p = db["pairs"][1]
    (a, b, x), (a0, b0, x0) = pair.tables(db, p)
    dist = abs(p["centres"][1][0] - p["centres"][0][0])
    for wi, w in enumerate(db["omega"]):
        for m, m0 in ((a[wi], a0[wi]), (b[wi], b0[wi])):
            diag = np.zeros((12, 12), dtype=bool)
            diag[:6, :6] = diag[6:, 6:] = True
            err = np.abs(m - m0) * relative(m0)
            assert np.max(err[diag]) < 0.02, (w, np.max(err[diag]))
        sb = np.max(np.abs(x[wi][:, :6] - x0[wi][:, :6]), axis=0) / np.max(np.abs(x0[wi][:, :6]), axis=0)
        assert np.max(sb) < 0.05, (w, sb)
        assert np.max(np.abs(a[wi][:6, 6:]) * relative(a[wi])[:6, 6:]) < 0.15
        spread = math.sqrt(2 / (math.pi * w * w / G * dist))
        assert np.max(np.abs(b[wi][:6, 6:]) * relative(b[wi])[:6, 6:]) < 2 * spread
    # The near pair is another matter: its T-Craft blocks move well beyond that.
    (a, b, x), (a0, b0, x0) = pair.tables(db, db["pairs"][0])
    assert np.max(np.abs(a - a0)[:, 6:, 6:] * relative(a0[0])[6:, 6:]) > 0.05


def test_the_report_gives_the_interaction(db, tmp_path):
    path = tmp_path / "pair.json"
    path.write_text(json.dumps(db))
    r = subprocess.run([sys.executable, "-m", "rampcraft", "pair-report", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "ramp length 8 m" in r.stdout and "rel.heave" in r.stdout and "gap centre" in r.stdout
    # Without interaction the coupled response is each hull's own.
    p = db["pairs"][0]
    xi0 = pair.responses(db, p, "alone")
    xi = pair.responses(db, p)
    assert np.all(np.isfinite(xi)) and np.max(np.abs(xi - xi0)) > 0
