"""FMI 1.0 Co-Simulation: the C test FMU tests/fmus/fmi1.c (functions named with the model
identifier, callbacks by value, a variadic logger given the component, no initialization
mode) validates in fmpy and runs in rampsim as fmpy runs it; mixed with an FMI 2.0 FMU in
one system it gives libcosim's rows; what it logs reaches rampsim's errors; a negated alias
is refused by name."""
import csv
import pathlib
import subprocess
import zipfile

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
TEST_FMUS = ROOT / "target" / "test-fmu"
FMU = TEST_FMUS / "Fmi1Types.fmu"
OUTPUTS = ["y", "x", "gain.y", "n_out", "b_out", "counter"]


def rampsim(*args, check=True):
    return subprocess.run([str(RAMPSIM), *map(str, args)], capture_output=True, text=True, check=check)


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_the_fmi1_test_fmu_validates_and_describes_itself_as_fmpy_reads_it():
    assert validate_fmu(str(FMU)) == []
    md = read_model_description(str(FMU))
    assert md.fmiVersion == "1.0" and md.coSimulation.modelIdentifier == "Fmi1Types"
    info = rampsim("info", FMU).stdout
    assert "FMI 1.0" in info and "binary reports FMI 1.0" in info
    # FMI 1.0's internal parameters are parameters; the unit comes from the declared type.
    rows = {line.split()[0]: line.split() for line in info.splitlines()[5:] if line.strip()}
    assert rows["k"][3:5] == ["parameter", "fixed"]
    assert rows["u"][2:4] == ["Real", "input"] and "rad" in rows["u"]


