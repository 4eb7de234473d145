"""Every summary.json carries its run's metrics: a closed loop the control metrics of
`cdcr compare` (the same numbers, whichever way the run is made), an open loop each module's
peak angle and dominant frequency; `cdcr simulate` prints them."""
import json
import math

import numpy as np
import pytest

import cdcr
from conftest import run_cli

KEYS = ("IAE", "ISE", "ITAE", "ITSE", "overshoot", "rise_time", "settling_time", "steady_state_error", "peak_tension",
        "control_effort")


def metrics_dict(m):
    """A ControlMetrics as summary.json writes it (NaN: null)."""
    values = dict(IAE=m.iae, ISE=m.ise, ITAE=m.itae, ITSE=m.itse, overshoot=m.overshoot, rise_time=m.rise_time,
                  settling_time=m.settling_time, steady_state_error=m.steady_state_error, peak_tension=m.peak_tension,
                  control_effort=m.control_effort)
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in values.items()}


def test_closed_loop_summaries_carry_the_metrics_of_compare(cli, source_dir, tmp_path):
    scen = f"{source_dir}/examples/paper/fig15a_module1.yaml"
    study = tmp_path / "study.yaml"
    study.write_text(f"""name: metrics
scenarios: [{scen}]
controllers:
  - {{label: PID, set: [controller.preset=PID, duration=0.4]}}
  - {{label: OPID+ff, set: [controller.preset=OPID, controller.feedforward=true, duration=0.4]}}
""")
    run_cli(cli, "compare", str(study), "--out", str(tmp_path / "cmp"))
    table = {r["controller"]: r for r in json.load(open(tmp_path / "cmp" / "comparison.json"))["rows"]}
    sets = {"PID": ["controller.preset=PID", "duration=0.4"],
            "OPID+ff": ["controller.preset=OPID", "controller.feedforward=true", "duration=0.4"]}
    for label, overrides in sets.items():
        expected = {k: table[label][k] for k in KEYS}
        assert expected["ITAE"] > 0 and expected["overshoot"] >= 0
        # cdcr compare's own runs/ folder
        run_summary = json.load(open(tmp_path / "cmp" / "runs" / label / "fig15a_module1" / "summary.json"))
        assert run_summary["metrics"] == expected
        # cdcr simulate of the same scenario and controller, and its printed line
        args = ["simulate", scen, "--out", str(tmp_path / label)]
        for s in overrides:
            args += ["--set", s]
        p = run_cli(cli, *args)
        assert json.load(open(tmp_path / label / "summary.json"))["metrics"] == expected
        assert f"ITAE {expected['ITAE']:.4g} rad s^2" in p.stdout and f"overshoot {expected['overshoot']:.4g} %" in p.stdout
        assert f"settling {float('nan') if expected['settling_time'] is None else expected['settling_time']:.4g} s" in p.stdout
        # Python: simulate() and compare() give the same
        assert cdcr.simulate(scen, overrides).summary["metrics"] == expected
    for row in cdcr.compare(str(study))["rows"]:
        assert row["run"].summary["metrics"] == metrics_dict(row["metrics"]) == {k: table[row["controller"]][k] for k in KEYS}


def test_open_loop_summary_has_peak_angle_and_the_natural_frequency(cli, source_dir, tmp_path):
    """A free swing of one undamped module from a small angle: the dominant frequency is the
    small-oscillation frequency of natural_modes, the peak angle the release angle (the
    largest |theta| of the samples, at t = 0)."""
    robot = cdcr.uniform_robot(1, [0.0])
    robot.modules[0].damping = 0.0
    sc = cdcr.Scenario()
    sc.name = "swing"
    sc.robot = robot
    sc.q0 = [0.01]
    sc.qd0 = [0.0]
    sc.inputs.ncables = robot.ncables
    f0 = cdcr.natural_modes(robot)[0].frequency
    sc.duration = 20.0 / f0  # 20 periods
    sc.dt_out = 1.0 / (200.0 * f0)
    sc.integrator.rtol = 1e-10
    sc.integrator.atol = 1e-12
    run = cdcr.simulate(sc)
    (resp,) = run.summary["module_response"]
    assert resp["module"] == 1
    assert resp["peak_angle"] == np.max(np.abs(run["theta1"])) and resp["peak_time"] == 0.0
    assert resp["dominant_frequency"] == pytest.approx(f0, rel=2e-3)
    # a two-module step response: one entry per module, frequencies positive
    scen_run = cdcr.simulate(f"{source_dir}/examples/paper/fig7c_step_both.yaml", ["duration=0.5"])
    resp = scen_run.summary["module_response"]
    assert [r["module"] for r in resp] == [1, 2]
    for k, r in enumerate(resp, start=1):
        theta = scen_run[f"theta{k}"]
        i = int(np.argmax(np.abs(theta)))
        assert r["peak_angle"] == abs(theta[i]) and r["peak_time"] == scen_run["t"][i]
        assert r["dominant_frequency"] > 0
    p = run_cli(cli, "simulate", f"{source_dir}/examples/paper/fig7c_step_both.yaml", "--out", str(tmp_path / "o"),
                "--set", "duration=0.5")
    for k, r in enumerate(resp, start=1):
        assert f"module {k}: peak |theta| {r['peak_angle']:.4g} rad at {r['peak_time']:.4g} s, dominant frequency " \
               f"{r['dominant_frequency']:.4g} Hz" in p.stdout

