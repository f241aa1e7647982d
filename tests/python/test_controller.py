"""The controller template (examples/controller, docs/controller.md): the Rust and C
builds validate in fmpy and run the same in it as in rampsim, give the same rows as each
other in the loop with the plant, and the template's bench passes in its seas and fails
with the fin stuck."""
import csv
import pathlib
import subprocess

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
TEMPLATE = ROOT / "examples" / "controller"
BUILDS = [ROOT / "target" / "test-fmu" / f"{n}.fmu" for n in ("PdFin", "PdFinC")]


def test_both_builds_validate_and_compute_the_law_as_fmpy_runs_them(tmp_path):
    t = np.linspace(0.0, 2.0, 21)
    signal = np.array(list(zip(t, 0.3 * np.sin(t), 0.3 * np.cos(t), 0.1 * t, np.full_like(t, 0.1))),
                      dtype=[("time", float), ("tcraft.heave", float), ("tcraft.heaveRate", float),
                             ("seabase.heave", float), ("seabase.heaveRate", float)])
    table = tmp_path / "in.csv"
    table.write_text("time,tcraft.heave,tcraft.heaveRate,seabase.heave,seabase.heaveRate\n"
                     + "".join(",".join(repr(float(x)) for x in row) + "\n" for row in signal))
    rows = []
    for fmu in BUILDS:
        assert validate_fmu(str(fmu)) == []
        ref = simulate_fmu(str(fmu), stop_time=2.0, output_interval=0.1, input=signal, start_values={"kd": 1.0e6})
        out = tmp_path / f"{fmu.stem}.csv"
        subprocess.run([str(RAMPSIM), "simulate", str(fmu), "--stop-time", "2", "--output-interval", "0.1",
                        "--input-file", str(table), "--start-value", "kd=1e6", "--output-file", str(out), "--quiet"],
                       check=True)
        ours = np.array([float(r["fin.torque"]) for r in csv.DictReader(open(out))])
        assert np.allclose(ours, ref["fin.torque"], rtol=1e-12, atol=0)
        rows.append(ours)
    assert np.array_equal(rows[0], rows[1]), "the C and Rust builds compute the same law"
    # The law, kp (z_tc - z_sb) + kd (z'_tc - z'_sb), on the inputs set at the start of each
    # step: the row at t shows it for the inputs at t - h (both tools hold them over the step).
    law = 2.0e7 * (0.3 * np.sin(t) - 0.1 * t) + 1.0e6 * (0.3 * np.cos(t) - 0.1)
    assert np.allclose(rows[0], np.concatenate([law[:1], law[:-1]]), rtol=1e-12, atol=1e-3)


def test_the_builds_run_the_same_with_the_plant_and_the_bench_passes_and_fails_where_it_should(tmp_path):
    outs = []
    for system in ("pd-fins.toml", "pd-fins-c.toml"):
        out = tmp_path / f"{system}.csv"
        subprocess.run([str(RAMPSIM), "run", str(TEMPLATE / system), "--stop-time", "200", "--output-file", str(out),
                        "--quiet"], check=True)
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]
    junit = tmp_path / "pd-fin.xml"
    r = subprocess.run([str(RAMPSIM), "test", str(TEMPLATE / "bench.toml"), "--junit", str(junit), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 1, r.stderr
    failing = {line.split()[0] for line in r.stdout.splitlines()[1:-1] if line.split()[-1] == "FAIL"}
    assert failing == {"fin-stuck"}, r.stdout
    assert "10 checks in 5 cases: 8 passed, 2 failed" in r.stdout
    assert junit.exists()
