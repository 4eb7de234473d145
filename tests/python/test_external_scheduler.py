"""The Dask drivers against a real cluster, not a LocalCluster of this process: a ``dask
scheduler`` and two ``dask worker`` processes started here on the loopback (free ports: the
scheduler takes one of its own and writes its address to a scheduler file), then
``python3 -m cdcr.campaign ... --scheduler ADDRESS`` and ``python3 -m cdcr.islands ...
--scheduler ADDRESS`` write what the local commands write. Every process started is ended by
a finalizer, also when a test fails, and every wait has a timeout. Skipped (with the reason)
only when distributed's command line is not installed."""
import importlib.util
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import run_cli
from test_campaign import RANDOM, write_campaign, without_wall_time
from test_islands import ISLAND_ALGORITHMS, assert_same_folder, read, write_tuning

CLI_MISSING = [m for m in ("distributed.cli.dask_scheduler", "distributed.cli.dask_worker") if importlib.util.find_spec(m) is None]
pytestmark = pytest.mark.skipif(bool(CLI_MISSING), reason=f"distributed's command line is not installed ({', '.join(CLI_MISSING)})")

START_TIMEOUT = 60  # s for the scheduler to write its file and the workers to join
RUN_TIMEOUT = 300  # s for one driver run


def _start(request, args, log):
    """A process of this Python running `args`, its output in the file `log`, ended by a finalizer."""
    out = open(log, "w")
    p = subprocess.Popen([sys.executable, *args], stdout=out, stderr=subprocess.STDOUT, env=dict(os.environ),
                         start_new_session=True)

    def end():
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)  # a worker's nanny closes its worker process on it
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pass
        try:  # whatever is left of its session (a worker process its nanny left behind)
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait(timeout=20)
        out.close()

    request.addfinalizer(end)
    return p


def _log_of(path):
    with open(path) as f:
        return f.read()


@pytest.fixture(scope="module")
def scheduler(request, tmp_path_factory):
    """The address of a scheduler with two workers of one thread each (workers find cdcr on the
    PYTHONPATH this process has: ctest's, build/python)."""
    d = tmp_path_factory.mktemp("cluster")
    info = d / "scheduler.json"
    sched_log = str(d / "scheduler.log")
    sched = _start(request, ["-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                             "--scheduler-file", str(info)], sched_log)
    deadline = time.monotonic() + START_TIMEOUT
    address = None
    while address is None:
        if sched.poll() is not None:
            pytest.fail(f"dask scheduler exited {sched.returncode}:\n{_log_of(sched_log)}")
        if time.monotonic() > deadline:
            pytest.fail(f"dask scheduler wrote no {info} in {START_TIMEOUT} s:\n{_log_of(sched_log)}")
        try:
            address = json.loads(info.read_text())["address"]
        except (OSError, ValueError, KeyError):
            time.sleep(0.1)
    assert address.startswith("tcp://127.0.0.1:"), address
    for i in range(2):
        (d / f"worker{i}").mkdir()
        _start(request, ["-m", "distributed.cli.dask_worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--nworkers", "1",
                         "--no-dashboard", "--local-directory", str(d / f"worker{i}"), "--death-timeout", str(START_TIMEOUT),
                         "--name", f"w{i}"], str(d / f"worker{i}.log"))
    from dask.distributed import Client

    with Client(address, timeout=START_TIMEOUT) as c:
        try:
            c.wait_for_workers(2, timeout=START_TIMEOUT)
        except Exception as e:
            pytest.fail(f"the workers did not join in {START_TIMEOUT} s ({e}):\n" +
                        "\n".join(_log_of(str(d / f"worker{i}.log")) for i in range(2)))
        assert sorted(v for v in c.nthreads().values()) == [1, 1]
    return address


def _driver(module, *args):
    p = subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True, timeout=RUN_TIMEOUT)
    assert p.returncode == 0, f"python3 -m {module} exited {p.returncode}:\n{p.stderr}"
    return p


def test_campaign_at_a_scheduler_writes_the_table_of_cdcr_campaign(cli, tmp_path, scheduler):
    file = write_campaign(tmp_path, "keep: summary\n" + RANDOM.format(n=6))
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "1")
    _driver("cdcr.campaign", file, "--out", remote, "--scheduler", scheduler, "--chunk", "2")
    table = without_wall_time(os.path.join(local, "runs.csv"))
    assert len(table) == 8  # header, 6 rows, the final newline
    assert without_wall_time(os.path.join(remote, "runs.csv")) == table
    with open(os.path.join(remote, "inputs", "campaign.yaml"), "rb") as a, open(os.path.join(local, "inputs", "campaign.yaml"), "rb") as b:
        assert a.read() == b.read()
    prov = json.load(open(os.path.join(remote, "provenance.json")))
    assert prov["threads"] == 2 and scheduler in prov["argv"]


def test_islands_at_a_scheduler_write_the_folder_of_cdcr_tune(cli, tmp_path, scheduler):
    file = write_tuning(tmp_path, 3, extra=ISLAND_ALGORITHMS)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "tune", file, "--out", local, "--threads", "2")
    p = _driver("cdcr.islands", file, "--out", remote, "--scheduler", scheduler)
    assert f"on {scheduler}" in p.stderr, p.stderr
    assert_same_folder(local, remote)  # best.json byte for byte
    best = json.loads(read(os.path.join(remote, "best.json")))
    assert [i["algorithm"] for i in best["islands"]] == ["de", "cmaes", "de"]
