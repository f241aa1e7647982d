"""The test FMUs that behave as other exporters' FMUs do (tests/fmus): fmpy runs each, and
rampsim gives the same results with the same start values and input, which shows rampsim
calls them as an independent tool does (memory callbacks, start values after
fmi2SetupExperiment, dotted model names, Enumerations; FMI 3.0 Co-Simulation)."""
import csv
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
TEST_FMUS = ROOT / "target" / "test-fmu"

CASES = [
    pytest.param("MemoryCallbacks", {"k": 3.0}, id="memory-callbacks"),
    pytest.param("ResetInSetup", {"k": 69.0}, id="reset-in-setup"),
    pytest.param("Modelica_Blocks_Math_Gain", {"k": -0.5}, id="dotted-model-name"),
    pytest.param("Enumerations", {"shape": 2, "k": 1.5}, id="enumerations"),
    pytest.param("NanOutput", {"nanTime": 0.45}, id="nan-output"),
]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def input_signal(path):
    """u(t) = sin(3 t) on a 0.05 s grid: fmpy's input array and rampsim's input file."""
    t = np.linspace(0.0, 1.0, 21)
    u = np.sin(3.0 * t)
    with open(path, "w") as f:
        f.write("time,u\n")
        for a, b in zip(t, u):
            f.write(f"{float(a)!r},{float(b)!r}\n")
    return np.array(list(zip(t, u)), dtype=[("time", float), ("u", float)])


@pytest.mark.parametrize("name,start", CASES)
def test_rampsim_equals_fmpy(name, start, tmp_path):
    fmu = str(TEST_FMUS / f"{name}.fmu")
    assert validate_fmu(fmu) == []
    signal = input_signal(tmp_path / "u.csv")
    ref = simulate_fmu(fmu, stop_time=1.0, output_interval=0.1, start_values=start, input=signal)
    out = tmp_path / "out.csv"
    args = [str(RAMPSIM), "simulate", fmu, "--stop-time", "1", "--output-interval", "0.1",
            "--input-file", str(tmp_path / "u.csv"), "--output-file", str(out), "--quiet", "--allow-nonfinite"]
    for k, v in start.items():
        args += ["--start-value", f"{k}={v}"]
    subprocess.run(args, check=True, capture_output=True)
    header, data = read_csv(out)
    assert header == list(ref.dtype.names)
    assert data.shape[0] == len(ref)
    for i, col in enumerate(header):
        a, b = data[:, i], ref[col].astype(float)
        assert np.array_equal(np.isnan(a), np.isnan(b)), col
        ok = ~np.isnan(a)
        assert np.allclose(a[ok], b[ok], rtol=1e-12, atol=1e-12), f"{col}: {a} vs {b}"
    if name == "ResetInSetup":
        # The start value survives the FMU's reset in fmi2SetupExperiment in both tools.
        # Outputs are sampled after each step, whose input was set at its start:
        # y(t_n) = k u(t_(n-1)).
        t = data[:, 0]
        expected = 69.0 * np.sin(3.0 * np.concatenate([[0.0], t[:-1]]))
        assert np.allclose(data[:, header.index("y")], expected, atol=1e-12)


FMI3_OUTPUTS = ["y", "x", "f32_out", "i8_out", "u16_out", "i32_out", "i64_out", "u64_out", "b_out", "counter"]


def test_fmi3_rampsim_equals_fmpy(tmp_path):
    """FMI 3.0 Co-Simulation: every scalar type, start values of each and a time-varying
    Float64 input, in fmpy and rampsim (scalar outputs; rampsim refuses the array)."""
    fmu = str(TEST_FMUS / "Fmi3Types.fmu")
    assert validate_fmu(fmu) == []
    start = {"k": 3.0, "f32_in": 0.1, "i8_in": 127, "u16_in": 40000, "i32_in": -7, "i64_in": 2**40, "u64_in": 2**50, "b_in": True}
    signal = input_signal(tmp_path / "u.csv")
    ref = simulate_fmu(fmu, stop_time=1.0, output_interval=0.1, start_values=dict(start, label="sea"), input=signal, output=FMI3_OUTPUTS)
    out = tmp_path / "out.csv"
    args = [str(RAMPSIM), "simulate", fmu, "--stop-time", "1", "--output-interval", "0.1", "--input-file", str(tmp_path / "u.csv"),
            "--output-file", str(out), "--quiet", "--output", ",".join(FMI3_OUTPUTS), "--start-value", "label=sea"]
    for k, v in start.items():
        args += ["--start-value", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    subprocess.run(args, check=True)
    header, data = read_csv(out)
    assert header == ["time"] + FMI3_OUTPUTS
    assert data.shape[0] == len(ref)
    for i, col in enumerate(header):
        a, b = data[:, i], ref[col].astype(float)
        assert np.allclose(a, b, rtol=1e-12, atol=0), f"{col}: {a} vs {b}"
    # The wrapping integer types and the Float32 output come back as the FMU computes them.
    assert data[-1, header.index("i8_out")] == -128
    assert data[-1, header.index("u16_out")] == (2 * 40000) % 65536
    assert data[-1, header.index("f32_out")] == float(np.float32(2.0) * np.float32(0.1))
