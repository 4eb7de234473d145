"""The library's own guards seen from Python: the checks the CLI makes hold for every entry
point of the module (a robot edited after construction, negative or non-finite tensions,
non-finite states and commands), with the same messages."""
import math

import numpy as np
import pytest

import cdcr


def edited(field, value, module=0):
    robot = cdcr.preset()
    setattr(robot.modules[module], field, value)
    return robot


BAD_EDITS = [("mass", -1.0, "modules[0].mass"), ("length", 0.0, "modules[0].length"),
             ("bending_stiffness", math.nan, "modules[0].bending_stiffness"), ("cable_distance", -0.01, "modules[0].cable_distance")]


@pytest.mark.parametrize("field,value,name", BAD_EDITS)
def test_a_robot_edited_after_construction_is_refused_by_every_function(field, value, name):
    robot = edited(field, value)
    q, qd = np.array([0.1, -0.2]), np.zeros(2)
    calls = [
        lambda: cdcr.mass_matrix(robot, q),
        lambda: cdcr.coriolis(robot, q, qd),
        lambda: cdcr.potential_forces(robot, q),
        lambda: cdcr.compute_all(robot, q, qd),
        lambda: cdcr.forward_dynamics(robot, q, qd),
        lambda: cdcr.kinetic_energy(robot, q, qd),
        lambda: cdcr.potential_energy(robot, q),
        lambda: cdcr.tip_pose(robot, q),
        lambda: cdcr.cable_lengths(robot, q),
        lambda: cdcr.generalized_force(robot, [1.0, 0.0, 0.0, 0.0]),
        lambda: cdcr.allocate_tensions(robot, [0.1, 0.0]),
    ]
    for call in calls:
        with pytest.raises(ValueError, match=name.replace("[", r"\[").replace("]", r"\]")):
            call()


@pytest.mark.parametrize("F", [[-1.0, 0, 0, 0], [0, math.nan, 0, 0], [0, 0, math.inf, 0], [0, 0, 0, -1e-300]])
def test_tensions_must_be_finite_and_non_negative_as_in_the_cli(F):
    robot = cdcr.preset()
    with pytest.raises(ValueError, match=r"tensions: cable \d_\d has .* N, but cables can only pull"):
        cdcr.generalized_force(robot, F)
    with pytest.raises(ValueError, match="cables can only pull"):
        cdcr.forward_dynamics(robot, np.zeros(2), np.zeros(2), tensions=F)


@pytest.mark.parametrize("u", [[math.nan, 0.0], [0.0, math.inf], [-math.inf, 1.0]])
def test_allocate_tensions_refuses_non_finite_commands(u):
    with pytest.raises(ValueError, match="u: must be finite"):
        cdcr.allocate_tensions(cdcr.preset(), u)


@pytest.mark.parametrize("q", [[math.nan, 0.0], [0.0, math.inf]])
def test_states_must_be_finite(q):
    robot = cdcr.preset()
    for call in (lambda: cdcr.mass_matrix(robot, q), lambda: cdcr.tip_pose(robot, q),
                 lambda: cdcr.forward_dynamics(robot, q, [0.0, 0.0])):
        with pytest.raises(ValueError, match="q: must be finite"):
            call()


def test_valid_calls_are_unchanged():
    robot = cdcr.preset()
    F, ok = cdcr.allocate_tensions(robot, [0.5, -0.5])
    assert np.all(np.isfinite(F)) and np.all(F >= 0)
    assert np.all(np.isfinite(cdcr.forward_dynamics(robot, [0.1, 0.2], [0.0, 0.0], tensions=[1.0, 0.0, 0.0, 2.0])))


