"""Tuning from Python equals `cdcr tune` (same file, seed: the same best.json), and a
candidate's cost from Python equals the tuner's."""
import json
import os

import cdcr
import pytest

from conftest import run_cli

SCENARIO = """robot: dcm-cdcr
controller: {{preset: OPID}}
reference: {{equilibrium_of: {eq}}}
duration: 0.2
output: {{dt: 1.0e-3}}
integrator: {{method: rosenbrock4, rtol: 1.0e-7, atol: 1.0e-9}}
"""

TUNING = """name: py_tune
scenarios: [a.yaml, b.yaml]
parameters:
  kp: [0, 60]
  ki: [0, 120]
  kd: [0.5, 10]
algorithm: {name: pso, population: 6}
budget: {generations: 2}
seed: 4
"""


@pytest.fixture
def tuning_file(tmp_path):
    (tmp_path / "a.yaml").write_text(SCENARIO.format(eq="{1_1: 2.0}"))
    (tmp_path / "b.yaml").write_text(SCENARIO.format(eq="{2_1: 2.0}"))
    (tmp_path / "tune.yaml").write_text(TUNING)
    return tmp_path / "tune.yaml"


def test_tune_equals_the_cli(cli, tuning_file, tmp_path):
    r = cdcr.tune(tuning_file, ["threads=1"])
    out = tmp_path / "out"
    run_cli(cli, "tune", str(tuning_file), "--out", str(out), "--threads", "2")
    assert r["best"] == json.loads((out / "best.json").read_text())
    assert list(r["history"]["generation"]) == [0, 1, 2]
    assert r["history"]["best_cost"][-1] == r["best"]["cost"]
    assert r["pareto"] == {}


def test_candidate_cost_equals_the_tuners(tuning_file):
    r = cdcr.tune(tuning_file)
    p = r["best"]["params"]
    c = cdcr.evaluate_candidate(tuning_file, [p["kp"], p["ki"], p["kd"]])
    assert c["parameters"] == ["kp", "ki", "kd"]
    assert c["cost"] == r["best"]["cost"]
    assert [s["ITAE"] for s in c["scenarios"]] == [s["metrics"]["ITAE"] for s in r["best"]["scenarios"]]


def test_bad_tuning_file_is_a_value_error(tuning_file):
    with pytest.raises(ValueError, match="budget.generations: must be in"):
        cdcr.tune(tuning_file, ["budget.generations=0"])
    with pytest.raises(ValueError, match="values: expected 3 values, got 2"):
        cdcr.evaluate_candidate(tuning_file, [1.0, 2.0])
