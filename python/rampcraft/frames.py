"""Runs and results as pandas DataFrames: `simulate` runs an FMU or a system through
rampsim and returns its results; `read_results` reads a table rampsim wrote (a run's CSV
or a sweep's table). A frame's `attrs["units"]` maps each column to its unit where the
FMU's model description declares one (runs of a single FMU)."""
import os
import pathlib
import subprocess
import tempfile

import pandas as pd

from .sweep import find_rampsim


def read_results(path):
    """A results table as a DataFrame: a run's CSV or Parquet file (`time` first, Strings
    as text) or a sweep's table (`cell`, `configuration`, the swept variables, the
    metrics, `error`)."""
    if str(path).lower().endswith(".parquet"):
        return pd.read_parquet(path)
    # round_trip: the numbers rampsim wrote, bit for bit (pandas' default parser is not).
    df = pd.read_csv(path, keep_default_na=False, na_values=["NaN", "nan"], float_precision="round_trip")
    if "configuration" in df.columns:
        df["configuration"] = df["configuration"].astype(str)
    return df


def _units(fmu):
    """Unit per variable name of an FMU's model description (fmpy reads it)."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    types = {t.name: t.unit for t in md.typeDefinitions if getattr(t, "unit", None)}
    units = {}
    for v in md.modelVariables:
        u = getattr(v, "unit", None) or (types.get(v.declaredType.name) if getattr(v, "declaredType", None) else None)
        if u:
            units[v.name] = u
    return units


def simulate(fmu_or_system, start=None, stop=None, outputs=None, step=None, display_units=False, rampsim=None):
    """Runs an FMU (`.fmu`: `rampsim simulate`) or a system (a TOML, SSP or OSP file:
    `rampsim run`) and returns its results as a DataFrame.

    `start`: start values by name (`INSTANCE.VARIABLE` for a system), numbers or text with
    a unit (`"45deg"`); `stop`: the stop time [s]; `step`: the output interval (an FMU) or
    communication step (a system) [s]; `outputs`: the variables to record;
    `display_units`: Reals in their display units (degrees for angles), the units then
    read from rampsim's header (for systems too). Raises
    RuntimeError with rampsim's message when it refuses a value or the run fails."""
    path = pathlib.Path(fmu_or_system)
    is_fmu = path.suffix.lower() == ".fmu"
    args = [find_rampsim(rampsim), "simulate" if is_fmu else "run", str(path), "--quiet"]
    if stop is not None:
        args += ["--stop-time", repr(float(stop))]
    if step is not None:
        args += ["--output-interval" if is_fmu else "--step-size", repr(float(step))]
    for k, v in (start or {}).items():
        args += ["--start-value", f"{k}={v if isinstance(v, str) else repr(v) if not isinstance(v, bool) else str(v).lower()}"]
    if outputs:
        args += ["--output", ",".join(outputs)]
    if display_units:
        args += ["--display-units"]
    fd, out = tempfile.mkstemp(suffix=".csv", prefix="rampcraft-")
    os.close(fd)
    try:
        r = subprocess.run(args + ["--output-file", out], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(r.stderr.strip())
        df = read_results(out)
    finally:
        os.unlink(out)
    if display_units:
        # "ramp.pitch [deg]": the name, and its unit into attrs.
        units, names = {"time": "s"}, []
        for c in df.columns:
            name, _, unit = c.partition(" [")
            names.append(name)
            if unit.endswith("]"):
                units[name] = unit[:-1]
        df.columns = names
        df.attrs["units"] = units
    elif is_fmu:
        units = _units(path)
        df.attrs["units"] = {c: units[c] for c in df.columns if c in units}
        df.attrs["units"]["time"] = "s"
    else:
        df.attrs["units"] = {"time": "s"}
    return df
