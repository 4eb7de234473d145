"""What the Dask drivers (cdcr.campaign, cdcr.islands) share: the inputs/ of a run as every
task carries them (no shared file system is assumed), written once per worker process into a
folder named by their digest, and a local cluster of this machine's worker processes."""

import hashlib
import os
import shutil
import tempfile
import threading

_written = {}  # in a worker: (kind, digest) -> the folder holding the files
_written_lock = threading.Lock()


def bundle(inputs):
    """(digest, files): the (name, bytes) pairs of an inputs/ folder with their SHA-256."""
    h = hashlib.sha256()
    for name, content in inputs:
        h.update(name.encode() + b"\0" + str(len(content)).encode() + b"\0" + content)
    return h.hexdigest(), list(inputs)


def folder(bundle_, kind):
    """The folder of the bundle's files in this process's temporary directory, written once
    (whole or not at all: built beside and renamed into place) and cached per process."""
    digest, files = bundle_
    with _written_lock:
        root = _written.get((kind, digest))
        if root is not None:
            return root
        root = os.path.join(tempfile.gettempdir(), f"cdcr-{kind}-{os.getuid()}-{digest[:24]}")
        if not os.path.isdir(root):
            tmp = tempfile.mkdtemp(prefix=f"cdcr-{kind}-{digest[:8]}-", dir=tempfile.gettempdir())
            for name, content in files:
                parts = name.split("/")
                if name.startswith("/") or ".." in parts or "" in parts:
                    raise ValueError(f"{kind} inputs: {name!r} is not a path under inputs/")
                p = os.path.join(tmp, *parts)
                os.makedirs(os.path.dirname(p), exist_ok=True)
                with open(p, "wb") as f:
                    f.write(content)
            try:
                os.rename(tmp, root)  # another process may have won the race
            except OSError:
                shutil.rmtree(tmp, ignore_errors=True)
        _written[(kind, digest)] = root
        return root


def local_cluster(workers):
    """A LocalCluster of `workers` processes of one thread each, on the loopback, without a dashboard."""
    from dask.distributed import LocalCluster
    import logging

    return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                        silence_logs=logging.ERROR)


class Stop(KeyboardInterrupt):
    """SIGINT or SIGTERM received by a driver (stop_on_signals)."""


def stop_on_signals():
    """From now on SIGINT and SIGTERM raise Stop in the main thread (a second signal ends the
    process at once); returns a dict whose "signal" names the first one once it came."""
    import signal

    stop = {"signal": None}

    def on_signal(sig, _frame):
        stop["signal"] = signal.Signals(sig).name
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, signal.SIG_DFL)
        raise Stop()

    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, on_signal)
    return stop


def client_at(scheduler):
    """A dask.distributed Client of the scheduler at ADDRESS, or None without one (a local cluster then)."""
    if not scheduler:
        return None
    from dask.distributed import Client

    return Client(scheduler)
