"""Figures of cdcr run folders (matplotlib, Agg backend).

    python3 -m cdcr.plot RUN_DIR [--out DIR] [--format png,pdf] [--robot FILE]
    cdcr plot RUN_DIR ...                        (the CLI runs the line above)
    cdcr.plot.plot_run("out/paper/fig7a_step_cable11")

The kind of run is read from its files (see ``detect_kinds``):

  timeseries.csv (+ summary.json)     open-loop response: bending angles, end-tip
                                      displacement of each module (paper Figs. 5-7)
    ... with theta<k>_d               closed loop: angles vs set-point, controller output, tensions
    ... with tip_x_d                  tracking: 3D tip path (Fig. 8), tensions (9), angles (10),
                                      cable lengths (11), tip error
  static.csv                          static sweep: tip position and angles vs tension (Figs. 13-14)
  comparison.csv + runs/              controller comparison: responses and tensions per task
                                      (Fig. 15) and the ITAE of every controller
  workspace.csv                       workspace sample (theta<k>, tip_x/y/z)
  history.csv                         tuning convergence (best and mean cost per generation)
  pareto.csv                          NSGA-II Pareto front (objective columns first)
  residuals.csv + calibration.json    calibration residuals

Every figure function takes the data (a dict of columns as ``read_csv`` returns) and
returns a matplotlib Figure whose lines hold exactly the plotted arrays (SI from the
files, converted only where the axis label says so: positions and lengths in mm).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MM = 1e3  # m -> mm for positions and lengths on the axes

COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]


# --------------------------------------------------------------------------------------
# reading
# --------------------------------------------------------------------------------------

def read_csv(path):
    """A CSV file with a header row as a dict name -> 1-D array, in file order. Lines
    starting with '#' are comments. Numeric columns are float64 ('nan' allowed); any other
    column (e.g. ``status``) is an array of strings."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if line.strip() and not line.startswith("#"))]
    if not rows:
        raise ValueError(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(header):
        cells = [r[j] if j < len(r) else "" for r in body]
        try:
            out[name] = np.array([float(c) for c in cells], dtype=float)
        except ValueError:
            out[name] = np.array(cells, dtype=str)
    return out


def read_json(path):
    with open(path) as f:
        return json.load(f)


def count_indexed(cols, prefix, suffix=""):
    """The number of modules k for which ``prefix<k>suffix`` is a column (k = 1, 2, ...)."""
    k = 0
    while f"{prefix}{k + 1}{suffix}" in cols:
        k += 1
    return k


def cable_columns(cols, prefix):
    """Names ``<prefix><k>_<j>`` present, in module order."""
    names = []
    k = 1
    while f"{prefix}{k}_1" in cols:
        names += [f"{prefix}{k}_{j}" for j in (1, 2) if f"{prefix}{k}_{j}" in cols]
        k += 1
    return names


# --------------------------------------------------------------------------------------
# figure helpers
# --------------------------------------------------------------------------------------

def _figure(rows=1, cols=1, title=None, size=None, **kw):
    fig, axes = plt.subplots(rows, cols, figsize=size or (6.4 * cols if cols > 1 else 6.4, 2.8 * rows + 0.8),
                             squeeze=False, **kw)
    if title:
        fig.suptitle(title)
    return fig, axes


def _finish(fig):
    for ax in fig.axes:
        if ax.name != "3d":
            ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------
# open-loop responses (Figs. 5-7)
# --------------------------------------------------------------------------------------

def fig_bending_angles(ts, title="Bending angles"):
    """theta_k(t) [rad] of every module; with dashed theta_k,d where the run has them."""
    n = count_indexed(ts, "theta")
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    for k in range(1, n + 1):
        c = COLORS[(k - 1) % len(COLORS)]
        if f"theta{k}_d" in ts:
            ax.plot(ts["t"], ts[f"theta{k}_d"], "--", color=c, label=f"θ{k},d")
        ax.plot(ts["t"], ts[f"theta{k}"], color=c, label=f"θ{k}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("bending angle [rad]")
    return _finish(fig)


def fig_tip_displacement(ts, title="End-tip displacement of each module"):
    """tip<k>_x/y/z(t) - tip<k>_x/y/z(0) [mm], one panel per module."""
    n = count_indexed(ts, "tip", "_x")
    fig, axes = _figure(n, 1, title=title, sharex=True)
    for k in range(1, n + 1):
        ax = axes[k - 1, 0]
        for a in "xyz":
            col = ts[f"tip{k}_{a}"]
            ax.plot(ts["t"], (col - col[0]) * MM, label=f"Δ{a}")
        ax.set_ylabel(f"module {k} end-tip Δ [mm]")
    axes[-1, 0].set_xlabel("t [s]")
    return _finish(fig)


def fig_tensions(ts, title="Cable tensions"):
    """F<k>_<j>(t) [N] of every cable that carries tension at some time."""
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    for name in cable_columns(ts, "F"):
        if np.any(ts[name] != 0):
            ax.plot(ts["t"], ts[name], label=f"F{name[1:].replace('_', ',')}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tension [N]")
    return _finish(fig)


def fig_cable_lengths(ts, title="Cable lengths"):
    """L<k>_<j>(t) [mm] of every cable."""
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    for name in cable_columns(ts, "L"):
        ax.plot(ts["t"], ts[name] * MM, label=f"L{name[1:].replace('_', ',')}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("cable length [mm]")
    return _finish(fig)


def fig_controller_output(ts, title="Controller output"):
    """u_k(t) [N]: the differential tension each module's controller asks for."""
    n = count_indexed(ts, "u")
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    for k in range(1, n + 1):
        ax.plot(ts["t"], ts[f"u{k}"], label=f"u{k}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("differential tension u [N]")
    return _finish(fig)


# --------------------------------------------------------------------------------------
# tracking runs (Figs. 8-11)
# --------------------------------------------------------------------------------------

def fig_tip_path(ts, workspace=None, title="Tip path"):
    """Desired and actual tip path in 3D [mm], over a workspace sample if given."""
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(projection="3d")
    if workspace is not None:
        ax.scatter(workspace["tip_x"] * MM, workspace["tip_y"] * MM, workspace["tip_z"] * MM, s=1, alpha=0.15,
                   color="grey", label="workspace")
    ax.plot(ts["tip_x_d"] * MM, ts["tip_y_d"] * MM, ts["tip_z_d"] * MM, "--", color="k", label="desired")
    ax.plot(ts["tip_x"] * MM, ts["tip_y"] * MM, ts["tip_z"] * MM, color=COLORS[1], label="actual")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(title)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def fig_tip_error(ts, title="Tip error"):
    """|tip - tip_d|(t) [mm]."""
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    ax.plot(ts["t"], ts["tip_error"] * MM)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("tip error [mm]")
    return _finish(fig)


def fig_workspace(ws, title="Workspace"):
    """Tip positions of a workspace sample [mm], coloured by theta_1."""
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(projection="3d")
    c = ws["theta1"] if "theta1" in ws else None
    sc = ax.scatter(ws["tip_x"] * MM, ws["tip_y"] * MM, ws["tip_z"] * MM, s=2, c=c, cmap="viridis")
    if c is not None:
        fig.colorbar(sc, ax=ax, shrink=0.6, label="θ1 [rad]")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(title)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------
# statics (Figs. 13-14)
# --------------------------------------------------------------------------------------

def fig_static_tip(st, title="Static end-tip position vs tension"):
    """tip_x/y/z [mm] against the swept tension [N]; points not 'ok' are marked."""
    fig, axes = _figure(1, 2, title=title)
    ax = axes[0, 0]
    for a in "xyz":
        ax.plot(st["tension"], st[f"tip_{a}"] * MM, label=f"tip {a}")
    bad = st["status"] != "ok" if "status" in st else np.zeros(len(st["tension"]), bool)
    if np.any(bad):
        for a in "xyz":
            ax.plot(st["tension"][bad], st[f"tip_{a}"][bad] * MM, "rx", label="not ok" if a == "x" else None)
    ax.set_xlabel("tension [N]")
    ax.set_ylabel("tip position [mm]")
    ax = axes[0, 1]
    n = count_indexed(st, "theta")
    for k in range(1, n + 1):
        ax.plot(st["tension"], st[f"theta{k}"], label=f"θ{k}")
    ax.set_xlabel("tension [N]")
    ax.set_ylabel("equilibrium bending angle [rad]")
    return _finish(fig)


def fig_static_path(st, title="Static end-tip path"):
    """The tip's path in the x-z and y-z planes [mm] as the tension grows."""
    fig, axes = _figure(1, 2, title=title)
    for ax, a in zip(axes[0], "xy"):
        ax.plot(st[f"tip_{a}"] * MM, st["tip_z"] * MM, ".-", markersize=3)
        ax.set_xlabel(f"tip {a} [mm]")
        ax.set_ylabel("tip z [mm]")
        ax.set_aspect("equal", adjustable="datalim")
    return _finish(fig)


# --------------------------------------------------------------------------------------
# controller comparison (Fig. 15)
# --------------------------------------------------------------------------------------

def _excited_modules(ts):
    n = count_indexed(ts, "theta")
    ks = [k for k in range(1, n + 1) if f"theta{k}_d" in ts and np.any(ts[f"theta{k}_d"] != 0)]
    return ks or list(range(1, n + 1))


STYLES = ["-", "--", ":", "-."]  # one per controller in a panel; colours are the modules'
MARKERS = [None, "o", "s", "^", "v", "D"]  # past four controllers, the styles again with markers


def _controller_style(i):
    """Line style and marker of the i-th controller of a panel (distinct for 24)."""
    return STYLES[i % len(STYLES)], MARKERS[(i // len(STYLES)) % len(MARKERS)]


def _uses_feedforward(label, summary):
    """Whether a run's controller adds the static feedforward: its summary.json says so
    (``controller.feedforward``); only a run without one falls back to the label's ``+ff``."""
    if summary and isinstance(summary.get("controller"), dict) and "feedforward" in summary["controller"]:
        return bool(summary["controller"]["feedforward"])
    return label.endswith("+ff")


def default_window(summaries, duration):
    """The time shown by default [s]: three times the longest settling time of the runs
    (at least 0.05 s), or the whole run when one never settles or none reports it."""
    times = []
    for sm in summaries:
        st = (sm or {}).get("metrics", {}).get("settling_time", "missing")
        if st is None or st == "missing":
            return duration
        times.append(float(st))
    if not times:
        return duration
    return min(duration, max(0.05, 3.0 * max(times)))


def fig_compare_task(runs, scenario, title=None, summaries=None, window=None):
    """One closed-loop task under several controllers: angles against the set-point (top)
    and the tensions of the excited modules' cables (bottom), one panel column per
    feedforward setting found in the runs' summaries (``summaries``: label -> summary.json
    dict; without them the labels' ``+ff``), each with its own time window. One colour per
    module (its cables share it: F<k>,1 thick, F<k>,2 thin), one line style (and past four a
    marker) per controller; the legend lists controllers
    and series separately. ``window``: the time shown [s] (default ``default_window``); the
    figure says when it shows less than the run or leaves a series out (a cable at 0 N)."""
    summaries = summaries or {}
    groups = {}
    for c in runs:
        groups.setdefault(_uses_feedforward(c, summaries.get(c)), []).append(c)
    order = [ff for ff in (False, True) if ff in groups]
    names = {False: "feedback only", True: "feedback + static feedforward"}
    fig, axes = _figure(2, len(order), title=title or f"Controllers on {scenario}", sharex="col",
                        size=(6.0 * len(order), 6.8))
    for g, ff in enumerate(order):
        ctrls = groups[ff]
        ax_q, ax_f = axes[0, g], axes[1, g]
        duration = max(float(runs[c]["t"][-1]) for c in ctrls)
        shown = float(window) if window is not None else default_window([summaries.get(c) for c in ctrls], duration)
        first = runs[ctrls[0]]
        ks = _excited_modules(first)
        for k in ks:
            if f"theta{k}_d" in first:
                ax_q.plot(first["t"], first[f"theta{k}_d"], color="0.45", linewidth=0.9, label=f"θ{k},d")
        zero = []
        for i, c in enumerate(ctrls):
            ts = runs[c]
            style, marker = _controller_style(i)
            marks = dict(marker=marker, markevery=max(1, len(ts["t"]) // 12), markersize=3) if marker else {}
            for k in ks:
                col = COLORS[(k - 1) % len(COLORS)]
                ax_q.plot(ts["t"], ts[f"theta{k}"], color=col, linestyle=style, label=f"{c} θ{k}", **marks)
                for j, cable in enumerate((f"F{k}_1", f"F{k}_2")):
                    if cable not in ts:
                        continue
                    if not np.any(ts[cable] != 0):
                        zero.append(f"{c} F{cable[1:].replace('_', ',')}")
                        continue
                    ax_f.plot(ts["t"], ts[cable], color=col, linestyle=style, linewidth=1.6 if j == 0 else 0.9,
                              label=f"{c} F{cable[1:].replace('_', ',')}", **marks)
        ax_q.set_title(names[ff])
        ax_q.set_ylabel("bending angle [rad]")
        ax_f.set_ylabel("cable tension [N]")
        ax_f.set_xlabel("t [s]")
        ax_f.set_xlim(0.0, shown)
        # the legend: controllers by line style, modules and cables by colour and width
        from matplotlib.lines import Line2D
        handles = [Line2D([], [], color="0.2", linestyle=_controller_style(i)[0], marker=_controller_style(i)[1], markersize=3,
                          label=c) for i, c in enumerate(ctrls)]
        handles += [Line2D([], [], color=COLORS[(k - 1) % len(COLORS)], label=f"module {k}: θ{k}, F{k},1 (thick), F{k},2 (thin)")
                    for k in ks]
        if any(f"theta{k}_d" in first for k in ks):
            handles.append(Line2D([], [], color="0.45", linewidth=0.9, label="set-point θ_d"))
        ax_q.legend(handles=handles, fontsize="x-small")
        if zero:
            ax_f.text(0.01, 0.98, "at 0 N throughout, not drawn: " + ", ".join(zero), transform=ax_f.transAxes,
                      fontsize="x-small", va="top")
        if shown < duration:
            why = " (3 × the longest settling time)" if window is None else ""
            ax_f.text(0.99, 0.02, f"t ≤ {shown:.3g} s shown of {duration:.3g} s{why}", transform=ax_f.transAxes,
                      fontsize="x-small", ha="right", va="bottom")
    for ax in fig.axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def fig_compare_metric(comparison, metric="ITAE", title=None):
    """A bar per controller and task of one metric from comparison.csv, each labelled with
    its value; a log scale only when the values span more than a factor 100 (the axis says
    so); diverged runs get no bar and an 'x' on the axis."""
    ctrls = list(dict.fromkeys(comparison["controller"]))
    scen = list(dict.fromkeys(comparison["scenario"]))
    fig, ax = _figure(title=title or f"{metric} of every controller and task", size=(max(7.0, 0.6 * len(ctrls)), 5.2))
    ax = ax[0, 0]
    width = 0.8 / len(scen)
    x = np.arange(len(ctrls))
    values = []
    for s, name in enumerate(scen):
        vals = np.full(len(ctrls), np.nan)
        for i, c in enumerate(ctrls):
            m = (comparison["controller"] == c) & (comparison["scenario"] == name)
            if np.any(m) and comparison["status"][m][0] == "ok":
                vals[i] = comparison[metric][m][0]
        values.append(vals)
        bars = ax.bar(x + (s - (len(scen) - 1) / 2) * width, vals, width, label=name)
        ax.bar_label(bars, labels=["" if np.isnan(v) else f"{v:.2g}" for v in vals], fontsize=6, rotation=90, padding=1)
        dv = np.isnan(vals)
        if np.any(dv):
            ax.plot(x[dv] + (s - (len(scen) - 1) / 2) * width, np.full(dv.sum(), 0.02), "rx",
                    transform=ax.get_xaxis_transform())
    finite = np.concatenate(values)
    finite = finite[np.isfinite(finite) & (finite > 0)]
    log = finite.size > 0 and finite.max() > 100 * finite.min()
    if log:
        ax.set_yscale("log")
    ax.set_xticks(x)
    ax.set_xticklabels(ctrls, rotation=45, ha="right", fontsize="small")
    units = {"ITAE": "rad s²", "IAE": "rad s", "ISE": "rad² s"}
    ax.set_ylabel(f"{metric} [{units.get(metric, '-')}]" + (", log scale" if log else "") + " (x: diverged)")
    return _finish(fig)


# --------------------------------------------------------------------------------------
# tuning
# --------------------------------------------------------------------------------------

def fig_convergence(hist, title="Tuning convergence"):
    """Best and mean cost per generation (log scale)."""
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    ax.plot(hist["generation"], hist["best_cost"], label="best")
    if "mean_cost" in hist:
        ax.plot(hist["generation"], hist["mean_cost"], label="mean")
    if np.all(hist["best_cost"] > 0):
        ax.set_yscale("log")
    ax.set_xlabel("generation [-]")
    ax.set_ylabel("cost [-]")
    return _finish(fig)


PARAMETER_PREFIXES = ("kp", "ki", "kd", "lambda", "mu", "gain", "param")


def pareto_objectives(pareto, objectives=None):
    """The objective columns of a pareto.csv: ``objectives`` if given (plot_run takes them
    from best.json's ``params``: every other column), else the leading columns up to the
    first that names a controller parameter (kp, ki, kd, lambda, mu, or a
    key path with '.' or '[')."""
    if objectives:
        return list(objectives)
    obj = []
    for name in pareto:
        low = name.lower()
        if low.startswith(PARAMETER_PREFIXES) or "." in name or "[" in name:
            break
        obj.append(name)
    return obj


def fig_pareto(pareto, objectives=None, title="Pareto front"):
    """The first two objectives of a Pareto front against each other."""
    obj = pareto_objectives(pareto, objectives)
    if len(obj) < 2:
        raise ValueError(f"pareto: need two objective columns, found {obj}")
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    order = np.argsort(pareto[obj[0]])
    ax.plot(pareto[obj[0]][order], pareto[obj[1]][order], "o-", markersize=4)
    ax.set_xlabel(f"{obj[0]} [-]")
    ax.set_ylabel(f"{obj[1]} [-]")
    return _finish(fig)


# --------------------------------------------------------------------------------------
# calibration
# --------------------------------------------------------------------------------------

def fig_calibration_residuals(res, title="Calibration residuals"):
    """Residual of every bench point after the fit [mm]."""
    fig, ax = _figure(title=title)
    ax = ax[0, 0]
    for a in "xyz":
        ax.plot(res["row"], res[f"residual_{a}"] * MM, ".", label=a)
    ax.plot(res["row"], res["residual_norm"] * MM, "k.", label="|r|")
    ax.set_xlabel("bench point [-]")
    ax.set_ylabel("residual [mm]")
    return _finish(fig)


# --------------------------------------------------------------------------------------
# run folders
# --------------------------------------------------------------------------------------

def detect_kinds(run_dir):
    """What a folder holds: a list of 'tracking', 'closed_loop', 'response', 'static',
    'compare', 'workspace', 'convergence', 'pareto', 'calibration'."""
    has = lambda f: os.path.isfile(os.path.join(run_dir, f))  # noqa: E731
    kinds = []
    if has("comparison.csv"):
        kinds.append("compare")
    if has("timeseries.csv"):
        with open(os.path.join(run_dir, "timeseries.csv")) as f:
            header = next(line for line in f if not line.startswith("#")).strip().split(",")
        kinds.append("tracking" if "tip_x_d" in header else "closed_loop" if "theta1_d" in header else "response")
    if has("static.csv"):
        kinds.append("static")
    if has("workspace.csv"):
        kinds.append("workspace")
    if has("history.csv"):
        kinds.append("convergence")
    if has("pareto.csv"):
        kinds.append("pareto")
    if has("residuals.csv"):
        kinds.append("calibration")
    return kinds


def _robot_for(run_dir, robot):
    """The robot of a run for the 3D drawing: `robot` (a Robot or a robot file), else the
    robot the run used (RUN_DIR/inputs/robot.yaml, written with provenance.json), else the
    preset named in summary.json (folders of older versions), else None with a note on
    stderr saying why the panel is missing."""
    import cdcr

    if robot is not None:
        return robot if isinstance(robot, cdcr.Robot) else cdcr.load_robot(os.fspath(robot))
    used = os.path.join(run_dir, "inputs", "robot.yaml")
    if os.path.isfile(used):
        return cdcr.load_robot(used)
    summary = os.path.join(run_dir, "summary.json")
    name = read_json(summary).get("robot") if os.path.isfile(summary) else None
    if name in cdcr.preset_names():
        return cdcr.preset(name)
    print(f"cdcr.plot: {run_dir}: no robot_3d figure: the folder has no inputs/robot.yaml and its robot "
          f"{name!r} is not a preset (give --robot FILE)", file=sys.stderr)
    return None


def figures_for(run_dir, robot=None, draw_robot=True, window=None):
    """All figures of a run folder: a list of (name, Figure, one-line caption). ``window``:
    the time the comparison panels show [s] (default: from the runs' settling times)."""
    name = os.path.basename(os.path.normpath(run_dir))
    out = []
    for kind in detect_kinds(run_dir):
        if kind in ("response", "closed_loop", "tracking"):
            ts = read_csv(os.path.join(run_dir, "timeseries.csv"))
            if kind == "tracking":
                ws_path = next((p for p in (os.path.join(run_dir, "workspace.csv"),) if os.path.isfile(p)), None)
                ws = read_csv(ws_path) if ws_path else None
                out += [("tip_path", fig_tip_path(ts, ws, f"{name}: tip path"), "desired and actual 3D tip path (Fig. 8)"),
                        ("tensions", fig_tensions(ts, f"{name}: cable tensions"), "cable tensions along the motion (Fig. 9)"),
                        ("bending_angles", fig_bending_angles(ts, f"{name}: bending angles"),
                         "desired (dashed) and actual bending angles (Fig. 10)"),
                        ("cable_lengths", fig_cable_lengths(ts, f"{name}: cable lengths"), "cable lengths (Fig. 11)")]
                if "tip_error" in ts:
                    out.append(("tip_error", fig_tip_error(ts, f"{name}: tip error"), "distance of the tip from its desired position"))
            elif kind == "closed_loop":
                out += [("bending_angles", fig_bending_angles(ts, f"{name}: bending angles"), "bending angles and set-points (dashed)"),
                        ("controller_output", fig_controller_output(ts, f"{name}: controller output"),
                         "differential tension asked by each module's controller"),
                        ("tensions", fig_tensions(ts, f"{name}: cable tensions"), "cable tensions after allocation")]
            else:
                out += [("bending_angles", fig_bending_angles(ts, f"{name}: bending angles"), "bending angles over time (Figs. 5-7 a)"),
                        ("tip_displacement", fig_tip_displacement(ts, f"{name}: end-tip displacement"),
                         "end-tip displacement of each module from its initial position (Figs. 5-6 b)")]
            if draw_robot:
                r = _robot_for(run_dir, robot)
                if r is not None:
                    from . import robot3d

                    out.append(("robot_3d", robot3d.fig_run_snapshots(r, ts, title=f"{name}: the robot"),
                                "the robot drawn at a few instants of the run (backbone, sheets, cables)"))
        elif kind == "static":
            st = read_csv(os.path.join(run_dir, "static.csv"))
            out += [("static_tip", fig_static_tip(st, f"{name}: static tip position"),
                     "equilibrium end-tip position and bending angles against the cable tension (Figs. 13-14)"),
                    ("static_path", fig_static_path(st, f"{name}: static tip path"), "the tip's equilibrium path as the tension grows")]
        elif kind == "compare":
            comp = read_csv(os.path.join(run_dir, "comparison.csv"))
            out.append(("compare_itae", fig_compare_metric(comp, "ITAE", f"{name}: ITAE"),
                        "ITAE of every controller on every task (each bar labelled; log scale when the values span 100x; x: diverged)"))
            runs_dir = os.path.join(run_dir, "runs")
            for scen in dict.fromkeys(comp["scenario"]):
                runs = {}
                summaries = {}
                for c in dict.fromkeys(comp["controller"]):
                    p = os.path.join(runs_dir, c, scen, "timeseries.csv")
                    sp = os.path.join(runs_dir, c, scen, "summary.json")
                    summary = read_json(sp) if os.path.isfile(sp) else None
                    sampled = summary["controller"].get("mode") == "sampled" if summary and "controller" in summary else "@" in c
                    if not sampled and os.path.isfile(p):
                        runs[c] = read_csv(p)
                        summaries[c] = summary
                if runs:
                    out.append((f"compare_{scen}", fig_compare_task(runs, scen, summaries=summaries, window=window),
                                f"{scen}: responses and tensions of the continuous-mode controllers (Fig. 15)"))
        elif kind == "workspace":
            out.append(("workspace", fig_workspace(read_csv(os.path.join(run_dir, "workspace.csv")), f"{name}: workspace"),
                        "tip positions of a workspace sample"))
        elif kind == "convergence":
            out.append(("convergence", fig_convergence(read_csv(os.path.join(run_dir, "history.csv")), f"{name}: convergence"),
                        "best and mean cost per generation of the tuner"))
        elif kind == "pareto":
            pareto = read_csv(os.path.join(run_dir, "pareto.csv"))
            objectives = None
            best = os.path.join(run_dir, "best.json")
            if os.path.isfile(best) and isinstance(read_json(best).get("params"), dict):
                params = read_json(best)["params"]  # `cdcr tune`: the parameters by name
                objectives = [c for c in pareto if c not in params]
            out.append(("pareto", fig_pareto(pareto, objectives, title=f"{name}: Pareto front"),
                        "NSGA-II Pareto front of the first two objectives"))
        elif kind == "calibration":
            out.append(("calibration_residuals",
                        fig_calibration_residuals(read_csv(os.path.join(run_dir, "residuals.csv")), f"{name}: residuals"),
                        "tip residual of every bench point after the fit"))
    return out


def figure_metadata(run_dir, fmt):
    """What a figure file records of the run folder it was drawn from: its absolute path, and
    from its provenance.json the command and cdcr's version and revision (PNG text chunks,
    the SVG's and PDF's metadata). Empty without a run folder."""
    if run_dir is None:
        return {"Date": None} if fmt == "pdf" else {}
    source = os.path.abspath(run_dir)
    prov = os.path.join(run_dir, "provenance.json")
    made = ""
    if os.path.isfile(prov):
        p = read_json(prov)
        made = f"cdcr {p.get('command', '')}, cdcr {p.get('cdcr', {}).get('version', '')} ({p.get('cdcr', {}).get('revision', '')})"
    if fmt == "png":
        return {"Source": source, "Comment": made} if made else {"Source": source}
    if fmt == "svg":
        return {"Source": source, "Description": made} if made else {"Source": source}
    return {"Date": None, "Subject": f"drawn from {source}" + (f"; {made}" if made else "")}


def save(fig, path_stem, formats=("png", "pdf"), run_dir=None):
    """Writes fig as path_stem.<format> for every format; returns the paths. ``run_dir``:
    the run folder the figure was drawn from, recorded in each file (figure_metadata)."""
    os.makedirs(os.path.dirname(path_stem) or ".", exist_ok=True)
    paths = []
    for fmt in formats:
        p = f"{path_stem}.{fmt}"
        fig.savefig(p, dpi=110, metadata=figure_metadata(run_dir, fmt) or None)
        paths.append(p)
    return paths


def plot_run(run_dir, out=None, formats=("png", "pdf"), robot=None, draw_robot=True, close=False, window=None):
    """Writes every figure of a run folder to ``out`` (default RUN_DIR/figures) in each
    format. Returns a list of dicts {name, figure, caption, files}. Raises ValueError if
    the folder holds nothing plottable."""
    if not os.path.isdir(run_dir):
        raise ValueError(f"run_dir: not a folder: {run_dir}")
    figs = figures_for(run_dir, robot=robot, draw_robot=draw_robot, window=window)
    if not figs:
        raise ValueError(f"run_dir: {run_dir} holds no timeseries.csv, static.csv, comparison.csv, workspace.csv, "
                         "history.csv, pareto.csv or residuals.csv")
    out = out or os.path.join(run_dir, "figures")
    result = []
    for name, fig, caption in figs:
        files = save(fig, os.path.join(out, name), formats, run_dir=run_dir)
        result.append({"name": name, "figure": fig, "caption": caption, "files": files})
        if close:
            plt.close(fig)
    return result


def parse_formats(text):
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    bad = [f for f in formats if f not in ("png", "pdf", "svg")]
    if bad or not formats:
        raise ValueError(f"--format: expected a comma-separated list of png, pdf, svg, got '{text}'")
    return formats


def main(argv=None):
    p = argparse.ArgumentParser(prog="cdcr plot", description="Figures of a cdcr run folder")
    p.add_argument("run_dir")
    p.add_argument("--out", help="folder for the figures (default RUN_DIR/figures)")
    p.add_argument("--format", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    p.add_argument("--robot", help="robot file for the 3D drawings (default: the run's inputs/robot.yaml, "
                                   "else the preset named in summary.json)")
    p.add_argument("--window", help="comparison panels: the time shown [s] (default: 3 x the longest settling time)")
    a = p.parse_args(argv)
    try:
        window = None
        if a.window is not None:
            try:
                window = float(a.window)
            except ValueError:
                window = math.nan
            if not (window > 0 and math.isfinite(window)):
                raise ValueError(f"--window: expected a time > 0 [s], got '{a.window}'")
        result = plot_run(a.run_dir, a.out, parse_formats(a.format), robot=a.robot, close=True, window=window)
    except ValueError as e:
        print(f"cdcr: plot: {e}", file=sys.stderr)
        return 2
    for r in result:
        print(f"{r['name']}: {', '.join(r['files'])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
