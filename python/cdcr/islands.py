"""The islands of a tuning file on a Dask cluster: every island (docs/tuning-file.md,
"Islands") is one task on a worker, and this process merges them and writes the folder
``cdcr tune`` writes.

    python3 -m cdcr.islands FILE --out DIR [--scheduler ADDRESS] [--workers N] [--set key=value ...]

    import cdcr
    cdcr.tune_islands("tuning.yaml", "out/tuned")                                    # a local cluster
    cdcr.tune_islands(file, out, client=distributed.Client("tcp://host:8786"))      # a real one

Without a scheduler a ``dask.distributed.LocalCluster`` of worker processes (one thread each)
starts on this machine. Each task carries the tuning file's inputs/ (the file with every
default written out and its scenarios resolved, as ``cdcr rerun`` runs it), so workers need
no shared file system; a worker runs its island with ``threads: 1`` and returns its outcome
(tuning::tuneIsland) as plain values. This process merges the outcomes (tuning::mergeIslands,
the function ``cdcr tune`` uses) and writes DIR: best.json is ``cdcr tune``'s byte for byte.

A worker that dies loses nothing: Dask runs its island again elsewhere, with the same seed and
so the same outcome. Ctrl-C (or SIGTERM) cancels the tasks and writes nothing.
"""
import argparse
import os
import sys
import time

from . import _tasks


def _tuning():
    from . import _tuning  # pagmo2 and TBB: loaded only when tuning

    return _tuning


def _tuning_file(bundle):
    """The path of the bundle's tuning.yaml in this (worker) process."""
    return os.path.join(_tasks.folder(bundle, "tuning"), "tuning.yaml")


def _run_island(bundle, island, threads=1):
    """A task: island `island` of the bundle's tuning file on this worker, on `threads` threads;
    its outcome as a dict of plain values (cdcr._tuning._tune_island)."""
    return _tuning()._tune_island(_tuning_file(bundle), island, [f"threads={threads}"])


