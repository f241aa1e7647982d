"""Our FMUs and systems in libcosim (DNV's Open Simulation Platform engine, through
libcosimpy): each FMU loads and runs there, and the plant with extremum seeking, written
from its TOML system file as an SSP archive and as an OSP system structure, gives in
libcosim the trajectories `rampsim run` gives from the same files; so do the plant and the
fin controller stepping at different rates (each instance at a step of its own), and an
OSP VariableGroupConnection read through the simulators' OspModelDescription files."""
import csv
import json
import math
import pathlib
import subprocess

import numpy as np
import pytest
from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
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
    """Steps an execution of STEP and samples (instance, variable) pairs after every step."""
    return libcosim_rows(ex, int(round(seconds / STEP)), names)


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


def multi_rate_system(tmp_path, base, plant_step=None, lqr_step=None):
    """The plant with the fin controller (Jacobi) at a base step of `base`, each instance at
    a step of its own where given, written as TOML and exported to OSP and SSP."""
    text = (ROOT / "harness" / "systems" / "plant-fins.toml").read_text()
    text = text.replace('algorithm = "gauss-seidel"\n', "").replace('order = ["lqr", "plant"]\n', "")
    text = text.replace("../../target/fmu", str(ROOT / "target" / "fmu")).replace("step = 0.1\n", f"step = {base}\n")
    for name, step in [("plant", plant_step), ("lqr", lqr_step)]:
        if step is not None:
            text = text.replace(f'name = "{name}"\n', f'name = "{name}"\nstep = {step}\n')
    d = tmp_path / f"mr-{base}-{plant_step}-{lqr_step}"
    d.mkdir()
    toml = d / "system.toml"
    toml.write_text(text)
    subprocess.run([str(RAMPSIM), "export-osp", str(toml), str(d / "osp")], check=True, capture_output=True)
    subprocess.run([str(RAMPSIM), "export-ssp", str(toml), str(d / "system.ssp")], check=True, capture_output=True)
    return toml, d / "osp" / "OspSystemStructure.xml", d / "system.ssp"


MR_NAMES = [("plant", "ramp.pitch"), ("plant", "attach.dz"), ("lqr", "fin.torque"), ("lqr", "fin.requiredArea")]


def libcosim_rows(ex, steps, names):
    """Takes `steps` steps of an execution and samples (instance, variable) pairs after each."""
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = [(idx[i], variables(ex, idx[i])[v].reference) for i, v in names]
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    rows = []
    for _ in range(steps):
        assert ex.step()
        rows.append([obs.last_real_values(s, [r])[0] for s, r in refs])
    return rows


@pytest.mark.parametrize(
    "base,plant_step,lqr_step,seconds",
    [(0.1, None, 0.5, 300.0), (0.02, 0.1, None, 60.0)],
    ids=["controller at 5x the plant's step", "controller at a fifth of the plant's step"],
)
def test_a_plant_and_controller_at_different_rates_give_libcosim_s_rows(tmp_path, base, plant_step, lqr_step, seconds):
    toml, osp, ssp = multi_rate_system(tmp_path, base, plant_step, lqr_step)
    ours = rampsim_run(toml, tmp_path, seconds, MR_NAMES)
    steps = int(round(seconds / base))
    assert len(ours) == steps
    # rampsim reads the steps back from both files it wrote.
    assert rampsim_run(osp, tmp_path, seconds, MR_NAMES) == ours
    assert rampsim_run(ssp, tmp_path, seconds, MR_NAMES) == ours
    for ex in (CosimExecution.from_osp_config_file(str(osp)), CosimExecution.from_ssp_file(str(ssp))):
        theirs = libcosim_rows(ex, steps, MR_NAMES)
        worst = max(abs(x - y) for ra, rb in zip(ours, theirs) for x, y in zip(ra, rb))
        assert worst < AGREEMENT, f"largest difference {worst:e}"
    # The rates matter: the same system with every instance at the base step runs otherwise.
    single, _, _ = multi_rate_system(tmp_path, base)
    same_rate = rampsim_run(single, tmp_path, seconds, MR_NAMES)
    assert max(abs(x - y) for ra, rb in zip(ours, same_rate) for x, y in zip(ra, rb)) > 1e-6
    # The slow instance's outputs hold between the ends of its steps.
    k = int(round((lqr_step or plant_step) / base))
    col = 2 if lqr_step else 0
    assert all(ours[j][col] == ours[j - 1][col] for j in range(1, steps) if (j + 1) % k != 0)


