"""Every figure function writes non-empty images, and the arrays it plots are the run's
CSV data (read back from the matplotlib Figure objects, not just "a file exists").

Runs are small synthetic CSVs in the formats of the commands (`cdcr simulate`, `static`,
`compare`, `calibrate`, and `track`, `tune` and the workspace sample being built on other
branches), plus one real `cdcr simulate` run through the CLI's `cdcr plot`."""
import json
import os

import numpy as np
import pytest
from PIL import Image

import cdcr
from cdcr import plot, robot3d
from conftest import run_cli

T = np.linspace(0.0, 0.2, 41)


def write_csv(path, cols):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    names = list(cols)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for i in range(len(cols[names[0]])):
            f.write(",".join(str(cols[n][i]) if isinstance(cols[n][i], str) else repr(float(cols[n][i])) for n in names) + "\n")


def response_columns(closed_loop=False, tracking=False):
    th1, th2 = 0.03 * np.sin(40 * T), -0.02 * (1 - np.cos(90 * T))
    c = {"t": T}
    if tracking:
        c |= {"theta1_d": 0.03 * np.sin(40 * T) + 1e-3, "theta2_d": th2 - 1e-3}
    c |= {"theta1": th1, "theta2": th2}
    if not tracking:
        c |= {"dtheta1": np.gradient(th1, T), "dtheta2": np.gradient(th2, T)}
    if tracking:
        c |= {"tip_x_d": 0.02 * np.sin(5 * T), "tip_y_d": 0.01 * np.cos(5 * T), "tip_z_d": 0.17 + 0.001 * T,
              "tip_x": 0.02 * np.sin(5 * T) + 1e-4, "tip_y": 0.01 * np.cos(5 * T), "tip_z": 0.17 + 0.0011 * T}
    c |= {"F1_1": 2.0 + T, "F1_2": np.zeros_like(T), "F2_1": np.zeros_like(T), "F2_2": 0.5 + 3 * T,
          "L1_1": 0.09 - 0.023 * th1, "L1_2": 0.09 + 0.023 * th1, "L2_1": 0.18 - 0.023 * th2, "L2_2": 0.18 + 0.023 * th2}
    if tracking:
        c["tip_error"] = 1e-4 * (1 + T)
        return c
    c |= {"tip_x": 0.18 * th1, "tip_y": -0.09 * th2, "tip_z": 0.18 - th1 ** 2}
    c |= {"tip1_x": 0.045 * th1, "tip1_y": 0 * T, "tip1_z": 0.09 - 0.3 * th1 ** 2,
          "tip2_x": 0.18 * th1, "tip2_y": -0.09 * th2, "tip2_z": 0.18 - th1 ** 2}
    c |= {"T": 0.01 + 0 * T, "U": 0.02 + 0 * T}
    if closed_loop:
        c |= {"theta1_d": 0.0256 + 0 * T, "theta2_d": 0.0 * T, "u1": 3 - T, "u2": -0.5 - 3 * T}
    return c


def assert_png_not_blank(path):
    assert os.path.getsize(path) > 1000, path
    im = Image.open(path).convert("L")
    lo, hi = im.getextrema()
    assert hi - lo > 100, f"{path} is blank"


def assert_written(result, formats):
    for r in result:
        assert len(r["files"]) == len(formats)
        for p in r["files"]:
            assert os.path.getsize(p) > 500, p
            if p.endswith(".png"):
                assert_png_not_blank(p)


def lines_of(ax):
    return [(np.asarray(l.get_xdata(), float), np.asarray(l.get_ydata(), float), l.get_label()) for l in ax.lines]


def by_name(result):
    return {r["name"]: r["figure"] for r in result}


