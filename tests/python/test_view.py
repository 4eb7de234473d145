"""The viewer's Python side (cdcr.viewer): the frames it stores are the library's
backbonePose, the encodings round-trip to their stated resolution, decimation keeps the
samples it says, and bad folders raise ViewError before anything is written. The page
itself is tested in headless Chromium (tests/viewer/viewer.test.mjs)."""
import base64
import json
import os
import re
import zlib

import numpy as np
import pytest

import cdcr
from cdcr import plot, viewer
from conftest import run_cli


def _decode(text, dtype):
    return np.frombuffer(zlib.decompress(base64.b64decode(text)), dtype=dtype)


@pytest.fixture(scope="module")
def step_run(cli, source_dir, tmp_path_factory):
    d = tmp_path_factory.mktemp("view") / "step"
    run_cli(cli, "simulate", os.path.join(source_dir, "examples/paper/fig7c_step_both.yaml"), "--out", str(d),
            "--duration", "0.05")
    return str(d)


def test_quaternions_give_back_the_rotations():
    rng = np.random.default_rng(1)
    robot = cdcr.preset()
    for q in rng.uniform(-2.5, 2.5, size=(20, 2)):
        _, R = cdcr.backbone_pose(robot, q, 1, 0.07)
        x, y, z, w = viewer._quaternions(R)
        Rq = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                       [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                       [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        np.testing.assert_allclose(Rq, R, atol=1e-14)


def test_node_frames_are_the_librarys_backbone_poses(step_run):
    g, robot = viewer.read_geometry(os.path.join(step_run, "geometry.json"))
    Q = np.array([[0.0, 0.0], [0.3, -0.7], [-1.2, 2.0]])
    P, R = viewer.node_frames(robot, g, Q)
    for f, q in enumerate(Q):
        for i, n in enumerate(g["nodes"]):
            p, r = cdcr.backbone_pose(robot, q, n["module"] - 1, n["s"])
            np.testing.assert_array_equal(P[f, i], p)
            np.testing.assert_array_equal(R[f, i], r)
        # The last node is the robot's tip, exactly.
        np.testing.assert_array_equal(P[f, -1], cdcr.tip_pose(robot, q)[0])


def test_position_encoding_resolves_a_tenth_of_a_nanometre():
    rng = np.random.default_rng(2)
    P = rng.uniform(-0.18, 0.18, size=(5, 32, 3))
    R = np.broadcast_to(np.eye(3), (5, 32, 3, 3))
    enc = viewer.encode_frames(P, R)
    back = _decode(enc["positions"], "<i4").astype(float).reshape(P.shape) * enc["unit"]
    assert enc["unit"] == 2.0 ** -enc["exponent"] and enc["unit"] < 2.5e-10
    assert np.max(np.abs(back - P)) <= enc["unit"] / 2
    quats = _decode(enc["quaternions"], "<i2").reshape(5, 32, 4)
    assert np.all(quats[..., 3] == 32767)


def test_frame_samples_keep_all_or_every_nth_and_the_last():
    np.testing.assert_array_equal(viewer.frame_samples(5, 10), np.arange(5))
    idx = viewer.frame_samples(10001, 1001)
    assert len(idx) == 1001 and idx[0] == 0 and idx[-1] == 10000
    assert set(np.diff(idx)) == {10}
    idx = viewer.frame_samples(10001, 1000)  # stride 11, and the last sample
    assert len(idx) == 911 and idx[-1] == 10000 and set(np.diff(idx)[:-1]) == {11}
    idx = viewer.frame_samples(10, 4)
    assert list(idx) == [0, 3, 6, 9]


def test_view_writes_one_self_contained_page(step_run, tmp_path):
    out = cdcr.view(step_run, tmp_path / "page.html")
    assert out == str(tmp_path / "page.html")
    text = open(out).read()
    assert "<script src" not in text and "http://" not in text.split("cdcr-data")[0]
    data = json.loads(re.search(r'<script type="application/json" id="cdcr-data">(.*?)</script>', text, re.S).group(1))
    assert data["kind"] == "response" and len(data["runs"]) == 1
    run = data["runs"][0]
    ts = plot.read_csv(os.path.join(step_run, "timeseries.csv"))
    t = _decode(run["columns"]["t"], "<f8")
    assert run["samples"] == len(t) == 501 and run["frames"]["count"] == 501
    np.testing.assert_array_equal(_decode(run["columns"]["theta1"], "<f8"), ts["theta1"])
    assert data["geometries"][0]["format"] == "cdcr-geometry"


def test_bad_folders_raise_before_writing(step_run, tmp_path):
    out = tmp_path / "never.html"
    with pytest.raises(viewer.ViewError, match="not a folder"):
        cdcr.view(tmp_path / "missing", out)
    bad = tmp_path / "bad"
    bad.mkdir()
    for f in ("timeseries.csv", "geometry.json"):
        (bad / f).write_text(open(os.path.join(step_run, f)).read())
    g = json.loads((bad / "geometry.json").read_text())
    g["version"] = 99
    (bad / "geometry.json").write_text(json.dumps(g))
    with pytest.raises(viewer.ViewError, match="version 99"):
        cdcr.view(bad, out)
    g["version"] = 1
    g["nodes"][3]["s"] = 1.0
    (bad / "geometry.json").write_text(json.dumps(g))
    with pytest.raises(viewer.ViewError, match=r"nodes\[3\]: .* not on the robot"):
        cdcr.view(bad, out)
    g["nodes"][3]["s"] = 0.018
    g["robot"]["modules"][1]["length"] = -0.09
    (bad / "geometry.json").write_text(json.dumps(g))
    with pytest.raises(viewer.ViewError, match="robot: .*length"):
        cdcr.view(bad, out)
    (bad / "geometry.json").write_text('{"format": "cdcr-geometry", ')
    with pytest.raises(viewer.ViewError, match=r"geometry\.json:1: not valid JSON"):
        cdcr.view(bad, out)
    (bad / "geometry.json").write_text(open(os.path.join(step_run, "geometry.json")).read())
    ts = open(os.path.join(step_run, "timeseries.csv")).read()
    (bad / "timeseries.csv").write_text(ts.replace("t,theta1,", "t,angle1,", 1))
    with pytest.raises(viewer.ViewError, match="no column 'theta1'"):
        cdcr.view(bad, out)
    (bad / "timeseries.csv").write_text(ts)
    with pytest.raises(viewer.ViewError, match="max-frames"):
        cdcr.view(step_run, out, max_frames=1)
    assert not out.exists()


def test_a_pcc_run_is_drawn_with_its_own_shape(tmp_path):
    # The nodes come from the model's coordinates in the table (q<k>_<j>): the sub-segment
    # arcs, not the cc arcs of the module angles. The drawn tip is the table's tip.
    import json
    import subprocess
    cli = os.environ["CDCR_CLI"]
    src = os.environ["CDCR_SOURCE_DIR"]
    for kind, args in [("simulate", ["simulate", f"{src}/examples/paper/fig7c_step_both.yaml", "--duration", "0.01",
                                     "--set", "model.type=pcc", "--set", "model.segments=3",
                                     "--set", "integrator.method=generalized_alpha", "--set", "integrator.step=1e-4"]),
                       ("static", ["static", "--robot", str(tmp_path / "pcc.yaml"), "--cables", "1_1,2_1", "--tension", "0:20:5"])]:
        (tmp_path / "pcc.yaml").write_text(open(f"{src}/examples/robots/dcm_cdcr.yaml").read() + "model: {type: pcc, segments: 3}\n")
        run = tmp_path / kind
        r = subprocess.run([cli, *args, "--out", str(run)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        g, robot = viewer.read_geometry(str(run / "geometry.json"))
        assert g["model"] == "piecewise-constant-curvature"
        assert g["state"][:4] == ["q1_1", "q1_2", "q1_3", "q2_1"]
        table = viewer._read_table(str(run / ("timeseries.csv" if kind == "simulate" else "static.csv")))
        Q = np.column_stack([table[c] for c in g["state"]])
        P, R = viewer.node_frames(robot, g, Q)
        plant = cdcr.make_plant(robot)
        for f in (0, len(Q) - 1):
            tip = np.array([table["tip_x"][f], table["tip_y"][f], table["tip_z"][f]])
            np.testing.assert_allclose(P[f, -1], tip, atol=1e-12)
            np.testing.assert_allclose(plant.module_angles(Q[f]), [table["theta1"][f], table["theta2"][f]], atol=1e-14)
        # Off the uniform arcs: the sub-segments differ, and the cc arcs of the angles would be wrong.
        assert np.abs(np.diff(Q[-1][:3])).max() > 1e-6
        out = tmp_path / f"{kind}.html"
        v = subprocess.run([cli, "view", str(run), "--out", str(out)], capture_output=True, text=True)
        assert v.returncode == 0, v.stderr
        assert out.stat().st_size > 100_000


def test_a_cosserat_run_is_drawn_with_the_rods_shape_and_a_static_sweep_is_refused(tmp_path):
    # A dynamics run of the cosserat model lists the strain rod's coordinates (three per
    # segment): the drawn tip is the table's, and module 1's node frames turn about the
    # backbone by its twist, which the sheets and holes (attached to the frames) show.
    import subprocess
    cli = os.environ["CDCR_CLI"]
    src = os.environ["CDCR_SOURCE_DIR"]
    run = tmp_path / "rod"
    r = subprocess.run([cli, "simulate", f"{src}/examples/paper/fig7c_step_both.yaml", "--duration", "0.02",
                        "--set", "model.type=cosserat", "--set", "model.segments=2",
                        "--set", "integrator.method=generalized_alpha", "--set", "integrator.step=1e-4",
                        "--out", str(run)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    g, robot = viewer.read_geometry(str(run / "geometry.json"))
    assert g["model"] == "cosserat" and robot.model.type == cdcr.ModelType.cosserat
    assert len(g["state"]) == 12 and g["state"][:3] == ["q1_1", "q1_2", "q1_3"]
    table = viewer._read_table(str(run / "timeseries.csv"))
    Q = np.column_stack([table[c] for c in g["state"]])
    P, R = viewer.node_frames(robot, g, Q)
    f = len(Q) - 1
    np.testing.assert_allclose(P[f, -1], [table["tip_x"][f], table["tip_y"][f], table["tip_z"][f]], atol=1e-12)
    twist = Q[f][2] + Q[f][5]  # psi of module 1's two segments
    assert abs(twist) > 1e-6
    end1 = max(i for i, n in enumerate(g["nodes"]) if n["module"] == 1)
    plant = cdcr.make_plant(robot)
    p, rot = plant.backbone_points(Q[f], 0, [robot.modules[0].length])
    np.testing.assert_allclose(R[f, end1], rot[0], atol=1e-12)
    out = tmp_path / "rod.html"
    v = subprocess.run([cli, "view", str(run), "--out", str(out)], capture_output=True, text=True)
    assert v.returncode == 0, v.stderr
    # A static sweep by shooting holds no rod shape: refused, naming why, nothing written.
    (tmp_path / "rod.yaml").write_text(open(f"{src}/examples/robots/dcm_cdcr.yaml").read() + "model: {type: cosserat}\n")
    st = tmp_path / "static"
    r = subprocess.run([cli, "static", "--robot", str(tmp_path / "rod.yaml"), "--cables", "1_1", "--tension", "0:10:5",
                        "--out", str(st)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "static.html"
    v = subprocess.run([cli, "view", str(st), "--out", str(out)], capture_output=True, text=True)
    assert v.returncode == 2 and "static sweep of the cosserat model" in v.stderr
    assert not out.exists()
