"""rampsim against fmpy: the same FMU, start values and output interval give the same
results (to 1e-12), which shows the master calls FMUs as an independent tool does."""
import csv
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
AGREEMENT = 1e-12  # absolute and relative, issue requirement

RUNS = [
    pytest.param("ExtremumSeeking", 600.0, 0.1, {"penalty": 1.05, "start.delay": 50.0}, id="ExtremumSeeking"),
    pytest.param("ShipRampShip", 300.0, 0.1, {"jointCase": 1, "wave.model": 2, "wave.seed": 7}, id="ShipRampShip-P-saelid"),
    pytest.param("ShipRampShip", 120.0, 0.05, {"jointCase": 3, "joint.tc.roll.k": 1e2, "joint.tc.yaw.k": 1e6, "joint.sb.roll.k": 1e5, "joint.sb.yaw.k": 1e6}, id="ShipRampShip-PRY-regular"),
]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return header, data


@pytest.mark.parametrize("name,stop,interval,start", RUNS)
def test_rampsim_simulate_equals_fmpy(name, stop, interval, start, fmu_dir, tmp_path):
    fmu = str(fmu_dir / f"{name}.fmu")
    ref = simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=stop, output_interval=interval, start_values=start)
    out = tmp_path / "out.csv"
    args = [str(RAMPSIM), "simulate", fmu, "--stop-time", str(stop), "--output-interval", str(interval), "--output-file", str(out), "--quiet"]
    for k, v in start.items():
        args += ["--start-value", f"{k}={v}"]
    subprocess.run(args, check=True)
    header, data = read_csv(out)
    assert header == list(ref.dtype.names)
    assert data.shape[0] == len(ref)
    for i, col in enumerate(header):
        a, b = data[:, i], ref[col].astype(float)
        assert np.allclose(a, b, rtol=AGREEMENT, atol=AGREEMENT), f"{col}: largest difference {np.max(np.abs(a - b))}"


def test_rampcraft_plot_draws_a_run_and_names_a_bad_column(fmu_dir, tmp_path):
    import rampcraft

    out = tmp_path / "run.csv"
    subprocess.run([str(RAMPSIM), "simulate", str(fmu_dir / "ShipRampShip.fmu"), "--stop-time", "30", "--output", "ramp.pitch,attach.dz", "--output-file", str(out), "--quiet"], check=True)
    png = rampcraft.plot(out, tmp_path / "run.png", output=["attach.dz"], rampsim=str(RAMPSIM))
    data = pathlib.Path(png).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(data[16:20], "big") == 1100
    with pytest.raises(RuntimeError, match='has no column "dz"'):
        rampcraft.plot(out, tmp_path / "bad.png", output=["dz"], rampsim=str(RAMPSIM))


def test_rampcraft_simulate_returns_rampsims_results_as_a_dataframe_with_units(fmu_dir, tmp_path):
    import rampcraft

    fmu = fmu_dir / "ShipRampShip.fmu"
    csv_path = tmp_path / "run.csv"
    subprocess.run([str(RAMPSIM), "simulate", str(fmu), "--stop-time", "20", "--start-value", "cmd.heading=30deg", "--start-value", "jointCase=2", "--output-file", str(csv_path), "--quiet"], check=True)
    header, rows = read_csv(csv_path)
    df = rampcraft.simulate(fmu, stop=20, start={"cmd.heading": "30deg", "jointCase": 2}, rampsim=str(RAMPSIM))
    assert list(df.columns) == header
    # The frame holds rampsim's numbers exactly (the CSV's shortest round-trip digits).
    assert np.array_equal(df.to_numpy(dtype=float), np.array(rows, dtype=float))
    assert df.attrs["units"]["time"] == "s" and df.attrs["units"]["ramp.pitch"] == "rad"
    # A system, and a refused value with rampsim's message.
    sys_df = rampcraft.simulate(ROOT / "harness" / "systems" / "plant.toml", stop=10, start={"plant.jointCase": 3}, outputs=["plant.ramp.pitch"], rampsim=str(RAMPSIM))
    assert list(sys_df.columns) == ["time", "plant.ramp.pitch"] and len(sys_df) == 101
    with pytest.raises(RuntimeError, match="jointCase"):
        rampcraft.simulate(fmu, stop=1, start={"jointCase": 7}, rampsim=str(RAMPSIM))
    back = rampcraft.read_results(csv_path)
    assert np.array_equal(back.to_numpy(dtype=float), df.to_numpy(dtype=float))


def test_rampcraft_simulate_in_display_units_gives_degrees_and_names_them(fmu_dir):
    import rampcraft

    fmu = fmu_dir / "ShipRampShip.fmu"
    rad = rampcraft.simulate(fmu, stop=5, outputs=["ramp.pitch"], rampsim=str(RAMPSIM))
    deg = rampcraft.simulate(fmu, stop=5, outputs=["ramp.pitch"], display_units=True, rampsim=str(RAMPSIM))
    assert list(deg.columns) == ["time", "ramp.pitch"] and deg.attrs["units"]["ramp.pitch"] == "deg"
    assert np.allclose(np.degrees(rad["ramp.pitch"].to_numpy()), deg["ramp.pitch"].to_numpy(), rtol=1e-12, atol=1e-12)


def test_rampsims_parquet_reads_in_pandas_as_its_csv_does(fmu_dir, tmp_path):
    import rampcraft

    fmu = fmu_dir / "ShipRampShip.fmu"
    for name in ["r.csv", "r.parquet"]:
        subprocess.run([str(RAMPSIM), "simulate", str(fmu), "--stop-time", "20", "--output", "ramp.pitch,jointCase,attach.dz", "--output-file", str(tmp_path / name), "--quiet"], check=True)
    a, b = rampcraft.read_results(tmp_path / "r.csv"), rampcraft.read_results(tmp_path / "r.parquet")
    assert list(a.columns) == list(b.columns) and str(b["jointCase"].dtype) == "int64"
    assert np.array_equal(a.to_numpy(dtype=float), b.to_numpy(dtype=float))
