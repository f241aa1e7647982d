"""Every FMU also as FMI 3.0 Co-Simulation (target/fmu/3.0), checked by fmpy: the archives
validate, describe the same variables as the FMI 2.0 ones, give the same outputs bit for bit
in fmpy and in rampsim, and refuse what the FMI 2.0 archives refuse, in FMI 3.0's names."""
import pathlib
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
TWO, THREE = ROOT / "target" / "fmu", ROOT / "target" / "fmu" / "3.0"
RAMPSIM = ROOT / "target" / "release" / "rampsim"
IDS = ["ShipRampShip", "ExtremumSeeking", "FinLqr"]


@pytest.mark.parametrize("fmu_id", IDS)
def test_every_fmu_comes_as_fmi3_and_validates(fmu_id):
    path = THREE / f"{fmu_id}.fmu"
    assert path.exists(), "cargo xtask fmus packages target/fmu/3.0"
    assert validate_fmu(str(path)) == []
    assert read_model_description(str(path)).fmiVersion == "3.0"


def described(path):
    md = read_model_description(str(path))
    types = {"Real": "Float64", "Integer": "Int32"}
    rows = {}
    for v in md.modelVariables:
        start = v.start if v.type == "String" or v.start is None else float(v.start if v.type != "Boolean" else v.start in ("true", True))
        rows[v.name] = (v.valueReference, types.get(v.type, v.type), v.causality, v.variability, v.initial, start, v.unit, v.min, v.max)
    outputs = [u.variable.name for u in md.outputs]
    return md, rows, outputs


@pytest.mark.parametrize("fmu_id", IDS)
def test_both_versions_describe_the_same_variables(fmu_id):
    md2, two, out2 = described(TWO / f"{fmu_id}.fmu")
    md3, three, out3 = described(THREE / f"{fmu_id}.fmu")
    # FMI 3.0 has the independent variable FMI 2.0 leaves out; everything else is the table's.
    independent = [n for n, r in three.items() if r[2] == "independent"]
    assert independent == ["time"]
    del three["time"]
    assert three == two
    assert out3 == out2 and out2
    assert md3.guid == md2.guid, "the instantiation token is the FMI 2.0 GUID"
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier == fmu_id


