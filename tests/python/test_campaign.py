"""cdcr.campaign: campaigns on a Dask cluster write the table `cdcr campaign` writes (but
wall_time), lose no point when a worker dies, resume after the driver is killed, and refuse
bad files as the CLI does. Dask must be installed (scripts/install-deps.sh): without it these
tests fail at import, they do not skip."""
import json
import os
import signal
import subprocess
import sys
import time

import dask  # noqa: F401  (python3-dask: missing is a failure, not a skip)
import distributed
import pytest

import cdcr.campaign
from conftest import run_cli, run_killing_a_worker


def write_campaign(tmp_path, body, name="c.yaml", duration=0.02):
    base = os.path.join(os.environ.get("CDCR_SOURCE_DIR", ""), "examples", "paper", "fig7c_step_both.yaml")
    path = tmp_path / name
    path.write_text(f"base: {base}\nset: [duration={duration}, output.dt=1e-3]\n{body}")
    return str(path)


RANDOM = ("random:\n  n: {n}\n  seed: 11\n  vary:\n    inputs[0].value: {{uniform: [1, 3]}}\n"
          "    robot.modules[0].bending_stiffness: {{relative: 0.2}}\n")


def rows_of(path):
    with open(path, newline="") as f:
        return f.read().split("\n")


def without_wall_time(path):
    """runs.csv as lines, its wall_time column left out (the rows here have no quoted commas)."""
    lines = rows_of(path)
    col = lines[0].split(",").index("wall_time")
    return [",".join(c for j, c in enumerate(line.split(",")) if j != col) for line in lines]


def without_timing(summary):
    """A summary.json as a dict, its one timing value (wall_time) left out."""
    d = json.loads(summary)
    assert "wall_time" in d
    del d["wall_time"]
    return d


def kept_files(out):
    """{index/name: content} of the files under runs/."""
    files = {}
    for i in sorted(os.listdir(os.path.join(out, "runs"))):
        for name in sorted(os.listdir(os.path.join(out, "runs", i))):
            with open(os.path.join(out, "runs", i, name), "rb") as f:
                files[f"{i}/{name}"] = f.read()
    return files


def python_campaign(*args, **kw):
    env = dict(os.environ)
    return subprocess.Popen([sys.executable, "-m", "cdcr.campaign", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env, **kw)


def test_dask_table_is_the_local_commands_but_wall_time(cli, tmp_path, client):
    file = write_campaign(tmp_path, "keep: summary\n" + RANDOM.format(n=7))
    local1, local2, remote = (str(tmp_path / d) for d in ("t1", "t2", "dask"))
    run_cli(cli, "campaign", file, "--out", local1, "--threads", "1")
    run_cli(cli, "campaign", file, "--out", local2, "--threads", "2")
    r = cdcr.campaign.run(file, remote, client=client, chunk=2)
    assert r == {"total": 7, "done_before": 0, "done": 7, "diverged": 0, "failed": 0, "stopped": False}
    t1 = without_wall_time(os.path.join(local1, "runs.csv"))
    assert len(t1) == 9 and t1[-1] == ""  # header, 7 rows, the final newline
    assert [line.split(",")[0] for line in t1[1:-1]] == [str(i) for i in range(7)]
    assert t1 == without_wall_time(os.path.join(local2, "runs.csv"))
    assert t1 == without_wall_time(os.path.join(remote, "runs.csv"))
    # The kept files came back from the workers as bytes: the same summaries, point by point.
    assert sorted(kept_files(remote)) == sorted(kept_files(local1)) == [f"{i}/summary.json" for i in range(7)]
    for name, content in kept_files(local1).items():
        assert without_timing(kept_files(remote)[name]) == without_timing(content), name
    # provenance.json and inputs/ as the local command writes them; cdcr rerun runs it locally and finds it equal.
    assert os.path.isfile(os.path.join(remote, "inputs", "campaign.yaml"))
    with open(os.path.join(remote, "inputs", "campaign.yaml")) as a, open(os.path.join(local1, "inputs", "campaign.yaml")) as b:
        assert a.read() == b.read()
    prov = json.load(open(os.path.join(remote, "provenance.json")))
    assert prov["command"] == "campaign" and prov["rerun"] == ["campaign", "inputs/campaign.yaml"]
    assert prov["threads"] == 2 and prov["seeds"] == {"seed": 11}
    re = run_cli(cli, "rerun", remote, check=False)
    assert re.returncode == 0 and "rerun: equal" in re.stdout, re.stdout + re.stderr


def test_grid_with_every_file_kept_matches_byte_for_byte(cli, tmp_path, client):
    file = write_campaign(tmp_path, "keep: all\ngrid:\n  inputs[0].value: [1.0, 2.0, 3.0]\n  duration: [0.01, 0.02]\n")
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "2")
    cdcr.campaign.run(file, remote, client=client, chunk=4)
    assert without_wall_time(os.path.join(remote, "runs.csv")) == without_wall_time(os.path.join(local, "runs.csv"))
    lf, rf = kept_files(local), kept_files(remote)
    assert sorted(lf) == sorted(rf) and len(lf) == 18  # 6 points x summary.json, timeseries.csv, geometry.json
    for name in lf:
        if name.endswith("summary.json"):
            assert without_timing(rf[name]) == without_timing(lf[name]), name
        else:
            assert rf[name] == lf[name], name


