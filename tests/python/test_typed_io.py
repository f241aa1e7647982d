"""Inputs and outputs of every type, rampsim against fmpy on the Typed test FMU: a
continuous Real input is interpolated, discrete Real, Integer and Boolean inputs are held
piecewise constant (the later row at a repeated time), Integer and Boolean outputs are
written as integers, and String outputs are recorded, quoted (fmpy leaves them out)."""
import csv
import pathlib
import subprocess

import numpy as np
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
TYPED = ROOT / "target" / "test-fmu" / "Typed.fmu"

ROWS = [(0.0, 0.0, 0.0, 0, False), (0.5, 1.0, 1.0, 3, True), (1.0, 3.0, -2.0, -7, False), (1.0, 4.0, 5.0, 9, True), (2.0, 0.0, 0.5, 1, False)]


def test_every_input_type_is_fed_as_fmpy_feeds_it(tmp_path):
    sig = np.array(ROWS, dtype=[("time", np.double), ("uc", np.double), ("ud", np.double), ("ui", np.int32), ("ub", np.bool_)])
    ref = simulate_fmu(str(TYPED), fmi_type="CoSimulation", stop_time=2.5, output_interval=0.25, input=sig)
    table = tmp_path / "in.csv"
    with open(table, "w") as f:
        f.write("time,uc,ud,ui,ub\n")
        for t, c, d, i, b in ROWS:
            f.write(f"{t},{c},{d},{i},{'true' if b else 'false'}\n")
    out = tmp_path / "out.csv"
    subprocess.run(
        [str(RAMPSIM), "simulate", str(TYPED), "--stop-time", "2.5", "--output-interval", "0.25", "--input-file", str(table), "--output-file", str(out), "--quiet"],
        check=True,
    )
    with open(out) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert header == ["time", "yc", "yd", "yi", "yb", "label"]
    assert len(body) == len(ref)
    for got, want in zip(body, ref):
        assert float(got[0]) == want["time"]
        assert float(got[1]) == want["yc"] and float(got[2]) == want["yd"]
        # Integers and Booleans as integers, not "3.0".
        assert got[3] == str(want["yi"]) and got[4] == str(int(want["yb"]))
    # The String output, quoted in the file, read back by a CSV reader.
    assert body[0][5] == "step 0, ub = false"
    assert body[5][5] == "step 5, ub = true"
    with open(out) as f:
        assert '"step 5, ub = true"' in f.read()
    # A discrete input at a time between rows is held, not interpolated (issue: at
    # t = 0.25 the step from 0 to 1 at t = 0.5 must read 0, not 0.5).
    assert float(body[2][2]) == 0.0 and float(body[2][1]) == 0.5
