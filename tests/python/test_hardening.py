"""Regression tests for hostile and careless input through the FMUs' C ABI (fmpy): every
call is bounded, and nothing non-finite leaves an FMU with fmi2OK."""
import zlib
from ctypes import byref

import numpy as np
import pytest
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

_KEEP_ALIVE = []


def open_fmu(path, tmp_path, name, messages):
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(path, str(tmp_path / name))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)

    def logger(env, instance, status, category, message):
        messages.append(message.decode())

    # fmpy's native proxy keeps the last logger it was given in a global, so the
    # callbacks must outlive the test (as in test_fmus.py).
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    _KEEP_ALIVE.append((callbacks, logger, callbacks.logger))
    addLoggerProxy(byref(callbacks))
    s.instantiate(loggingOn=True, callbacks=callbacks)
    s.setupExperiment(startTime=0.0)
    return s, vr


def test_a_huge_plant_step_is_refused_not_run(tmp_path, fmu_dir):
    # Regression: h = 1e6 ran for ever (1e7 internal steps).
    messages = []
    s, vr = open_fmu(str(fmu_dir / "ShipRampShip.fmu"), tmp_path, "ShipRampShip", messages)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e6)
    assert any("internal steps" in m for m in messages), messages
    s.freeInstance()


def test_a_step_is_bounded_by_its_work_not_only_its_internal_steps(tmp_path, fmu_dir):
    # Regression: PRY, 128 JONSWAP components with exact loads and h = 1e4 took 1e5
    # internal steps (within the old bound on their count) of 8x the cheapest one's cost,
    # 6-12 s in one call. The bound counts work; the message names what to change.
    def plant(name, messages):
        s, vr = open_fmu(str(fmu_dir / "ShipRampShip.fmu"), tmp_path, name, messages)
        s.setInteger([vr["jointCase"], vr["wave.model"], vr["wave.components"], vr["solver.waveLoads"]], [3, 3, 128, 1])
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s

    messages = []
    s = plant("costly", messages)
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e4)
    said = " ".join(messages)
    assert "units of work" in said and "wave.components" in said and "solver.waveLoads" in said, messages
    longest = float(said.split("communication steps of at most ")[1].split(" s")[0])
    s.freeInstance()
    # The step the message proposes is taken; one 10 % longer is not.
    s = plant("proposed", [])
    s.doStep(0.0, 0.99 * longest)
    with pytest.raises(FMICallException):
        s.doStep(0.99 * longest, 1.1 * longest)
    s.freeInstance()


def test_the_stiffest_declared_joint_damper_still_steps(tmp_path, fmu_dir):
    # Regression: c = 1e20, inside the old declared range, cut a 1 s step without bound;
    # the range now ends where a step stays bounded, and the bound refuses the rest.
    messages = []
    s, vr = open_fmu(str(fmu_dir / "ShipRampShip.fmu"), tmp_path, "ShipRampShip", messages)
    with pytest.raises(FMICallException):
        s.setReal([vr["joint.tc.roll.c"]], [1e20])
    assert any("joint.tc.roll.c" in m for m in messages), messages
    s.freeInstance()
    s, vr = open_fmu(str(fmu_dir / "ShipRampShip.fmu"), tmp_path, "ShipRampShip2", [])
    s.setInteger([vr["jointCase"]], [2])
    s.setReal([vr["joint.tc.roll.c"]], [1e9])
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.1)
    with pytest.raises(FMICallException):
        s.doStep(0.1, 100.0)
    s.freeInstance()


def test_a_huge_es_step_and_a_huge_signal_are_refused(tmp_path, es_fmu):
    # Regression: h = 1e9 ran for ever; one huge y left NaN in the filters for good and the
    # FMU then reported amplitude 0 with fmi2OK.
    messages = []
    s, vr = open_fmu(es_fmu, tmp_path, "ExtremumSeeking", messages)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.setReal([vr["y"]], [1e200])
    assert any('"y"' in m or " y " in m or "y =" in m for m in messages), messages
    s.freeInstance()
    s, vr = open_fmu(es_fmu, tmp_path, "ExtremumSeeking2", [])
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e9)
    s.freeInstance()


