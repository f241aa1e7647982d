"""The ShipRampShip FMU in fmpy: 600 s of sea state 4 in every joint case and wave model."""
import numpy as np
import pytest
from fmpy import simulate_fmu

# Springs that keep the free ramp axes bounded: PR with roll springs (without them the
# ramp's spin about its own axis is pumped by its pitching, physics of a pitching plate),
# PRY with the paper's minimum springs (docs/model.md section 5).
SPRINGS = {
    1: {},
    2: {"joint.tc.roll.k": 1e5, "joint.sb.roll.k": 1e5},  # stiffer than the default 1e2 at the T-Craft
    3: {"joint.tc.roll.k": 1e2, "joint.tc.yaw.k": 1e6, "joint.sb.roll.k": 1e5, "joint.sb.yaw.k": 1e6},
}
CASES = [pytest.param(c, m, id=f"case{c}-model{m}") for c in (1, 2, 3) for m in (1, 2, 3)]
# A plausible ramp-pitch amplitude for R = 5 m in sea state 4 at 45 deg: the ends move by
# about a metre each (T-Craft heave RAO near 1, plus its pitch at a 20 m lever), so the
# ramp swings by tens of degrees, never near the 80 deg fold-over limit.
PITCH_AMPLITUDE_DEG = (3.0, 60.0)


@pytest.mark.parametrize("case,model", CASES)
def test_600_s_of_sea_state_4(case, model, fmu_dir):
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    start = {"jointCase": case, "wave.model": model, **SPRINGS[case]}
    res = simulate_fmu(fmu, stop_time=600.0, output_interval=0.1, start_values=start)
    for name in res.dtype.names:
        assert np.all(np.isfinite(res[name])), name
    pitch = res["ramp.pitch"][res["time"] > 200.0]
    amp = np.degrees(pitch.max() - pitch.min()) / 2.0
    assert PITCH_AMPLITUDE_DEG[0] < amp < PITCH_AMPLITUDE_DEG[1], amp
    assert res["constraintError"].max() < 1e-6
    assert np.all(np.abs(res["ramp.length"] - 5.0) < 1e-9)


def test_an_unrestrained_spinning_ramp_is_reported_as_an_error_not_as_nan(fmu_dir):
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        simulate_fmu(fmu, stop_time=600.0, output_interval=0.1, start_values={"jointCase": 2, "joint.tc.roll.k": 0.0, "joint.sb.roll.k": 0.0})


@pytest.mark.parametrize("case,model", [pytest.param(c, m, id=f"case{c}-model{m}") for c in (2, 3) for m in (1, 2)])
def test_default_start_values_run_600_s_in_every_joint_case(case, model, fmu_dir):
    # A user's first run names only the joint case and the sea: the default roll and yaw
    # springs (the paper's minimum springs) keep the ramp upright.
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    res = simulate_fmu(fmu, stop_time=600.0, output_interval=0.1, start_values={"jointCase": case, "wave.model": model})
    assert res["time"][-1] == pytest.approx(600.0)
    assert np.all(np.isfinite(res["ramp.pitch"]))
    assert np.degrees(np.abs(res["joint.tc.roll"]).max()) < 80.0


def test_the_turned_cross_keeps_the_vessels_roll_pin_normal_to_the_ramps_pitch_pin(fmu_dir):
    # jointCase 2 is a Hooke joint. As built (joint.rollAxis = 1) the pins are the vessel's
    # y and the ramp's x, so the ZYX relative yaw is held at zero; with the cross turned
    # (2) they are the vessel's x and the ramp's y, and a relative yaw of the order of
    # roll x pitch appears while the constraints still hold.
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    outs = ["joint.tc.roll", "joint.tc.pitch", "joint.tc.yaw", "joint.sb.yaw", "constraintError"]

    def run(axis):
        start = {"jointCase": 2, "wave.amplitude": 0.05, "joint.rollAxis": axis}
        return simulate_fmu(fmu, stop_time=300.0, output_interval=0.1, start_values=start, output=outs)

    level, turned = run(1), run(2)
    for r in (level, turned):
        assert r["constraintError"].max() < 1e-6
    assert np.abs(level["joint.tc.yaw"]).max() < 1e-9 and np.abs(level["joint.sb.yaw"]).max() < 1e-9
    yaw = np.abs(turned["joint.tc.yaw"]).max()
    bound = np.abs(turned["joint.tc.roll"] * turned["joint.tc.pitch"]).max()
    assert 1e-6 < yaw < 2.0 * bound + 1e-6, (yaw, bound)