def test_open_loop_response(tmp_path):
    cols = response_columns()
    write_csv(str(tmp_path / "run" / "timeseries.csv"), cols)
    (tmp_path / "run" / "summary.json").write_text(json.dumps({"robot": "dcm-cdcr", "status": "ok"}))
    assert plot.detect_kinds(str(tmp_path / "run")) == ["response"]
    res = plot.plot_run(str(tmp_path / "run"), str(tmp_path / "figs"), ["png", "svg"])
    assert_written(res, ["png", "svg"])
    figs = by_name(res)
    assert set(figs) == {"bending_angles", "tip_displacement", "robot_3d"}
    ls = lines_of(figs["bending_angles"].axes[0])
    assert [l[2] for l in ls] == ["θ1", "θ2"]
    for (x, y, _), k in zip(ls, (1, 2)):
        np.testing.assert_array_equal(x, cols["t"])
        np.testing.assert_array_equal(y, cols[f"theta{k}"])
    axes = figs["tip_displacement"].axes
    assert len(axes) == 2
    for k, ax in enumerate(axes, start=1):
        for (x, y, label), a in zip(lines_of(ax), "xyz"):
            assert label == f"Δ{a}"
            np.testing.assert_array_equal(y, (cols[f"tip{k}_{a}"] - cols[f"tip{k}_{a}"][0]) * 1e3)
        assert "[mm]" in ax.get_ylabel()
    assert figs["bending_angles"].axes[0].get_xlabel() == "t [s]"
    assert "[rad]" in figs["bending_angles"].axes[0].get_ylabel()


def test_closed_loop_run(tmp_path):
    cols = response_columns(closed_loop=True)
    write_csv(str(tmp_path / "cl" / "timeseries.csv"), cols)
    assert plot.detect_kinds(str(tmp_path / "cl")) == ["closed_loop"]
    res = plot.plot_run(str(tmp_path / "cl"), str(tmp_path / "f"), ["png"])
    assert_written(res, ["png"])
    figs = by_name(res)
    assert "robot_3d" not in figs  # no summary.json naming a robot: no 3D drawing
    ls = lines_of(figs["bending_angles"].axes[0])
    assert [l[2] for l in ls] == ["θ1,d", "θ1", "θ2,d", "θ2"]
    np.testing.assert_array_equal(ls[0][1], cols["theta1_d"])
    np.testing.assert_array_equal(ls[3][1], cols["theta2"])
    ls = lines_of(figs["controller_output"].axes[0])
    np.testing.assert_array_equal(ls[1][1], cols["u2"])
    ls = lines_of(figs["tensions"].axes[0])
    assert [l[2] for l in ls] == ["F1,1", "F2,2"]  # cables that never pull are left out
    np.testing.assert_array_equal(ls[1][1], cols["F2_2"])


def test_tracking_run_figs_8_to_11(tmp_path):
    cols = response_columns(tracking=True)
    write_csv(str(tmp_path / "tr" / "timeseries.csv"), cols)
    ws = {"theta1": np.linspace(-1, 1, 30), "theta2": np.linspace(1, -1, 30)}
    ws |= {"tip_x": 0.1 * ws["theta1"], "tip_y": 0.05 * ws["theta2"], "tip_z": 0.18 - 0.01 * ws["theta1"] ** 2}
    write_csv(str(tmp_path / "tr" / "workspace.csv"), ws)
    assert plot.detect_kinds(str(tmp_path / "tr")) == ["tracking", "workspace"]
    res = plot.plot_run(str(tmp_path / "tr"), str(tmp_path / "f"), ["png", "pdf"])
    assert_written(res, ["png", "pdf"])
    figs = by_name(res)
    assert {"tip_path", "tensions", "bending_angles", "cable_lengths", "tip_error", "workspace"} <= set(figs)
    ax = figs["tip_path"].axes[0]
    desired, actual = ax.lines[0].get_data_3d(), ax.lines[1].get_data_3d()
    for got, a in zip(desired, "xyz"):
        np.testing.assert_array_equal(got, cols[f"tip_{a}_d"] * 1e3)
    for got, a in zip(actual, "xyz"):
        np.testing.assert_array_equal(got, cols[f"tip_{a}"] * 1e3)
    np.testing.assert_array_equal(ax.collections[0]._offsets3d[0], ws["tip_x"] * 1e3)  # the workspace under it
    ls = lines_of(figs["cable_lengths"].axes[0])
    assert [l[2] for l in ls] == ["L1,1", "L1,2", "L2,1", "L2,2"]
    for (x, y, _), n in zip(ls, ("L1_1", "L1_2", "L2_1", "L2_2")):
        np.testing.assert_array_equal(y, cols[n] * 1e3)
    np.testing.assert_array_equal(lines_of(figs["tip_error"].axes[0])[0][1], cols["tip_error"] * 1e3)
    ls = lines_of(figs["bending_angles"].axes[0])
    np.testing.assert_array_equal(ls[0][1], cols["theta1_d"])
    np.testing.assert_array_equal(ls[1][1], cols["theta1"])
    ax = figs["workspace"].axes[0]
    for got, a in zip(ax.collections[0]._offsets3d, "xyz"):
        np.testing.assert_array_equal(np.asarray(got), ws[f"tip_{a}"] * 1e3)


