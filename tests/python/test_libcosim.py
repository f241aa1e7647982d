"""Our FMUs and systems in libcosim (DNV's Open Simulation Platform engine, through
libcosimpy): each FMU loads and runs there, and the plant with extremum seeking, written
from its TOML system file as an SSP archive and as an OSP system structure, gives in
libcosim the trajectories `rampsim run` gives from the same files."""
import csv
import math
import pathlib
import subprocess

import pytest
from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

ROOT = pathlib.Path(__file__).resolve().parents[2]
RAMPSIM = ROOT / "target" / "release" / "rampsim"
SYSTEM = ROOT / "harness" / "systems" / "plant-es.toml"
AGREEMENT = 1e-9  # absolute, issue requirement
STEP = 0.1
NANOS = 100_000_000  # the step in libcosim's integer nanoseconds

log_output_level(CosimLogLevel.WARNING)


def variables(ex, slave):
    return {v.name.decode(): v for v in ex.slave_variables(slave)}


@pytest.mark.parametrize("name", ["ShipRampShip", "ExtremumSeeking", "FinLqr"])
def test_each_fmu_loads_and_runs_in_libcosim(name, fmu_dir):
    ex = CosimExecution.from_step_size(NANOS)
    slave = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_dir / f"{name}.fmu"), instance_name=name.lower()))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    assert ex.simulate_until(60 * 10**9)
    outs = [v for v in variables(ex, slave).values() if v.causality == CosimVariableCausality.OUTPUT.value and v.type == CosimVariableType.REAL.value]
    assert outs, "no Real outputs"
    values = obs.last_real_values(slave, [v.reference for v in outs])
    assert all(math.isfinite(x) for x in values)
    assert ex.status().current_time == 60 * 10**9


def libcosim_run(ex, seconds, names):
    """Steps an execution and samples (instance, variable) pairs after every step."""
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = [(idx[i], variables(ex, idx[i])[v].reference) for i, v in names]
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    rows = []
    for _ in range(int(round(seconds / STEP))):
        assert ex.step()
        rows.append([obs.last_real_values(s, [r])[0] for s, r in refs])
    return rows


def rampsim_run(path, tmp_path, seconds, names):
    out = tmp_path / f"{pathlib.Path(path).stem}.csv"
    cols = [f"{i}.{v}" for i, v in names]
    subprocess.run(
        [str(RAMPSIM), "run", str(path), "--stop-time", str(seconds), "--output", ",".join(cols), "--output-file", str(out), "--quiet"],
        check=True,
    )
    with open(out) as f:
        rows = list(csv.DictReader(f))
    # libcosim samples after each step; rampsim's first row is the initial point.
    return [[float(r[c]) for c in cols] for r in rows[1:]]


NAMES = [("es", "p1"), ("plant", "ramp.pitch")]
SECONDS = 3000.0


@pytest.fixture(scope="module")
def exported(tmp_path_factory, fmu_dir):
    d = tmp_path_factory.mktemp("exported")
    ssp = d / "plant-es.ssp"
    osp = d / "osp"
    subprocess.run([str(RAMPSIM), "export-ssp", str(SYSTEM), str(ssp)], check=True, capture_output=True)
    subprocess.run([str(RAMPSIM), "export-osp", str(SYSTEM), str(osp)], check=True, capture_output=True)
    return ssp, osp / "OspSystemStructure.xml"


def compare(a, b):
    assert len(a) == len(b) == int(SECONDS / STEP)
    worst = max(abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb))
    assert worst < AGREEMENT, f"largest difference {worst:e}"
    # The run moves: extremum seeking changes the ramp length, the ramp pitches.
    assert max(r[0] for r in a) - min(r[0] for r in a) > 0.1
    assert max(abs(r[1]) for r in a) > 0.05


def test_the_ssp_archive_runs_the_same_in_libcosim_and_rampsim(exported, tmp_path):
    ssp, _ = exported
    ours = rampsim_run(ssp, tmp_path, SECONDS, NAMES)
    theirs = libcosim_run(CosimExecution.from_ssp_file(str(ssp)), SECONDS, NAMES)
    compare(ours, theirs)


def test_the_osp_structure_runs_the_same_in_libcosim_and_rampsim(exported, tmp_path):
    _, osp = exported
    ours = rampsim_run(osp, tmp_path, SECONDS, NAMES)
    theirs = libcosim_run(CosimExecution.from_osp_config_file(str(osp)), SECONDS, NAMES)
    compare(ours, theirs)


def test_the_exported_systems_run_as_the_toml_does(exported, tmp_path):
    ssp, osp = exported
    toml = rampsim_run(SYSTEM, tmp_path, 600.0, NAMES)
    assert rampsim_run(ssp, tmp_path, 600.0, NAMES) == toml
    assert rampsim_run(osp, tmp_path, 600.0, NAMES) == toml


def test_the_exported_ssp_validates_against_the_ssp_schema(exported):
    # fmpy reads SSP and checks SystemStructure.ssd against the SSP 1.0 schema it ships.
    from fmpy.ssp.ssd import read_ssd

    ssp, _ = exported
    sys_ = read_ssd(str(ssp), validate=True)
    assert [c.name for c in sys_.system.elements] == ["plant", "es"]
    assert len(sys_.system.connections) == 3