def test_a_worker_killed_mid_campaign_changes_nothing(cli, tmp_path):
    from dask.distributed import Client

    file = write_campaign(tmp_path, "keep: none\n" + RANDOM.format(n=24), duration=0.05)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "1")
    cluster = cdcr._tasks.local_cluster(2)
    client = Client(cluster)
    try:
        csv = os.path.join(remote, "runs.csv")
        # A chunk lost with the worker, mid-campaign: fewer rows than points when it was killed.
        r, rows = run_killing_a_worker(client, lambda: cdcr.campaign.run(file, remote, client=client, chunk=1),
                                       lambda: len(rows_of(csv)) - 2 if os.path.exists(csv) else 0)
        assert rows < 24, rows
    finally:
        client.close()
        cluster.close()
    assert r["done"] == 24 and not r["stopped"]
    table = without_wall_time(os.path.join(remote, "runs.csv"))
    assert table == without_wall_time(os.path.join(local, "runs.csv"))
    assert [line.split(",")[0] for line in table[1:-1]] == [str(i) for i in range(24)]  # each point once, in order


def start_until_rows(file, out, rows):
    """The Dask driver (2 workers, chunks of 1) in a process group of its own, returned once
    runs.csv holds `rows` complete rows (within 60 s)."""
    csv = os.path.join(out, "runs.csv")
    p = python_campaign(file, "--out", out, "--workers", "2", "--chunk", "1", start_new_session=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (os.path.exists(csv) and len(rows_of(csv)) - 2 >= rows):
        assert p.poll() is None, p.communicate()
        time.sleep(0.005)
    return p


def test_resume_after_the_driver_is_killed_completes_each_point_once(cli, tmp_path):
    file = write_campaign(tmp_path, "keep: summary\n" + RANDOM.format(n=30), duration=0.05)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "2")
    csv = os.path.join(remote, "runs.csv")
    # The driver and its local cluster in their own process group: SIGKILL to all of them, as a crash.
    p = start_until_rows(file, remote, 3)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate()
    before = rows_of(csv)
    assert 3 <= len(before) - 2 < 30, len(before)  # killed mid-campaign
    assert not os.path.exists(os.path.join(remote, ".cdcr-run"))
    with open(csv, "a") as f:
        f.write("17,partial")  # a row cut by the kill: --resume drops it
    q = python_campaign(file, "--out", remote, "--workers", "1", "--resume")
    out, err = q.communicate(timeout=120)
    assert q.returncode == 0, err
    assert f"run now, {len(before) - 2} before" in out, out
    after = rows_of(csv)
    assert after[:len(before) - 1] == before[:-1]  # the rows written before the kill stay as they were, wall_time too
    assert without_wall_time(csv) == without_wall_time(os.path.join(local, "runs.csv"))
    assert [line.split(",")[0] for line in after[1:-1]] == [str(i) for i in range(30)]
    assert os.path.exists(os.path.join(remote, ".cdcr-run"))


def test_sigint_stops_cleanly_and_resume_completes(cli, tmp_path):
    file = write_campaign(tmp_path, "keep: none\n" + RANDOM.format(n=30), duration=0.05)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "2")
    csv = os.path.join(remote, "runs.csv")
    p = start_until_rows(file, remote, 2)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 1, err
    assert "stopped by SIGINT after" in err and "--resume completes it" in err, err
    stopped = rows_of(csv)
    assert stopped[-1] == "" and len(stopped) - 2 < 30  # whole rows only
    assert os.path.exists(os.path.join(remote, "provenance.json")) and not os.path.exists(os.path.join(remote, ".cdcr-run"))
    q = python_campaign(file, "--out", remote, "--workers", "1", "--resume")
    out, err = q.communicate(timeout=120)
    assert q.returncode == 0, err
    assert without_wall_time(csv) == without_wall_time(os.path.join(local, "runs.csv"))