def test_static_sweep(tmp_path):
    F = np.linspace(0, 40, 9)
    st = {"tension": F, "theta1": 0.0128 * F, "theta2": 0 * F, "tip_x": 0.0017 * F, "tip_y": 0 * F,
          "tip_z": 0.18 - 1e-5 * F ** 2, "residual": 0 * F, "iterations": 3 + 0 * F, "stable": 1 + 0 * F,
          "status": ["ok"] * 8 + ["not_converged"]}
    write_csv(str(tmp_path / "st" / "static.csv"), st)
    res = plot.plot_run(str(tmp_path / "st"), str(tmp_path / "f"), ["png"])
    assert_written(res, ["png"])
    figs = by_name(res)
    tip_ax, ang_ax = figs["static_tip"].axes
    ls = lines_of(tip_ax)
    for (x, y, _), a in zip(ls[:3], "xyz"):
        np.testing.assert_array_equal(x, F)
        np.testing.assert_array_equal(y, st[f"tip_{a}"] * 1e3)
    np.testing.assert_array_equal(ls[3][0], F[-1:])  # the point that is not ok is marked
    assert tip_ax.get_xlabel() == "tension [N]" and "[mm]" in tip_ax.get_ylabel()
    np.testing.assert_array_equal(lines_of(ang_ax)[0][1], st["theta1"])
    x, y, _ = lines_of(figs["static_path"].axes[0])[0]
    np.testing.assert_array_equal(x, st["tip_x"] * 1e3)
    np.testing.assert_array_equal(y, st["tip_z"] * 1e3)


def test_controller_comparison_fig_15(tmp_path):
    root = tmp_path / "cmp"
    ctrls, scens = ["PID", "FOPID", "PID+ff", "PID@1ms"], ["task_a", "task_b"]
    rows = {k: [] for k in ("controller", "scenario", "status", "ITAE")}
    series = {}
    for i, c in enumerate(ctrls):
        for j, s in enumerate(scens):
            cols = response_columns(closed_loop=True)
            cols["theta1"] = cols["theta1"] * (1 + i) + j
            series[c, s] = cols
            write_csv(str(root / "runs" / c / s / "timeseries.csv"), cols)
            rows["controller"].append(c)
            rows["scenario"].append(s)
            rows["status"].append("diverged" if (c, s) == ("PID@1ms", "task_b") else "ok")
            rows["ITAE"].append(0.01 * (i + 1) * (j + 1))
    write_csv(str(root / "comparison.csv"), rows)
    assert plot.detect_kinds(str(root)) == ["compare"]
    res = plot.plot_run(str(root), str(tmp_path / "f"), ["png"])
    assert_written(res, ["png"])
    figs = by_name(res)
    assert set(figs) == {"compare_itae", "compare_task_a", "compare_task_b"}
    fig = figs["compare_task_b"]
    q_fb, q_ff, f_fb, f_ff = fig.axes[0], fig.axes[1], fig.axes[2], fig.axes[3]
    labels = [l.get_label() for l in q_fb.lines]
    assert labels == ["θ1,d", "PID θ1", "FOPID θ1"]  # sampled runs (@) are left out of the panels
    np.testing.assert_array_equal(q_fb.lines[2].get_ydata(), series["FOPID", "task_b"]["theta1"])
    np.testing.assert_array_equal(q_ff.lines[1].get_ydata(), series["PID+ff", "task_b"]["theta1"])
    np.testing.assert_array_equal(f_ff.lines[0].get_ydata(), series["PID+ff", "task_b"]["F1_1"])
    assert f_fb.get_ylabel() == "cable tension [N]"
    bars = figs["compare_itae"].axes[0].containers
    heights = [[p.get_height() for p in b.patches] for b in bars]
    np.testing.assert_array_equal(heights[0], [0.01, 0.02, 0.03, 0.04])
    assert heights[1][:3] == [0.02, 0.04, 0.06] and np.isnan(heights[1][3])  # diverged: no bar