def test_fins_make_no_torque_without_flow(fmu_dir):
    # The fin torque is lift: with no flow past the fins (fin.flowSpeed = 0) a commanded
    # torque moves nothing; at the paper's 10 m/s it is made in full.
    fmu = str(fmu_dir / "ShipRampShip.fmu")

    def run(u, torque):
        return simulate_fmu(
            fmu, stop_time=20.0, output_interval=0.1, start_values={"fin.flowSpeed": u, "fin.torque": torque}, output=["tcraft.pitch", "fin.appliedTorque"]
        )

    none, still, on = run(10.0, 0.0), run(0.0, 5e7), run(10.0, 5e7)
    assert np.array_equal(none["tcraft.pitch"], still["tcraft.pitch"])
    assert np.all(still["fin.appliedTorque"] == 0.0)
    assert np.all(on["fin.appliedTorque"][1:] == 5e7)
    assert not np.array_equal(on["tcraft.pitch"], none["tcraft.pitch"])


def test_a_spread_sea_rolls_the_vessels_in_following_seas_and_is_refused_where_it_cannot_apply(fmu_dir):
    # wave.spreading makes the JONSWAP sea short-crested: in following seas the long-crested sea
    # gives the symmetric T-Craft no roll, the spread one does (the same in fmpy and
    # rampsim: the FMU decides). A regular sea cannot be spread: refused, by name.
    from fmpy.fmi1 import FMICallException

    fmu = str(fmu_dir / "ShipRampShip.fmu")
    roll = {}
    for s in (0.0, 2.0):
        res = simulate_fmu(fmu, stop_time=300.0, output_interval=0.1,
                           start_values={"wave.model": 3, "wave.spreading": s, "heading.initial": 0.0, "cmd.heading": 0.0},
                           output=["tcraft.roll"])
        roll[s] = np.std(res["tcraft.roll"][res["time"] > 100.0])
    assert roll[0.0] < 1e-6 * roll[2.0] and roll[2.0] > np.radians(0.05), roll
    with pytest.raises(FMICallException):
        simulate_fmu(fmu, stop_time=10.0, start_values={"wave.model": 1, "wave.spreading": 2.0})
    # The FMU's log line names it (read through rampsim, which reports the FMU's messages
    # with its error; fmpy's logger is a process-wide global that other tests replace).
    import subprocess
    rampsim = fmu_dir.parent / "release" / "rampsim"
    r = subprocess.run([str(rampsim), "simulate", fmu, "--stop-time", "10", "--start-value", "wave.model=1",
                        "--start-value", "wave.spreading=2"], capture_output=True, text=True)
    assert r.returncode == 2 and "wave.spreading = 2 spreads a spectral sea only" in r.stderr, r.stderr


@pytest.mark.parametrize("model", [1, 2, 3])
def test_the_joint_point_accelerations_read_alone_are_those_read_with_everything(model, fmu_dir):
    # The FMU computes attach.*.zAcc and attach.dzAcc (a right-hand side each step) only
    # when a host reads them. Read alone, or only now and then, they are the values a run
    # reading every output gets, to the bit, and the relative one is their difference.
    fmu = str(fmu_dir / "ShipRampShip.fmu")
    start = {"wave.model": model}
    acc = ["attach.sb.zAcc", "attach.tc.zAcc", "attach.dzAcc"]
    full = simulate_fmu(fmu, stop_time=60.0, output_interval=0.1, start_values=start)
    alone = simulate_fmu(fmu, stop_time=60.0, output_interval=0.1, start_values=start, output=acc)
    # Steps of 0.1 s, as fmpy takes them, read after every tenth.
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="ShipRampShip", instanceName="sparse")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.setInteger([vr["wave.model"]], [model])
    slave.exitInitializationMode()
    sparse = []
    for n in range(600):
        slave.doStep(n * 0.1, 0.1)
        if (n + 1) % 10 == 0:
            sparse.append(slave.getReal([vr[a] for a in acc]))
    slave.terminate()
    slave.freeInstance()
    for name in acc:
        assert np.array_equal(full[name], alone[name]), name
        assert np.abs(full[name][full["time"] > 10.0]).max() > 0.01, name
    assert np.array_equal(np.array(sparse), np.column_stack([full[a][10::10] for a in acc]))
    assert np.array_equal(full["attach.dzAcc"], full["attach.tc.zAcc"] - full["attach.sb.zAcc"])
