#!/usr/bin/python3
"""Whole-process costs of the command line and the Python module: wall time (median of
--runs runs) and peak resident memory (the child's ru_maxrss) of
    cdcr --help, cdcr info, cdcr simulate <Fig. 7c> --duration 0.3 --dt-out 0.001,
    python3 -c "import numpy", python3 -c "import numpy, cdcr",
and the SciPy solve_ivp baseline of the same Fig. 7c run (bench/scipy_fig7c.py, once, as
it takes seconds), with the ratio of the two whole-process times.

    /usr/bin/python3 bench/whole_process.py [--cli build/bin/cdcr] [--python-dir build/python] [--runs 21]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def measure(cmd, env=None, runs=21):
    """Median wall time [s], median CPU time (user + system) [s] and the largest peak RSS
    [MiB] of `runs` runs of cmd. The CPU time is the steadier one on a busy machine."""
    walls, cpus, rss = [], [], []
    for _ in range(runs):
        start = time.perf_counter()
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, status, usage = os.wait4(proc.pid, 0)
        walls.append(time.perf_counter() - start)
        err = proc.stderr.read().decode()
        proc.stderr.close()
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"whole_process: {' '.join(cmd)} failed: {err}")
        cpus.append(usage.ru_utime + usage.ru_stime)
        rss.append(usage.ru_maxrss / 1024)
    return statistics.median(walls), statistics.median(cpus), max(rss)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cli", default=os.path.join(ROOT, "build", "bin", "cdcr"))
    p.add_argument("--python-dir", default=os.path.join(ROOT, "build", "python"),
                   help="folder holding the package cdcr/ ('' : the installed one)")
    p.add_argument("--runs", type=int, default=21)
    p.add_argument("--no-scipy", action="store_true", help="skip the SciPy baseline")
    a = p.parse_args()
    py_env = dict(os.environ)
    py_env.pop("PYTHONPATH", None)
    if a.python_dir:
        py_env["PYTHONPATH"] = a.python_dir
    fig7c = os.path.join(ROOT, "examples", "paper", "fig7c_step_both.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        rows = [
            ("cdcr --help", [a.cli, "--help"], None),
            ("cdcr info", [a.cli, "info"], None),
            ("cdcr simulate fig7c (0.3 s, 301 rows)",
             [a.cli, "simulate", fig7c, "--duration", "0.3", "--dt-out", "0.001", "--out", os.path.join(tmp, "cdcr")], None),
            ("python3 -c 'import numpy'", [sys.executable, "-c", "import numpy"], py_env),
            ("python3 -c 'import numpy, cdcr'", [sys.executable, "-c", "import numpy, cdcr"], py_env),
        ]
        results = {}
        for name, cmd, env in rows:
            wall, cpu, rss = measure(cmd, env, a.runs)
            results[name] = (wall, cpu)
            print(f"{name:42s} {wall * 1e3:9.1f} ms wall {cpu * 1e3:9.1f} ms cpu {rss:7.1f} MiB peak")
        on, off = results["python3 -c 'import numpy, cdcr'"], results["python3 -c 'import numpy'"]
        print(f"{'import cdcr on top of numpy':42s} {(on[0] - off[0]) * 1e3:9.1f} ms wall {(on[1] - off[1]) * 1e3:9.1f} ms cpu")
        if not a.no_scipy:
            scipy = [sys.executable, os.path.join(HERE, "scipy_fig7c.py"), "--duration", "0.3", "--dt-out", "0.001",
                     "--out", os.path.join(tmp, "scipy")]
            wall, cpu, rss = measure(scipy, py_env, 1)
            print(f"{'SciPy solve_ivp fig7c (whole process)':42s} {wall * 1e3:9.1f} ms wall {cpu * 1e3:9.1f} ms cpu {rss:7.1f} MiB peak")
            ours = results["cdcr simulate fig7c (0.3 s, 301 rows)"]
            print(f"{'cdcr simulate is faster by':42s} {wall / ours[0]:9.0f} x wall {cpu / ours[1]:9.0f} x cpu")


if __name__ == "__main__":
    main()
