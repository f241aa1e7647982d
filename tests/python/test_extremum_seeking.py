"""The ExtremumSeeking FMU closed in a loop in Python with a synthetic plant."""
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

W_WAVE = 0.714  # sea state 4 modal frequency [rad/s], docs/model.md section 4
R_OPT, BETA_OPT = 11.5, 0.5  # the minimum of the synthetic cost below
TOL_R, TOL_BETA = 0.5, 0.05  # [m], [rad]: one dither amplitude of p1, under one of p2


def synthetic_amplitude(r, beta, penalty):
    # amplitude ~ 1/R makes d/dR ln(A P^R) = 0 at R = 1/ln P; the heading term is quadratic.
    return (0.1 / np.log(penalty) / r) * (1.0 + 2.0 * (beta - BETA_OPT) ** 2)


# Mode 2, the paper's loop without dither, as the paper study runs it: demodulation
# periods 200 s and 1000 s, gains for excursions of 2 m and 0.12 rad (gain = 2 w a), the
# cost divided by its mean over about 2000 s.
PAPER_LOOP = {
    "mode": 2,
    "highpass.frequency": 0.0005,
    "p1.ditherFrequency": 2 * np.pi / 200.0,
    "p2.ditherFrequency": 2 * np.pi / 1000.0,
    "p1.gain": 2 * (2 * np.pi / 200.0) * 2.0,
    "p2.gain": 2 * (2 * np.pi / 1000.0) * 0.12,
    "p1.maxRate": 0.1,
}
STEPS = {1: 120_000, 2: 240_000}  # the paper's loop descends the shallow heading term more slowly


@pytest.mark.parametrize("mode", [1, 2], ids=["dithered", "paper-loop"])
def test_es_fmu_converges_to_the_minimum_of_a_synthetic_map(es_fmu, tmp_path, mode):
    md = read_model_description(es_fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(es_fmu, str(tmp_path / "es"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="ExtremumSeeking", instanceName="es")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    penalty = float(np.exp(1.0 / R_OPT))
    s.setReal([vr["penalty"], vr["response.lag"]], [penalty, 0.0])  # a static map has no lag
    if mode == 2:
        s.setInteger([vr["mode"]], [2])
        names = [n for n in PAPER_LOOP if n != "mode"]
        s.setReal([vr[n] for n in names], [PAPER_LOOP[n] for n in names])
    s.exitInitializationMode()
    h = 0.1
    t = 0.0
    for i in range(STEPS[mode]):
        p1, p2 = s.getReal([vr["p1"], vr["p2"]])
        y = synthetic_amplitude(p1, p2, penalty) * np.sin(W_WAVE * t)
        s.setReal([vr["y"]], [y])
        s.doStep(t, h)
        t = (i + 1) * h
    r, beta = s.getReal([vr["p1.estimate"], vr["p2.estimate"]])
    s.terminate()
    s.freeInstance()
    assert abs(r - R_OPT) < TOL_R, r
    assert abs(beta - BETA_OPT) < TOL_BETA, beta
