"""The project's CARE solver against scipy.linalg.solve_continuous_are on random
stabilizable systems of sizes 2 to 12 (the same matrices)."""
import pathlib
import subprocess

import numpy as np
import pytest
from scipy.linalg import solve_continuous_are

ROOT = pathlib.Path(__file__).resolve().parents[2]
CARE = ROOT / "target" / "release" / "care-solve"
AGREEMENT = 1e-9  # relative, issue requirement

CASES = [pytest.param(n, m, seed, id=f"n{n}-m{m}-seed{seed}") for seed, (n, m) in enumerate([(2, 1), (3, 1), (4, 2), (5, 1), (6, 3), (8, 2), (10, 1), (12, 4), (12, 1), (7, 7)])]


def random_system(n, m, seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    b = rng.normal(size=(n, m))
    c = rng.normal(size=(n, n))
    q = c.T @ c + 1e-3 * np.eye(n)
    d = rng.normal(size=(m, m))
    r = d.T @ d + 0.5 * np.eye(m)
    return a, b, q, r


@pytest.mark.parametrize("n,m,seed", CASES)
def test_care_agrees_with_scipy(n, m, seed, tmp_path):
    a, b, q, r = random_system(n, m, seed)
    f = tmp_path / "m.txt"
    with open(f, "w") as out:
        out.write(f"{n} {m}\n")
        for mat in (a, b, q, r):
            for row in mat:
                out.write(" ".join(repr(float(x)) for x in row) + "\n")
    res = subprocess.run([str(CARE), str(f)], check=True, capture_output=True, text=True)
    x = np.array([[float(v) for v in line.split()] for line in res.stdout.strip().splitlines()])
    ref = solve_continuous_are(a, b, q, r)
    assert np.linalg.norm(x - ref) / np.linalg.norm(ref) < AGREEMENT


def test_an_unstabilizable_system_is_refused(tmp_path):
    f = tmp_path / "m.txt"
    f.write_text("2 1\n1 0\n0 -1\n0\n1\n1 0\n0 1\n1\n")
    res = subprocess.run([str(CARE), str(f)], capture_output=True, text=True)
    assert res.returncode == 1
    assert "stabiliz" in res.stderr or "imaginary axis" in res.stderr
