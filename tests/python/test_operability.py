"""`rampcraft.operability`: a small scatter study through `rampsim operability`, and a study
without an [tool.operability] table refused with rampsim's message."""
import pytest

import rampcraft

SCATTER = "sea_state,wave.Hs,wave.Tp,wave.amplitude,probability\n3,1.0,7.0,0.5,0.6\n5,3.0,9.0,1.5,0.4\n"

OPERABILITY = """[tool.operability]
scatter = "scatter.csv"
metric = "usable"
criteria = ["ok_pitch"]
criteria_names = ["ramp pitch"]
usable_not_run = 0.0
unusable_not_run = 0.0
gamma = 3.3
screen = { usable_above = 0.99, unusable_below = 0.01, sample_every = 2, tolerance = 0.05, budget = 100 }
"""


def write_study(tmp_path, root, operability):
    (tmp_path / "scatter.csv").write_text(SCATTER)
    system = root / "harness" / "systems" / "plant.toml"
    metric = """[[metric]]
name = "{name}"
kind = "within"
settle = 10.0
limits = [{{ variable = "plant.ramp.pitch", max_abs = 0.05 }}]
"""
    study = f"""[[configuration]]
name = "none"
system = "{system}"
start = {{ "plant.wave.model" = 3, "plant.wave.gamma" = 3.3, "plant.wave.components" = 16, "plant.ramp.initialLength" = 10.0, "plant.cmd.rampLength" = 10.0 }}

[experiment]
stop = 60.0

[[sweep]]
variables = ["plant.wave.Hs", "plant.wave.Tp", "plant.wave.amplitude"]
table = "scatter.csv"

[[sweep]]
variables = ["plant.heading.initial", "plant.cmd.heading"]
linspace = [0.0, 90.0, 2]
unit = "deg"

[[sweep]]
variables = ["plant.wave.seed"]
seeds = 2

{metric.format(name="usable")}
{metric.format(name="ok_pitch")}
{operability}"""
    path = tmp_path / "study.toml"
    path.write_text(study)
    return path


def test_a_scatter_study_returns_its_summary(tmp_path, root, fmu_dir):
    study = write_study(tmp_path, root, OPERABILITY)
    out = tmp_path / "out"
    summary = rampcraft.operability(study, out, jobs=2)
    none = summary["configurations"]["none"]
    assert 0.0 <= none["operability"] <= 1.0
    assert [h["heading_deg"] for h in none["by_heading"]] == [0.0, 90.0]
    # Every second cell of the diagram's four is sampled: two cells, two seeds each.
    assert summary["screen"]["cells"] == 4
    assert summary["screen"]["time_domain_runs"] >= 4
    assert (out / "report.md").read_text().count("`rampsim operability`") == 1
    assert (out / "diagram.csv").read_text().count("\n") == 5
    # Run again: the same result, from the cells already in cells.csv.
    assert rampcraft.operability(study, out)["configurations"]["none"] == none


def test_a_study_without_an_operability_table_is_refused(tmp_path, root, fmu_dir):
    study = write_study(tmp_path, root, "")
    with pytest.raises(RuntimeError, match=r"no \[tool\.operability\] table"):
        rampcraft.operability(study, tmp_path / "out")
