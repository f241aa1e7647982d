#!/usr/bin/env bash
# The heading study of pr-roll-in-degrees.toml on a local Dask cluster of two worker
# processes, then the same with rampsim sweep: the two tables are the same bytes.
#   bash examples/dask-sweep.sh [OUT_DIR]
set -euo pipefail
out=${1:-.}
PY=${PYTHON:-.venv/bin/python}
R=${RAMPSIM:-target/release/rampsim}
"$PY" -m rampcraft sweep examples/pr-roll-in-degrees.toml --output-file "$out/dask.csv" --scheduler local:2 --rampsim "$R" --quiet
"$R" sweep examples/pr-roll-in-degrees.toml --output-file "$out/local.csv" --quiet
cmp "$out/dask.csv" "$out/local.csv" && echo "the Dask table equals rampsim sweep's ($out/dask.csv)"
