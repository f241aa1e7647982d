"""The Dask engine for studies (see the package's docstring)."""
import fcntl
import hashlib
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import zipfile

from distributed import Client, LocalCluster, as_completed


def find_rampsim(explicit=None):
    """The rampsim binary: given, $RAMPSIM, on PATH, or this checkout's release build."""
    for c in [explicit, os.environ.get("RAMPSIM"), shutil.which("rampsim"), pathlib.Path(__file__).resolve().parents[2] / "target" / "release" / "rampsim"]:
        if c and pathlib.Path(c).is_file():
            return str(pathlib.Path(c).resolve())
    raise RuntimeError("no rampsim binary: build it (cargo build --release -p rampsim), put it on PATH or pass --rampsim")


def _interval():
    """Seconds between progress lines off a terminal: 10, or $RAMPCRAFT_PROGRESS_SECONDS."""
    try:
        v = float(os.environ.get("RAMPCRAFT_PROGRESS_SECONDS", "10"))
        return v if v >= 0 else 10.0
    except ValueError:
        return 10.0


def _sig(x):
    """About three significant figures, as rampsim's progress lines write them."""
    if x >= 100:
        return f"{x:.0f}"
    s = f"{x:.3g}"
    return s


def progress_line(done, total, elapsed):
    """A progress line: the count, the time, the rate and the time left, estimated from
    finished cells only ("unknown" until one finishes, rather than a guess that grows)."""
    if done == 0:
        return f"rampcraft: 0/{total} cells, {_sig(elapsed)} s, time left unknown (none finished yet)"
    rate = done / elapsed if elapsed > 0 else float("inf")
    left = elapsed / done * (total - done)
    return f"rampcraft: {done}/{total} cells, {_sig(elapsed)} s, {_sig(rate)} cells/s, about {_sig(left)} s left"


class _Progress:
    """A line that rewrites itself on a terminal; off one (a log file), a line every
    interval and nothing in between."""

    def __init__(self, total, quiet):
        self.total, self.quiet, self.t0 = total, quiet, time.monotonic()
        self.tty = sys.stderr.isatty()
        self.every, self.last = _interval(), None

    def update(self, done):
        if self.quiet:
            return
        now = time.monotonic()
        line = progress_line(done, self.total, now - self.t0)
        if self.tty:
            print("\r" + line, end="", file=sys.stderr, flush=True)
        elif now - (self.last if self.last is not None else self.t0) >= self.every:
            self.last = now
            print(line, file=sys.stderr, flush=True)

    def close(self, done, workers, out):
        if self.quiet:
            return
        if self.tty:
            print(file=sys.stderr)
        el = time.monotonic() - self.t0
        print(f"rampcraft: {done} of {self.total} cells in {_sig(el)} s on {workers} workers; results in {out}", file=sys.stderr, flush=True)


def _run(args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, args))}: {r.stderr.strip()}")
    return r.stdout


def run_chunk(bundle, digest, cells, rampsim):
    """On a worker: unpack the bundle once (into a cache named by its hash) and run the
    cells with rampsim; returns [(cell, row)]."""
    cache = pathlib.Path(tempfile.gettempdir()) / "rampcraft-cache" / digest
    if not (cache / "study.toml").is_file():
        tmp = pathlib.Path(tempfile.mkdtemp(prefix=f"rampcraft-{digest}-"))
        with zipfile.ZipFile(__import__("io").BytesIO(bundle)) as z:
            for name in z.namelist():
                if name.startswith("/") or ".." in pathlib.PurePosixPath(name).parts:
                    raise RuntimeError(f"bundle entry {name!r} points outside it")
            z.extractall(tmp)
        cache.parent.mkdir(parents=True, exist_ok=True)
        try:
            tmp.rename(cache)
        except OSError:
            shutil.rmtree(tmp, ignore_errors=True)  # another task unpacked it first
    with tempfile.TemporaryDirectory(prefix="rampcraft-cells-") as d:
        out = pathlib.Path(d) / "part.csv"
        _run([rampsim, "sweep", str(cache / "study.toml"), "--output-file", str(out), "--cells", ",".join(map(str, cells)), "--jobs", "1", "--quiet"])
        lines = out.read_text().splitlines()[1:]
    return [(int(l.split(",", 1)[0]), l) for l in lines]


