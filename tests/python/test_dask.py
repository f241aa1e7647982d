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
