"""Tracking and IK from Python: a tracking file equals `cdcr track`'s CSV, IK round trips
through the forward kinematics, inverse dynamics inverts forward dynamics."""
import csv
import os

import cdcr
import numpy as np
import pytest

from conftest import run_cli


def test_track_equals_the_cli(cli, source_dir, tmp_path):
    f = os.path.join(source_dir, "examples", "paper", "track_p2p.yaml")
    over = ["duration=0.3"]
    run = cdcr.track(f, over)
    out = tmp_path / "trk"
    run_cli(cli, "track", f, "--out", str(out), "--set", over[0])
    rows = list(csv.DictReader(open(out / "timeseries.csv")))
    assert list(rows[0].keys()) == run.names
    for name in ["t", "theta1_d", "theta2", "tip_x", "tip_x_d", "F1_1", "L2_2", "tip_error"]:
        np.testing.assert_array_equal(run[name], [float(r[name]) for r in rows])
    import json

    def untimed(d):  # wall and build times differ between two runs; everything else may not
        d = dict(d)
        d.pop("wall_time", None)
        d["trajectory"] = {k: v for k, v in d["trajectory"].items() if k != "build_time"}
        return d

    assert untimed(run.summary) == untimed(json.loads((out / "summary.json").read_text()))
    assert run.status == "ok"


def test_ik_round_trip_and_nearest_point():
    robot = cdcr.preset()
    q = np.array([0.31, -0.42])
    target = cdcr.tip_pose(robot, q)[0]
    r = cdcr.solve_ik(robot, target)
    assert r.status == "converged"
    assert np.linalg.norm(cdcr.tip_pose(robot, r.theta)[0] - target) < 1e-9
    far = np.array([0.0, 0.0, 1.0])  # 1 m up: beyond the 0.18 m robot
    r = cdcr.solve_ik(robot, far)
    assert r.status == "nearest_point" and r.distance > 0.8


def test_inverse_dynamics_inverts_forward_dynamics():
    robot = cdcr.preset()
    q, qd, qdd = np.array([0.2, -0.1]), np.array([0.5, 1.0]), np.array([3.0, -2.0])
    Q = cdcr.inverse_dynamics(robot, q, qd, qdd)
    np.testing.assert_allclose(cdcr.forward_dynamics(robot, q, qd, Q=Q), qdd, rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="qdd: expected 2 values"):
        cdcr.inverse_dynamics(robot, q, qd, [1.0])


def test_workspace_sample_shapes():
    theta, tip = cdcr.sample_workspace(cdcr.preset(), per_module=5)
    assert theta.shape == (25, 2) and tip.shape == (25, 3)
