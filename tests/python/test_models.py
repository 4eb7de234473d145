"""The model choice from Python: Robot.model, the plant interface, and closed loops on pcc."""
import os

import numpy as np
import pytest

import cdcr


def model_robot(model, n):
    """The paper's robot with the model `model` (cdcr.ModelType) at n segments per module."""
    r = cdcr.preset("dcm-cdcr")
    r.model.type = model
    r.model.segments = n
    return r


def pcc_robot(n):
    return model_robot(cdcr.ModelType.pcc, n)


def test_the_model_is_part_of_the_robot_and_of_its_file():
    r = pcc_robot(4)
    assert r.model.segments == 4
    assert r.modules[0].sheets.count == 15
    text = r.to_yaml()
    assert "pcc" in text
    back = cdcr.parse_robot_yaml(text)
    assert back.model.type == cdcr.ModelType.pcc and back.model.segments == 4


def test_the_plant_measures_module_angles_linearly():
    p = cdcr.make_plant(pcc_robot(3))
    assert p.nq == 6 and p.model_name == "pcc"
    A = p.angle_matrix
    q = np.linspace(-0.2, 0.3, 6)
    np.testing.assert_allclose(p.module_angles(q), A @ q, atol=1e-15)
    # The cables act through the module angles: B = A^T B_cc.
    B_cc = cdcr.make_plant(cdcr.preset("dcm-cdcr")).input_matrix
    np.testing.assert_allclose(p.input_matrix, A.T @ B_cc, atol=1e-15)


def test_holding_torques_without_gravity_are_those_of_one_arc():
    r = pcc_robot(5)
    r.gravity = np.zeros(3)
    p = cdcr.make_plant(r)
    theta = np.array([0.4, -0.25])
    h = cdcr.holding_torques(p, theta)
    assert h.converged
    expected = [m.bending_stiffness * t / m.length for m, t in zip(r.modules, theta)]
    np.testing.assert_allclose(h.tau, expected, rtol=1e-12)


def test_bad_model_settings_name_the_key():
    r = pcc_robot(0)
    with pytest.raises(cdcr.InvalidParameter, match="model.segments"):
        cdcr.make_plant(r)


def test_a_closed_loop_runs_on_pcc_through_overrides(source_dir):
    run = cdcr.simulate(os.path.join(source_dir, "examples", "paper", "fig15a_module1.yaml"),
                        overrides=["model.type=pcc", "model.segments=2", "duration=0.02"])
    assert run.status == "ok"
    assert np.all(np.isfinite(run["theta1"]))
    assert "u1" in run


def test_the_cosserat_model_and_the_strips_stiffnesses_from_python():
    r = model_robot(cdcr.ModelType.cosserat, 3)
    m = r.modules[0]
    assert m.bending_stiffness_out > 1000 * m.bending_stiffness  # the strip's strong axis
    assert 0 < m.torsional_stiffness < m.bending_stiffness
    r.modules[1].friction_coefficient = 0.1
    back = cdcr.parse_robot_yaml(r.to_yaml())
    assert back.model.type == cdcr.ModelType.cosserat and back.model.segments == 3
    assert back.modules[1].friction_coefficient == 0.1
    assert back.modules[0].torsional_stiffness == m.torsional_stiffness
    p = cdcr.make_plant(r)
    assert p.nq == 18 and p.model_name == "cosserat"
    assert [p.deformation_of(i) for i in range(3)] == ["out-of-plane", "in-plane", "torsion"]
    # Module 1 twisting is the robot's third mode, between the bending modes.
    modes = cdcr.natural_modes(r)
    assert [md.deformation for md in modes[:3]] == ["in-plane", "in-plane", "torsion"]
    assert modes[2].frequency == pytest.approx(67.66, abs=0.01)
    r.modules[0].torsional_stiffness = 0.0
    with pytest.raises(cdcr.InvalidParameter, match="torsional_stiffness"):
        cdcr.make_plant(r)


def test_a_static_sweep_reports_module_angles_on_every_model():
    # pcc's coordinates are segment angles: theta<k> is module k's sum of them, as on cc.
    cc = cdcr.preset("dcm-cdcr")
    pcc = cc.copy()
    pcc.model.type = cdcr.ModelType.pcc
    pcc.model.segments = 4
    ros = cc.copy()
    ros.model.type = cdcr.ModelType.cosserat
    sweeps = [cdcr.static_sweep(r, [0], [2.0, 4.0]) for r in (cc, pcc, ros)]
    for s in sweeps[1:]:
        assert np.allclose(s["theta1"], sweeps[0]["theta1"], rtol=2e-2)
        assert np.allclose(s["theta2"], sweeps[0]["theta2"], atol=1e-3)
    assert sweeps[0]["theta1"][1] > 0.03


def test_cable_routes_from_python():
    r = cdcr.preset("dcm-cdcr")
    r.model.type = cdcr.ModelType.cosserat
    n = r.modules[0].sheets.count
    s = np.arange(1, n + 1) / n
    converging = np.column_stack([0.023 - 0.010 * s, np.zeros(n)])  # cable 1_1 from 23 mm to 13 mm
    r.modules[0].routes = {"1_1": converging}
    assert list(r.modules[0].routes) == ["1_1"]
    assert np.array_equal(r.modules[0].routes["1_1"], converging)
    back = cdcr.parse_robot_yaml(r.to_yaml())
    assert np.array_equal(back.modules[0].routes["1_1"], converging)
    straight = cdcr.preset("dcm-cdcr")
    straight.model.type = cdcr.ModelType.cosserat
    routed = cdcr.static_sweep(r, [0], [5.0])
    plain = cdcr.static_sweep(straight, [0], [5.0])
    assert 0 < routed["theta1"][0] < plain["theta1"][0]  # closer to the backbone towards the tip: less moment
    assert "twist1" in routed and "twist1" not in cdcr.static_sweep(cdcr.preset("dcm-cdcr"), [0], [5.0])
    with pytest.raises(cdcr.InvalidParameter, match="expected a cable name"):
        r.modules[0].routes = {"one": converging}
    r.modules[0].routes = {"1_1": converging[:3]}
    with pytest.raises(cdcr.InvalidParameter, match=r"routes.1_1: expected 15 holes"):
        r.validate()
    r.modules[0].routes = {"1_1": converging}
    r.model.type = cdcr.ModelType.pcc
    with pytest.raises(cdcr.InvalidParameter, match="cable routes need model"):
        cdcr.make_plant(r)


def test_a_closed_loop_runs_on_the_cosserat_model(source_dir):
    run = cdcr.simulate(os.path.join(source_dir, "examples", "paper", "fig15a_module1.yaml"),
                        overrides=["model.type=cosserat", "model.segments=2", "duration=0.02",
                                   "integrator.method=generalized_alpha", "integrator.step=1e-3"])
    assert run.status == "ok"
    assert np.all(np.isfinite(run["theta1"]))
    assert "q1_6" in run  # three coordinates per segment
