"""`rampcraft.test`: a bench (`rampsim test BENCH.toml`) run from Python, its table as a DataFrame."""
import pathlib
import subprocess
import tempfile

import pandas as pd

from .sweep import find_rampsim


def test(bench, jobs=None, junit=None, plots=None, rampsim=None):
    """Runs every case of the bench file `bench` against its criteria, as `rampsim test`
    does, and returns the table as a DataFrame: one row per case and criterion with
    `case`, `criterion`, `measured`, `limit`, `result` ("pass", "fail", or "error" for a
    case whose run failed, with its text in `error`) and a boolean `passed`. `junit` and
    `plots` write the JUnit XML file and the failing criteria's plots as the command's
    options do. A failing criterion is a row, not an exception; a bench that cannot be
    read raises RuntimeError with rampsim's message, which names the bad key or file."""
    with tempfile.TemporaryDirectory() as d:
        table = pathlib.Path(d) / "table.csv"
        args = [find_rampsim(rampsim), "test", str(bench), "--output-file", str(table), "--quiet"]
        if jobs is not None:
            args += ["--jobs", str(int(jobs))]
        if junit is not None:
            args += ["--junit", str(junit)]
        if plots is not None:
            args += ["--plots", str(plots)]
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode == 130:
            raise KeyboardInterrupt(r.stderr.strip())
        if r.returncode not in (0, 1) or not table.exists():
            raise RuntimeError(r.stderr.strip() or f"rampsim test exited with {r.returncode}")
        frame = pd.read_csv(table, keep_default_na=False, na_values={"measured": [""]})
    frame["passed"] = frame["result"] == "pass"
    return frame