def test_tuning_history_and_pareto(tmp_path):
    gen = np.arange(1, 21)
    hist = {"generation": gen, "evaluations": 30 * gen, "best_cost": 1.0 / gen, "mean_cost": 2.0 / gen,
            "wall_time_s": 0.1 * gen}
    write_csv(str(tmp_path / "tune" / "history.csv"), hist)
    pareto = {"ITAE": np.linspace(0.01, 0.1, 8), "control_effort": np.linspace(1.0, 0.2, 8),
              "kp": np.linspace(5, 9, 8), "ki": np.ones(8), "kd": np.ones(8)}
    write_csv(str(tmp_path / "tune" / "pareto.csv"), pareto)
    assert plot.pareto_objectives(plot.read_csv(str(tmp_path / "tune" / "pareto.csv"))) == ["ITAE", "control_effort"]
    res = plot.plot_run(str(tmp_path / "tune"), str(tmp_path / "f"), ["png", "svg"])
    assert_written(res, ["png", "svg"])
    figs = by_name(res)
    ls = lines_of(figs["convergence"].axes[0])
    np.testing.assert_array_equal(ls[0][0], gen)
    np.testing.assert_array_equal(ls[0][1], hist["best_cost"])
    np.testing.assert_array_equal(ls[1][1], hist["mean_cost"])
    x, y, _ = lines_of(figs["pareto"].axes[0])[0]
    np.testing.assert_array_equal(x, pareto["ITAE"])
    np.testing.assert_array_equal(y, pareto["control_effort"])
    assert figs["pareto"].axes[0].get_xlabel().startswith("ITAE")


def test_calibration_residuals(tmp_path):
    res_cols = {"row": np.arange(1, 6), "residual_x": 1e-4 * np.arange(5), "residual_y": -1e-4 * np.arange(5),
                "residual_z": 0 * np.arange(5.0), "residual_norm": 1.5e-4 * np.arange(5)}
    write_csv(str(tmp_path / "cal" / "residuals.csv"), res_cols)
    res = plot.plot_run(str(tmp_path / "cal"), str(tmp_path / "f"), ["png"])
    ls = lines_of(res[0]["figure"].axes[0])
    np.testing.assert_array_equal(ls[3][1], res_cols["residual_norm"] * 1e3)


def test_empty_folder_is_a_value_error(tmp_path):
    with pytest.raises(ValueError, match="holds no timeseries.csv"):
        plot.plot_run(str(tmp_path))


def test_cli_plot_on_a_real_run(cli, source_dir, tmp_path):
    run_cli(cli, "simulate", f"{source_dir}/examples/paper/fig7a_step_cable11.yaml", "--out", str(tmp_path / "run"),
            "--set", "duration=0.05")
    p = run_cli(cli, "plot", str(tmp_path / "run"), "--out", str(tmp_path / "figs"), "--format", "png,svg")
    assert "bending_angles" in p.stdout
    for name in ("bending_angles", "tip_displacement", "robot_3d"):
        assert_png_not_blank(str(tmp_path / "figs" / f"{name}.png"))
        assert os.path.getsize(tmp_path / "figs" / f"{name}.svg") > 1000
    bad = run_cli(cli, "plot", str(tmp_path / "run"), "--format", "jpg", check=False)
    assert bad.returncode == 2 and "--format" in bad.stderr


def test_index_of_a_folder_of_runs(tmp_path):
    root = tmp_path / "paper"
    write_csv(str(root / "a_response" / "timeseries.csv"), response_columns())
    (root / "a_response" / "summary.json").write_text(json.dumps({"robot": "dcm-cdcr"}))
    write_csv(str(root / "b_static" / "static.csv"), {"tension": [0.0, 1.0], "theta1": [0.0, 0.01], "theta2": [0.0, 0.0],
                                                     "tip_x": [0.0, 0.001], "tip_y": [0.0, 0.0], "tip_z": [0.18, 0.18],
                                                     "status": ["ok", "ok"]})
    from cdcr import figures

    index = figures.write_index(str(root), formats=("png",), frames=3)
    text = open(index).read()
    for name in ("a_response/bending_angles.png", "a_response/robot_3d.png", "a_response/robot.gif",
                 "b_static/static_tip.png"):
        assert f"]({name})" in text, name
        assert os.path.getsize(os.path.join(os.path.dirname(index), name)) > 1000
    assert Image.open(os.path.join(os.path.dirname(index), "a_response", "robot.gif")).n_frames == 3