MEASURED = ["seabase.heave", "seabase.pitch", "seabase.heaveRate", "seabase.pitchRate", "tcraft.heave", "tcraft.pitch",
            "tcraft.heaveRate", "tcraft.pitchRate", "wave.elevation.sb", "wave.elevation.tc"]


def osp_model_description(command_first=False):
    """An OspModelDescription with a group "fins" holding the measured motions and the fin
    command (nested groups, in that order, or the other way round)."""
    measured = "".join(f'<Variable ref="{v}"/>' for v in MEASURED)
    groups = [f'<Generic name="measured">{measured}</Generic>', '<Generic name="command"><Variable ref="fin.torque"/></Generic>']
    if command_first:
        groups.reverse()
    return ('<?xml version="1.0" encoding="utf-8"?>\n'
            '<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">\n'
            f'  <VariableGroups><Generic name="fins">{"".join(groups)}</Generic></VariableGroups>\n</OspModelDescription>\n')


def test_an_osp_variable_group_connection_runs_as_its_variable_connections_in_rampsim_and_libcosim(tmp_path):
    toml, plain, _ = multi_rate_system(tmp_path, 0.1)
    d = plain.parent
    grouped = d / "Grouped.xml"
    text = plain.read_text()
    start, end = text.index("  <Connections>"), text.index("</Connections>") + len("</Connections>")
    grouped.write_text(text[:start] + '  <Connections>\n    <VariableGroupConnection>\n'
                       '      <VariableGroup simulator="lqr" name="fins"/>\n      <VariableGroup simulator="plant" name="fins"/>\n'
                       '    </VariableGroupConnection>\n  </Connections>' + text[end:])
    # libcosim finds <modelName>_OspModelDescription.xml beside the FMU, as rampsim does.
    for model in ["ShipRampShip", "FinLqr"]:
        (d / f"{model}_OspModelDescription.xml").write_text(osp_model_description())
    seconds = 120.0
    ours = rampsim_run(grouped, tmp_path, seconds, MR_NAMES)
    assert ours == rampsim_run(plain, tmp_path, seconds, MR_NAMES)
    theirs = libcosim_rows(CosimExecution.from_osp_config_file(str(grouped)), int(seconds / 0.1), MR_NAMES)
    worst = max(abs(x - y) for ra, rb in zip(ours, theirs) for x, y in zip(ra, rb))
    assert worst < AGREEMENT, f"largest difference {worst:e}"
    # Groups are matched in order: with the controller's nested groups the other way
    # round, the measured motions would meet the fin command; refused with both groups named.
    (d / "FinLqr_OspModelDescription.xml").write_text(osp_model_description(command_first=True))
    r = subprocess.run([str(RAMPSIM), "run", str(grouped), "--stop-time", "1", "--output-file", str(tmp_path / "x.csv")],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "lqr:command and plant:measured do not match: 1 and 10 variables" in r.stderr, r.stderr


SUM_NAMES = [("c", "yc"), ("c", "yd"), ("b", "yc"), ("one", "x")]


def sum_system(d):
    """Three Typed FMUs (outputs are the inputs at the start of the last step) and the FMI
    1.0 integrator (x += u h): c's inputs are the vector sum of a's and b's outputs, the
    integrator's input the sum of c's two outputs, and b.uc its state; written as an OSP
    structure with a VectorSum and a Sum, and as TOML with summed connections. The loop
    runs through the integrator's state, which its input does not change during
    initialization, so the initial values do not depend on how often a master passes
    them around before the first step (libcosim does it once per simulator and function)."""
    for name in ["Typed", "Fmi1Types"]:
        (d / f"{name}.fmu").write_bytes((ROOT / "target" / "test-fmu" / f"{name}.fmu").read_bytes())
    (d / "Typed_OspModelDescription.xml").write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n'
        '<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">\n'
        '  <VariableGroups><Generic name="in"><Variable ref="uc"/><Variable ref="ud"/></Generic>'
        '<Generic name="out"><Variable ref="yc"/><Variable ref="yd"/></Generic></VariableGroups>\n</OspModelDescription>\n')
    sim = lambda n, init="", src="Typed": f'<Simulator name="{n}" source="{src}.fmu">{init}</Simulator>'
    real = lambda v, x: f'<InitialValue variable="{v}"><Real value="{x}"/></InitialValue>'
    osp = d / "OspSystemStructure.xml"
    osp.write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">\n'
        '  <StartTime>0</StartTime><EndTime>2</EndTime><BaseStepSize>0.1</BaseStepSize><Algorithm>fixedStep</Algorithm>\n'
        f'  <Simulators>{sim("a", "<InitialValues>" + real("uc", 1.0) + real("ud", -2.0) + "</InitialValues>")}'
        f'{sim("b", "<InitialValues>" + real("ud", 0.5) + "</InitialValues>")}{sim("c")}{sim("one", src="Fmi1Types")}</Simulators>\n'
        '  <Functions><Sum name="s" inputCount="2"/><VectorSum name="vs" inputCount="2" dimension="2"/></Functions>\n'
        '  <Connections>\n'
        '    <SignalGroupConnection><VariableGroup simulator="a" name="out"/><SignalGroup function="vs" name="in[0]"/></SignalGroupConnection>\n'
        '    <SignalGroupConnection><VariableGroup simulator="b" name="out"/><SignalGroup function="vs" name="in[1]"/></SignalGroupConnection>\n'
        '    <SignalGroupConnection><SignalGroup function="vs" name="out"/><VariableGroup simulator="c" name="in"/></SignalGroupConnection>\n'
        '    <SignalConnection><Variable simulator="c" name="yc"/><Signal function="s" name="in[0]"/></SignalConnection>\n'
        '    <SignalConnection><Variable simulator="c" name="yd"/><Signal function="s" name="in[1]"/></SignalConnection>\n'
        '    <SignalConnection><Signal function="s" name="out"/><Variable simulator="one" name="u"/></SignalConnection>\n'
        '    <VariableConnection><Variable simulator="one" name="x"/><Variable simulator="b" name="uc"/></VariableConnection>\n'
        '  </Connections>\n</OspSystemStructure>\n')
    table = lambda f, t, s: f'  {{ from = "{f}", to = "{t}", sum = "{s}" }},\n'
    toml = d / "sums.toml"
    toml.write_text(
        "connections = [\n" + table("a.yc", "c.uc", "vs") + table("b.yc", "c.uc", "vs") + table("a.yd", "c.ud", "vs")
        + table("b.yd", "c.ud", "vs") + table("c.yc", "one.u", "s") + table("c.yd", "one.u", "s") + '  "one.x -> b.uc",\n]\n\n'
        "[experiment]\nstart = 0.0\nstop = 2.0\nstep = 0.1\n\n"
        '[[instance]]\nname = "a"\nfmu = "Typed.fmu"\nstart = { uc = 1.0, ud = -2.0 }\n\n'
        '[[instance]]\nname = "b"\nfmu = "Typed.fmu"\nstart = { ud = 0.5 }\n\n'
        '[[instance]]\nname = "c"\nfmu = "Typed.fmu"\n\n'
        '[[instance]]\nname = "one"\nfmu = "Fmi1Types.fmu"\n')
    return osp, toml


