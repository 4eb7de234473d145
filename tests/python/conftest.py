"""Shared fixtures of the Python tests (run by ctest: tests/CMakeLists.txt sets CDCR_CLI,
CDCR_SOURCE_DIR and PYTHONPATH=build/python)."""
import os
import signal
import subprocess
import threading
import time

import pytest

SOURCE_DIR = os.environ.get("CDCR_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CDCR_CLI", os.path.join(SOURCE_DIR, "build", "bin", "cdcr"))
    if not os.path.isfile(path):
        pytest.fail(f"the cdcr CLI is not built at {path} (set CDCR_CLI)")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="module")
def client():
    """A dask.distributed client of a local cluster of 2 worker processes (one per test module)."""
    from cdcr import _tasks
    from dask.distributed import Client

    cluster = _tasks.local_cluster(2)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def run_killing_a_worker(client, run, when_killed=lambda: None):
    """Runs run() while a thread SIGKILLs one of the client's two worker processes as soon as
    it is processing a task (that task is lost with it). Asserts that it was killed mid-run and
    that its process is gone (its nanny starts another). Returns run()'s result and what
    when_killed() returned right after the kill."""
    pids = client.run(os.getpid)  # worker address -> pid of its process
    assert len(pids) == 2
    address, victim = sorted(pids.items())[0]
    killed = {}

    def kill_when_started():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            running = client.processing([address]).get(address, ())
            if running:
                os.kill(victim, signal.SIGKILL)
                killed["then"] = when_killed()
                killed["running"] = running
                return
            time.sleep(0.002)

    t = threading.Thread(target=kill_when_started)
    t.start()
    result = run()
    t.join()
    assert killed.get("running"), killed
    assert victim not in client.run(os.getpid).values()
    return result, killed["then"]


def run_cli(cli, *args, check=True):
    p = subprocess.run([cli, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"cdcr {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


@pytest.fixture(autouse=True)
def close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
