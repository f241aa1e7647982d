"""FMI 2.0 Model Exchange: the C test FMUs of tests/fmus/me2.c (a bouncing ball with state
events, a stair of time events ending in terminateSimulation, the van der Pol oscillator,
stiff or not, and the Dahlquist equation, which is also a Co-Simulation FMU) validate in
fmpy and run in rampsim, integrated by CVODE or by Euler, as fmpy runs them; the ball's
bounces are where the closed form puts them; an ME FMU and a CS FMU run in one system from
TOML and SSP."""
import csv
import math
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
TEST_FMUS = ROOT / "target" / "test-fmu"
MODELS = ["MeBall", "MeStair", "MeVanDerPol", "MeDahlquist", "MeBall3"]


def fmu(name):
    return TEST_FMUS / f"{name}.fmu"


def rampsim(*args, check=True):
    return subprocess.run([str(RAMPSIM), *map(str, args)], capture_output=True, text=True, check=check)


def ours(tmp_path, name, *args):
    out = tmp_path / f"{name}.csv"
    r = rampsim("simulate", fmu(name), "--output-file", out, "--quiet", "--verbose", *args)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}, r.stderr


def on_grid(res, times):
    """fmpy's rows at the output grid (it also records a row before and after each event)."""
    t = res["time"]
    idx = [int(np.flatnonzero(np.isclose(t, x, rtol=0, atol=1e-9))[-1]) for x in times]
    return res[idx]


@pytest.mark.parametrize("name", MODELS)
def test_the_me_test_fmus_validate_and_say_what_they_offer(name):
    assert validate_fmu(str(fmu(name))) == []
    info = rampsim("info", fmu(name)).stdout
    offers = info.splitlines()[1].split("interfaces: ")[1]
    assert offers.startswith("Co-Simulation, Model Exchange" if name == "MeDahlquist" else "Model Exchange")


def ball_bounces(n, h0=1.0, g=9.81, e=0.7, v_min=0.1):
    """The impact times of the closed form: t1 = sqrt(2 h0 / g), then each flight
    2 v / g with the rebound v = e^k g t1, until a rebound is slower than v_min."""
    t, v = math.sqrt(2 * h0 / g), math.sqrt(2 * g * h0)
    times = [t]
    while len(times) < n:
        v *= e
        if v < v_min:
            break
        t += 2 * v / g
        times.append(t)
    return times


def test_the_ball_bounces_where_the_closed_form_says_and_as_fmpy_finds(tmp_path):
    grid = np.round(np.arange(0, 3.0 + 1e-9, 0.01), 10)
    res, err = ours(tmp_path, "MeBall", "--output-interval", "0.01", "--output", "h,v,bounces,lastBounce")
    assert np.allclose(res["time"], grid)
    assert "CVODE (BDF, rtol 0.00000001)" in err and " events" in err, err
    # Each impact's time, read where the count goes up, against the closed form.
    seen = [res["lastBounce"][k] for k in range(1, len(grid)) if res["bounces"][k] > res["bounces"][k - 1]]
    closed = ball_bounces(100)
    assert len(seen) == len(closed) == 11
    assert max(abs(a - b) for a, b in zip(seen, closed)) < 1e-6
    # fmpy's CVODE (the same tolerance, from the DefaultExperiment) at the same grid.
    ref = on_grid(simulate_fmu(str(fmu("MeBall")), fmi_type="ModelExchange", output_interval=0.01,
                               output=["h", "v", "bounces", "lastBounce"]), grid)
    assert list(ref["bounces"]) == list(res["bounces"])
    # Each solver's impacts lie within 1e-6 s of the closed form (fmpy's by 1.01e-6 at the
    # eleventh; the error grows from bounce to bounce), so the two within 2e-6 of each other.
    assert np.allclose(res["lastBounce"], ref["lastBounce"], rtol=0, atol=2e-6)
    assert np.allclose(res["h"], ref["h"], rtol=0, atol=1e-6)
    assert np.allclose(res["v"], ref["v"], rtol=0, atol=1e-5)
    # Euler: one step per output interval, a bounce at the end of the step that crosses
    # the floor, as fmpy's Euler has it (the same arithmetic, so the same numbers).
    eu, err = ours(tmp_path, "MeBall", "--solver", "euler", "--output-interval", "0.01", "--output", "h,v,bounces")
    assert "Euler: 300 steps" in err, err
    ref = on_grid(simulate_fmu(str(fmu("MeBall")), fmi_type="ModelExchange", solver="Euler", step_size=0.01,
                               output_interval=0.01, output=["h", "v", "bounces"]), grid)
    assert list(ref["bounces"]) == list(eu["bounces"])
    assert np.allclose(eu["h"], ref["h"], rtol=0, atol=1e-12) and np.allclose(eu["v"], ref["v"], rtol=0, atol=1e-12)