# --------------------------------------------------------------------------------------
# cdcr view: hostile run folders and arguments end as ViewError (exit 2), nothing written
# --------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def view_run(tmp_path_factory):
    import os
    import subprocess
    d = tmp_path_factory.mktemp("view_guards") / "step"
    r = subprocess.run([os.environ["CDCR_CLI"], "simulate", os.environ["CDCR_SOURCE_DIR"] + "/examples/paper/fig7c_step_both.yaml",
                        "--out", str(d), "--duration", "0.02"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d


def _copy_run(src, dst):
    dst.mkdir()
    for f in ("timeseries.csv", "geometry.json", "summary.json"):
        (dst / f).write_bytes((src / f).read_bytes())
    return dst


def test_view_refuses_unusable_out_before_reading_the_run(view_run, tmp_path):
    import os
    from cdcr import viewer
    (tmp_path / "a_file").write_text("x")
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    link = tmp_path / "link.html"
    link.symlink_to(tmp_path / "a_file")
    cases = [("", "--out: an empty file name"), (str(tmp_path), "a folder, not a file name"),
             (str(tmp_path) + "/sub/", "a folder, not a file name"), ("/dev/null", "not a regular file"),
             (str(fifo), "not a regular file"), (str(link), "not a regular file"),
             (str(tmp_path / "a_file" / "x.html"), "cannot create a file"), ("/proc/x/view.html", "cannot create a file")]
    for out, message in cases:
        with pytest.raises(viewer.ViewError, match=message):
            cdcr.view(view_run, out)
    assert (tmp_path / "a_file").read_text() == "x"
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")
    assert sorted(os.listdir(view_run)) == sorted(["timeseries.csv", "geometry.json", "summary.json", ".cdcr-run", "provenance.json", "inputs"])


def test_view_refuses_special_and_malformed_run_files(view_run, tmp_path):
    import json
    import os
    from cdcr import viewer
    out = tmp_path / "never.html"
    cases = []
    d = _copy_run(view_run, tmp_path / "fifo_series")
    (d / "timeseries.csv").unlink()
    os.mkfifo(d / "timeseries.csv")  # must not block
    cases.append((d, "timeseries.csv: not a regular file"))
    d = _copy_run(view_run, tmp_path / "latin1")
    (d / "timeseries.csv").write_bytes((view_run / "timeseries.csv").read_bytes().replace(b"theta1", b"th\xe9ta1", 1))
    cases.append((d, r"timeseries.csv:1: byte 0xE9 is not valid UTF-8"))
    d = _copy_run(view_run, tmp_path / "latin1_json")
    (d / "geometry.json").write_bytes(b'{"format": "cdcr-geometry\xff"}')
    cases.append((d, r"geometry.json:1: byte 0xFF is not valid UTF-8"))
    d = _copy_run(view_run, tmp_path / "deep_json")
    (d / "geometry.json").write_text("[" * 100000 + "]" * 100000)
    cases.append((d, "nested too deeply"))
    d = _copy_run(view_run, tmp_path / "nan_json")
    g = json.loads((view_run / "geometry.json").read_text())
    g["robot"]["gravity"] = "NaN"
    (d / "geometry.json").write_text(json.dumps(g).replace('"NaN"', "NaN"))
    cases.append((d, "NaN is not a JSON number"))
    d = _copy_run(view_run, tmp_path / "state_objects")
    g = json.loads((view_run / "geometry.json").read_text())
    g["state"] = [["theta1"], {"a": 1}]
    (d / "geometry.json").write_text(json.dumps(g))
    cases.append((d, "state: expected column names"))
    d = _copy_run(view_run, tmp_path / "many_nodes")
    g = json.loads((view_run / "geometry.json").read_text())
    g["nodes"] = [{"module": 1, "s": 0.0}] * 20000
    (d / "geometry.json").write_text(json.dumps(g))
    cases.append((d, "nodes: 20000, above the limit of 10000"))
    d = _copy_run(view_run, tmp_path / "summary_list")
    (d / "summary.json").write_text("[1, 2]")
    cases.append((d, None))  # a summary without a status is no status: the page is written
    d = _copy_run(view_run, tmp_path / "summary_status")
    (d / "summary.json").write_text('{"status": {"a": 1}}')
    cases.append((d, "status: expected a text"))
    d = _copy_run(view_run, tmp_path / "dup_header")
    ts = (view_run / "timeseries.csv").read_text()
    (d / "timeseries.csv").write_text(ts.replace("t,theta1,theta2,", "t,theta1,theta1,", 1))
    cases.append((d, "a column name appears twice"))
    for run, message in cases:
        if message is None:
            assert os.path.exists(cdcr.view(run, tmp_path / (run.name + ".html")))
            continue
        with pytest.raises(viewer.ViewError, match=message):
            cdcr.view(run, out)
        assert not out.exists()


def test_view_refuses_comparison_rows_that_leave_the_run_folder(tmp_path):
    from cdcr import viewer
    d = tmp_path / "cmp"
    (d / "runs").mkdir(parents=True)
    for c, s in (("..", "x"), ("a/../../b", "x"), ("ok", "."), ("ok", "")):
        (d / "comparison.csv").write_text(f"controller,scenario,status\n{c},{s},ok\n")
        with pytest.raises(viewer.ViewError, match="is not a run's folder name"):
            cdcr.view(d, tmp_path / "never.html")
    assert not (tmp_path / "never.html").exists()


def test_view_max_frames_is_a_bounded_whole_number(view_run, tmp_path):
    import subprocess
    import os
    for bad in ("1", "0", "-5", "abc", "1e9", " 5", "٣", "1_000", "99999999999999999999", "2000001"):
        r = subprocess.run([os.environ["CDCR_CLI"], "view", str(view_run), "--out", str(tmp_path / "v.html"), "--max-frames", bad],
                           capture_output=True, text=True)
        assert r.returncode == 2, (bad, r.stderr)
        assert "--max-frames: need a whole number in 2..1000000" in r.stderr, (bad, r.stderr)
        assert not (tmp_path / "v.html").exists()