def test_fin_lqr_never_returns_a_non_finite_output_with_ok(tmp_path, fmu_dir):
    # Regression: huge but finite measurements gave inf torque with fmi2OK.
    messages = []
    s, vr = open_fmu(str(fmu_dir / "FinLqr.fmu"), tmp_path, "FinLqr", messages)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.setReal([vr["tcraft.heaveRate"], vr["seabase.heave"]], [1.7e308, -1.7e308])
    try:
        values = s.getReal([vr["fin.torque"], vr["fin.force"], vr["fin.torqueDemand"]])
        assert all(np.isfinite(values)), values
    except FMICallException:
        assert any("is not finite" in m for m in messages), messages
    s.freeInstance()


def es_state(tmp_path, es_fmu, name, messages, penalty=1.2345678901):
    s, vr = open_fmu(es_fmu, tmp_path, name, messages)
    s.setReal([vr["penalty"]], [penalty])
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.1)
    state = s.getFMUstate()
    blob = bytes(s.serializeFMUstate(state))
    s.freeFMUstate(state)
    return s, vr, blob


def test_a_damaged_serialized_state_is_refused(tmp_path, es_fmu):
    # Regression: 888 of 900 single flipped bits were accepted with fmi2OK.
    messages = []
    s, vr, blob = es_state(tmp_path, es_fmu, "ExtremumSeeking", messages)
    rng = np.random.default_rng(7)
    for bit in rng.choice(len(blob) * 8, size=60, replace=False):
        damaged = bytearray(blob)
        damaged[bit // 8] ^= 1 << (bit % 8)
        with pytest.raises(FMICallException):
            s.deSerializeFMUstate(bytes(damaged))
        s.reset()
    assert any("checksum" in m or "not a serialized state" in m for m in messages), messages[-3:]
    # The intact state still restores.
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.setFMUstate(s.deSerializeFMUstate(blob))
    s.freeInstance()


def test_an_edited_state_with_a_valid_checksum_goes_through_the_setters_checks(tmp_path, es_fmu):
    # Regression: restored values skipped the finite and range checks of the setters.
    messages = []
    s, vr, blob = es_state(tmp_path, es_fmu, "ExtremumSeeking", messages)
    needle = np.float64(1.2345678901).tobytes()
    # The state ends in the CRC-32 of the rest (zlib's, the same polynomial).
    body = blob[:-4]
    assert zlib.crc32(body).to_bytes(4, "little") == blob[-4:]
    assert needle in body
    edited = body.replace(needle, np.float64(float("nan")).tobytes(), 1)
    edited += zlib.crc32(edited).to_bytes(4, "little")
    with pytest.raises(FMICallException):
        s.deSerializeFMUstate(edited)
    assert any("penalty" in m and "not finite" in m for m in messages), messages[-3:]
    s.freeInstance()


@pytest.mark.parametrize("case", [1, 2, 3])
def test_steps_as_libcosim_passes_them_give_the_nominal_run_bit_for_bit(case, tmp_path, fmu_dir):
    # Regression: h = t(n+1) - t(n) exceeds the nominal step by a few ULP on about half the
    # steps; the plant then cut those steps in two and the run differed by 1e-4.
    def run(name, libcosim):
        s, vr = open_fmu(str(fmu_dir / "ShipRampShip.fmu"), tmp_path, name, [])
        s.setInteger([vr["jointCase"], vr["wave.model"]], [case, 2])
        s.enterInitializationMode()
        s.exitInitializationMode()
        out = []
        for n in range(3000):
            t, h = n * 0.1, ((n + 1) * 0.1 - n * 0.1) if libcosim else 0.1
            s.doStep(t, h)
            out.append(s.getReal([vr["ramp.pitch"], vr["attach.dz"], vr["tcraft.roll"]]))
        s.freeInstance()
        return np.array(out)

    nominal, libcosim = run(f"nominal{case}", False), run(f"libcosim{case}", True)
    assert np.array_equal(nominal, libcosim), np.abs(nominal - libcosim).max()
