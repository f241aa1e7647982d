"""Times Model Exchange as a user runs it: rampsim simulate and fmpy's simulate_fmu (both
with CVODE) on the ME test FMUs, whole processes writing their CSV, the median of 5 runs
each (used by `cargo xtask bench`).

    python tests/python/bench_me.py RAMPSIM TEST_FMU_DIR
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
stop, interval = float(sys.argv[2]), float(sys.argv[3])
starts = dict(kv.split("=") for kv in sys.argv[5:])
r = simulate_fmu(sys.argv[1], fmi_type="ModelExchange", stop_time=stop, output_interval=interval,
                 start_values={k: float(v) for k, v in starts.items()})
write_csv(sys.argv[4], r)
"""
# (FMU, stop time, output interval, start values)
CASES = [
    ("MeBall", 3.0, 0.001, []),
    ("MeVanDerPol", 20.0, 0.01, []),
    ("MeVanDerPol", 3000.0, 1.0, ["mu=1000"]),
    ("MeStair", 1000.0, 0.5, []),
]


def median_seconds(args):
    times = []
    for _ in range(RUNS):
        t0 = time.perf_counter()
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    rampsim, fmus = sys.argv[1], Path(sys.argv[2])
    with tempfile.TemporaryDirectory() as d:
        for name, stop, interval, starts in CASES:
            fmu = str(fmus / f"{name}.fmu")
            out_r, out_f = Path(d) / "rampsim.csv", Path(d) / "fmpy.csv"
            starts_r = [a for s in starts for a in ("--start-value", s)]
            r = median_seconds([rampsim, "simulate", fmu, "--interface", "me", "--stop-time", str(stop),
                                "--output-interval", str(interval), "--output-file", str(out_r), "--quiet", *starts_r])
            f = median_seconds([sys.executable, "-c", FMPY, fmu, str(stop), str(interval), str(out_f), *starts])
            rows = sum(1 for _ in out_r.open()) - 1
            label = name + (f" ({', '.join(starts)})" if starts else "")
            print(f"Model Exchange, {label}, {rows} rows, median of {RUNS} whole processes: rampsim simulate {r:.3f} s; "
                  f"fmpy simulate_fmu with write_csv {f:.3f} s ({f / r:.0f}x)")


main()
