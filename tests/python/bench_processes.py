"""Times rampsim simulate and fmpy's simulate_fmu as a user runs them: whole processes
(interpreter start-up and imports included for fmpy), every output written to a CSV file,
the median of 5 runs each, side by side (used by `cargo xtask bench`).

    python tests/python/bench_processes.py RAMPSIM STEPS FMU [FMU ...]
"""
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUNS = 5
FMPY = """
import sys
from fmpy import simulate_fmu
from fmpy.util import write_csv
r = simulate_fmu(sys.argv[1], fmi_type="CoSimulation", stop_time=float(sys.argv[2]), output_interval=0.1)
if sys.argv[3] != "-":
    write_csv(sys.argv[3], r)
"""


def median_seconds(args):
    times = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    rampsim, steps, fmus = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    stop = steps * 0.1
    with tempfile.TemporaryDirectory() as d:
        for fmu in fmus:
            name = Path(fmu).stem
            out_r, out_f = Path(d) / f"{name}-rampsim.csv", Path(d) / f"{name}-fmpy.csv"
            r = median_seconds([rampsim, "simulate", fmu, "--stop-time", str(stop), "--output-interval", "0.1", "--output-file", str(out_r), "--quiet"])
            f = median_seconds([sys.executable, "-c", FMPY, fmu, str(stop), str(out_f)])
            # fmpy's CSV writing takes most of its time; without it, its run alone.
            g = median_seconds([sys.executable, "-c", FMPY, fmu, str(stop), "-"])
            rows = sum(1 for _ in out_r.open()) - 1
            print(
                f"{name}, {steps} steps, {rows} rows, median of {RUNS} whole processes: rampsim simulate writing its CSV {r:.3f} s; "
                f"fmpy simulate_fmu with write_csv {f:.3f} s ({f / r:.0f}x), without writing {g:.3f} s ({g / r:.0f}x)"
            )
            print(f"PROCESS_{name}={r},{f},{g}")


main()
