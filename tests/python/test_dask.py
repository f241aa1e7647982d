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

import pytest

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


def test_a_busy_dashboard_port_is_no_warning_of_the_dask_command(tmp_path):
    # Another cluster (a second run on the same machine, say) holds Dask's default port
    # 8787: the command's own cluster takes a free port without a word about it.
    import socket

    held = socket.socket()
    try:
        held.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        held.bind(("", 8787))
        held.listen()
    except OSError:
        pass  # already held, which is the case under test too
    try:
        r = subprocess.run(
            [sys.executable, "-m", "rampcraft", "sweep", str(SMOKE), "--output-file", "s.csv", "--scheduler", "local:1", "--rampsim", str(RAMPSIM)],
            cwd=tmp_path, capture_output=True, text=True, check=True,
        )
    finally:
        held.close()
    assert "already in use" not in r.stderr and "Warning" not in r.stderr, r.stderr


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


def _stop_study(d):
    """A study whose first configuration's three cells take a fraction of a second and
    whose second's take hours (5e8 steps each): a stop after the first rows always finds
    the second's cells running, whatever the machine's speed or load."""
    fmu = ROOT / "target" / "fmu" / "ShipRampShip.fmu"
    for name, stop in [("fast", 1.0), ("slow", 5e7)]:
        (d / f"{name}.toml").write_text(
            f'record = ["plant.ramp.pitch"]\n[experiment]\nstart = 0.0\nstop = {stop}\nstep = 0.1\n'
            f'[[instance]]\nname = "plant"\nfmu = "{fmu}"\n'
        )
    study = d / "stop.toml"
    study.write_text(
        '[[configuration]]\nname = "fast"\nsystem = "fast.toml"\n[[configuration]]\nname = "slow"\nsystem = "slow.toml"\n'
        '[[sweep]]\nvariables = ["plant.wave.amplitude"]\nvalues = [0.1, 0.2, 0.3]\n'
        '[[metric]]\nname = "pitch_max"\nkind = "max_abs"\nvariable = "plant.ramp.pitch"\n'
    )
    return study


def _rampsim_processes_under(folder):
    """The pids of the processes whose command line names `folder` (the rampsim processes
    of the workers, which run the bundle unpacked there)."""
    found = []
    for p in pathlib.Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                cmd = (p / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                continue
            if str(folder) in cmd and "rampsim" in cmd:
                found.append(int(p.name))
    return found


def _wait_rows(path, n, p, limit=300):
    """Waits (at most `limit` s, polling) until `path` holds `n` rows or `p` exits."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline and p.poll() is None:
        if path.exists() and len(path.read_text().splitlines()) - 1 >= n:
            return True
        time.sleep(0.05)
    return False


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_dask_command_cleanly_and_keeps_the_rows(tmp_path, signum):
    # A terminal's Ctrl-C reaches the whole process group: the command and its workers;
    # SIGTERM (a batch system's stop) reaches the command alone. Three rounds each: the
    # outcome may not depend on timing.
    study = _stop_study(tmp_path)
    for round in range(3):
        d = tmp_path / f"round{round}"
        tmp = d / "tmp"
        tmp.mkdir(parents=True)
        env = dict(os.environ, RAMPCRAFT_PROGRESS_SECONDS="0", TMPDIR=str(tmp))
        p = subprocess.Popen(
            [sys.executable, "-m", "rampcraft", "sweep", str(study), "--output-file", "p.csv", "--scheduler", "local:2", "--chunk", "1", "--rampsim", str(RAMPSIM)],
            cwd=d,
            env=env,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        try:
            # The first row is in (the earliest cells go first); slow cells run or wait.
            assert _wait_rows(d / "p.csv", 1, p), p.stderr.read() if p.poll() is not None else "no row in 300 s"
            (os.killpg if signum == signal.SIGINT else os.kill)(p.pid, signum)
            _, err = p.communicate(timeout=120)
        finally:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
        assert p.returncode == 128 + signum, err
        assert "Traceback" not in err, err
        rows = (d / "p.csv").read_text().splitlines()
        # Rows in cell order, only fast ones (the slow cells cannot have finished), and the
        # count the message gives is the table's.
        assert 2 <= len(rows) <= 4 and all(r.split(",")[:2] == [str(i), "fast"] for i, r in enumerate(rows[1:])), rows
        assert f"rampcraft: stopped; {len(rows) - 1} rows kept in p.csv" in err, err
        # Nothing of the sweep runs on or is left behind: no rampsim process of its workers,
        # no temporary folder of a cell.
        assert _rampsim_processes_under(tmp) == [], _rampsim_processes_under(tmp)
        assert not list(tmp.rglob("rampcraft-cells-*")), list(tmp.rglob("*"))
    # The same command again resumes: the table is this study's, with the rows it kept.
    table = tmp_path / "round0" / "p.csv"
    kept = len(table.read_text().splitlines()) - 1
    r = subprocess.run([str(RAMPSIM), "sweep", str(study), "--output-file", str(table), "--check"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "[" + ",".join(map(str, range(kept))) + "]", r.stderr


def test_a_stop_from_python_raises_stopped_after_cleaning_up(tmp_path):
    # From a script or a notebook: the same clean stop, as an exception the caller sees.
    study = _stop_study(tmp_path)
    out = tmp_path / "p.csv"
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    code = (
        "import rampcraft, sys\n"
        "try:\n"
        f"    rampcraft.sweep({str(study)!r}, {str(out)!r}, scheduler='local:2', chunk=1, rampsim={str(RAMPSIM)!r}, quiet=True)\n"
        "except rampcraft.Stopped as e:\n"
        "    print('stopped', e.signum, e.kept)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], env=dict(os.environ, TMPDIR=str(tmp)), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert _wait_rows(out, 1, p), "no rows"
        os.kill(p.pid, signal.SIGINT)
        o, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    kept = len(out.read_text().splitlines()) - 1
    assert kept >= 1 and o.strip() == f"stopped {int(signal.SIGINT)} {kept}", o + err
    assert _rampsim_processes_under(tmp) == []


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
