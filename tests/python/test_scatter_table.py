"""The default scatter diagram of the operability study: the file is its derivation from the
published sea-state table, it keeps each sea state's probability, and the period
distribution reproduces the published percentiles it was built from."""
import csv
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "studies" / "north-atlantic-scatter.py"
TABLE = ROOT / "studies" / "north-atlantic-scatter.csv"
sys.path.insert(0, str(SCRIPT.parent))
import importlib.util  # noqa: E402

spec = importlib.util.spec_from_file_location("scatter", SCRIPT)
scatter = importlib.util.module_from_spec(spec)
spec.loader.exec_module(scatter)


def rows():
    return list(csv.DictReader(TABLE.open()))


def test_the_committed_table_is_its_derivation():
    r = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_each_sea_state_keeps_its_probability_and_the_year_adds_up():
    by = {}
    for x in rows():
        by[int(x["sea_state"])] = by.get(int(x["sea_state"]), 0.0) + float(x["probability"])
    for ss, p, *_ in scatter.SEA_STATES:
        assert abs(by[ss] - p) < 1e-6, (ss, by[ss], p)
    # With the calm (0.70 %) and the above-8 (0.05 %) sea states the study adds: one year.
    assert abs(sum(by.values()) + 0.0070 + 0.0005 - 1.0) < 1e-6
    assert len(rows()) >= 100


def test_hs_stays_in_each_band_and_the_amplitude_is_half_of_it():
    bands = {ss: hb for ss, _, hb, _, _ in scatter.SEA_STATES}
    for x in rows():
        lo, hi = bands[int(x["sea_state"])]
        hs = float(x["wave.Hs"])
        assert lo < hs < hi
        assert abs(float(x["wave.amplitude"]) - hs / 2) < 1e-9


def test_the_period_distribution_has_the_published_percentiles():
    for ss, _, _, (t5, t95), _ in scatter.SEA_STATES:
        mu = 0.5 * (math.log(t5) + math.log(t95))
        s = (math.log(t95) - math.log(t5)) / (2 * scatter.Z95)
        assert abs(scatter.lognormal_cdf(t5, mu, s) - 0.05) < 1e-9
        assert abs(scatter.lognormal_cdf(t95, mu, s) - 0.95) < 1e-9
