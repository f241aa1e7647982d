"""`rampcraft.operability`: the operability assessment of a study through `rampsim operability`."""
import json
import pathlib
import subprocess

from .sweep import find_rampsim


def operability(study, output_dir, jobs=None, rampsim=None, quiet=True):
    """Runs the operability assessment of `study` (a study file with an `[tool.operability]`
    table: a scatter diagram or a sea-state table) into the folder `output_dir`, as
    `rampsim operability` does: `cells.csv`, `summary.json`, `report.md` and the figures;
    the cells already in its `cells.csv` are not run again. `jobs`: threads (default: one
    per core). Returns `summary.json` as a dict (per configuration its operability and by
    heading under "configurations"); raises RuntimeError with rampsim's message, which
    names the bad input, when rampsim refuses the study or fails, and KeyboardInterrupt
    when a signal stopped it (the finished cells stay in `cells.csv`)."""
    out = pathlib.Path(output_dir)
    args = [find_rampsim(rampsim), "operability", str(study), "--output-dir", str(out)]
    if jobs is not None:
        args += ["--jobs", str(int(jobs))]
    if quiet:
        args += ["--quiet"]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode == 130:
        raise KeyboardInterrupt(r.stderr.strip())
    if r.returncode != 0:
        raise RuntimeError(r.stderr.strip())
    return json.loads((out / "summary.json").read_text())
