#!/usr/bin/env bash
# One run of the plant FMU: pitch-roll joints, waves from 30 deg (a display unit of the
# heading), a 10 m ramp; the ramp's pitch and roll and the ends' height difference written
# to a CSV and drawn as a PNG.
#   bash examples/single-run.sh [OUT_DIR]
set -euo pipefail
out=${1:-.}
stop=${STOP:-300}
R=${RAMPSIM:-target/release/rampsim}
"$R" simulate target/fmu/ShipRampShip.fmu --stop-time "$stop" --output-interval 0.1 \
  --start-value jointCase=2 --start-value heading.initial=30deg --start-value cmd.heading=30deg \
  --start-value ramp.initialLength=10 --start-value cmd.rampLength=10 \
  --output ramp.pitch,ramp.roll,attach.dz --output-file "$out/single-run.csv" --quiet
"$R" plot "$out/single-run.csv" --output-file "$out/single-run.png"
echo "wrote $out/single-run.csv and $out/single-run.png"
