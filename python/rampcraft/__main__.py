"""Command line: python -m rampcraft sweep STUDY.toml --output-file OUT.csv [--scheduler ...], and
python -m rampcraft hydrodb --hull t-craft --output FILE.json (a hydrodynamic database),
python -m rampcraft hydrodb --pair --ramp-length 5 8 12 --output pair.json (the two hulls
together) and python -m rampcraft pair-report pair.json (what their interaction does)."""
import argparse
import sys



def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m rampcraft", description="Run ship-ramp-ship studies on a Dask cluster.")
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("sweep", help="run a study file (as `rampsim sweep` does) on Dask")
    s.add_argument("study")
    s.add_argument("--output-file", required=True)
    s.add_argument("--scheduler", default="local:2", help="local:N (a LocalCluster of N worker processes) or tcp://HOST:PORT")
    s.add_argument("--chunk", type=int, default=0, help="cells per task (default: about four tasks per worker)")
    s.add_argument("--rampsim", default=None, help="the rampsim binary on the workers (default: $RAMPSIM, rampsim on PATH, or this checkout's target/release/rampsim)")
    s.add_argument("--quiet", action="store_true")
    from . import hydrodb

    hydrodb.add_parser(sub)
    from . import pair

    pair.add_report_parser(sub)
    a = p.parse_args(argv)
    if a.cmd == "pair-report":
        try:
            return pair.main_report(a)
        except (ValueError, KeyError, OSError) as e:
            print(f"rampcraft pair-report: error: {e}", file=sys.stderr)
            return 2
    if a.cmd == "hydrodb":
        if not (a.hull or a.mesh or a.refit or a.update_drift or a.pair or (a.length and a.radius)):
            p.error("hydrodb needs --hull, --mesh, --refit, --update-drift, --pair or both --length and --radius")
        if not a.pair and (a.ramp_length or a.resolution_sb or a.resolution_tc):
            p.error("--ramp-length, --resolution-sb and --resolution-tc go with --pair")
        if a.mesh and a.cog is None:
            p.error("--mesh needs the hull's centre of gravity: --cog X Y Z")
        try:
            return hydrodb.main(a)
        except (RuntimeError, ValueError, KeyError, OSError) as e:
            print(f"rampcraft hydrodb: error: {e}", file=sys.stderr)
            return 2
    from .sweep import Stopped, _rows, sweep

    try:
        sweep(a.study, a.output_file, scheduler=a.scheduler, chunk=a.chunk, rampsim=a.rampsim, quiet=a.quiet)
    except (RuntimeError, ValueError, OSError) as e:
        print(f"rampcraft: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as e:
        # Stopped: the sweep cleaned up first. A bare KeyboardInterrupt comes only from a
        # Ctrl-C before the sweep installed its handlers (while the imports ran).
        kept = e.kept if isinstance(e, Stopped) else _rows(a.output_file)
        print(f"rampcraft: stopped; {kept} rows kept in {a.output_file} (run the same command again to resume)", file=sys.stderr)
        return 128 + e.signum if isinstance(e, Stopped) else 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
