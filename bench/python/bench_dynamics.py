"""Vectorised dynamics from Python against a Python loop of single calls (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_dynamics.py
"""
import time

import numpy as np

import cdcr


def main():
    robot = cdcr.preset()
    rng = np.random.default_rng(1)
    S, n_loop = 100_000, 20_000
    q, qd, F = rng.uniform(-1, 1, (S, 2)), rng.uniform(-5, 5, (S, 2)), rng.uniform(0, 5, (S, 4))  # batch-first
    for _ in range(3):
        t = time.perf_counter()
        cdcr.forward_dynamics_batch(robot, q, qd)
        tb = (time.perf_counter() - t) / S
        t = time.perf_counter()
        cdcr.forward_dynamics_batch(robot, q, qd, tensions=F)
        tt = (time.perf_counter() - t) / S
        t = time.perf_counter()
        for i in range(n_loop):
            cdcr.forward_dynamics(robot, q[i], qd[i])
        tl = (time.perf_counter() - t) / n_loop
        print(f"N = 2: batch {tb * 1e9:.0f} ns/state ({1 / tb / 1e6:.2f} M states/s), with tensions {tt * 1e9:.0f} ns; "
              f"Python loop {tl * 1e6:.2f} us/call ({1 / tl / 1e3:.0f} k calls/s): batch {tl / tb:.0f}x faster")
    r8 = cdcr.uniform_robot(8, [0.3 * k for k in range(8)])
    q8, qd8 = rng.uniform(-1, 1, (S, 8)), rng.uniform(-1, 1, (S, 8))
    t = time.perf_counter()
    cdcr.forward_dynamics_batch(r8, q8, qd8)
    print(f"N = 8: batch {(time.perf_counter() - t) / S * 1e9:.0f} ns/state")


if __name__ == "__main__":
    main()
