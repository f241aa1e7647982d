"""The error state through fmpy, in both FMI versions: what the standards allow there
(FMI 2.0.4 §4.2.4; FMI 3.0 §2.3, where an error leads to Terminated), no non-finite value
leaving an FMU with OK in any state, and a setter refusing a value the model's arithmetic
cannot take (ExtremumSeeking's z.reference = 5e-324)."""
import pathlib
import shutil

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
ES = {2: ROOT / "target" / "fmu" / "ExtremumSeeking.fmu", 3: ROOT / "target" / "fmu" / "3.0" / "ExtremumSeeking.fmu"}


class Es:
    """ExtremumSeeking through fmpy's classes, its log lines kept."""

    def __init__(self, version):
        self.version = version
        self.lines = []
        md = read_model_description(str(ES[version]))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.dir = extract(str(ES[version]))
        if version == 2:
            self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dir, modelIdentifier="ExtremumSeeking", instanceName="es")
            # FMI 2.0's log lines go to fmpy's own logger: the FMI 2.0 cases check the
            # statuses, the FMI 3.0 cases the lines too.
            self.fmu.instantiate(loggingOn=True)
            self.fmu.setupExperiment(startTime=0.0)
        else:
            self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.dir, modelIdentifier="ExtremumSeeking", instanceName="es")
            self.fmu.instantiate(loggingOn=True, logMessage=lambda env, status, category, message: self.lines.append(message.decode()))

    def set(self, values):
        f = self.fmu.setReal if self.version == 2 else self.fmu.setFloat64
        f([self.vr[n] for n in values], list(values.values()))

    def get(self, name):
        f = self.fmu.getReal if self.version == 2 else self.fmu.getFloat64
        return f([self.vr[name]])[0]

    def init(self):
        if self.version == 2:
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def step(self, t, h):
        self.fmu.doStep(t, h)

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def status_of(call):
    """The status a call answers (0 for OK), from fmpy's exception."""
    try:
        call()
    except FMICallException as e:
        return e.status
    return 0


@pytest.mark.parametrize("version", [2, 3])
def test_a_subnormal_reference_is_refused_by_the_setter(version):
    # Regression: z.reference = 5e-324 was accepted; with a huge z2 the step then failed,
    # fmiTerminate was accepted after the error and the cost was read as NaN with OK.
    es = Es(version)
    assert status_of(lambda: es.set({"z.reference": 5e-324})) == 3
    if version == 3:
        assert any("fmi3SetFloat64: z.reference = 5e-324 refused" in m and "overflow" in m for m in es.lines), es.lines
    # In the error state: no fmiTerminate; values may be read (for debugging); reset.
    assert status_of(es.fmu.terminate) == 3
    if version == 3:
        assert any("fmi3Terminate: illegal call sequence" in m for m in es.lines), es.lines
    es.fmu.reset()
    es.set({"z.reference": 1e-100, "z2": 1e100})
    es.init()
    es.step(0.0, 0.1)
    assert es.get("cost") == 0.0 and es.get("z.reference") == 1e-100
    es.close()


@pytest.mark.parametrize("version", [2, 3])
def test_after_an_error_no_getter_returns_a_non_finite_value(version):
    # A cost past the largest double: A(y) = 1.4e100 times penalty^p1 = 1e300. The step
    # that computes it fails, and afterwards the cost is refused, not read as inf with OK.
    es = Es(version)
    es.set({"penalty": 1e10, "p1.initial": 30.0, "p1.max": 30.0})
    es.init()
    es.set({"y": 1e100})
    t = 0.0
    failed = None
    for _ in range(100):
        s = status_of(lambda: es.step(t, 1.0))
        if s:
            failed = s
            break
        t += 1.0
    assert failed == 3, "the step whose cost overflows fails"
    if version == 3:
        assert any("cost = inf is not finite" in m for m in es.lines), es.lines
        es.lines.clear()
    assert status_of(lambda: es.get("cost")) == 3
    if version == 3:
        assert any("fmi3GetFloat64: cost = inf is not finite" in m for m in es.lines), es.lines
    assert es.get("amplitude") > 1e99
    assert status_of(es.fmu.terminate) == 3
    assert status_of(lambda: es.get("cost")) == 3
    es.close()
