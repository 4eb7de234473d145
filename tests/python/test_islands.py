"""cdcr.islands: the islands of a tuning file as Dask tasks write the folder `cdcr tune` writes
(best.json byte for byte, whatever the threads, each island with its own algorithm too), lose nothing when a worker dies, refuse bad
files as the CLI does, stop cleanly on SIGINT, and load pagmo only when tuning. Dask must be
installed (scripts/install-deps.sh): without it these tests fail at import, they do not skip."""
import json
import os
import signal
import subprocess
import sys
import time

import dask  # noqa: F401  (python3-dask: missing is a failure, not a skip)
import distributed  # noqa: F401

import cdcr
import cdcr.islands
from conftest import run_cli, run_killing_a_worker

# PID (the cheapest loop to simulate), population 6, 2 generations, 0.2 s tasks.
SCENARIO = """robot: dcm-cdcr
controller: {{preset: PID}}
reference: {{equilibrium_of: {eq}}}
duration: 0.2
output: {{dt: 1.0e-3}}
integrator: {{method: rosenbrock4, rtol: 1.0e-7, atol: 1.0e-9}}
"""

TUNING = """name: py_islands
scenarios: [a.yaml, {{file: b.yaml, weight: 2}}]
parameters:
  kp: [0, 60]
  ki: [0, 120]
  kd: [0.5, 10]
algorithm: {{name: pso, population: 6}}
budget: {{generations: {generations}}}
seed: 7
islands: {islands}
"""


def write_tuning(tmp_path, islands, generations=2, name="tune.yaml", extra=""):
    (tmp_path / "a.yaml").write_text(SCENARIO.format(eq="{1_1: 2.0}"))
    (tmp_path / "b.yaml").write_text(SCENARIO.format(eq="{2_1: 2.0}"))
    (tmp_path / name).write_text(TUNING.format(islands=islands, generations=generations) + extra)
    return str(tmp_path / name)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def without_wall_time(history):
    """history.csv's lines without their last column (wall_time_s)."""
    return [line.rsplit(b",", 1)[0] for line in history.split(b"\n")]


def assert_same_folder(local, remote):
    """The files of `cdcr tune`: best.json and the tuned files byte for byte, history.csv but
    its wall times, run.json but its timing and threads."""
    names = ["best.json", "tuned/a.yaml", "tuned/b.yaml", "tuned_compare.yaml"]
    for name in names:
        assert read(os.path.join(remote, name)) == read(os.path.join(local, name)), name
    assert (without_wall_time(read(os.path.join(remote, "history.csv"))) ==
            without_wall_time(read(os.path.join(local, "history.csv"))))
    timing = ("wall_time", "evaluations_per_second", "simulations_per_second", "threads")
    lr, rr = (json.loads(read(os.path.join(d, "run.json"))) for d in (local, remote))
    assert sorted(lr) == sorted(rr)
    assert {k: v for k, v in rr.items() if k not in timing} == {k: v for k, v in lr.items() if k not in timing}
    assert os.path.isfile(os.path.join(remote, "provenance.json"))
    assert os.path.isfile(os.path.join(remote, "inputs", "tuning.yaml"))


def test_three_islands_on_dask_write_the_folder_of_cdcr_tune(cli, tmp_path, client):
    file = write_tuning(tmp_path, 3)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "tune", file, "--out", local, "--threads", "2")  # the workers run each island on 1 thread
    r = cdcr.tune_islands(file, remote, client=client)
    assert_same_folder(local, remote)
    best = json.loads(read(os.path.join(remote, "best.json")))
    assert len(best["islands"]) == 3 and best["best_island"] == r["best_island"]
    assert [i["seed"] for i in best["islands"]][0] == 7
    assert best["cost"] == r["cost"] and best["params"] == r["params"]
    assert sum(i["evaluations"] for i in best["islands"]) == r["evaluations"] == best["evaluations"]
    prov = json.load(open(os.path.join(remote, "provenance.json")))
    assert prov["command"] == "tune" and prov["threads"] == 2 and prov["seeds"] == {"seed": 7}
    re = run_cli(cli, "rerun", remote, check=False)  # cdcr rerun runs it locally and finds it equal
    assert re.returncode == 0 and "rerun: equal" in re.stdout, re.stdout + re.stderr


# Each island its own algorithm (island i: entry i mod 2); DE and CMA-ES evaluate one
# candidate at a time, PSO a batch: the workers' islands are cdcr tune's all the same.
ISLAND_ALGORITHMS = "island_algorithms: [{name: de}, {name: cmaes, population: 5, cmaes: {sigma0: 0.2}}]\n"


