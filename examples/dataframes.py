"""Runs from Python as pandas DataFrames: the plant alone at two headings, and the fins in
the loop off and on, compared by the standard deviation of the ends' height difference.

    .venv/bin/python examples/dataframes.py [STOP]
"""
import pathlib
import sys

import rampcraft

ROOT = pathlib.Path(__file__).resolve().parents[1]
stop = float(sys.argv[1]) if len(sys.argv) > 1 else 300.0
plant = ROOT / "target" / "fmu" / "ShipRampShip.fmu"
for heading in ["0deg", "45deg"]:
    df = rampcraft.simulate(plant, stop=stop, start={"heading.initial": heading, "cmd.heading": heading}, outputs=["ramp.pitch"])
    print(f"heading {heading}: ramp pitch std {df['ramp.pitch'].std():.4f} {df.attrs['units']['ramp.pitch']}")
system = ROOT / "examples" / "fins-in-the-loop.toml"
for on in [False, True]:
    df = rampcraft.simulate(system, stop=stop, start={"lqr.enabled": on})
    print(f"fins {'on' if on else 'off'}: attach.dz std {df['plant.attach.dz'].std():.4f} m")