def test_time_events_raise_the_stair_and_terminate_simulation_ends_the_run(tmp_path):
    res, err = ours(tmp_path, "MeStair", "--stop-time", "5", "--output-interval", "0.25", "--output", "counter")
    assert list(res["counter"]) == [math.floor(t + 1e-12) for t in res["time"]]
    assert "5 events" in err, err  # at t = 1, 2, 3, 4 and 5
    ref = simulate_fmu(str(fmu("MeStair")), fmi_type="ModelExchange", stop_time=5, output_interval=0.25, output=["counter"])
    assert list(on_grid(ref, res["time"])["counter"]) == list(res["counter"])
    # The FMU ends the run at tStop (terminateSimulation in its event iteration).
    r = rampsim("simulate", fmu("MeStair"), "--stop-time", "5", "--output-interval", "0.25", "--start-value", "tStop=2.1",
                "--output-file", tmp_path / "stop.csv", "--quiet")
    assert "ended the run at t = 2.1 (terminated: true)" in r.stderr, r.stderr


def test_van_der_pol_agrees_with_fmpy_and_its_stiff_form_needs_bdf(tmp_path):
    grid = np.arange(0, 20.0 + 1e-9, 0.1)
    res, _ = ours(tmp_path, "MeVanDerPol", "--output-interval", "0.1", "--relative-tolerance", "1e-8")
    ref = on_grid(simulate_fmu(str(fmu("MeVanDerPol")), fmi_type="ModelExchange", output_interval=0.1,
                               relative_tolerance=1e-8), grid)
    for col in ["x0", "x1"]:
        assert np.allclose(res[col], ref[col], rtol=0, atol=1e-5), col
    # mu = 1000: BDF takes a few thousand steps over 3000 s; explicit Euler at the output
    # interval blows up, and the run stops naming the instance and the time.
    stiff, err = ours(tmp_path, "MeVanDerPol", "--start-value", "mu=1000", "--stop-time", "3000", "--output-interval", "10")
    steps = int(err.split("CVODE (BDF, rtol 0.00001): ")[1].split(" steps")[0])
    assert steps < 5000, err
    assert np.all(np.abs(stiff["x0"]) < 2.1)
    r = rampsim("simulate", fmu("MeVanDerPol"), "--start-value", "mu=1000", "--stop-time", "3000", "--output-interval", "10",
                "--solver", "euler", "--output-file", tmp_path / "euler.csv", "--quiet", check=False)
    assert r.returncode != 0 and "MeVanDerPol" in r.stderr, r.stderr


def test_dahlquist_as_me_meets_its_closed_form_and_fmpy_and_as_cs_is_exact(tmp_path):
    me, err = ours(tmp_path, "MeDahlquist", "--interface", "me", "--output-interval", "0.5", "--relative-tolerance", "1e-9")
    exact = np.exp(-me["time"])
    # The global error within ten times the tolerances (rtol 1e-9, atol 1e-9 x nominal 1).
    assert np.allclose(me["x"], exact, rtol=0, atol=1e-8)
    assert not np.array_equal(me["x"], exact), "integrated, not stepped exactly"
    ref = simulate_fmu(str(fmu("MeDahlquist")), fmi_type="ModelExchange", output_interval=0.5, relative_tolerance=1e-9)
    assert np.allclose(me["x"], on_grid(ref, me["time"])["x"], rtol=0, atol=2e-8)
    # Co-Simulation is the default where the FMU has both, and steps the closed form.
    cs, err = ours(tmp_path, "MeDahlquist", "--output-interval", "0.5")
    assert "CVODE" not in err
    assert np.allclose(cs["x"], exact, rtol=1e-15, atol=0)
    # Euler is x(n+1) = (1 - h) x(n), as in fmpy.
    eu, _ = ours(tmp_path, "MeDahlquist", "--interface", "me", "--solver", "euler", "--output-interval", "0.5")
    assert np.allclose(eu["x"], 0.5 ** np.arange(len(eu["x"])), rtol=1e-15, atol=0)
    ref = simulate_fmu(str(fmu("MeDahlquist")), fmi_type="ModelExchange", solver="Euler", step_size=0.5, output_interval=0.5)
    assert np.allclose(eu["x"], ref["x"], rtol=1e-15, atol=0)