def tune_islands(file, out, client=None, workers=None, overrides=(), log=None, argv=None):
    """Runs the tuning file `file` with every island a Dask task and writes the folder `out` as
    ``cdcr tune FILE --out OUT`` does (docs/tuning-file.md, "Islands on a Dask cluster");
    returns a dict: cost, start_cost, best_island, evaluations, params.

    client: a ``distributed.Client``; None starts a LocalCluster of ``workers`` processes
    (default: min(islands, this machine's cores)) with one thread each and closes it at the end.
    overrides: ``key.path=value`` assignments, as ``cdcr tune --set``. log: a stream for the
    progress lines (None: none). argv: the command line provenance.json records.

    A bad tuning file or folder raises cdcr.InvalidParameter (the message ``cdcr tune`` prints)
    before anything runs or is written. KeyboardInterrupt cancels the tasks, writes nothing and
    is raised again.
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers: expected a whole number >= 1 (worker processes), got {workers!r}")
    file, out = os.fspath(file), os.fspath(out)
    overrides = [str(o) for o in overrides]
    lib = _tuning()
    prep = lib._tuning_prepare(file, overrides, out)  # every check before a worker starts
    islands = prep["islands"]
    bundle = _tasks.bundle(prep["inputs"])
    own = None
    try:
        if client is None:
            from dask.distributed import Client

            own = _tasks.local_cluster(workers or max(1, min(islands, len(os.sched_getaffinity(0)))))
            client = Client(own)
        threads = max(1, sum(client.nthreads().values()))
        if log is not None:
            where = "a local cluster" if own is not None else client.scheduler.address
            log.write(f"cdcr tune: {prep['name']} ({islands} island{'s' if islands > 1 else ''} as Dask tasks, seed {prep['seed']}, "
                      f"{threads} worker thread{'s' if threads > 1 else ''} on {where})\n")
            log.flush()
        token = bundle[0][:12]
        futures = [client.submit(_run_island, bundle, i, pure=False, key=f"cdcr-island-{token}-{i}-{time.monotonic_ns()}")
                   for i in range(islands)]
        try:
            from dask.distributed import as_completed

            outcomes = [None] * islands
            for f in as_completed(futures):
                d = f.result()
                outcomes[d["island"]] = d
                if log is not None:
                    log.write(f"island {d['island']} ({d['algorithm']}): best {d['best_cost']:.6g} after {d['evaluations']} evaluations "
                              f"({d['wall_time']:.1f} s)\n")
                    log.flush()
        except BaseException:
            client.cancel(futures)
            raise
        if argv is None:
            argv = ["cdcr.tune_islands", file, "--out", out] + [a for o in overrides for a in ("--set", o)]
        return lib._tune_merge(file, overrides, outcomes, out, [str(a) for a in argv], threads)
    finally:
        if own is not None:
            if client is not None:
                client.close()
            own.close()


def main(args=None):
    """python3 -m cdcr.islands: exit 0 when DIR is written, 1 when stopped or an island failed to
    come back, 2 for a bad tuning file or folder (the message cdcr tune prints)."""
    p = argparse.ArgumentParser(prog="python3 -m cdcr.islands",
                                description="Run a tuning file (docs/tuning-file.md) with every island a task on a Dask cluster; "
                                "write DIR as cdcr tune does.")
    p.add_argument("file", help="Tuning file (YAML, see docs/tuning-file.md)")
    p.add_argument("--out", required=True, help="Output folder: best.json, run.json, history.csv, tuned/*.yaml, tuned_compare.yaml")
    p.add_argument("--scheduler", help="Address of a Dask scheduler (tcp://host:8786); default: a local cluster")
    p.add_argument("--workers", type=int, help="Worker processes of the local cluster (default: the islands, at most the cores); "
                   "not with --scheduler")
    p.add_argument("--seed", type=int, help="Seed (overrides the file's `seed`)")
    p.add_argument("--set", action="append", default=[], help="Override a key of the tuning file: key.path=value; repeatable")
    argv = sys.argv[1:] if args is None else args
    o = p.parse_args(argv)
    if o.workers is not None and o.workers < 1:
        p.error(f"--workers: expected a whole number >= 1, got {o.workers}")
    if o.workers is not None and o.scheduler:
        p.error("--workers sizes the local cluster; a cluster at --scheduler has its own workers")
    if o.seed is not None and not 0 <= o.seed <= 4294967295:
        p.error(f"--seed: {o.seed} not in [0, 4294967295]")
    overrides = list(o.set) + ([f"seed={o.seed}"] if o.seed is not None else [])

    stop = _tasks.stop_on_signals()

    from . import InvalidParameter

    client = None
    try:
        client = _tasks.client_at(o.scheduler)
        r = tune_islands(o.file, o.out, client=client, workers=o.workers, overrides=overrides, log=sys.stderr,
                         argv=[sys.executable, "-m", "cdcr.islands", *argv])
    except InvalidParameter as e:
        sys.stderr.write(f"cdcr: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"cdcr tune: stopped by {stop['signal'] or 'SIGINT'}; nothing written\n")
        return 1
    except Exception as e:  # an island that failed for good (e.g. its worker died too often), an I/O error
        sys.stderr.write(f"cdcr: error: {e}\n")
        return 1
    finally:
        if client is not None:
            client.close()
    params = ", ".join(f"{k} = {v:.6g}" for k, v in r["params"].items())
    sys.stdout.write(f"cost {r['cost']:.6g} (the files' gains: {r['start_cost']:.6g}), island {r['best_island']}: {params} -> {o.out}\n")
    return 0


if __name__ == "__main__":
    # The functions the workers run come from the module cdcr.islands, not from __main__ (which
    # Dask would send by value with every task).
    from cdcr.islands import main as _main

    sys.exit(_main())
