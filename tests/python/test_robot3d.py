"""The 3D drawing is the library's geometry: backbones from backbonePose, cables whose
polyline lengths are the library's cable lengths."""
import numpy as np

import cdcr
from cdcr import robot3d


def polyline_length(p):
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def test_straight_robot_is_a_vertical_line_with_cables_at_half_d():
    robot = cdcr.preset()
    g = robot3d.robot_geometry(robot, [0.0, 0.0], sheets=15)
    b = np.vstack(g["backbones"])
    np.testing.assert_array_equal(b[:, :2], 0.0)
    assert b[-1, 2] == sum(m.length for m in robot.modules)
    assert len(g["sheets"]) == 30
    d = robot.modules[0].cable_distance
    np.testing.assert_allclose(g["cables"]["1_1"][:, 0], d / 2, atol=1e-15)
    np.testing.assert_allclose(g["cables"]["2_1"][:, 1], d / 2, atol=1e-15)  # module 2 bends in y-z


def test_cable_polylines_have_the_library_cable_lengths():
    robot = cdcr.preset()
    q = [0.5, -0.4]
    g = robot3d.robot_geometry(robot, q, samples=401)
    L = cdcr.cable_lengths(robot, q)
    for i in range(robot.ncables):
        c = g["cables"][cdcr.cable_name(i)]
        # the polyline is a chord approximation of the offset curve (and jumps by 0 at module joints)
        assert abs(polyline_length(c) - L[i]) < 1e-6, (i, polyline_length(c), L[i])


def test_drawn_backbone_equals_backbone_pose():
    robot = cdcr.preset()
    q = [0.3, 0.8]
    fig = robot3d.fig_robot(robot, q)
    ax = fig.axes[0]
    x, y, z = ax.lines[1].get_data_3d()  # module 2's backbone
    s = np.linspace(0.0, robot.modules[1].length, robot3d.BACKBONE_SAMPLES)
    for i in (0, len(s) // 2, len(s) - 1):
        p, _ = cdcr.backbone_pose(robot, q, 1, s[i])
        np.testing.assert_array_equal([x[i], y[i], z[i]], p * 1e3)
    # the sheets: one collection of 2 arms x 15 sheets x 2 modules, the geometry's crosses
    g = robot3d.robot_geometry(robot, q)
    segs = np.asarray(ax.collections[0]._segments3d)
    assert segs.shape == (60, 2, 3)
    np.testing.assert_array_equal(segs[0], g["sheets"][0][0] * 1e3)
    np.testing.assert_array_equal(segs[-1], g["sheets"][-1][1] * 1e3)


def test_animation_writes_a_gif(tmp_path):
    from PIL import Image

    robot = cdcr.preset()
    t = np.linspace(0, 1, 50)
    ts = {"t": t, "theta1": 0.3 * np.sin(6 * t), "theta2": -0.2 * t}
    idx = robot3d.animate_run(robot, ts, str(tmp_path / "a.gif"), frames=5)
    assert list(idx) == [0, 12, 24, 36, 49]
    im = Image.open(tmp_path / "a.gif")
    assert im.n_frames == 5
