"""The Dask engine (python/rampcraft) on a real LocalCluster of worker processes: its table
equals `rampsim sweep`'s bit for bit, run from another working directory, and a worker
killed mid-sweep loses and duplicates no row."""
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

from distributed import Client, LocalCluster

import rampcraft

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
SMOKE = ROOT / "studies" / "smoke.toml"


def rampsim_sweep(study, out):
    subprocess.run([str(RAMPSIM), "sweep", str(study), "--output-file", str(out), "--quiet"], check=True)
    return out.read_text()


def test_a_local_cluster_from_another_folder_gives_rampsim_sweeps_table(tmp_path):
    want = rampsim_sweep(SMOKE, tmp_path / "local.csv")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    out = elsewhere / "dask.csv"
    subprocess.run(
        [sys.executable, "-m", "rampcraft", "sweep", str(SMOKE), "--output-file", "dask.csv", "--scheduler", "local:2", "--quiet", "--rampsim", str(RAMPSIM)],
        check=True,
        cwd=elsewhere,
    )
    assert out.read_text() == want
    prov = (elsewhere / "dask.csv.provenance.json").read_text()
    assert '"engine": "dask"' in prov and "fmu_guids" in prov


def test_a_worker_killed_mid_sweep_loses_and_duplicates_no_row(tmp_path):
    # Longer cells than the smoke study's, one per task, so that a worker dies with work.
    study = tmp_path / "long.toml"
    study.write_text(SMOKE.read_text().replace('system = "../harness', f'system = "{ROOT}/harness').replace("stop = 300.0", "stop = 2400.0"))
    want = rampsim_sweep(study, tmp_path / "local.csv")
    out = tmp_path / "dask.csv"
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    killed = []

    def kill_one():
        # Once the first rows are in, kill one worker process outright.
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if out.exists() and len(out.read_text().splitlines()) >= 2:
                break
            time.sleep(0.02)
        pids = list(client.run(os.getpid).values())
        os.kill(pids[0], signal.SIGKILL)
        killed.append(pids[0])

    t = threading.Thread(target=kill_one)
    t.start()
    try:
        rampcraft.sweep(str(study), str(out), scheduler=cluster.scheduler_address, chunk=1, rampsim=str(RAMPSIM), quiet=True)
    finally:
        t.join()
        client.close()
        cluster.close()
    assert killed, "no worker was killed"
    got = out.read_text()
    cells = [l.split(",", 1)[0] for l in got.splitlines()[1:]]
    assert cells == [str(i) for i in range(9)], cells
    assert got == want


def test_off_a_terminal_the_dask_command_reports_in_lines_and_ends_with_a_summary(tmp_path):
    env = dict(os.environ, RAMPCRAFT_PROGRESS_SECONDS="0")
    r = subprocess.run(
        [sys.executable, "-m", "rampcraft", "sweep", str(SMOKE), "--output-file", "s.csv", "--scheduler", "local:2", "--rampsim", str(RAMPSIM)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    assert "\r" not in r.stderr, r.stderr
    lines = r.stderr.splitlines()
    assert lines[0].startswith("rampcraft: 0/9 cells") and "time left unknown" in lines[0], r.stderr
    assert any("cells/s, about" in l for l in lines), r.stderr
    assert lines[-1].startswith("rampcraft: 9 of 9 cells in ") and "on 2 workers" in lines[-1], r.stderr


def test_ctrl_c_stops_the_dask_command_without_a_traceback_and_keeps_the_rows(tmp_path):
    # A terminal's Ctrl-C reaches the whole process group: the command and its workers.
    study = ROOT / "studies" / "paper" / "passive.toml"
    env = dict(os.environ, RAMPCRAFT_PROGRESS_SECONDS="0")
    p = subprocess.Popen(
        [sys.executable, "-m", "rampcraft", "sweep", str(study), "--output-file", "p.csv", "--scheduler", "local:2", "--chunk", "1", "--rampsim", str(RAMPSIM)],
        cwd=tmp_path,
        env=env,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    seen, t0 = [], time.monotonic()
    for line in p.stderr:
        seen.append(line)
        if "cells/s" in line or time.monotonic() - t0 > 120:
            os.killpg(p.pid, signal.SIGINT)
            break
    rest = p.stderr.read()
    assert p.wait(timeout=120) == 130, "".join(seen) + rest
    assert "Traceback" not in rest, rest
    kept = len((tmp_path / "p.csv").read_text().splitlines()) - 1
    assert f"rampcraft: stopped; {kept} rows kept in p.csv" in rest, rest
    assert 1 <= kept < 12


def test_sweep_returns_the_table_as_a_dataframe(tmp_path):
    out = tmp_path / "s.csv"
    df = rampcraft.sweep(str(SMOKE), str(out), scheduler="local:2", rampsim=str(RAMPSIM), quiet=True)
    assert df.attrs["cells_run"] == 9 and len(df) == 9
    assert df.equals(rampcraft.read_results(out))
    want = rampcraft.read_results(rampsim_sweep(SMOKE, tmp_path / "local.csv") and tmp_path / "local.csv")
    assert df.equals(want)
    # Resumed with nothing left to run: the same table, no cells run.
    again = rampcraft.sweep(str(SMOKE), str(out), scheduler="local:2", rampsim=str(RAMPSIM), quiet=True)
    assert again.attrs["cells_run"] == 0 and again.equals(df)