def test_osp_sum_and_vector_sum_functions_give_libcosim_s_rows(tmp_path):
    osp, toml = sum_system(tmp_path)
    seconds = 2.0
    ours = rampsim_run(osp, tmp_path, seconds, SUM_NAMES)
    assert len(ours) == 20
    # The sums by hand: each Typed output is its input at the start of the step, so after
    # a step c = a + b (element-wise), x grows by h (c.yc + c.yd) and b.yc = x, all of the
    # step's start; a = (1, -2) and b.yd = 0.5 are fixed, and c = (1, -1.5) from the start.
    c, bc, x = (1.0, -1.5), 0.0, 0.0
    for row in ours:
        c, bc, x = (1.0 + bc, -1.5), x, x + 0.1 * (c[0] + c[1])
        assert np.allclose(row, [c[0], c[1], bc, x], rtol=0, atol=1e-12), (row, c, bc, x)
    assert len({r[3] for r in ours}) > 10, "the integrator moves"
    assert rampsim_run(toml, tmp_path, seconds, SUM_NAMES) == ours
    # Written back as OSP (each input's sum a Sum function), the same rows in both tools.
    subprocess.run([str(RAMPSIM), "export-osp", str(osp), str(tmp_path / "back")], check=True, capture_output=True)
    back = tmp_path / "back" / "OspSystemStructure.xml"
    assert "<Sum " in back.read_text()
    assert rampsim_run(back, tmp_path, seconds, SUM_NAMES) == ours
    for path in [osp, back]:
        theirs = libcosim_rows(CosimExecution.from_osp_config_file(str(path)), 20, SUM_NAMES)
        worst = max(abs(x - y) for ra, rb in zip(ours, theirs) for x, y in zip(ra, rb))
        assert worst < AGREEMENT, f"{path.name}: largest difference {worst:e}"
    # SSP has no sum of connections: the export says so instead of writing something else.
    r = subprocess.run([str(RAMPSIM), "export-ssp", str(osp), str(tmp_path / "x.ssp")], capture_output=True, text=True)
    assert r.returncode == 2 and "which SSP 1.0 cannot express" in r.stderr, r.stderr


