"""The DynamicPositioning FMU alone in fmpy: its model description validates, a steady
offset is pushed back at the thrust limit, and a wave-frequency motion barely reaches the
thrust (docs/controller.md, "Dynamic positioning")."""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


@pytest.fixture(scope="module")
def dp(fmu_dir):
    return str(fmu_dir / "DynamicPositioning.fmu")


def test_the_model_description_validates_and_declares_the_interface(dp):
    assert validate_fmu(dp) == []
    md = read_model_description(dp)
    v = {x.name: x for x in md.modelVariables}
    for n in ["tcraft.surge", "tcraft.sway", "tcraft.yaw"]:
        assert v[n].causality == "input"
    for n in ["tcraft.thrust.surge", "tcraft.thrust.sway", "tcraft.thrust.yaw", "thrust.saturated"]:
        assert v[n].causality == "output"
    assert v["dp.bandwidth"].start == "0.05" and v["tcraft.thrust.yaw"].unit == "N.m"


def inputs(t, surge=0.0, sway=0.0, yaw=0.0):
    sig = np.zeros(len(t), dtype=[("time", np.float64), ("tcraft.surge", np.float64), ("tcraft.sway", np.float64),
                                  ("tcraft.yaw", np.float64)])
    sig["time"], sig["tcraft.surge"], sig["tcraft.sway"], sig["tcraft.yaw"] = t, surge, sway, yaw
    return sig


def test_a_steady_offset_is_pushed_back_at_the_limit(dp):
    # 50 m to port: the demand (about 17 kN/m) is beyond 250 kN, so the sway thrust sits at
    # -250 kN, saturated; surge and yaw stay at 0.
    t = np.arange(0.0, 200.0, 0.1)
    res = simulate_fmu(dp, stop_time=200.0, output_interval=0.1, input=inputs(t, sway=50.0),
                       output=["tcraft.thrust.surge", "tcraft.thrust.sway", "tcraft.thrust.yaw", "thrust.saturated",
                               "thrust.demand.sway"])
    late = res[res["time"] > 50.0]
    assert np.all(late["tcraft.thrust.sway"] == -2.5e5) and np.all(late["thrust.saturated"])
    assert np.all(late["thrust.demand.sway"] < -2.5e5)
    assert np.all(late["tcraft.thrust.surge"] == 0.0) and np.all(late["tcraft.thrust.yaw"] == 0.0)
    # Off, no thrust.
    res = simulate_fmu(dp, stop_time=20.0, output_interval=0.1, input=inputs(np.arange(0.0, 20.0, 0.1), sway=50.0),
                       start_values={"enabled": False}, output=["tcraft.thrust.sway"])
    assert np.all(res["tcraft.thrust.sway"] == 0.0)


def test_a_wave_frequency_motion_is_attenuated_tenfold_in_the_thrust(dp):
    # 1 m of sway at 0.7 rad/s: the thrust's amplitude against the unfiltered PID's
    # |kp + ki/(jw) + kd jw| on the same motion, from the gains the FMU reports.
    w, t = 0.7, np.arange(0.0, 800.0, 0.1)
    res = simulate_fmu(dp, stop_time=800.0, output_interval=0.1, input=inputs(t, sway=np.sin(w * t)),
                       output=["tcraft.thrust.sway", "dp.sway.kp", "dp.sway.ki", "dp.sway.kd"])
    last = res[res["time"] >= 800.0 - 20 * 2 * np.pi / w]
    u = last["tcraft.thrust.sway"]
    amp = 2 * np.abs(np.sum(u * np.exp(-1j * w * last["time"]))) / len(u)
    kp, ki, kd = res["dp.sway.kp"][-1], res["dp.sway.ki"][-1], res["dp.sway.kd"][-1]
    pid = np.hypot(kp, kd * w - ki / w)
    assert amp < 0.1 * pid, (amp, pid)
    assert amp > 0.05 * pid, "the filter's notch is about a tenth deep, not a block"


def test_nan_and_out_of_range_parameters_are_refused(dp):
    for name, value in [("dp.bandwidth", float("nan")), ("thrust.max.sway", -1.0)]:
        with pytest.raises(Exception):
            simulate_fmu(dp, stop_time=1.0, start_values={name: value})