def _done(rampsim, study, path):
    """Cells already in a results file, by rampsim's own rules for resuming (header,
    provenance naming this study, every row a cell of the study, once), with its rows put
    in cell order; a cut-off last line is dropped."""
    p = pathlib.Path(path)
    if not p.exists():
        return set()
    text = p.read_text()
    if text and not text.endswith("\n"):
        p.write_text(text[: text.rfind("\n") + 1])
    return set(json.loads(_run([rampsim, "sweep", str(study), "--output-file", str(p), "--check"])))


def _frame(out, ran):
    from .frames import read_results

    df = read_results(out)
    df.attrs["cells_run"] = ran
    return df


def sweep(study, output_file, scheduler="local:2", chunk=0, rampsim=None, quiet=False):
    """Runs `study` on Dask into `output_file` (resuming a partial one); returns the whole
    table as a pandas DataFrame (`rampcraft.read_results`), with the number of cells this
    call ran in `attrs["cells_run"]`."""
    local = scheduler.startswith("local:")
    if local and not scheduler.split(":", 1)[1].isdigit() or not local and "://" not in scheduler:
        raise ValueError(f"--scheduler {scheduler!r}: give local:N (N worker processes) or the address of a scheduler, tcp://HOST:PORT")
    rampsim = find_rampsim(rampsim)
    study = pathlib.Path(study).resolve()
    info = json.loads(_run([rampsim, "sweep", str(study), "--describe"]))
    header, ncells = info["header"], info["cells"]
    with tempfile.TemporaryDirectory(prefix="rampcraft-bundle-") as d:
        b = pathlib.Path(d) / "bundle.zip"
        _run([rampsim, "sweep", str(study), "--bundle", str(b)])
        bundle = b.read_bytes()
    digest = hashlib.sha256(bundle).hexdigest()[:32]
    out = pathlib.Path(output_file)
    done = _done(rampsim, study, out)
    todo = [c for c in range(ncells) if c not in done]
    if not out.exists():
        out.write_text(header + "\n")
        prov = dict(info, engine="dask", study=str(study), scheduler=scheduler)
        prov.pop("header", None)
        pathlib.Path(str(out) + ".provenance.json").write_text(json.dumps(prov, indent=2) + "\n")
    if not todo:
        return _frame(out, 0)
    if scheduler.startswith("local:"):
        n = int(scheduler.split(":", 1)[1])
        # The worker processes ignore Ctrl-C (they inherit the ignoring): this process
        # stops the cluster itself, where a terminal's interrupt reaching every worker made
        # each print a traceback.
        # Their log then keeps errors only: cells cancelled by a stop are not news.
        os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "error")
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        finally:
            signal.signal(signal.SIGINT, previous)
        client = Client(cluster)
    else:
        cluster, client = None, Client(scheduler)
    try:
        workers = max(1, len(client.scheduler_info()["workers"]))
        k = chunk if chunk > 0 else max(1, len(todo) // (4 * workers))
        chunks = [todo[i : i + k] for i in range(0, len(todo), k)]
        # The bundle as a task's result (not scattered data), so that a lost copy is
        # computed again rather than lost with its worker.
        shared = client.submit(lambda b: b, bundle, key=f"rampcraft-bundle-{digest}", pure=False)
        futures = [client.submit(run_chunk, shared, digest, c, rampsim, key=f"rampcraft-cells-{digest}-{c[0]}-{len(c)}", retries=3) for c in chunks]
        pending, nxt, written = {}, 0, 0
        bar = _Progress(len(todo), quiet)
        bar.update(0)
        order = iter(todo)
        nxt = next(order, None)
        with open(out, "a") as f:
            # One writer at a time, the lock rampsim takes too (flock).
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                raise RuntimeError(f"{out}: another sweep is writing this file: wait for it or choose another --output-file") from None
            for fut in as_completed(futures):
                for cell, row in fut.result():
                    pending.setdefault(cell, row)  # a cell's row once, whatever reruns
                while nxt is not None and nxt in pending:
                    f.write(pending.pop(nxt) + "\n")
                    f.flush()
                    written += 1
                    nxt = next(order, None)
                bar.update(written)
        if written != len(todo):
            raise RuntimeError(f"{len(todo) - written} cells did not come back")
        _done(rampsim, study, out)  # rows in cell order after a resume
        bar.close(written, workers, out)
        return _frame(out, written)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