def test_an_me_fmu_and_a_cs_fmu_run_in_one_system_from_toml_and_ssp(tmp_path):
    toml = tmp_path / "mixed.toml"
    toml.write_text(f"""record = ["ball.h", "ball.bounces", "follow.y", "decay.x"]
connections = ["ball.h -> follow.u"]

[experiment]
stop = 3.0
step = 0.05

[[instance]]
name = "ball"
fmu = "{fmu('MeBall')}"

[[instance]]
name = "follow"
fmu = "{TEST_FMUS / 'Trivial.fmu'}"

[[instance]]
name = "decay"
fmu = "{fmu('MeDahlquist')}"
interface = "model-exchange"
""")
    out = tmp_path / "toml.csv"
    rampsim("run", toml, "--output-file", out, "--quiet")
    rows = list(csv.DictReader(open(out)))
    h = [float(r["ball.h"]) for r in rows]
    y = [float(r["follow.y"]) for r in rows]
    # The CS follower holds the ball's height from the start of each step (Jacobi).
    assert y[1:] == h[:-1]
    assert int(rows[-1]["ball.bounces"]) == 11
    assert np.allclose([float(r["decay.x"]) for r in rows], np.exp(-0.05 * np.arange(len(rows))), rtol=1e-4)
    # The SSP export names the interface of each component; the archive runs to the same rows.
    rampsim("export-ssp", toml, tmp_path / "mixed.ssp")
    out2 = tmp_path / "ssp.csv"
    rampsim("run", tmp_path / "mixed.ssp", "--output", "ball.h,ball.bounces,follow.y,decay.x", "--output-file", out2, "--quiet")
    assert list(csv.DictReader(open(out2))) == rows


def test_an_interface_the_fmu_lacks_is_refused_by_name(tmp_path):
    r = rampsim("simulate", fmu("MeBall"), "--interface", "cs", "--quiet", check=False)
    assert r.returncode != 0 and "has no <CoSimulation> (it offers Model Exchange only)" in r.stderr, r.stderr
    r = rampsim("simulate", TEST_FMUS / "Trivial.fmu", "--interface", "me", "--quiet", check=False)
    assert r.returncode != 0 and "has no <ModelExchange> (it offers Co-Simulation only)" in r.stderr, r.stderr
    r = rampsim("simulate", fmu("MeBall"), "--interface", "hybrid", "--quiet", check=False)
    assert r.returncode != 0 and 'interface "hybrid" is neither co-simulation (cs) nor model-exchange (me)' in r.stderr


def test_fmi3_model_exchange_runs_the_same_ball_and_agrees_with_fmpy(tmp_path):
    assert validate_fmu(str(fmu("MeBall3"))) == []
    cols = "h,v,bounces,lastBounce"
    three, err = ours(tmp_path, "MeBall3", "--output-interval", "0.01", "--output", cols)
    assert "11 events" in err, err
    # The same equations and events through FMI 3.0's functions: the FMI 2.0 ball's rows.
    two, _ = ours(tmp_path, "MeBall", "--output-interval", "0.01", "--output", cols)
    for c in cols.split(","):
        assert np.array_equal(three[c], two[c]), c
    ref = on_grid(simulate_fmu(str(fmu("MeBall3")), fmi_type="ModelExchange", output_interval=0.01,
                               output=cols.split(",")), three["time"])
    assert list(ref["bounces"]) == list(three["bounces"])
    assert np.allclose(three["lastBounce"], ref["lastBounce"], rtol=0, atol=2e-6)
    assert np.allclose(three["h"], ref["h"], rtol=0, atol=1e-6)
