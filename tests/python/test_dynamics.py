"""The module's kinematics and dynamics equal the CLI's `cdcr eval --json` (both call the
same library; JSON prints round-trip digits, so the comparison is exact)."""
import json

import numpy as np
import pytest

import cdcr
from conftest import run_cli

STATES = [
    ([0.3, -0.2], [1.0, 0.5], [2.0, 0.0, 0.0, 0.0]),
    ([0.0, 0.0], [0.0, 0.0], [0.0, 0.0, 0.0, 0.0]),   # exactly straight: the series branch
    ([1e-9, -0.7], [-3.0, 2.0], [0.0, 1.5, 4.0, 0.0]),
]


def fmt(v):
    return ",".join(repr(float(x)) for x in v)


@pytest.mark.parametrize("q,qd,F", STATES)
def test_dynamics_equal_cli_eval(cli, q, qd, F):
    ref = json.loads(run_cli(cli, "eval", "--q", fmt(q), "--qd", fmt(qd), "--tensions", fmt(F), "--json").stdout)
    robot = cdcr.preset("dcm-cdcr")
    M, c, K = cdcr.compute_all(robot, q, qd)
    np.testing.assert_array_equal(M, np.array(ref["M"]))
    np.testing.assert_array_equal(c, ref["c"])
    np.testing.assert_array_equal(K, ref["K"])
    np.testing.assert_array_equal(cdcr.mass_matrix(robot, q), np.array(ref["M"]))
    np.testing.assert_array_equal(cdcr.coriolis(robot, q, qd), ref["c"])
    np.testing.assert_array_equal(cdcr.potential_forces(robot, q), ref["K"])
    np.testing.assert_array_equal(cdcr.generalized_force(robot, F), ref["Q"])
    np.testing.assert_array_equal(cdcr.forward_dynamics(robot, q, qd, tensions=F), ref["qdd"])
    np.testing.assert_array_equal(cdcr.forward_dynamics(robot, q, qd, Q=ref["Q"]), ref["qdd"])
    assert cdcr.kinetic_energy(robot, q, qd) == ref["T"]
    assert cdcr.potential_energy(robot, q) == ref["U"]
    pos, rot = cdcr.tip_pose(robot, q)
    np.testing.assert_array_equal(pos, ref["tip"])
    np.testing.assert_array_equal(cdcr.cable_lengths(robot, q), ref["cable_lengths"])
    assert [cdcr.cable_name(i) for i in range(robot.ncables)] == ref["cables"]


def test_batch_equals_one_state_at_a_time(cli):
    """Batch-first: S states, one per row, q and qd (S, N), tensions (S, 2N); qdd, c, K (S, N)
    and M (S, N, N), row i equal to the single-state call on row i."""
    robot = cdcr.preset()
    rng = np.random.default_rng(7)
    S = 50
    q = rng.uniform(-1.0, 1.0, (S, 2))
    q[0, :] = 0.0
    qd = rng.uniform(-5.0, 5.0, (S, 2))
    F = rng.uniform(0.0, 5.0, (S, 4))
    qdd = cdcr.forward_dynamics_batch(robot, q, qd, tensions=F)
    assert qdd.shape == (S, 2)
    for i in range(S):
        np.testing.assert_array_equal(qdd[i], cdcr.forward_dynamics(robot, q[i], qd[i], tensions=F[i]))
    Q = np.stack([cdcr.generalized_force(robot, F[i]) for i in range(S)])
    np.testing.assert_array_equal(cdcr.forward_dynamics_batch(robot, q, qd, Q=Q), qdd)
    # a column-major (Fortran-ordered) array of the same shape means the same states
    np.testing.assert_array_equal(cdcr.forward_dynamics_batch(robot, np.asfortranarray(q), qd, Q=Q), qdd)
    M, c, K = cdcr.compute_all_batch(robot, q, qd)
    assert M.shape == (S, 2, 2) and c.shape == (S, 2) and K.shape == (S, 2)
    for i in (0, 17, S - 1):
        Mi, ci, Ki = cdcr.compute_all(robot, q[i], qd[i])
        np.testing.assert_array_equal(M[i], Mi)
        np.testing.assert_array_equal(c[i], ci)
        np.testing.assert_array_equal(K[i], Ki)
    # one state against the CLI as well
    ref = json.loads(run_cli(cli, "eval", "--q", fmt(q[3]), "--qd", fmt(qd[3]), "--tensions", fmt(F[3]),
                             "--json").stdout)
    np.testing.assert_array_equal(qdd[3], ref["qdd"])


