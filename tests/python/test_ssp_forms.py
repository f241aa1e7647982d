"""System files in the forms other tools' users write them, run by rampsim as their
standard reads them and compared with libcosim:

- an SSP system as OMSimulator's users write it (one parameter mapped to several
  targets, connections written from input to output, a parameter bound twice, names
  that match nothing, an empty element name) gives the rows libcosim gives for the
  same system written plainly, and the values the standard prescribes;
- a system whose start values carry units ("60deg") exports to SSP and OSP files that
  libcosim runs with rampsim's rows (the values written as Real, in the variable's own
  unit)."""
import pathlib
import re
import shutil
import subprocess
import zipfile

from libcosimpy.CosimExecution import CosimExecution

from test_libcosim import AGREEMENT, NAMES, RAMPSIM, ROOT, SYSTEM, libcosim_run, rampsim_run

GAIN = ROOT / "target" / "test-fmu" / "Modelica_Blocks_Math_Gain.fmu"

HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"
  xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" name="gains" version="1.0">
  <ssd:System name="gains">
"""
TAIL = """  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform">
      <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.1"/></osp:Algorithm>
    </ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"""


def params(values):
    rows = "".join(f'<ssv:Parameter name="{n}"><ssv:Real value="{v}"/></ssv:Parameter>' for n, v in values)
    return f'<ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>{rows}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>'


def gain(name, bindings=""):
    connectors = ('<ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>'
                  '<ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>'
                  '<ssd:Connector name="k" kind="parameter"><ssc:Real/></ssd:Connector></ssd:Connectors>')
    return f'<ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="resources/Gain.fmu">{connectors}{bindings}</ssd:Component>\n'


# A.u = 1.5; A.k = B.k = 2.5 (one parameter of the system, mapped to both); C.k = 3
# (bound twice: the later binding counts); A.y -> B.u -> C.u. The values the standard
# prescribes: A.y = 3.75, B.y = 9.375, C.y = 28.125.
OMSIMULATOR_FORM = HEAD + (
    # The system's parameter set, mapped to two targets; "unused" matches nothing.
    f'<ssd:ParameterBindings>{params([("gain", 2.5), ("unused", 9)])}'
    '<ssd:ParameterMapping><ssm:ParameterMapping version="1.0">'
    '<ssm:MappingEntry source="gain" target="A.k"/><ssm:MappingEntry source="gain" target="B.k"/>'
    '</ssm:ParameterMapping></ssd:ParameterMapping></ssd:ParameterBinding></ssd:ParameterBindings>\n'
    '<ssd:Elements>\n'
    + gain("A", f'<ssd:ParameterBindings>{params([("u", 1.5)])}</ssd:ParameterBinding></ssd:ParameterBindings>')
    + gain("B")
    + gain("C", f'<ssd:ParameterBindings>{params([("k", 5)])}</ssd:ParameterBinding>'
                f'{params([("k", 3), ("noSuchVariable", 1)])}</ssd:ParameterBinding></ssd:ParameterBindings>')
    + '</ssd:Elements>\n<ssd:Connections>\n'
    # Written from the input to the output, as the schema allows.
    '<ssd:Connection startElement="B" startConnector="u" endElement="A" endConnector="y"/>\n'
    '<ssd:Connection startElement="C" startConnector="u" endElement="B" endConnector="y"/>\n'
    '</ssd:Connections>\n'
) + TAIL

PLAIN_FORM = HEAD + (
    '<ssd:Elements>\n'
    + gain("A", f'<ssd:ParameterBindings>{params([("u", 1.5), ("k", 2.5)])}</ssd:ParameterBinding></ssd:ParameterBindings>')
    + gain("B", f'<ssd:ParameterBindings>{params([("k", 2.5)])}</ssd:ParameterBinding></ssd:ParameterBindings>')
    + gain("C", f'<ssd:ParameterBindings>{params([("k", 3)])}</ssd:ParameterBinding></ssd:ParameterBindings>')
    + '</ssd:Elements>\n<ssd:Connections>\n'
    '<ssd:Connection startElement="A" startConnector="y" endElement="B" endConnector="u"/>\n'
    '<ssd:Connection startElement="B" startConnector="y" endElement="C" endConnector="u"/>\n'
    '</ssd:Connections>\n'
) + TAIL


def archive(path, ssd):
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", ssd)
        z.write(GAIN, "resources/Gain.fmu")
    return path


GAINS = [("A", "y"), ("B", "y"), ("C", "y")]


def test_an_ssp_as_omsimulator_users_write_it_runs_as_the_standard_reads_it(tmp_path):
    ours_file = archive(tmp_path / "omsimulator-form.ssp", OMSIMULATOR_FORM)
    plain = archive(tmp_path / "plain.ssp", PLAIN_FORM)
    r = subprocess.run([str(RAMPSIM), "run", str(ours_file), "--output", "A.y,B.y,C.y", "--output-file", str(tmp_path / "o.csv")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # What the standard allows but a user may not mean is said, each once, and ignored.
    warnings = [line for line in r.stderr.splitlines() if "warning" in line]
    assert len(warnings) == 3, r.stderr
    # Named by the archive the user gave, not the folder it was unpacked into.
    assert all("rampsim-fmu-" not in w for w in warnings), r.stderr
    assert any('"k" again' in w and "later value counts" in w for w in warnings), r.stderr
    assert any('"unused"' in w and "ignored" in w for w in warnings), r.stderr
    assert any('"noSuchVariable"' in w and "ignored" in w for w in warnings), r.stderr
    ours = rampsim_run(ours_file, tmp_path, 1.0, GAINS)
    # The values SSP prescribes: A.y = 2.5 * 1.5, B.y = 2.5 A.y and C.y = 3 B.y.
    # Initialization passes the values along, so every row holds them.
    assert all(row == [3.75, 9.375, 28.125] for row in ours), ours
    # libcosim runs the plain form of the same system: the same rows.
    theirs = libcosim_run(CosimExecution.from_ssp_file(str(plain)), 1.0, GAINS)
    assert len(ours) == len(theirs) == 10
    assert max(abs(a - b) for ra, rb in zip(ours, theirs) for a, b in zip(ra, rb)) < AGREEMENT, (ours, theirs)


def test_start_values_with_units_export_to_files_libcosim_runs_alike(tmp_path):
    # plant-es.toml with its headings in degrees, as a user writes them.
    text = SYSTEM.read_text().replace('"heading.initial" = 1.0471975511965976', '"heading.initial" = "60deg"')
    text = text.replace('"cmd.heading" = 1.0471975511965976', '"cmd.heading" = "60 deg"')
    assert text.count("deg\"") == 2
    text = text.replace("../../target/fmu/", str(ROOT / "target" / "fmu") + "/")
    toml = tmp_path / "plant-es-units.toml"
    toml.write_text(text)
    ssp, osp = tmp_path / "deg.ssp", tmp_path / "osp"
    for cmd, out in [("export-ssp", ssp), ("export-osp", osp)]:
        r = subprocess.run([str(RAMPSIM), cmd, str(toml), str(out)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    ssd = zipfile.ZipFile(ssp).read("SystemStructure.ssd").decode()
    assert re.search(r'name="heading.initial"><ssv:Real value="1.047197551196597\d*"/>', ssd), ssd
    assert "deg\"" not in ssd and "String" not in ssd
    assert "deg\"" not in (osp / "OspSystemStructure.xml").read_text()
    seconds = 600.0
    want = rampsim_run(toml, tmp_path, seconds, NAMES)
    # The same heading as the radian file gives.
    assert want == rampsim_run(SYSTEM, tmp_path, seconds, NAMES)
    for theirs in [libcosim_run(CosimExecution.from_ssp_file(str(ssp)), seconds, NAMES),
                   libcosim_run(CosimExecution.from_osp_config_file(str(osp / "OspSystemStructure.xml")), seconds, NAMES)]:
        assert len(theirs) == len(want)
        assert max(abs(a - b) for ra, rb in zip(want, theirs) for a, b in zip(ra, rb)) < AGREEMENT