def test_index_lists_runs_in_the_papers_figure_order(tmp_path):
    from cdcr import figures

    for name in ("calibration", "fig13_static", "fig7b_step", "fig5_free", "fig7a_step"):
        write_csv(str(tmp_path / name / "static.csv"), {"tension": [0.0], "theta1": [0.0], "tip_x": [0.0], "tip_y": [0.0],
                                                        "tip_z": [0.18]})
    os.makedirs(tmp_path / "empty")
    got = [os.path.basename(p) for p in figures.run_folders(str(tmp_path))]
    assert got == ["fig5_free", "fig7a_step", "fig7b_step", "fig13_static", "calibration"]


def test_pareto_objectives_from_best_json(tmp_path):
    """cdcr tune's pareto.csv: objectives by name, then the parameters that best.json lists
    (here an objective whose name the heuristic alone would take for a parameter)."""
    pareto = {"cost": [0.1, 0.2, 0.3], "kd_effort": [3.0, 2.0, 1.0], "kp": [9.0, 8.0, 7.0]}
    write_csv(str(tmp_path / "t" / "pareto.csv"), pareto)
    assert plot.pareto_objectives(pareto) == ["cost"]
    (tmp_path / "t" / "best.json").write_text(json.dumps({"params": {"kp": 7.0}, "cost": 0.1}))
    res = plot.plot_run(str(tmp_path / "t"), str(tmp_path / "f"), ["png"])
    x, y, _ = lines_of(res[0]["figure"].axes[0])[0]
    np.testing.assert_array_equal(x, pareto["cost"])
    np.testing.assert_array_equal(y, pareto["kd_effort"])


