"""A scenario simulated from Python equals the CLI's files (same library, CSV with 17
significant digits, so equal to the last bit); the static sweep equals `cdcr static`."""
import json

import numpy as np

import cdcr
from cdcr.plot import read_csv
from conftest import run_cli


def compare_run(run, out_dir):
    csv = read_csv(out_dir / "timeseries.csv")
    assert list(run.columns) == list(csv)
    for name in csv:
        np.testing.assert_array_equal(run[name], csv[name], err_msg=name)
    summary = json.load(open(out_dir / "summary.json"))
    for key in ("status", "samples", "final", "module_tips"):
        assert run.summary[key] == summary[key], key


def test_open_loop_scenario_equals_cli_csv(cli, source_dir, tmp_path):
    scen = f"{source_dir}/examples/paper/fig7c_step_both.yaml"
    sets = ["duration=0.05"]
    run_cli(cli, "simulate", scen, "--out", str(tmp_path / "run"), "--set", sets[0])
    run = cdcr.simulate(scen, sets)
    assert run.status == "ok" and len(run["t"]) == 501  # 0.05 s at the scenario's 0.1 ms grid
    compare_run(run, tmp_path / "run")
    # the same from a loaded Scenario object
    sc = cdcr.load_scenario(scen, sets).plant
    np.testing.assert_array_equal(cdcr.simulate(sc)["theta2"], run["theta2"])


def test_closed_loop_scenario_equals_cli_csv(cli, source_dir, tmp_path):
    scen = f"{source_dir}/examples/paper/fig15c_both.yaml"
    sets = ["duration=0.05", "controller.feedforward=true"]
    run_cli(cli, "simulate", scen, "--out", str(tmp_path / "run"), "--set", sets[0], "--set", sets[1])
    f = cdcr.load_scenario(scen, sets)
    assert f.is_closed_loop
    run = cdcr.simulate(f)
    assert "theta1_d" in run and "u2" in run
    compare_run(run, tmp_path / "run")
    assert run.summary["controller"]["feedforward"] is True


def test_closed_loop_built_in_python(source_dir):
    f = cdcr.load_scenario(f"{source_dir}/examples/paper/fig15a_module1.yaml", ["duration=0.05"])
    cl = f.closed_loop
    cl.controller = cdcr.paper_controller("PID")
    cl.controller.feedforward = True
    run = cdcr.simulate_closed_loop(cl)
    ref = cdcr.simulate(f"{source_dir}/examples/paper/fig15a_module1.yaml",
                        ["duration=0.05", "controller.preset=PID", "controller.feedforward=true"])
    np.testing.assert_array_equal(run["theta1"], ref["theta1"])


def test_static_sweep_equals_cli(cli, tmp_path):
    run_cli(cli, "static", "--cables", "2_1", "--tension", "0:10:2.5", "--out", str(tmp_path / "st"))
    csv = read_csv(tmp_path / "st" / "static.csv")
    d = cdcr.static_sweep(cdcr.preset(), [2], [0.0, 2.5, 5.0, 7.5, 10.0])
    assert list(d) == list(csv)
    for name in csv:
        if name == "residual":  # the CLI prints the residual with 3 digits
            np.testing.assert_allclose(d[name], csv[name], rtol=5e-3, atol=0)
        else:
            np.testing.assert_array_equal(d[name], csv[name], err_msg=name)
    eq = cdcr.solve_equilibrium(cdcr.preset(), cdcr.generalized_force(cdcr.preset(), [0, 0, 10.0, 0]))
    assert eq.converged
    np.testing.assert_allclose(eq.q, [csv["theta1"][-1], csv["theta2"][-1]], rtol=0, atol=1e-12)


def test_comparison_study_equals_cli(cli, source_dir, tmp_path):
    study = tmp_path / "study.yaml"
    study.write_text(f"""name: small
scenarios:
  - {source_dir}/examples/paper/fig15a_module1.yaml
  - {source_dir}/examples/paper/fig15b_module2.yaml
controllers:
  - {{label: PID, set: [controller.preset=PID, duration=0.03]}}
  - {{label: PID+ff, set: [controller.preset=PID, controller.feedforward=true, duration=0.03]}}
""")
    p = run_cli(cli, "compare", str(study), "--out", str(tmp_path / "out"), check=False)
    assert p.returncode == 0, p.stderr
    d = cdcr.compare(str(study))
    assert d["name"] == "small" and len(d["rows"]) == 4
    csv = read_csv(tmp_path / "out" / "comparison.csv")
    for i, row in enumerate(d["rows"]):
        assert (row["controller"], row["scenario"], row["status"]) == (csv["controller"][i], csv["scenario"][i], "ok")
        assert row["metrics"].itae == csv["ITAE"][i]
        ts = read_csv(tmp_path / "out" / "runs" / row["controller"] / row["scenario"] / "timeseries.csv")
        for name in ts:
            np.testing.assert_array_equal(row["run"][name], ts[name], err_msg=name)
    # the texts are the CLI's files except the measured wall times
    strip = lambda text: [line.rsplit(",", 1)[0] for line in text.splitlines()]  # noqa: E731
    assert strip(d["csv"]) == strip((tmp_path / "out" / "comparison.csv").read_text())
