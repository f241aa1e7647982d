"""Times fmpy's simulate_fmu on the trivial test FMU and, if given, the ExtremumSeeking
FMU, each recording all its outputs (used by `cargo xtask bench`)."""
import sys
import time

from fmpy import simulate_fmu

fmu, steps = sys.argv[1], int(sys.argv[2])
t0 = time.perf_counter()
simulate_fmu(fmu, fmi_type="CoSimulation", stop_time=steps * 0.1, output_interval=0.1)
dt = time.perf_counter() - t0
print(f"fmpy simulate_fmu, {steps} steps: {dt:.3f} s ({dt / steps * 1e6:.2f} us per step)")
print(f"FMPY_SECONDS={dt}")

if len(sys.argv) > 3:
    t0 = time.perf_counter()
    simulate_fmu(sys.argv[3], fmi_type="CoSimulation", stop_time=steps * 0.1, output_interval=0.1)
    dt = time.perf_counter() - t0
    print(f"fmpy simulate_fmu, ExtremumSeeking, {steps} steps: {dt:.3f} s ({dt / steps * 1e6:.2f} us per step)")
    print(f"FMPY_ES_SECONDS={dt}")
