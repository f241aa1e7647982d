"""Every example of examples/ runs as its README says, on small settings."""
import csv
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
ENV = dict(os.environ, RAMPSIM=str(RAMPSIM), PYTHON=sys.executable, STOP="30")


def run(args, **kw):
    r = subprocess.run(args, cwd=ROOT, env=ENV, capture_output=True, text=True, **kw)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_every_example_is_listed_and_tested():
    listed = (ROOT / "examples" / "README.md").read_text()
    files = sorted(p.name for p in (ROOT / "examples").iterdir() if p.name != "README.md")
    # The two folders are run by their own tests: test_controller.py and test_bench.py.
    assert files == sorted(["single-run.sh", "pr-roll-in-degrees.toml", "fins-in-the-loop.toml", "dataframes.py", "dask-sweep.sh",
                            "dynamic-positioning.toml", "controller", "benches"])
    assert all(f"`{f}`" in listed or f"`{f}/" in listed for f in files)


def test_single_run_writes_a_csv_and_its_plot(tmp_path):
    run(["bash", "examples/single-run.sh", str(tmp_path)])
    header = (tmp_path / "single-run.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time" and {"ramp.pitch", "ramp.roll", "attach.dz", "wave.elevation.tc"} <= set(header)
    assert (tmp_path / "single-run.png").read_bytes()[:4] == b"\x89PNG"
    assert b"const RUN = " in (tmp_path / "single-run.html").read_bytes()


def test_the_study_in_degrees_keeps_degrees_in_its_table(tmp_path):
    out = tmp_path / "pr.csv"
    run([str(RAMPSIM), "sweep", "examples/pr-roll-in-degrees.toml", "--output-file", str(out), "--quiet"])
    rows = list(csv.DictReader(out.open()))
    assert [float(r["plant.heading.initial"]) for r in rows] == [0, 15, 30, 45, 60, 75, 90]
    # Following seas force no roll; oblique seas do.
    assert float(rows[0]["tc_joint_roll_max"]) == 0.0 and float(rows[3]["tc_joint_roll_max"]) > 0.0


def test_fins_in_the_loop_runs_with_and_without_the_fins(tmp_path):
    for on in ["true", "false"]:
        run([str(RAMPSIM), "run", "examples/fins-in-the-loop.toml", "--stop-time", "30", "--start-value", f"lqr.enabled={on}", "--output-file", str(tmp_path / f"{on}.csv"), "--quiet"])
    assert (tmp_path / "true.csv").read_text() != (tmp_path / "false.csv").read_text()


def test_dynamic_positioning_runs_with_the_dp_and_with_the_spring(tmp_path):
    # The DP's thrust moves the T-Craft; with the DP off and the spring on, no thrust.
    runs = {"dp": [], "spring": ["--start-value", "dp.enabled=false", "--start-value", "plant.tcraft.stationKeeping=true"]}
    for name, extra in runs.items():
        run([str(RAMPSIM), "run", "examples/dynamic-positioning.toml", "--stop-time", "30", *extra, "--output-file", str(tmp_path / f"{name}.csv"),
             "--quiet"])
    dp = list(csv.DictReader((tmp_path / "dp.csv").open()))
    spring = list(csv.DictReader((tmp_path / "spring.csv").open()))
    assert any(float(r["dp.tcraft.thrust.sway"]) != 0.0 for r in dp)
    assert all(float(r["dp.tcraft.thrust.sway"]) == 0.0 for r in spring)
    assert dp[-1]["plant.tcraft.sway"] != spring[-1]["plant.tcraft.sway"]


def test_dataframes_prints_both_comparisons():
    out = run([sys.executable, "examples/dataframes.py", "30"])
    assert "heading 45deg: ramp pitch std" in out and "fins on: attach.dz std" in out


def test_the_dask_sweep_equals_rampsim_sweep(tmp_path):
    assert "the Dask table equals rampsim sweep's" in run(["bash", "examples/dask-sweep.sh", str(tmp_path)])