@pytest.mark.parametrize("body, key", [
    ("grid: {duration: [0.1]}\nthreads: 2\n", "threads: unknown key"),
    ("grid:\n  robot.modules[0].EI: [0.1]\n", "robot.modules[0].EI: unknown key"),
    ("random:\n  n: 3\n  vary: {duration: {beta: [1, 2]}}\n", "random.vary.duration.beta: unknown distribution"),
])
def test_bad_campaign_file_exits_2_as_the_cli_does_writing_nothing(cli, tmp_path, body, key):
    file = write_campaign(tmp_path, body)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    c = run_cli(cli, "campaign", file, "--out", local, check=False)
    p = python_campaign(file, "--out", remote, "--workers", "1")
    out, err = p.communicate(timeout=60)
    assert c.returncode == 2 and p.returncode == 2, err
    assert key in err, err
    assert err.strip().split("\n")[-1] == c.stderr.strip().split("\n")[-1]  # the CLI's message, word for word
    assert not os.path.exists(remote) and not os.path.exists(local)


def test_the_campaign_module_does_not_load_pagmo():
    code = ("import cdcr, cdcr.campaign\n"
            "c = cdcr._cdcr._campaign\n"
            "assert callable(c.run_points)\n"
            "print('pagmo' in open('/proc/self/maps').read())\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "False"
    assert distributed.__version__  # the package the driver needs is there


def without_wall_time_cells(path):
    """runs.csv as rows of cells (RFC 4180), its wall_time column left out."""
    import csv
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    col = rows[0].index("wall_time")
    return [[c for j, c in enumerate(row) if j != col] for row in rows]


def without_timings(value):
    """A JSON value without its timings (wall_time, build_time) at any depth (comparison.json has one per row)."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in ("wall_time", "build_time")}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


@pytest.mark.parametrize("example, kept", [("compare_sample_time.yaml", "comparison.json"), ("track_p2p_stiffness.yaml", "summary.json")])
def test_comparison_and_tracking_campaigns_on_dask_are_the_local_commands(cli, tmp_path, client, example, kept):
    file = os.path.join(os.environ.get("CDCR_SOURCE_DIR", ""), "examples", "campaigns", example)
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "2")
    r = cdcr.campaign.run(file, remote, client=client, chunk=2)
    assert r["done"] == r["total"] and not r["stopped"]
    table = without_wall_time_cells(os.path.join(local, "runs.csv"))
    assert len(table) == r["total"] + 1 and table[0][0] == "index"
    assert without_wall_time_cells(os.path.join(remote, "runs.csv")) == table
    assert sorted(kept_files(remote)) == sorted(kept_files(local)) == [f"{i}/{kept}" for i in range(r["total"])]
    for name, content in kept_files(local).items():
        assert without_timings(json.loads(kept_files(remote)[name])) == without_timings(json.loads(content)), name
    re = run_cli(cli, "rerun", remote, check=False)
    assert re.returncode == 0 and "rerun: equal" in re.stdout, re.stdout + re.stderr


def test_a_tuning_campaign_on_dask_is_the_local_commands(cli, tmp_path, client):
    file = os.path.join(os.environ.get("CDCR_SOURCE_DIR", ""), "examples", "campaigns", "tune_seeds.yaml")
    local, remote = str(tmp_path / "local"), str(tmp_path / "dask")
    run_cli(cli, "campaign", file, "--out", local, "--threads", "2")
    r = cdcr.campaign.run(file, remote, client=client, chunk=2)
    assert r == {"total": 6, "done_before": 0, "done": 6, "diverged": 0, "failed": 0, "stopped": False}
    table = without_wall_time_cells(os.path.join(local, "runs.csv"))
    assert table[0][:3] == ["index", "seed", "cost.metric"] and table[0][-3:] == ["kp", "kd", "message"]
    assert without_wall_time_cells(os.path.join(remote, "runs.csv")) == table
    assert kept_files(remote) == kept_files(local)  # best.json: nothing timing-dependent, byte for byte
    re = run_cli(cli, "rerun", remote, check=False)
    assert re.returncode == 0 and "rerun: equal" in re.stdout, re.stdout + re.stderr
