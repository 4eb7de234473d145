"""Editing a robot from Python: vector fields edit in place, modules and cables by the files'
1-based names, and readable reprs; the recipe that opens docs/python.md runs as written."""
import contextlib
import io
import os
import re

import numpy as np
import pytest

import cdcr


def test_vector_fields_edit_in_place():
    robot = cdcr.preset()
    q = [0.3, -0.2]
    before = cdcr.mass_matrix(robot, q)
    inertia = np.array(robot.modules[0].inertia)
    robot.modules[0].inertia *= 1.1                      # failed before: "output array is read-only"
    np.testing.assert_array_equal(robot.modules[0].inertia, inertia * 1.1)
    robot.module(2).inertia[1] = 2 * robot.module(2).inertia[1]
    # the same robot built by assignment has the same dynamics
    ref = cdcr.preset()
    ref.modules[0].inertia = inertia * 1.1
    ref.modules[1].inertia = robot.modules[1].inertia.copy()
    np.testing.assert_array_equal(cdcr.mass_matrix(robot, q), cdcr.mass_matrix(ref, q))
    assert not np.array_equal(cdcr.mass_matrix(robot, q), before)
    robot.gravity[2] = 0.0
    np.testing.assert_array_equal(robot.gravity, [0.0, 0.0, 0.0])
    # without gravity the potential forces are the elastic ones only: K = E I theta / l
    K = cdcr.potential_forces(robot, q)
    np.testing.assert_allclose(K, [m.bending_stiffness * qk / m.length for m, qk in zip(robot.modules, q)], rtol=1e-12)
    # a view keeps its robot alive
    view = cdcr.preset().modules[0].inertia
    view *= 2.0
    assert np.all(np.isfinite(view))
    sheets = robot.modules[0].sheets
    sheets.inertia[0] = 1e-7
    assert robot.modules[0].sheets.inertia[0] == 1e-7


def test_modules_and_cables_by_their_one_based_names():
    robot = cdcr.uniform_robot(3, [0.0, 2.0, 4.0])
    robot.module(1).mass = 0.05
    assert robot.modules[0].mass == 0.05
    robot.module(3).length = 0.2
    assert robot.modules[2].length == 0.2
    with pytest.raises(IndexError, match=r"module: k = 0 outside 1\.\.3 \(counted from 1 as in the files"):
        robot.module(0)
    with pytest.raises(IndexError, match=r"k = 4 outside 1\.\.3"):
        robot.module(4)
    assert [robot.cable_index(cdcr.cable_name(i)) for i in range(robot.ncables)] == list(range(6))
    assert robot.cable_index("2_1") == 2
    with pytest.raises(ValueError, match=r"no cable named '4_1' on this robot \(names 1_1 \.\. 3_2\)"):
        robot.cable_index("4_1")


def test_reprs_show_the_values(source_dir):
    robot = cdcr.preset()
    for obj in (robot, robot.modules, robot.modules[0]):
        assert "object at 0x" not in repr(obj)
    assert repr(robot).startswith("Robot('dcm-cdcr', 2 modules (1..2), lengths [")
    assert "plane angles [0, 90] deg" in repr(robot)
    assert f"mass={robot.modules[0].mass!r}" in repr(robot.modules[0])
    assert repr(robot.modules).startswith("ModuleList([Module(length=")
    eq = cdcr.solve_equilibrium(robot, cdcr.generalized_force(robot, [2.0, 0, 0, 0]))
    r = repr(eq)
    assert r.startswith("Equilibrium(q=[") and f"iterations={eq.iterations}" in r and "converged=True" in r
    assert float(re.search(r"q=\[([^,]+),", r).group(1)) == eq.q[0]
    study_metrics = _one_metrics(source_dir)
    r = repr(study_metrics)
    assert r.startswith("ControlMetrics(itae=")
    for name in ("itae", "iae", "ise", "itse", "overshoot", "rise_time", "settling_time", "steady_state_error",
                 "peak_tension", "control_effort"):
        value = float(re.search(rf"\b{name}=([^,)]+)", r).group(1))
        assert value == getattr(study_metrics, name) or (np.isnan(value) and np.isnan(getattr(study_metrics, name)))
    run = cdcr.simulate(f"{source_dir}/examples/paper/fig7a_step_cable11.yaml", ["duration=0.01"])
    assert repr(run).startswith("Run('fig7a_step_cable11', ok, ")


