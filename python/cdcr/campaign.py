"""Campaigns on a Dask cluster: the points of a campaign file (docs/campaigns.md) run on
Dask workers, the table written here as ``cdcr campaign`` writes it.

    python3 -m cdcr.campaign FILE --out DIR [--scheduler ADDRESS] [--workers N] [--chunk K] [--resume]

    import cdcr.campaign
    cdcr.campaign.run("examples/campaigns/fig7c_monte_carlo.yaml", "out/mc")            # a local cluster
    cdcr.campaign.run(file, out, client=distributed.Client("tcp://host:8786"))         # a real one

Without a scheduler a ``dask.distributed.LocalCluster`` of worker processes (one thread each)
starts on this machine. Points go to the workers in chunks of ``chunk`` consecutive points;
each worker returns the rows (made by the library function ``cdcr campaign`` uses) and the
bytes of every kept file, so workers need no shared file system: they get the campaign's
inputs/ (the base resolved, as ``cdcr rerun`` runs it) with every task. This process writes
runs.csv (whole synced rows in index order, the resume rules), runs/<index>/, provenance.json
and inputs/ through the library's own table (cdcr._cdcr._campaign.Table). The table is the
local command's byte for byte except the ``wall_time`` column.

A worker that dies loses no point: Dask runs its chunk again elsewhere, and a point's row is
written once however often it ran. Ctrl-C (or SIGTERM) stops cleanly: the rows written stay,
``--resume`` completes the table.
"""
import argparse
import os
import sys
import threading
import time

from . import _tasks

# Points per task when ``chunk`` is not given: as many as give every worker thread at least
# four tasks (the last ones even out), at most CHUNK_MAX. A task costs about 6 ms of
# scheduling (docs/campaigns.md, "On a Dask cluster": measured), so 32 points of even the
# shortest example runs (4.6 ms each) keep it near 4 % of the work.
CHUNK_MAX = 32


