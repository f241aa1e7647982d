"""Every packaged FMU, checked by fmpy: a tool none of us wrote."""
import ctypes
import pathlib
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from ctypes import byref
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy
from fmpy.validation import validate_fmu

from conftest import fmu_paths

FMUS = [pytest.param(p, id=p.stem) for p in fmu_paths()]
_KEEP_ALIVE = []

# The 25 common and 9 co-simulation functions of FMI 2.0 (FMI 2.0.4, section 2.1 and 4.2).
FMI2_CS_FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate
fmi2FreeInstance fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode
fmi2Terminate fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus""".split()


def test_there_are_fmus(fmu_dir):
    assert FMUS, "target/fmu holds no FMU"


@pytest.mark.parametrize("fmu", FMUS)
def test_validate_fmu_finds_no_problems(fmu):
    assert validate_fmu(str(fmu)) == []


@pytest.mark.parametrize("fmu", FMUS)
def test_the_documentation_lists_every_variable_with_its_unit(fmu):
    import html
    import zipfile

    with zipfile.ZipFile(fmu) as z:
        page = z.read("documentation/index.html").decode()
    md = read_model_description(str(fmu))
    rows = {}
    for line in page.splitlines():
        if line.startswith("<tr><td><code>"):
            name = html.unescape(line.split("<code>")[1].split("</code>")[0])
            rows[name] = line
    assert sorted(rows) == sorted(v.name for v in md.modelVariables)
    for v in md.modelVariables:
        cells = [html.unescape(c.split("</td>")[0]) for c in rows[v.name].split("<td>")[1:]]
        assert cells[1] == v.causality and cells[3].split(" ")[0] == v.type, (v.name, cells)
        assert cells[4] == (v.unit or ""), (v.name, cells)
        assert cells[8] == (v.description or ""), (v.name, cells)


@pytest.mark.parametrize("fmu", FMUS)
def test_binary_exports_all_34_functions(fmu, tmp_path):
    md = read_model_description(str(fmu))
    d = extract(str(fmu), str(tmp_path / "x"))
    lib = ctypes.CDLL(str(pathlib.Path(d) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"))
    missing = [f for f in FMI2_CS_FUNCTIONS if not hasattr(lib, f)]
    assert len(FMI2_CS_FUNCTIONS) == 34
    assert missing == []


@pytest.mark.parametrize("fmu", FMUS)
def test_simulate_fmu_runs_in_cosimulation(fmu):
    md = read_model_description(str(fmu))
    stop = min(float(md.defaultExperiment.stopTime) if md.defaultExperiment else 10.0, 60.0)
    res = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=stop, output_interval=0.1)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert len(res) > 0
    for name in outputs:
        assert np.all(np.isfinite(res[name])), name


def _open(fmu, tmp_path, name="inst"):
    md = read_model_description(str(fmu))
    d = extract(str(fmu), str(tmp_path / name))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return md, s


def _outputs(md):
    return [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


@pytest.mark.parametrize("fmu", FMUS)
def test_fmu_state_round_trip_continues_bit_identically(fmu, tmp_path):
    md, s = _open(fmu, tmp_path)
    vrs = _outputs(md)
    h = 0.1
    for i in range(50):
        s.doStep(i * h, h)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    first = []
    for i in range(50, 80):
        s.doStep(i * h, h)
        first.append(s.getReal(vrs))
    s.setFMUstate(state)
    again = []
    for i in range(50, 80):
        s.doStep(i * h, h)
        again.append(s.getReal(vrs))
    assert first == again
    # A serialized state restores in another instance.
    md2, s2 = _open(fmu, tmp_path, "other")
    s2.setFMUstate(s2.deSerializeFMUstate(blob))
    third = []
    for i in range(50, 80):
        s2.doStep(i * h, h)
        third.append(s2.getReal(vrs))
    assert first == third
    s.freeFMUstate(state)
    for x in (s, s2):
        x.terminate()
        x.freeInstance()


@pytest.mark.parametrize("fmu", FMUS)
def test_nan_input_is_refused_with_a_log_line_naming_it(fmu, tmp_path):
    md = read_model_description(str(fmu))
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
    if not inputs:
        pytest.skip("no Real inputs")
    messages = []
    d = extract(str(fmu), str(tmp_path / "nan"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="nan")

    def logger(env, name, status, category, message):
        messages.append(message.decode())
        print(f"[{status}] {message.decode()}")

    # fmpy's native proxy keeps the last logger it was given in a global, so the
    # callbacks must outlive this test (later FMUs log through the same proxy).
    callbacks = fmi2CallbackFunctions()
    _KEEP_ALIVE.append((callbacks, logger))
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    _KEEP_ALIVE.append(callbacks.logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))  # fmpy's native shim formats the variadic message
    s.instantiate(callbacks=callbacks)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        s.setReal([inputs[0].valueReference], [float("nan")])
    assert any(inputs[0].name in m and "not finite" in m for m in messages), messages
    s.freeInstance()


RESTORE_SCRIPT = r"""
import sys, json
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu, blob_path, out_path = sys.argv[1:4]
md = read_model_description(fmu)
d = extract(fmu)
s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="other")
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.exitInitializationMode()
s.setFMUstate(s.deSerializeFMUstate(open(blob_path, "rb").read()))
vrs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
rows = []
for i in range(50, 80):
    s.doStep(i * 0.1, 0.1)
    rows.append(s.getReal(vrs))
json.dump(rows, open(out_path, "w"))
"""


@pytest.mark.parametrize("fmu", FMUS)
def test_a_serialized_state_restores_in_another_process(fmu, tmp_path):
    import json
    import subprocess
    import sys

    md, s = _open(fmu, tmp_path)
    vrs = _outputs(md)
    for i in range(50):
        s.doStep(i * 0.1, 0.1)
    blob = tmp_path / "state.bin"
    blob.write_bytes(bytes(s.serializeFMUstate(s.getFMUstate())))
    here = []
    for i in range(50, 80):
        s.doStep(i * 0.1, 0.1)
        here.append(s.getReal(vrs))
    out = tmp_path / "rows.json"
    subprocess.run([sys.executable, "-c", RESTORE_SCRIPT, str(fmu), str(blob), str(out)], check=True)
    # JSON keeps doubles exactly (shortest round-trip repr).
    assert json.loads(out.read_text()) == here
    s.terminate()
    s.freeInstance()