def test_wrong_shapes_are_value_errors_naming_the_argument():
    robot = cdcr.preset()
    with pytest.raises(ValueError, match=r"q: expected 2 values, got 3"):
        cdcr.mass_matrix(robot, [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match=r"tensions: expected 4 values, got 2"):
        cdcr.forward_dynamics(robot, [0, 0], [0, 0], tensions=[1, 2])
    with pytest.raises(ValueError, match=r"qd: expected shape \(5, 2\) \(S = 5 states, one per row; .*\), got \(4, 2\)$"):
        cdcr.forward_dynamics_batch(robot, np.zeros((5, 2)), np.zeros((4, 2)))


def test_the_transposed_batch_layout_is_an_error_not_a_silent_transpose():
    """One state per column, (N, S), is refused with the expected shape and the fix, for
    every batch argument; so is a 1-D array."""
    robot = cdcr.preset()
    S = 5
    with pytest.raises(ValueError, match=r"^q: expected shape \(S, 2\) \(S states, one per row; N = nq angles \[rad\]\), "
                                         r"got \(2, 5\): one state per column; pass q.T$"):
        cdcr.forward_dynamics_batch(robot, np.zeros((2, S)), np.zeros((2, S)))
    with pytest.raises(ValueError, match=r"^qd: expected shape \(5, 2\) .*got \(2, 5\): one state per column; pass qd.T$"):
        cdcr.compute_all_batch(robot, np.zeros((S, 2)), np.zeros((2, S)))
    with pytest.raises(ValueError, match=r"^tensions: expected shape \(5, 4\) .*got \(4, 5\): one state per column; pass tensions.T$"):
        cdcr.forward_dynamics_batch(robot, np.zeros((S, 2)), np.zeros((S, 2)), tensions=np.zeros((4, S)))
    with pytest.raises(ValueError, match=r"^Q: expected shape \(5, 2\) .*got \(2, 5\): one state per column; pass Q.T$"):
        cdcr.forward_dynamics_batch(robot, np.zeros((S, 2)), np.zeros((S, 2)), Q=np.zeros((2, S)))
    with pytest.raises(ValueError, match=r"^q: expected a 2-D array of shape \(S, 2\) .*got shape \(2,\)$"):
        cdcr.forward_dynamics_batch(robot, np.zeros(2), np.zeros(2))
    # a 3-module robot: (3, 7) for (7, 3)
    r3 = cdcr.uniform_robot(3, [0.0, 2.0, 4.0])
    with pytest.raises(ValueError, match=r"got \(3, 7\): one state per column; pass q.T$"):
        cdcr.forward_dynamics_batch(r3, np.zeros((3, 7)), np.zeros((3, 7)))
    assert cdcr.forward_dynamics_batch(r3, np.zeros((7, 3)), np.zeros((7, 3))).shape == (7, 3)


def test_backbone_points_equal_backbone_pose_and_end_at_the_tip():
    robot = cdcr.preset()
    q = [0.4, -0.6]
    s = np.linspace(0.0, robot.modules[1].length, 7)
    pos, rot = cdcr.backbone_points(robot, q, 1, s)
    for i, si in enumerate(s):
        p, R = cdcr.backbone_pose(robot, q, 1, si)
        np.testing.assert_array_equal(pos[i], p)
        np.testing.assert_array_equal(rot[i], R)
    np.testing.assert_array_equal(pos[-1], cdcr.tip_pose(robot, q)[0])
    tips, _ = cdcr.module_tips(robot, q)
    np.testing.assert_array_equal(tips[1], pos[-1])


def test_robot_fields_edit_in_place_and_round_trip_through_yaml():
    robot = cdcr.preset()
    robot.modules[1].mass = 0.03
    assert robot.modules[1].mass == 0.03
    again = cdcr.parse_robot_yaml(robot.to_yaml())
    assert again.modules[1].mass == 0.03
    np.testing.assert_array_equal(cdcr.mass_matrix(again, [0.2, 0.1]), cdcr.mass_matrix(robot, [0.2, 0.1]))
    assert not np.array_equal(cdcr.mass_matrix(robot, [0.2, 0.1]), cdcr.mass_matrix(cdcr.preset(), [0.2, 0.1]))


def test_docstrings_come_from_the_header_comments(source_dir):
    header = open(f"{source_dir}/include/cdcr/model/robot.hpp").read()
    for field in ("length", "mass", "bending_stiffness", "cable_distance"):
        doc = getattr(cdcr.Module, field).__doc__
        assert doc.endswith("]") and doc[:40] in header, (field, doc)  # the unit and the header's words
    assert "M^-1 (Q - c - K - D qd)" in cdcr.forward_dynamics.__doc__


def test_batch_call_releases_the_gil():
    """While a long batch call runs in a thread, the main thread keeps running Python: the
    longest pause between its loop iterations is far shorter than the call."""
    import threading
    import time

    robot = cdcr.preset()
    S = 300_000  # about 0.2 s
    q = np.full((S, 2), 0.3)
    qd = np.zeros((S, 2))
    done = {}

    def work():
        t = time.perf_counter()
        cdcr.forward_dynamics_batch(robot, q, qd)
        done["call"] = time.perf_counter() - t

    th = threading.Thread(target=work)
    th.start()
    last, gap = time.perf_counter(), 0.0
    while th.is_alive():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    th.join()
    assert done["call"] > 0.05
    assert gap < 0.5 * done["call"], (gap, done["call"])


def test_natural_modes_equal_cli_info_and_the_closed_form(cli):
    robot = cdcr.preset("dcm-cdcr")
    modes = cdcr.natural_modes(robot)
    assert [m.dominant_module for m in modes] == [0, 1]
    # The lines `cdcr info` prints (4 decimals in Hz) come from the same function.
    info = run_cli(cli, "info").stdout
    for i, m in enumerate(modes):
        assert f"mode {i + 1}: {m.frequency:10.4f} Hz" in info
    # docs/model.md: module 2's small-angle oscillator, k = EI/l - m g l/12, J = m l^2/36 + I_x/4.
    mod = robot.modules[1]
    l = mod.length
    k = mod.bending_stiffness / l - mod.mass * 9.81 * l / 12
    J = mod.mass * l * l / 36 + mod.inertia[0] / 4
    assert modes[1].omega_squared == pytest.approx(k / J, rel=1e-9)
    np.testing.assert_allclose(np.abs(modes[1].shape), [0.0, 1.0], atol=1e-12)
    same = cdcr.natural_modes(robot, q=[0.0, 0.0])
    assert [m.omega_squared for m in same] == [m.omega_squared for m in modes]
    with pytest.raises(ValueError):
        cdcr.natural_modes(robot, q=[0.0])