def default_chunk(points, threads):
    """The chunk size run() takes for `points` points on `threads` worker threads."""
    return max(1, min(CHUNK_MAX, points // (4 * max(1, threads))))

_campaigns = {}  # in a worker: digest of the inputs -> the loaded campaign
_campaigns_lock = threading.Lock()


def _lib(tuning=False):
    """The campaign bindings: cdcr._cdcr's, or for a campaign of tuning files cdcr._tuning's (the
    one module on pagmo2 and TBB, loaded only then)."""
    if tuning:
        from . import _tuning

        return _tuning._campaign
    from . import _cdcr

    return _cdcr._campaign


def _load_bundle(bundle, tuning=False):
    """The campaign of `bundle` in this (worker) process, loaded once from its files."""
    digest = bundle[0]
    with _campaigns_lock:
        c = _campaigns.get(digest)
        if c is None:
            c = _lib(tuning).load(os.path.join(_tasks.folder(bundle, "campaign"), "campaign.yaml"))
            _campaigns[digest] = c
        return c


def _run_chunk(bundle, modules, closed_loop, indices, tuning=False):
    """A task: runs the points `indices` on this worker; [(index, row, status, files), ...]."""
    return _lib(tuning).run_points(_load_bundle(bundle, tuning), modules, closed_loop, list(indices))


def _elapsed_text(s):
    if s is None or s != s or s < 0 or s == float("inf"):
        return "?"
    t = round(s)
    return f"{t // 3600}h{t // 60 % 60:02}m" if t >= 3600 else f"{t // 60}m{t % 60:02}s"


class _Progress:
    """The progress line of cdcr campaign on stderr: in place on a terminal, every 5 s in a log."""

    def __init__(self, stream):
        self.stream = stream
        self.tty = stream.isatty()
        self.last = -1.0
        self.printed = False

    def __call__(self, done, total, this_run, elapsed):
        if done < total and elapsed - self.last < (0.2 if self.tty else 5.0):
            return
        self.last = elapsed
        rate = this_run / elapsed if elapsed > 0 else 0.0
        left = (total - done) / rate if rate > 0 else None
        line = (f"campaign {done}/{total} points  {rate:.2f} points/s  {_elapsed_text(elapsed)} elapsed  "
                f"{_elapsed_text(left)} left")
        if self.tty:
            self.stream.write("\r\033[K" + line)
        else:
            self.stream.write(line + "\n")
        self.stream.flush()
        self.printed = True

    def end(self):
        if self.tty and self.printed:
            self.stream.write("\n")


def _cluster_threads(client):
    return max(1, sum(client.nthreads().values()))


def run(file, out, client=None, resume=False, chunk=None, workers=None, log=None, argv=None):
    """Runs the campaign `file` into the folder `out` on Dask workers (docs/campaigns.md, "On a
    Dask cluster") and returns the counts: a dict of total, done_before, done, diverged, failed
    and stopped.

    client: a ``distributed.Client``; None starts a LocalCluster of ``workers`` processes (default:
    this machine's cores) with one thread each and closes it at the end. resume: complete the
    table in `out` (the rules of ``cdcr campaign --resume``). chunk: points per task (default
    default_chunk(points to run, worker threads): at least four tasks per thread, at most
    CHUNK_MAX). log: a stream for the progress lines (None: none). argv: the command line
    provenance.json records.

    A bad campaign file or folder raises cdcr.InvalidParameter (the message ``cdcr campaign``
    prints) before anything is written. KeyboardInterrupt stops cleanly: the tasks are cancelled,
    provenance.json is written, the rows written stay (``resume=True`` completes them), and the
    KeyboardInterrupt is raised again.
    """
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1):
        raise ValueError(f"chunk: expected a whole number >= 1 (points per task), got {chunk!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers: expected a whole number >= 1 (worker processes), got {workers!r}")
    file, out = os.fspath(file), os.fspath(out)
    tuning = _lib().command_of(file) == "tune"
    lib = _lib(tuning)
    campaign = lib.load(file)
    bundle = _tasks.bundle(lib.inputs(file))
    fresh = not resume and not os.path.exists(out)
    # Every check (the folder, every point) before a worker starts; then the header is written.
    table = lib.Table(campaign, out, resume, len(os.sched_getaffinity(0)))
    own = None
    try:
        try:
            if client is None:
                from dask.distributed import Client

                own = _tasks.local_cluster(workers or len(os.sched_getaffinity(0)))
                client = Client(own)
            threads = _cluster_threads(client)
        except BaseException:
            if not resume:  # nothing ran: leave no folder behind that would need --resume
                table.close()
                os.remove(os.path.join(out, "runs.csv"))
                if fresh:
                    os.rmdir(out)
            raise
        if argv is None:
            argv = ["cdcr.campaign.run", file, "--out", out] + (["--resume"] if resume else [])
        lib.begin_record([str(a) for a in argv], file, threads)
        if chunk is None:
            chunk = default_chunk(len(table.todo), threads)
        if log is not None:
            where = "a local cluster" if own is not None else client.scheduler.address
            plural = "s" if threads > 1 else ""
            log.write(f"cdcr campaign: {campaign.size} points of {campaign.base} ({threads} worker thread{plural} on {where}, "
                      f"chunks of {chunk}){', resuming' if resume else ''}\n")
            log.flush()
        return _drive(client, table, bundle, chunk, threads, out, log, tuning)
    finally:
        table.close()
        if own is not None:
            if client is not None:
                client.close()
            own.close()


def _drive(client, table, bundle, chunk, threads, out, log, tuning=False):
    from dask.distributed import as_completed

    lib = _lib(tuning)
    todo = table.todo
    progress = _Progress(log) if log is not None else None
    done_before = table.total - len(todo)
    start = time.monotonic()
    next_chunk = 0
    token = bundle[0][:12]
    futures = as_completed()
    in_flight = set()

    def submit():
        nonlocal next_chunk
        if next_chunk >= len(todo):
            return False
        indices = todo[next_chunk:next_chunk + chunk]
        f = client.submit(_run_chunk, bundle, table.modules, table.closed_loop, indices, tuning, pure=False,
                          key=f"cdcr-campaign-{token}-{indices[0]}-{time.monotonic_ns()}")
        next_chunk += len(indices)
        in_flight.add(f)
        futures.add(f)
        return True

    # Enough tasks for every worker thread and one queued behind each: the workers never wait
    # for the driver, and the rows that finish early (waiting for an earlier point) stay few.
    window = 2 * threads + 2
    written = 0
    try:
        for _ in range(window):
            if not submit():
                break
        for f in futures:
            in_flight.discard(f)
            rows = f.result()
            f.release()
            written += table.add_all(rows)  # the rows this makes next: one write, one sync
            if progress is not None:
                progress(done_before + written, table.total, written, time.monotonic() - start)
            submit()
    except BaseException as e:
        client.cancel(list(in_flight))
        result = table.finish()
        table.close()
        lib.finish_folder(out, False)
        if progress is not None:
            progress.end()
        if isinstance(e, KeyboardInterrupt):
            e.counts = result  # what the stop message reports
        raise
    result = table.finish()
    table.close()
    if progress is not None:
        progress.end()
    lib.finish_folder(out, not result["stopped"])
    return result


def main(args=None):
    """python3 -m cdcr.campaign: exit 0 when every point has a row, 1 when stopped or a run
    failed to come back, 2 for a bad campaign file or folder (the message cdcr campaign prints)."""
    p = argparse.ArgumentParser(prog="python3 -m cdcr.campaign",
                                description="Run a campaign file (docs/campaigns.md) on a Dask cluster; write DIR/runs.csv "
                                "as cdcr campaign does.")
    p.add_argument("campaign", help="Campaign file (YAML, see docs/campaigns.md)")
    p.add_argument("--out", required=True, help="Output folder (created if missing; must be empty unless --resume)")
    p.add_argument("--scheduler", help="Address of a Dask scheduler (tcp://host:8786); default: a local cluster")
    p.add_argument("--workers", type=int, help="Worker processes of the local cluster (default: the cores); not with --scheduler")
    p.add_argument("--chunk", type=int,
                   help=f"Points per task (default: four tasks per worker thread at least, at most {CHUNK_MAX} points)")
    p.add_argument("--resume", action="store_true", help="Complete the campaign already in --out: run only the points runs.csv lacks")
    argv = sys.argv[1:] if args is None else args
    o = p.parse_args(argv)
    for name in ("workers", "chunk"):
        v = getattr(o, name)
        if v is not None and v < 1:
            p.error(f"--{name}: expected a whole number >= 1, got {v}")
    if o.workers is not None and o.scheduler:
        p.error("--workers sizes the local cluster; a cluster at --scheduler has its own workers")

    stop = _tasks.stop_on_signals()

    from . import InvalidParameter

    client = None
    try:
        client = _tasks.client_at(o.scheduler)
        r = run(o.campaign, o.out, client=client, resume=o.resume, chunk=o.chunk, workers=o.workers, log=sys.stderr,
                argv=[sys.executable, "-m", "cdcr.campaign", *argv])
    except InvalidParameter as e:
        sys.stderr.write(f"cdcr: {e}\n")
        return 2
    except KeyboardInterrupt as e:
        c = getattr(e, "counts", None)
        after = f" after {c['done']} of {c['total']} points" if c else ""
        sys.stderr.write(f"cdcr campaign: stopped by {stop['signal'] or 'SIGINT'}{after} (runs.csv holds them; "
                         "--resume completes it)\n")
        return 1
    except Exception as e:  # a task that failed for good (e.g. its worker died too often), an I/O error
        sys.stderr.write(f"cdcr: error: {e}\n")
        return 1
    finally:
        if client is not None:
            client.close()
    counts = f", {r['diverged']} diverged, {r['failed']} failed" if r["diverged"] or r["failed"] else ""
    sys.stdout.write(f"campaign: {r['total']} points ({r['done'] - r['done_before']} run now, {r['done_before']} before)"
                     f"{counts} -> {o.out}/runs.csv\n")
    return 0


if __name__ == "__main__":
    # The functions the workers run come from the module cdcr.campaign, not from __main__ (which
    # Dask would send by value with every task).
    from cdcr.campaign import main as _main

    sys.exit(_main())