def _one_metrics(source_dir):
    """The ControlMetrics of a short PID run of Fig. 15a."""
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "study.yaml")
        with open(path, "w") as f:
            f.write(f"name: r\nscenarios: [{source_dir}/examples/paper/fig15a_module1.yaml]\n"
                    "controllers:\n  - {label: PID, set: [controller.preset=PID, duration=0.2]}\n")
        return cdcr.compare(path)["rows"][0]["metrics"]


def python_recipe(source_dir):
    """The first python block of docs/python.md."""
    text = open(os.path.join(source_dir, "docs", "python.md")).read()
    return re.search(r"```python\n(.*?)```", text, re.S).group(1)


def test_the_docs_recipe_runs(source_dir, monkeypatch):
    monkeypatch.chdir(source_dir)
    code = python_recipe(source_dir)
    assert "robot.module(1)" in code and "cdcr.simulate" in code
    out = io.StringIO()
    ns = {}
    with contextlib.redirect_stdout(out):
        exec(compile(code, "docs/python.md", "exec"), ns)
    lines = out.getvalue().splitlines()
    assert [line.split(":")[0] for line in lines] == ["nominal", "softer"], lines
    nominal, softer = ns["nominal"].summary["metrics"], ns["softer"].summary["metrics"]
    # the edits reached the simulated robot: the softer module 1 needs less tension to hold
    # the same angle, so the loop (same gains) leaves a smaller error
    edited = ns["f"].closed_loop.plant.robot.modules[0]
    assert edited.bending_stiffness == 0.5 * cdcr.preset().modules[0].bending_stiffness
    np.testing.assert_array_equal(edited.inertia, 1.5 * cdcr.preset().modules[0].inertia)
    assert softer["peak_tension"] < nominal["peak_tension"] and softer["ITAE"] < nominal["ITAE"]
    assert lines[1] == (f"softer: ITAE {softer['ITAE']:.4g} rad s^2, steady-state error "
                        f"{softer['steady_state_error']:.3g} rad, peak tension {softer['peak_tension']:.3g} N")


def test_uniform_robots_in_robot_and_scenario_files(tmp_path, source_dir):
    """`uniform: {modules, plane_angles_deg}` in a robot file or a scenario's robot is
    uniform_robot(n, plane_angles); its errors name the key."""
    import math
    robot = cdcr.parse_robot_yaml("uniform: {modules: 3, plane_angles_deg: [0, 120, 240]}\n")
    ref = cdcr.uniform_robot(3, [0.0, 120 * math.pi / 180, 240 * math.pi / 180])
    assert robot.to_yaml() == ref.to_yaml() and robot.name == "uniform-3"
    named = cdcr.parse_robot_yaml("name: tri\ngravity: [0, 0, 0]\nuniform: {modules: 2, plane_angles: [0, 1.5]}\n")
    assert named.name == "tri" and list(named.gravity) == [0, 0, 0]
    assert named.to_yaml().count("length:") == 2
    np.testing.assert_array_equal(cdcr.mass_matrix(named, [0.1, 0.2]),
                                  cdcr.mass_matrix(cdcr.uniform_robot(2, [0.0, 1.5]), [0.1, 0.2]))
    scen = tmp_path / "s.yaml"
    scen.write_text("name: tri_step\nrobot: {uniform: {modules: 3, plane_angles_deg: [0, 120, 240]}}\n"
                    "inputs: [{cable: 3_1, type: step, value: 1.0}]\nduration: 0.01\noutput: {dt: 1.0e-3}\n")
    run = cdcr.simulate(str(scen))
    assert run.status == "ok" and "theta3" in run and "F3_2" in run
    assert cdcr.load_scenario(str(scen)).plant.robot.to_yaml() == ref.to_yaml()
    with pytest.raises(ValueError, match=r"uniform.plane_angles_deg: expected 3 values \(one per module\), got 2"):
        cdcr.parse_robot_yaml("uniform: {modules: 3, plane_angles_deg: [0, 120]}\n")
    with pytest.raises(ValueError, match=r"uniform: give uniform or modules"):
        cdcr.parse_robot_yaml("uniform: {modules: 1, plane_angles: [0]}\nmodules: [{length: 0.1}]\n")
    with pytest.raises(ValueError, match=r"uniform.modules: must be in 1\.\.100, got 0"):
        cdcr.parse_robot_yaml("uniform: {modules: 0, plane_angles: []}\n")
    with pytest.raises(ValueError, match=r"uniform: give plane_angles \[rad\] or plane_angles_deg"):
        cdcr.parse_robot_yaml("uniform: {modules: 1}\n")
