#!/usr/bin/python3
"""Throughput of one campaign (default examples/campaigns/fig7c_monte_carlo.yaml): points per
second with `cdcr campaign --threads 1` and `--threads 2`, and with cdcr.campaign on a Dask
LocalCluster of 1 and 2 worker processes (one thread each) at several chunk sizes; the
scheduling overhead of Dask per point and per chunk (Dask's time minus the local command's at
the same number of threads), the round trip of an empty task, and the result volume per point.
Median of --runs rounds (each runs every configuration once, interleaved). Not a test: the figures depend on the machine and its load.

    PYTHONPATH=build/python /usr/bin/python3 bench/campaign_throughput.py [--cli build/bin/cdcr] [--runs 5]
        [--campaign FILE] [--chunks 1,8,32]

The clusters are started once and kept (a real cluster is up before its campaigns), so their
start-up is not in the times; the local command's process start is (a few ms).
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def cpu_of_workers(client):
    """{worker: CPU time [s] of its process so far} (user + system)."""
    import resource

    def cpu():
        u = resource.getrusage(resource.RUSAGE_SELF)
        return u.ru_utime + u.ru_stime

    return client.run(cpu)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cli", default=os.path.join(ROOT, "build", "bin", "cdcr"))
    p.add_argument("--campaign", default=os.path.join(ROOT, "examples", "campaigns", "fig7c_monte_carlo.yaml"))
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--chunks", default="1,8,32", help="chunk sizes of the Dask runs (points per task)")
    a = p.parse_args()
    chunks = [int(c) for c in a.chunks.split(",")]

    import cdcr.campaign
    from dask.distributed import Client

    work = tempfile.mkdtemp(prefix="cdcr-bench-campaign-")
    lib = cdcr._cdcr._campaign
    c = lib.load(a.campaign)
    n = c.size
    counter = [0]

    def fresh():
        counter[0] += 1
        return os.path.join(work, str(counter[0]))

    def local(threads):
        """(wall [s], CPU [s]) of one cdcr campaign."""
        d = fresh()
        t0 = time.perf_counter()
        proc = subprocess.Popen([a.cli, "campaign", a.campaign, "--out", d, "--threads", str(threads)], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        err = proc.stderr.read().decode()
        proc.stderr.close()
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"campaign_throughput: cdcr campaign failed: {err}")
        shutil.rmtree(d)
        return wall, usage.ru_utime + usage.ru_stime

    clients = {}
    for workers in (1, 2):
        clients[workers] = Client(cdcr.campaign._local_cluster(workers))

    def remote(workers, chunk):
        """(wall [s], CPU [s] of the workers and this process) of one cdcr.campaign.run."""
        client = clients[workers]
        d = fresh()
        w0, p0 = cpu_of_workers(client), time.process_time()
        t0 = time.perf_counter()
        r = cdcr.campaign.run(a.campaign, d, client=client, chunk=chunk)
        wall = time.perf_counter() - t0
        w1, p1 = cpu_of_workers(client), time.process_time()
        if r["done"] != n:
            sys.exit(f"campaign_throughput: cdcr.campaign.run did {r['done']} of {n} points")
        shutil.rmtree(d)
        return wall, sum(w1[k] - w0[k] for k in w1) + p1 - p0

    print(f"campaign: {a.campaign} ({n} points); median of {a.runs} rounds, each round every configuration once "
          f"(interleaved: the load of this shared {os.cpu_count()}-core machine falls on all alike)")
    for client in clients.values():
        cdcr.campaign.run(a.campaign, fresh(), client=client, chunk=8)  # warm: every worker loads the campaign once
    configs = [("local", 1, None), ("local", 2, None)] + [("dask", w, k) for w in (1, 2) for k in chunks]
    walls = {cfg: [] for cfg in configs}
    cpus = {cfg: [] for cfg in configs}
    over = {cfg: [] for cfg in configs}  # wall against the local command at as many threads, same round
    for _ in range(a.runs):
        got = {}
        for cfg in configs:
            got[cfg] = local(cfg[1]) if cfg[0] == "local" else remote(cfg[1], cfg[2])
            walls[cfg].append(got[cfg][0])
            cpus[cfg].append(got[cfg][1])
        for cfg in configs:
            if cfg[0] == "dask":
                over[cfg].append(got[cfg][0] - got[("local", cfg[1], None)][0])
    med = statistics.median
    for cfg in configs:
        kind, threads, chunk = cfg
        name = f"cdcr campaign --threads {threads}" if kind == "local" else f"dask {threads} worker(s), chunk {chunk:>2}"
        line = (f"{name:<28} {med(walls[cfg]):7.3f} s  {n / med(walls[cfg]):7.1f} points/s  "
                f"CPU {1e3 * med(cpus[cfg]) / n:6.2f} ms/point")
        if kind == "dask":
            line += f"  overhead {1e3 * med(over[cfg]) / n:+6.2f} ms/point"
        print(line)
    # The cost of a task: the slope of the wall time over the number of tasks (the smallest
    # chunk against the largest, the same points), and what is left, fixed per run.
    k0, k1 = min(chunks), max(chunks)
    tasks = lambda k: -(-n // k)  # noqa: E731
    for workers in (1, 2):
        if k0 == k1:
            break
        per_task = (med(walls[("dask", workers, k0)]) - med(walls[("dask", workers, k1)])) / (tasks(k0) - tasks(k1))
        cpu_task = (med(cpus[("dask", workers, k0)]) - med(cpus[("dask", workers, k1)])) / (tasks(k0) - tasks(k1))
        fixed = med(over[("dask", workers, k1)]) - tasks(k1) * per_task
        print(f"dask {workers} worker(s): a task costs {1e3 * per_task:.2f} ms of the run's wall time, {1e3 * cpu_task:.2f} ms "
              f"of CPU (chunk {k0} against {k1}); a run costs {1e3 * fixed:+.0f} ms beyond the local command besides")

    # An empty task's round trip, one at a time (no pipelining): the floor of a task's cost.
    rtt = []
    for _ in range(200):
        t0 = time.perf_counter()
        clients[1].submit(len, [0], pure=False).result()
        rtt.append(time.perf_counter() - t0)
    print(f"dask: an empty task's round trip {1e3 * med(rtt):.2f} ms (median of 200)")
    # Throughput of empty tasks submitted together (the scheduler, the client and the workers'
    # messages, pipelined): the most tasks per second this cluster would take.
    for workers, client in clients.items():
        rates = []
        for _ in range(a.runs):
            t0 = time.perf_counter()
            client.gather(client.map(len, [[0]] * 1000, pure=False))
            rates.append(1000 / (time.perf_counter() - t0))
        print(f"dask {workers} worker(s): {med(rates):.0f} empty tasks/s submitted together (1000 tasks, median of {a.runs})")
    # The cost of a synced row: one write and fdatasync of a 300-byte line, as runs.csv gets each row.
    path = os.path.join(work, "sync.csv")
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    syncs = []
    for _ in range(200):
        t0 = time.perf_counter()
        os.write(fd, b"x" * 299 + b"\n")
        os.fdatasync(fd)
        syncs.append(time.perf_counter() - t0)
    os.close(fd)
    print(f"a synced row (write + fdatasync, {work}): {1e3 * med(syncs):.2f} ms (median of 200)")
    # The result volume per point: a row, and the files of keep: summary and keep: all.
    t = lib.Table(c, fresh(), False, 1)
    sample = lib.run_points(c, t.modules, t.closed_loop, list(range(min(n, 4))))
    t.close()
    print(f"result volume: {statistics.mean(len(r[1]) + 1 for r in sample):.0f} B per row of runs.csv")
    for keep in ("summary", "all"):
        path = os.path.join(work, f"keep_{keep}.yaml")
        with open(a.campaign) as f:
            text = f.read()
        base_dir = os.path.dirname(os.path.abspath(a.campaign))
        with open(path, "w") as f:
            f.write("".join(
                (f"base: {os.path.join(base_dir, line.split(':', 1)[1].split('#')[0].strip())}\n" if line.startswith("base:") else
                 f"keep: {keep}\n" if line.startswith("keep:") else line) for line in text.splitlines(True)))
        ck = lib.load(path)
        tk = lib.Table(ck, fresh(), False, 1)
        sample = lib.run_points(ck, tk.modules, tk.closed_loop, list(range(min(n, 4))))
        tk.close()
        print(f"result volume, keep: {keep}: {statistics.mean(sum(len(b) for _, b in r[3]) for r in sample) / 1024:.1f} KiB "
              "of files per point")
    for client in clients.values():
        cluster = client.cluster
        client.close()
        cluster.close()
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
