"""rampsim replay in a real browser (Debian's headless Chromium, no network): the drawn ramp's
attitude and the vessels' positions at given times are the CSV's, two times give two
different pictures, and a CSV without what the replay needs is refused by column."""
import csv
import json
import os
import pathlib
import re
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
FMU = ROOT / "target" / "fmu" / "ShipRampShip.fmu"
CHROMIUM = shutil.which("chromium")
FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--virtual-time-budget=4000"]


def browser(args):
    # No proxy and no network: the page must need nothing from outside.
    env = dict(os.environ, no_proxy="*")
    return subprocess.run([CHROMIUM, *FLAGS, "--no-proxy-server", *args], capture_output=True, text=True, timeout=120, env=env)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    assert CHROMIUM, "chromium is missing: cargo xtask test installs it"
    d = tmp_path_factory.mktemp("replay")
    csv_path, html = d / "pr.csv", d / "pr.html"
    r = subprocess.run([RAMPSIM, "simulate", FMU, "--stop-time", "60", "--start-value", "jointCase=2", "--start-value", "wave.amplitude=0.386",
                        "--quiet", "--output-file", csv_path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([RAMPSIM, "replay", csv_path, "--output-file", html], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(csv_path.open()))
    return d, html, rows


def state(html, t):
    r = browser(["--dump-dom", f"{html.as_uri()}#t={t}"])
    m = re.search(r'<pre id="state">([^<]*)</pre>', r.stdout)
    assert m and m.group(1), r.stderr[-2000:]
    return json.loads(m.group(1))


@pytest.mark.parametrize("t", [0.0, 12.3, 47.5])
def test_the_drawn_scene_is_the_csv_at_that_time(run, t):
    _, html, rows = run
    row = next(x for x in rows if abs(float(x["time"]) - t) < 1e-9)
    s = state(html, t)
    assert abs(s["t"] - t) < 1e-9
    for k in ["pitch", "roll", "yaw"]:
        assert abs(s["ramp"][k] - float(row[f"ramp.{k}"])) < 1e-9, k
    assert abs(s["ramp"]["length"] - float(row["ramp.length"])) < 1e-9
    assert abs(s["seabase"]["z"] - float(row["seabase.heave"])) < 1e-9
    assert abs(s["tcraft"]["z"] - float(row["tcraft.heave"])) < 1e-9
    assert abs(s["tcraft"]["y"] - float(row["tcraft.sway"])) < 1e-9
    # A ramp of the recorded length astern of the Sea Base, plus the recorded surge.
    assert abs(s["tcraft"]["x"] - (-100.0 - float(row["ramp.length"]) - 20.0 + float(row["tcraft.surge"]))) < 1e-9


def test_two_times_draw_two_pictures_and_neither_is_blank(run):
    d, html, _ = run
    shots = []
    for t in [5.0, 30.0]:
        png = d / f"shot-{t}.png"
        r = browser(["--window-size=800,500", f"--screenshot={png}", f"{html.as_uri()}#t={t}"])
        assert png.exists(), r.stderr[-2000:]
        shots.append(png.read_bytes())
    # A blank 800 x 500 picture compresses to a few kB; the scene, its sea and hulls, to more.
    for b in shots:
        assert b[:4] == b"\x89PNG" and len(b) > 10_000, f"a blank picture ({len(b)} bytes)"
    assert shots[0] != shots[1], "two times drew the same picture"


def test_a_csv_without_what_the_replay_needs_is_refused_by_column(tmp_path):
    p = tmp_path / "thin.csv"
    p.write_text("time,ramp.pitch\n0,0.1\n0.1,0.2\n")
    r = subprocess.run([RAMPSIM, "replay", p, "--output-file", tmp_path / "x.html"], capture_output=True, text=True)
    assert r.returncode != 0
    assert "ramp.roll" in r.stderr and "tcraft.heave" in r.stderr and "wave.elevation.sb" in r.stderr, r.stderr
    assert not (tmp_path / "x.html").exists()


def test_the_readme_example_run_replays_without_edits(tmp_path):
    # examples/single-run.sh records three columns; a run of every output (rampsim simulate's
    # default) replays as it is.
    out = tmp_path / "all.csv"
    r = subprocess.run([RAMPSIM, "simulate", FMU, "--stop-time", "10", "--quiet", "--output-file", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([RAMPSIM, "replay", out, "--output-file", tmp_path / "all.html"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "all.html").stat().st_size > 500_000


def test_the_python_package_writes_the_same_replay(run, tmp_path):
    import sys

    sys.path.insert(0, str(ROOT / "python"))
    import rampcraft

    d, html, _ = run
    out = rampcraft.replay(d / "pr.csv", tmp_path / "py.html", rampsim=str(RAMPSIM))
    assert pathlib.Path(out).read_bytes() == html.read_bytes()
    with pytest.raises(RuntimeError, match="ramp.roll"):
        p = tmp_path / "thin.csv"
        p.write_text("time,ramp.pitch\n0,0.1\n")
        rampcraft.replay(p, tmp_path / "no.html", rampsim=str(RAMPSIM))