def test_a_libcosim_scenario_gives_libcosim_s_rows_in_rampsim(tmp_path):
    # libcosim's JSON scenario on the plant and fin controller (Jacobi, one step): a bias
    # on the controller's output from 20 s, an override of the plant's fin torque input
    # from 30 s, a reset of the bias at 40 s, and the scenario's end (every modifier
    # removed) at 50 s.
    toml, osp, _ = multi_rate_system(tmp_path, 0.1)
    scenario = tmp_path / "faults.json"
    scenario.write_text(json.dumps({
        "events": [
            {"time": 20.0, "model": "lqr", "variable": "fin.torque", "action": "bias", "value": 2.0e6},
            {"time": 30.0, "model": "plant", "variable": "fin.torque", "action": "override", "value": -1.0e6},
            {"time": 40.0, "model": "lqr", "variable": "fin.torque", "action": "reset"},
        ],
        "end": 50.0,
    }))
    seconds = 60.0
    names = MR_NAMES
    out = tmp_path / "scenario.csv"
    cols = [f"{i}.{v}" for i, v in names]
    subprocess.run([str(RAMPSIM), "run", str(osp), "--stop-time", str(seconds), "--output", ",".join(cols),
                    "--scenario", str(scenario), "--output-file", str(out), "--quiet"], check=True)
    with open(out) as f:
        ours = [[float(r[c]) for c in cols] for r in list(csv.DictReader(f))[1:]]
    plain = rampsim_run(osp, tmp_path, seconds, names)
    # The events land where they say: nothing changes before 20 s; the bias shows on the
    # controller's column from the step that starts at 20 s until the one at 40 s.
    assert ours[:200] == plain[:200]
    torque = cols.index("lqr.fin.torque")
    assert ours[200][torque] != plain[200][torque]
    ex = CosimExecution.from_osp_config_file(str(osp))
    manipulator = CosimManipulator.create_scenario_manager()
    assert ex.add_manipulator(manipulator)
    assert ex.load_scenario(manipulator, str(scenario))
    theirs = libcosim_rows(ex, int(seconds / 0.1), names)
    worst = max(abs(x - y) for ra, rb in zip(ours, theirs) for x, y in zip(ra, rb))
    scale = max(abs(x) for r in theirs for x in r)
    assert worst <= 1e-9 * scale, f"largest difference {worst:e} (of values up to {scale:e})"