def test_rampsim_runs_an_fmi1_slave_as_fmpy_does(tmp_path):
    """Start values of every type, set before fmiInitializeSlave, and an input that varies in
    time: the same rows as fmpy's, for outputs computed in the step (x, counter) and on
    reading (y, and its alias gain.y)."""
    t = np.linspace(0.0, 1.0, 21)
    u = np.sin(3.0 * t)
    (tmp_path / "u.csv").write_text("time,u\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, u)))
    signal = np.array(list(zip(t, u)), dtype=[("time", float), ("u", float)])
    start = {"k": 3.0, "x0": 0.25, "n_in": 41, "b_in": True}
    ref = simulate_fmu(str(FMU), stop_time=1.0, output_interval=0.1, start_values=dict(start, label="sea"), input=signal,
                       output=OUTPUTS)
    out = tmp_path / "out.csv"
    args = ["simulate", FMU, "--stop-time", "1", "--output-interval", "0.1", "--input-file", tmp_path / "u.csv",
            "--output-file", out, "--quiet", "--output", ",".join(OUTPUTS + ["label_out"]), "--start-value", "label=sea"]
    for k, v in start.items():
        args += ["--start-value", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    rampsim(*args)
    rows = read_rows(out)
    assert len(rows) == len(ref) == 11
    for col in OUTPUTS:
        ours = np.array([float(r[col]) for r in rows])
        assert np.allclose(ours, ref[col].astype(float), rtol=1e-12, atol=0), f"{col}: {ours} vs {ref[col]}"
    # fmpy records no String; rampsim's column holds the parameter set before initialization.
    assert {r["label_out"].strip('"') for r in rows} == {"sea"}
    # The slave did integrate the input held over each step, from x0.
    x = [float(r["x"]) for r in rows]
    assert np.allclose(x[1:], 0.25 + np.cumsum(np.sin(3.0 * np.arange(10) * 0.1)) * 0.1, rtol=0, atol=1e-12)
    assert [int(float(r["counter"])) for r in rows] == list(range(11))


def mixed_system(tmp_path):
    """An FMI 2.0 gain and the FMI 1.0 slave in a loop: gain.u = one.x, one.u = gain.y, so
    x(n+1) = x(n) - h x(n-1) under Jacobi exchange, from x0 = 1."""
    text = f"""record = ["one.x", "one.y", "gain.y", "one.counter"]
connections = ["gain.y -> one.u", "one.x -> gain.u"]

[experiment]
start = 0.0
stop = 2.0
step = 0.1

[[instance]]
name = "gain"
fmu = "{TEST_FMUS / 'Modelica_Blocks_Math_Gain.fmu'}"
start = {{ k = -1.0 }}

[[instance]]
name = "one"
fmu = "{FMU}"
start = {{ x0 = 1.0, k = 3.0 }}
"""
    toml = tmp_path / "mixed.toml"
    toml.write_text(text)
    return toml


def test_fmi1_and_fmi2_in_one_system_give_libcosim_s_rows(tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    toml = mixed_system(tmp_path)
    names = ["one.x", "one.y", "gain.y"]
    out = tmp_path / "ours.csv"
    rampsim("run", toml, "--output", ",".join(names), "--output-file", out, "--quiet")
    ours = [[float(r[n]) for n in names] for r in read_rows(out)[1:]]
    assert len(ours) == 20
    # The recurrence the exchange gives (one step of delay through the gain).
    x = [1.0, 1.0 - 0.1]
    for _ in range(19):
        x.append(x[-1] - 0.1 * x[-2])
    assert np.allclose([r[0] for r in ours], x[1:], rtol=0, atol=1e-12)
    rampsim("export-osp", toml, tmp_path / "osp")
    rampsim("export-ssp", toml, tmp_path / "mixed.ssp")
    for exported in [tmp_path / "osp" / "OspSystemStructure.xml", tmp_path / "mixed.ssp"]:
        again = tmp_path / f"{exported.stem}.csv"
        rampsim("run", exported, "--output", ",".join(names), "--output-file", again, "--quiet")
        assert [[float(r[n]) for n in names] for r in read_rows(again)[1:]] == ours
    # libcosim (through FMI Library) runs the OSP file. (Its SSP reader applies parameter
    # values to inputs only and sees an FMI 1.0 internal parameter as a local, so it skips
    # x0 and k there with a warning: the OSP file is the comparison.)
    ex = CosimExecution.from_osp_config_file(str(tmp_path / "osp" / "OspSystemStructure.xml"))
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = []
    for n in names:
        inst, var = n.split(".", 1)
        vs = {v.name.decode(): v.reference for v in ex.slave_variables(idx[inst])}
        refs.append((idx[inst], vs[var]))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    theirs = []
    for _ in range(20):
        assert ex.step()
        theirs.append([obs.last_real_values(s, [r])[0] for s, r in refs])
    worst = max(abs(a - b) for ra, rb in zip(ours, theirs) for a, b in zip(ra, rb))
    assert worst < 1e-12, f"largest difference {worst:e}"


def test_what_an_fmi1_slave_logs_reaches_the_error(tmp_path):
    # Through a live component: the slave refuses a String too long for it, in a message
    # the variadic logger formats (%u).
    r = rampsim("simulate", FMU, "--stop-time", "0.1", "--start-value", "label=" + "w" * 80, "--quiet", check=False)
    assert r.returncode != 0
    assert "fmiSetString" in r.stderr and "value reference 9: not settable or too long" in r.stderr, r.stderr
    # During fmiInstantiateSlave, before there is a component: a GUID the slave does not know.
    bad = tmp_path / "Fmi1Types.fmu"
    with zipfile.ZipFile(FMU) as zin, zipfile.ZipFile(bad, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.replace(b"{test-fmu-Fmi1Types}", b"{another}")
            zout.writestr(item, data)
    r = rampsim("simulate", bad, "--stop-time", "0.1", "--quiet", check=False)
    assert r.returncode != 0
    assert "fmiInstantiateSlave" in r.stderr and "GUID {another} is not {test-fmu-Fmi1Types}" in r.stderr, r.stderr


def test_a_negated_alias_is_refused_by_name_and_a_plain_alias_is_the_variable(tmp_path):
    r = rampsim("simulate", FMU, "--stop-time", "0.1", "--output", "minus_y", "--quiet", check=False)
    assert r.returncode != 0
    assert "minus_y" in r.stderr and "negated alias" in r.stderr, r.stderr
    out = tmp_path / "alias.csv"
    rampsim("simulate", FMU, "--stop-time", "0.3", "--output-interval", "0.1", "--start-value", "u=0.5",
            "--output", "y,gain.y", "--output-file", out, "--quiet")
    assert [(r["y"], r["gain.y"]) for r in read_rows(out)] == [("1.0", "1.0")] * 4