def test_compare_figure_takes_titles_legend_and_window_from_the_runs(tmp_path):
    """Panels by the feedforward the runs' summary.json report (not the labels), one colour
    per module and one line style per controller, a legend of controllers + modules (not
    their product), a note for a cable left out, and the time window from the settling
    times (or the --window given), said in the figure."""
    root = tmp_path / "cmp"
    T2 = np.linspace(0.0, 2.0, 401)
    rows = {k: [] for k in ("controller", "scenario", "status", "ITAE")}
    settling = {"A": 0.1, "B": 0.05}
    for i, c in enumerate(("A", "B")):
        cols = {"t": T2, "theta1": (0.02 + 0.001 * i) * (1 - np.exp(-40 * T2)), "theta2": 0.01 * (1 - np.exp(-30 * T2)),
                "theta1_d": 0.02 + 0 * T2, "theta2_d": 0.01 + 0 * T2, "F1_1": 1.0 + T2, "F1_2": 0.2 + 0 * T2,
                "F2_1": 0.5 + T2, "F2_2": 0 * T2}
        write_csv(str(root / "runs" / c / "task" / "timeseries.csv"), cols)
        summary = {"status": "ok", "controller": {"name": "PID", "mode": "continuous", "feedforward": True},
                   "metrics": {"ITAE": 0.01, "settling_time": settling[c]}}
        (root / "runs" / c / "task" / "summary.json").write_text(json.dumps(summary))
        rows["controller"].append(c)
        rows["scenario"].append("task")
        rows["status"].append("ok")
        rows["ITAE"].append([1e-4, 0.5][i])
    write_csv(str(root / "comparison.csv"), rows)
    figs = {n: f for n, f, _ in plot.figures_for(str(root))}
    fig = figs["compare_task"]
    assert len(fig.axes) == 2  # both runs use feedforward: one column, named after it
    ax_q, ax_f = fig.axes
    assert ax_q.get_title() == "feedback + static feedforward"
    q_lines = [l for l in ax_q.lines if l.get_label().startswith(("A ", "B "))]
    colour = {l.get_label(): l.get_color() for l in q_lines}
    style = {l.get_label(): l.get_linestyle() for l in q_lines}
    assert colour["A θ1"] == colour["B θ1"] != colour["A θ2"] == colour["B θ2"]
    assert style["A θ1"] == style["A θ2"] != style["B θ1"] == style["B θ2"]
    legend = [t.get_text() for t in ax_q.get_legend().get_texts()]
    assert legend[:2] == ["A", "B"] and len(legend) == 2 + 2 + 1 and "module 2: θ2, F2,1 (thick), F2,2 (thin)" in legend
    texts = [t.get_text() for t in ax_f.texts]
    assert texts == ["at 0 N throughout, not drawn: A F2,2, B F2,2", "t ≤ 0.3 s shown of 2 s (3 × the longest settling time)"]
    assert [l.get_label() for l in ax_f.lines] == ["A F1,1", "A F1,2", "A F2,1", "B F1,1", "B F1,2", "B F2,1"]
    assert ax_f.get_xlim() == pytest.approx((0.0, 0.3))  # 3 x the longest settling time, 0.1 s
    assert fig._suptitle.get_text() == "Controllers on task"
    notes = lambda f: [t.get_text() for t in f.axes[1].texts if t.get_text().startswith("t ≤")]  # noqa: E731
    # a run that never settles: the whole run; an explicit window wins
    summary = json.loads((root / "runs" / "B" / "task" / "summary.json").read_text())
    summary["metrics"]["settling_time"] = None
    (root / "runs" / "B" / "task" / "summary.json").write_text(json.dumps(summary))
    fig = {n: f for n, f, _ in plot.figures_for(str(root))}["compare_task"]
    assert fig.axes[1].get_xlim() == pytest.approx((0.0, 2.0)) and notes(fig) == []
    fig = {n: f for n, f, _ in plot.figures_for(str(root), window=0.5)}["compare_task"]
    assert fig.axes[1].get_xlim() == pytest.approx((0.0, 0.5))
    assert notes(fig) == ["t ≤ 0.5 s shown of 2 s"]
    # the bars: a log scale because the values span 5000x, said on the axis; every bar labelled
    ax = figs["compare_itae"].axes[0]
    assert ax.get_yscale() == "log" and "log scale" in ax.get_ylabel()
    assert [t.get_text() for t in ax.texts] == ["0.0001", "0.5"]


def test_compare_bars_are_linear_when_the_values_are_close(tmp_path):
    rows = {"controller": ["A", "B"], "scenario": ["s", "s"], "status": ["ok", "ok"], "ITAE": [0.01, 0.03]}
    write_csv(str(tmp_path / "comparison.csv"), rows)
    fig = plot.fig_compare_metric(plot.read_csv(str(tmp_path / "comparison.csv")))
    ax = fig.axes[0]
    assert ax.get_yscale() == "linear" and "log" not in ax.get_ylabel()
    assert [t.get_text() for t in ax.texts] == ["0.01", "0.03"]


def test_cli_plot_window_option(cli, tmp_path):
    """`cdcr plot --window` reaches the comparison panels; a bad value is exit 2 naming it."""
    rows = {"controller": ["A"], "scenario": ["s"], "status": ["ok"], "ITAE": [0.01]}
    root = tmp_path / "cmp"
    write_csv(str(root / "comparison.csv"), rows)
    cols = response_columns(closed_loop=True)
    write_csv(str(root / "runs" / "A" / "s" / "timeseries.csv"), cols)
    p = run_cli(cli, "plot", str(root), "--out", str(tmp_path / "f"), "--format", "png", "--window", "0.05")
    assert "compare_s: " in p.stdout
    bad = run_cli(cli, "plot", str(root), "--window", "-1", check=False)
    assert bad.returncode == 2 and "--window: expected a time > 0 [s], got '-1'" in bad.stderr


def test_compare_figure_tells_many_controllers_apart():
    """Six controllers in one panel: six distinct (line style, marker) pairs."""
    runs = {f"C{i}": response_columns(closed_loop=True) for i in range(6)}
    fig = plot.fig_compare_task(runs, "s")
    pairs = {(l.get_linestyle(), l.get_marker()) for l in fig.axes[0].lines if l.get_label().endswith(" θ1")}
    assert len(pairs) == 6
