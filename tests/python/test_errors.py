"""Validation errors surface as Python exceptions (cdcr.InvalidParameter, a ValueError)
with the library's message: the same text the CLI prints."""
import pytest

import cdcr
from conftest import run_cli

BAD_ROBOT = """\
name: bad
modules:
  - {length: 0.09, plane_angle: 0, mass: -0.02, inertia_x: 1e-7, inertia_y: 1e-7, inertia_z: 2e-7, bending_stiffness: 0.16, cable_distance: 0.046}
"""


def test_validate_raises_value_error_naming_field_and_value():
    robot = cdcr.preset()
    robot.modules[0].mass = -1.0
    with pytest.raises(cdcr.InvalidParameter) as e:
        robot.validate()
    assert isinstance(e.value, ValueError)
    assert str(e.value) == "modules[0].mass: must be a finite number > 0 [kg], got -1"


def test_unknown_preset_lists_the_known_names():
    with pytest.raises(ValueError, match=r"unknown name 'nope' \(known: dcm-cdcr\)"):
        cdcr.preset("nope")


def test_bad_robot_file_same_message_as_cli(cli, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_ROBOT)
    with pytest.raises(cdcr.InvalidParameter) as e:
        cdcr.load_robot(str(path))
    msg = str(e.value)
    assert "modules[0].mass" in msg and "-0.02" in msg
    p = run_cli(cli, "info", "--robot", str(path), check=False)
    assert p.returncode == 2
    assert msg in p.stderr


def test_bad_scenario_override_same_message_as_cli(cli, source_dir, tmp_path):
    scen = f"{source_dir}/examples/paper/fig7a_step_cable11.yaml"
    with pytest.raises(ValueError) as e:
        cdcr.simulate(scen, ["duration=-1"])
    p = run_cli(cli, "simulate", scen, "--out", str(tmp_path / "x"), "--set", "duration=-1", check=False)
    assert p.returncode == 2
    assert str(e.value) in p.stderr and "duration" in str(e.value)
    assert not (tmp_path / "x").exists()
