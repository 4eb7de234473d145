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