class Slave:
    """One FMU of either version through fmpy's own classes, started with `starts`."""

    def __init__(self, path, name, starts=(), log=None):
        self.md = md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.two = md.fmiVersion == "2.0"
        cls = FMU2Slave if self.two else FMU3Slave
        self.fmu = cls(guid=md.guid, unzipDirectory=self.dir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        if self.two:
            self.fmu.instantiate()
        else:
            self.fmu.instantiate(logMessage=log)
        self.var = {v.name: v for v in md.modelVariables}
        for k, x in dict(starts).items():
            self.set([k], [x])
        if self.two:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def _calls(self, name):
        t = self.var[name].type
        if self.two:
            return {"Real": (self.fmu.getReal, self.fmu.setReal), "Integer": (self.fmu.getInteger, self.fmu.setInteger),
                    "Boolean": (self.fmu.getBoolean, self.fmu.setBoolean)}[t]
        return {"Float64": (self.fmu.getFloat64, self.fmu.setFloat64), "Int32": (self.fmu.getInt32, self.fmu.setInt32),
                "Boolean": (self.fmu.getBoolean, self.fmu.setBoolean)}[t]

    def get(self, names):
        return [self._calls(n)[0]([self.var[n].valueReference])[0] for n in names]

    def set(self, names, values):
        for n, x in zip(names, values):
            self._calls(n)[1]([self.var[n].valueReference], [x])

    def step(self, t, h):
        if self.two:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        else:
            event, terminate, early, last = self.fmu.doStep(t, h)
            assert not event and not early and not terminate and abs(last - (t + h)) < 1e-9

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


SEAS = {"regular": 1, "Saelid": 2, "JONSWAP": 3}


@pytest.mark.parametrize("sea", list(SEAS))
@pytest.mark.parametrize("joints", [1, 2, 3])
def test_the_plant_gives_the_same_outputs_in_both_versions(joints, sea):
    starts = {"jointCase": joints, "wave.model": SEAS[sea], "heading.initial": 0.5, "cmd.heading": 0.5}
    runs = [simulate_fmu(str(d / "ShipRampShip.fmu"), stop_time=120.0, output_interval=0.1, start_values=starts) for d in (TWO, THREE)]
    assert runs[0].dtype.names == runs[1].dtype.names
    for k in runs[0].dtype.names:
        assert np.array_equal(runs[0][k], runs[1][k]), k
    assert np.std(runs[0]["ramp.pitch"]) > 1e-4, "the run does not move: the comparison could not fail"


def static_map(path):
    # The ES FMU alone on a static map with its minimum at (8 m, 0.8 rad), stepped by hand.
    es = Slave(path, "es")
    rows = []
    for k in range(3000):
        p1, p2 = es.get(["p1", "p2"])
        es.set(["y"], [(p1 - 8.0) ** 2 + 4.0 * (p2 - 0.8) ** 2])
        es.step(0.1 * k, 0.1)
        rows.append(es.get(["p1", "p2", "cost"]))
    es.close()
    return np.array(rows)


def test_extremum_seeking_on_its_static_map_is_the_same_in_both_versions():
    a, b = static_map(TWO / "ExtremumSeeking.fmu"), static_map(THREE / "ExtremumSeeking.fmu")
    assert np.array_equal(a, b)
    assert abs(a[-1, 0] - a[0, 0]) > 0.1, "the seeker does not move: the comparison could not fail"


FIN_INPUTS = ["seabase.heave", "seabase.pitch", "seabase.heaveRate", "seabase.pitchRate", "tcraft.heave", "tcraft.pitch",
              "tcraft.heaveRate", "tcraft.pitchRate", "wave.elevation.sb", "wave.elevation.tc"]


def fins_on_the_plant(folder):
    # The fin LQR on the plant in the Saelid sea (harness/systems/plant-fins.toml's system),
    # coupled by hand, Gauss-Seidel with the controller first.
    plant = Slave(folder / "ShipRampShip.fmu", "plant", {"wave.model": 2, "wave.seed": 1, "ramp.initialLength": 10.0,
                                                         "cmd.rampLength": 10.0})
    lqr = Slave(folder / "FinLqr.fmu", "lqr", {"ramp.length": 10.0})
    rows = []
    for k in range(1200):
        t = 0.1 * k
        lqr.set(FIN_INPUTS, plant.get(FIN_INPUTS))
        lqr.step(t, 0.1)
        plant.set(["fin.torque"], lqr.get(["fin.torque"]))
        plant.step(t, 0.1)
        rows.append(plant.get(["attach.dz", "ramp.pitch", "fin.appliedTorque"]))
    plant.close()
    lqr.close()
    return np.array(rows)


def test_the_fin_lqr_on_the_plant_is_the_same_in_both_versions():
    a, b = fins_on_the_plant(TWO), fins_on_the_plant(THREE)
    assert np.array_equal(a, b)
    assert np.max(np.abs(a[:, 2])) > 1e3, "the fins do nothing: the comparison could not fail"


@pytest.mark.parametrize("system,stop", [("plant-fins.toml", "300"), ("plant-es.toml", "600")])
def test_rampsim_runs_both_versions_to_the_same_bytes(tmp_path, system, stop):
    text = (ROOT / "harness" / "systems" / system).read_text()
    three = text.replace("../../target/fmu/", str(THREE) + "/")
    assert three != text
    src = tmp_path / "three.toml"
    src.write_text(three)
    outs = []
    for i, path in enumerate([ROOT / "harness" / "systems" / system, src]):
        out = tmp_path / f"{i}.csv"
        r = subprocess.run([RAMPSIM, "run", path, "--stop-time", stop, "--output-file", out, "--quiet"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]
    assert len(outs[0].splitlines()) > 100


def test_rampsim_reads_and_writes_display_units_of_both_versions_alike(tmp_path):
    # Start values in degrees and results written in display units: the FMI 3.0 archive's
    # <DisplayUnit>s are read as the FMI 2.0 archive's are.
    outs = []
    for d in (TWO, THREE):
        out = tmp_path / f"{d.name}.csv"
        r = subprocess.run([RAMPSIM, "simulate", d / "ShipRampShip.fmu", "--stop-time", "20", "--start-value", "cmd.heading=30deg",
                            "--start-value", "heading.initial=30deg", "--display-units", "--output-file", out, "--quiet"],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        outs.append(out.read_text())
    assert outs[0] == outs[1]
    assert "ramp.pitch [deg]" in outs[1].splitlines()[0]


def test_fmi3_refuses_what_fmi2_refuses_in_its_own_names():
    lines = []

    def log(env, status, category, message):
        lines.append(message.decode())

    plant = Slave(THREE / "ShipRampShip.fmu", "plant", log=log)
    vr = plant.var["wave.amplitude"].valueReference
    with pytest.raises(Exception):
        plant.fmu.setFloat64([vr], [float("nan")])
    assert any("fmi3SetFloat64" in m and "wave.amplitude" in m and "not finite" in m for m in lines), lines
    plant.fmu.reset()
    lines.clear()
    with pytest.raises(Exception):
        plant.fmu.setFloat64([plant.var["wave.Hs"].valueReference], [100.0])
    assert any("wave.Hs" in m for m in lines), lines
    plant.fmu.reset()
    lines.clear()
    plant.fmu.enterInitializationMode(startTime=0.0)
    plant.fmu.exitInitializationMode()
    with pytest.raises(Exception):
        plant.fmu.getFloat64([plant.var["jointCase"].valueReference])
    assert any("fmi3GetFloat64" in m and "jointCase" in m and "Int32" in m for m in lines), lines
    plant.fmu.freeInstance()
    shutil.rmtree(plant.dir, ignore_errors=True)


def test_start_values_are_read_before_initialization_and_an_error_is_rolled_back():
    md = read_model_description(str(THREE / "ShipRampShip.fmu"))
    d = extract(str(THREE / "ShipRampShip.fmu"))
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="ShipRampShip", instanceName="p")
    fmu.instantiate()
    var = {v.name: v for v in md.modelVariables}
    # Instantiated: the start values of the description (FMI 3.0 allows this get).
    assert fmu.getFloat64([var["wave.Hs"].valueReference, var["time"].valueReference]) == [float(var["wave.Hs"].start), 0.0]
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 0.1)
    saved = fmu.getFMUState()
    with pytest.raises(Exception):
        fmu.setFloat64([var["wave.amplitude"].valueReference], [float("inf")])
    # After the error: a value may be read for debugging, and the saved state restores the run.
    fmu.getFloat64([var["ramp.pitch"].valueReference])
    fmu.setFMUState(saved)
    assert fmu.doStep(0.1, 0.1)[3] == pytest.approx(0.2)
    fmu.freeFMUState(saved)
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(d, ignore_errors=True)


def test_an_fmi3_state_is_saved_serialized_and_refused_when_damaged():
    lines = []
    plant = Slave(THREE / "ShipRampShip.fmu", "plant", {"jointCase": 2}, log=lambda e, s, c, m: lines.append(m.decode()))
    for k in range(50):
        plant.step(0.1 * k, 0.1)
    state = plant.fmu.getFMUState()
    blob = plant.fmu.serializeFMUState(state)
    for k in range(50, 80):
        plant.step(0.1 * k, 0.1)
    a = plant.get(["ramp.pitch", "tcraft.heave"])
    plant.fmu.setFMUState(plant.fmu.deserializeFMUState(blob))
    for k in range(50, 80):
        plant.step(0.1 * k, 0.1)
    assert plant.get(["ramp.pitch", "tcraft.heave"]) == a
    damaged = bytearray(blob)
    damaged[len(damaged) // 2] ^= 1
    with pytest.raises(Exception):
        plant.fmu.deserializeFMUState(bytes(damaged))
    assert any("fmi3DeserializeFMUState" in m for m in lines), lines
    plant.fmu.freeInstance()
    shutil.rmtree(plant.dir, ignore_errors=True)


def test_both_archives_hold_the_same_binary():
    # One binary, two descriptions: the FMI 3.0 archive holds the same shared library.
    for fmu_id in IDS:
        two = zipfile.ZipFile(TWO / f"{fmu_id}.fmu").read(f"binaries/linux64/{fmu_id}.so")
        three = zipfile.ZipFile(THREE / f"{fmu_id}.fmu").read(f"binaries/x86_64-linux/{fmu_id}.so")
        assert two == three



def test_fmi3_aliases_are_named_set_and_recorded_as_fmpy_does(tmp_path):
    # The C test FMU declares <Alias> elements: gain.u of the input u (y = k u) and tag of
    # the String parameter label. (An output's alias is left out: fmpy's validator then
    # misses it in InitialUnknowns, which list it by its value reference.)
    fmu = ROOT / "target" / "test-fmu" / "Fmi3Types.fmu"
    theirs = simulate_fmu(str(fmu), output=["y", "u", "gain.u", "x"], start_values={"gain.u": 1.5}, stop_time=0.3, output_interval=0.1)
    out = tmp_path / "alias.csv"
    subprocess.run([str(RAMPSIM), "simulate", str(fmu), "--start-value", "gain.u=1.5", "--output", "y,u,gain.u,x,tag",
                    "--stop-time", "0.3", "--output-file", str(out), "--quiet"], check=True)
    ours = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert len(ours) == len(theirs) == 4
    # The alias is the variable: set through its alias, the same values under both names.
    assert list(ours["gainu"]) == list(ours["u"]) == list(theirs["gain.u"]) == list(theirs["u"]) == [1.5] * 4
    assert list(ours["y"]) == list(theirs["y"]) == [3.0] * 4
    assert np.allclose(ours["x"], theirs["x"], rtol=0, atol=1e-12)
    assert {str(t).strip('"') for t in ours["tag"]} == {"fmi3"}


def test_fmi2_aliases_by_value_reference_are_named_set_and_recorded_as_fmpy_does(tmp_path):
    # FMI 2.0 writes an alias as a second ScalarVariable of the same value reference:
    # the Trivial test FMU (y = u) with gain.u and gain.y added that way.
    src = ROOT / "target" / "test-fmu" / "Trivial.fmu"
    fmu = tmp_path / "Aliased.fmu"
    aliases = ('<ScalarVariable name="gain.u" valueReference="0" causality="input" variability="continuous"><Real start="0.0"/></ScalarVariable>\n'
               '<ScalarVariable name="gain.y" valueReference="3" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>\n'
               "</ModelVariables>")
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(fmu, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.decode().replace("</ModelVariables>", aliases, 1).encode()
            zout.writestr(item, data)
    theirs = simulate_fmu(str(fmu), output=["y", "gain.y"], start_values={"gain.u": 2.5}, stop_time=0.3, output_interval=0.1)
    out = tmp_path / "alias2.csv"
    subprocess.run([str(RAMPSIM), "simulate", str(fmu), "--start-value", "gain.u=2.5", "--output", "y,gain.y",
                    "--stop-time", "0.3", "--output-file", str(out), "--quiet"], check=True)
    ours = np.genfromtxt(out, delimiter=",", names=True)
    assert list(ours["gainy"]) == list(ours["y"]) == list(theirs["gain.y"]) == list(theirs["y"]) == [2.5] * len(theirs)
