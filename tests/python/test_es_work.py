"""ExtremumSeeking's work per doStep through fmpy, in both FMI versions: a step whose
updates exceed the bound (fmu::MAX_WORK) is refused before it runs, with the reason."""
import pytest

from test_error_state import Es, status_of


@pytest.mark.parametrize("version", [2, 3])
def test_a_step_of_a_million_seconds_is_refused_before_it_runs(version):
    # Regression: h = 1e6 s (1e7 updates of 0.1 s) was taken, for about a second of CPU.
    es = Es(version)
    es.init()
    assert status_of(lambda: es.step(0.0, 1e6)) == 3
    if version == 3:
        assert any("1.000e7 updates" in m and "units of work" in m for m in es.lines), es.lines
    es.fmu.reset()
    es.init()
    # The largest step the bound allows at the default solver.maxStep = 0.1 s is taken.
    es.step(0.0, 2e5)
    assert es.get("p1") == pytest.approx(5.0, abs=1.0)
    es.close()