def test_islands_with_their_own_algorithms_on_dask_write_the_folder_of_cdcr_tune(cli, tmp_path, client):
    file = write_tuning(tmp_path, 3, extra=ISLAND_ALGORITHMS)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "tune", file, "--out", local, "--threads", "2")
    r = cdcr.tune_islands(file, remote, client=client)
    assert_same_folder(local, remote)
    best = json.loads(read(os.path.join(remote, "best.json")))
    assert [i["algorithm"] for i in best["islands"]] == ["de", "cmaes", "de"]
    assert [i["evaluations"] for i in best["islands"]] == [6 * 3, 5 * 3, 6 * 3]  # population x (1 + generations)
    assert best["algorithm"] == best["islands"][r["best_island"]]["algorithm"]
    assert best["cost"] == min(i["cost"] for i in best["islands"])
    # An island alone: cdcr tune of one island of its algorithm with its seed gives its cost.
    one = str(tmp_path / "one")
    run_cli(cli, "tune", file, "--out", one, "--threads", "1", "--set", "islands=1", "--set", "island_algorithms=[{name: cmaes, population: 5, "
            "cmaes: {sigma0: 0.2}}]", "--seed", str(best["islands"][1]["seed"]))
    assert json.loads(read(os.path.join(one, "best.json")))["cost"] == best["islands"][1]["cost"]
    re = run_cli(cli, "rerun", remote, check=False)  # inputs/ carry every island's algorithm
    assert re.returncode == 0 and "rerun: equal" in re.stdout, re.stdout + re.stderr


def test_a_bad_island_algorithm_exits_2_as_cdcr_tune_does_and_writes_nothing(cli, tmp_path):
    file = write_tuning(tmp_path, 2, extra=ISLAND_ALGORITHMS)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    for bad in ("island_algorithms[1].name=nsga2", "island_algorithms[0].de.variant=11", "island_algorithms[0].name=ga"):
        c = run_cli(cli, "tune", file, "--out", local, "--set", bad, check=False)
        p = subprocess.run([sys.executable, "-m", "cdcr.islands", file, "--out", remote, "--workers", "1", "--set", bad],
                           capture_output=True, text=True, timeout=120)
        key, value = bad.split("=")
        assert c.returncode == p.returncode == 2, p.stderr
        assert p.stderr == c.stderr and f"--set {key}: {value}" in p.stderr.replace("'", ""), p.stderr
        assert not os.path.exists(remote) and not os.path.exists(local)


def test_one_island_from_the_command_line(cli, tmp_path):
    file = write_tuning(tmp_path, 1)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "tune", file, "--out", local, "--threads", "1", "--seed", "12")
    p = subprocess.run([sys.executable, "-m", "cdcr.islands", file, "--out", remote, "--workers", "1", "--seed", "12"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert f"-> {remote}" in p.stdout and "1 island as Dask tasks, seed 12" in p.stderr, p.stdout + p.stderr
    assert_same_folder(local, remote)
    assert json.loads(read(os.path.join(remote, "best.json")))["seed"] == 12


def test_a_worker_killed_mid_run_changes_nothing(cli, tmp_path):
    from dask.distributed import Client

    file = write_tuning(tmp_path, 4)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "tune", file, "--out", local, "--threads", "2")
    cluster = cdcr._tasks.local_cluster(2)
    client = Client(cluster)
    try:
        run_killing_a_worker(client, lambda: cdcr.tune_islands(file, remote, client=client))  # an island lost with it
    finally:
        client.close()
        cluster.close()
    assert_same_folder(local, remote)


def test_a_bad_file_exits_2_with_the_message_of_cdcr_tune_and_writes_nothing(cli, tmp_path):
    file = write_tuning(tmp_path, 2)
    with open(file, "a") as f:
        f.write("threads: -1\n")
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    c = run_cli(cli, "tune", file, "--out", local, check=False)
    assert c.returncode == 2
    p = subprocess.run([sys.executable, "-m", "cdcr.islands", file, "--out", remote, "--workers", "1"], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2, p.stderr
    assert p.stderr == c.stderr and "threads" in p.stderr, p.stderr
    assert not os.path.exists(remote) and not os.path.exists(local)
    # Islands with NSGA-II: the spec's own check, the same message.
    nsga = write_tuning(tmp_path, 2, name="nsga.yaml")
    with open(nsga) as f:
        text = f.read().replace("name: pso, population: 6", "name: nsga2, population: 8")
    with open(nsga, "w") as f:
        f.write(text)
    c = run_cli(cli, "tune", nsga, "--out", local, check=False)
    p = subprocess.run([sys.executable, "-m", "cdcr.islands", nsga, "--out", remote], capture_output=True, text=True, timeout=120)
    assert c.returncode == p.returncode == 2 and p.stderr == c.stderr and "islands" in p.stderr, p.stderr
    assert not os.path.exists(remote) and not os.path.exists(local)


def test_sigint_stops_cleanly_and_writes_nothing(tmp_path):
    file = write_tuning(tmp_path, 2, generations=200)
    remote = str(tmp_path / "dask")
    p = subprocess.Popen([sys.executable, "-m", "cdcr.islands", file, "--out", remote, "--workers", "2"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    seen = ""
    while "2 islands as Dask tasks" not in seen:  # written once the cluster is up, before the islands are submitted
        line = p.stderr.readline()
        assert line, seen + p.communicate(timeout=60)[1]
        seen += line
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 1, err
    assert "stopped by SIGINT; nothing written" in err, err
    assert not os.path.exists(remote)


def test_the_islands_module_does_not_load_pagmo():
    code = ("import cdcr, cdcr.islands\n"
            "assert callable(cdcr.tune_islands) and callable(cdcr.tune)\n"
            "print('pagmo' in open('/proc/self/maps').read())\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "False"
