"""rampsim test: the fin LQR's bench (examples/benches/fin-lqr) runs its ten cases, passes
where the controller meets its requirements and fails where it should (a fin stuck at
300 s, and the controller weakened by a 1 MN m torque limit), exits 1, and writes JUnit XML
that a schema of the format accepts and junitparser reads back with the same counts, and
a plot per failing criterion."""
import pathlib
import subprocess

from junitparser import Error, Failure, JUnitXml
from lxml import etree

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
BENCH = ROOT / "examples" / "benches" / "fin-lqr" / "bench.toml"


def test_the_fin_lqr_bench_passes_and_fails_where_it_should(tmp_path):
    junit, plots = tmp_path / "fin-lqr.xml", tmp_path / "plots"
    r = subprocess.run([str(RAMPSIM), "test", str(BENCH), "--junit", str(junit), "--plots", str(plots), "--jobs", "2"],
                       capture_output=True, text=True)
    assert r.returncode == 1, r.stderr
    # Each row: case, variable, the criterion's words, measured, "<=", limit, result.
    rows = [line.split() for line in r.stdout.splitlines()[1:-1]]
    failed = {(row[0], " ".join(row[2:-4])) for row in rows if row[-1] == "FAIL"}
    assert failed == {("fin-stuck", "max |x|"), ("fin-stuck", "rms"), ("weakened", "max |x|"), ("weakened", "rms")}, r.stdout
    assert "30 checks in 10 cases: 26 passed, 4 failed, 0 cases could not run" in r.stdout
    # The weakened controller's torque never exceeds its limit, and its heave is worse.
    weakened = {" ".join(row[1:-4]): float(row[-4]) for row in rows if row[0] == "weakened"}
    nominal = {" ".join(row[1:-4]): float(row[-4]) for row in rows if row[0] == "saelid-head"}
    assert weakened["lqr.fin.torque max |x|"] <= 1.0e6 * (1 + 1e-12)
    assert weakened["plant.attach.dz rms"] > 1.5 * nominal["plant.attach.dz rms"]
    # The JUnit file: valid against the format's schema, and read back by junitparser.
    schema = etree.XMLSchema(etree.parse(str(ROOT / "tests" / "python" / "junit.xsd")))
    assert schema.validate(etree.parse(str(junit))), schema.error_log
    xml = JUnitXml.fromfile(str(junit))
    suites = list(xml)
    assert len(suites) == 1 and suites[0].name == "fin-lqr"
    assert (suites[0].tests, suites[0].failures, suites[0].errors) == (30, 4, 0)
    failing = sorted(c.classname for c in suites[0] if any(isinstance(x, Failure) for x in c.result))
    assert failing == ["fin-lqr.fin-stuck"] * 2 + ["fin-lqr.weakened"] * 2
    # A plot of each failing criterion's signal.
    assert sorted(p.name for p in plots.iterdir()) == ["fin-stuck-0.png", "fin-stuck-1.png", "weakened-0.png", "weakened-1.png"]


def test_a_case_that_cannot_run_is_an_error_in_the_table_and_the_junit_file(tmp_path):
    bench = tmp_path / "bench.toml"
    bench.write_text(f'''system = "{ROOT / 'harness' / 'systems' / 'plant-fins.toml'}"
stop = 20.0
[[case]]
name = "fine"
[[case]]
name = "typo"
start = {{ "plant.wave.modle" = 2 }}
[[criterion]]
variable = "plant.attach.dz"
max_abs = 10.0
''')
    junit = tmp_path / "j.xml"
    r = subprocess.run([str(RAMPSIM), "test", str(bench), "--junit", str(junit), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 1
    assert "ERROR" in r.stdout and "wave.modle" in r.stdout, r.stdout
    suite = list(JUnitXml.fromfile(str(junit)))[0]
    assert (suite.tests, suite.failures, suite.errors) == (2, 0, 1)
    errors = [c for c in suite if any(isinstance(x, Error) for x in c.result)]
    assert [c.classname for c in errors] == ["bench.typo"]
    # A bench that names no limit is refused before anything runs.
    bench.write_text(bench.read_text().replace("max_abs = 10.0\n", ""))
    r = subprocess.run([str(RAMPSIM), "test", str(bench), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 2 and "sets no limit" in r.stderr, r.stderr


def test_rampcraft_test_returns_the_table_as_a_dataframe(tmp_path):
    import rampcraft

    frame = rampcraft.test(ROOT / "examples" / "controller" / "bench.toml", rampsim=RAMPSIM, junit=tmp_path / "j.xml")
    assert list(frame.columns) == ["case", "criterion", "measured", "limit", "result", "error", "passed"]
    assert len(frame) == 10 and frame["passed"].sum() == 8
    assert set(frame.loc[~frame["passed"], "case"]) == {"fin-stuck"}
    rms = frame[(frame["case"] == "saelid-head") & (frame["criterion"] == "plant.attach.dz rms")]["measured"].item()
    assert 0.4 < rms < 0.7
    assert (tmp_path / "j.xml").exists()
