"""The interactive 3D viewer of a run folder: one self-contained HTML file.

    python3 -m cdcr.viewer RUN_DIR [--out FILE.html] [--max-frames N]
    cdcr view RUN_DIR ...                          (the CLI runs the line above)
    cdcr.view("out/paper/fig7a_step_cable11")      (returns the path written)

Run kinds (read from the folder's files):

  timeseries.csv + geometry.json       simulate (open loop), closed loop (theta<k>_d),
                                       track (tip_x_d...; workspace.csv when present)
  static.csv + geometry.json           static sweep: the slider runs over the tension
  comparison.csv + runs/<c>/<s>/       compare: one scene per controller and task, switchable

The scene's shape is the library's: for every frame the frames at the nodes that
geometry.json lists are evaluated by ``backbone_points`` (the C++ kinematics through the
Python module) and stored in the page; the page only places the tube, the sheets and the
cable holes at those frames. Positions are stored as integers of 2^-e m (e chosen so the
largest coordinate fits; below 1e-10 m for robots up to 0.2 m), orientations as unit
quaternions to 1/32767; the time series (plots, cursor read-outs) as float64, exactly as in
the CSV. The page script and three.js come inlined (``viewer.js``, bundled at build time
from the npm packages in viewer/). Layout and encodings: docs/viewer.md.
"""
import argparse
import base64
import html
import json
import math
import os
import re
import stat
import sys
import tempfile
import zlib

import numpy as np

from . import _cdcr

FORMAT = "cdcr-geometry"
VERSION = 1
SHAPE_MODELS = ("constant-curvature", "piecewise-constant-curvature", "cosserat")
DEFAULT_MAX_FRAMES = 12000
# Bounds of what a page holds (docs/viewer.md): --max-frames, the nodes of one geometry.json,
# frames x nodes of one run (each a position and a rotation in memory: 96 bytes), and the
# size of one file read (1 GiB: a time series near cdcr's own limit of 5e7 values, ~1.2 GB
# of text, is viewed from a coarser output.dt).
MAX_FRAMES_LIMIT = 1_000_000
MAX_NODES = 10_000
MAX_NODE_FRAMES = 2_000_000
MAX_FILE_BYTES = 1 << 30
BUNDLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "viewer.js")


class ViewError(ValueError):
    """A run folder that cannot be viewed (missing or malformed files): exit code 2."""


# --------------------------------------------------------------------------------------
# reading a run folder
# --------------------------------------------------------------------------------------

def _read_text(path):
    """The text of a run file: a regular file (a FIFO or device is refused without opening
    it), at most MAX_FILE_BYTES, UTF-8. Raises ViewError naming the file."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise ViewError(f"{path}: missing") from None
    except OSError as e:
        raise ViewError(f"{path}: cannot read ({e.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ViewError(f"{path}: not a regular file")
    if st.st_size > MAX_FILE_BYTES:
        raise ViewError(f"{path}: {st.st_size} bytes, above the limit of {MAX_FILE_BYTES} bytes for one run file")
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise ViewError(f"{path}: cannot read ({e.strerror})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise ViewError(f"{path}:{line}: byte 0x{data[e.start]:02X} is not valid UTF-8 (run files are UTF-8 text)") from None


def _lines(path):
    """(line number, line) of a run file's non-empty lines that are not comments."""
    return [(n, l.rstrip("\r")) for n, l in enumerate(_read_text(path).split("\n"), 1) if l.strip() and not l.startswith("#")]


def _read_table(path, required=()):
    """A numeric CSV (header, then rows) as dict name -> float64 array; a text column
    (``status``) as an array of str. Raises ViewError naming the file and line."""
    lines = _lines(path)
    if not lines:
        raise ViewError(f"{path}: empty file (no header)")
    header = [c.strip() for c in lines[0][1].split(",")]
    if len(set(header)) != len(header):
        raise ViewError(f"{path}:{lines[0][0]}: a column name appears twice in the header")
    if len(lines) < 2:
        raise ViewError(f"{path}: a header but no rows")
    cells = []
    for n, l in lines[1:]:
        row = [c.strip() for c in l.split(",")]
        if len(row) != len(header):
            raise ViewError(f"{path}:{n}: expected {len(header)} values (as in the header), got {len(row)}")
        cells.append(row)
    out = {}
    for j, name in enumerate(header):
        col = [r[j] for r in cells]
        if name == "status":
            out[name] = np.array(col, dtype=str)
            continue
        try:
            v = np.array([float(c) for c in col], dtype=float)
        except ValueError:
            bad = next(i for i, c in enumerate(col) if not _is_float(c))
            raise ViewError(f"{path}:{lines[bad + 1][0]}: column {name}: '{col[bad]}' is not a number") from None
        if not np.all(np.isfinite(v)):
            bad = int(np.argmax(~np.isfinite(v)))
            raise ViewError(f"{path}:{lines[bad + 1][0]}: column {name}: '{col[bad]}' is not a finite number")
        out[name] = v
    for name in required:
        if name not in out:
            raise ViewError(f"{path}: no column '{name}'")
    return out


def _is_float(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def _read_json(path):
    text = _read_text(path)
    try:
        return json.loads(text, parse_constant=lambda c: _not_finite(path, c))
    except json.JSONDecodeError as e:
        raise ViewError(f"{path}:{e.lineno}: not valid JSON ({e.msg})") from None
    except RecursionError:
        raise ViewError(f"{path}: not valid JSON (nested too deeply)") from None


def _not_finite(path, constant):
    raise ViewError(f"{path}: {constant} is not a JSON number (run files hold finite numbers)")


def _field(d, key, path, kind):
    if not isinstance(d, dict) or key not in d:
        raise ViewError(f"{path}: missing key '{key}'")
    v = d[key]
    ok = {"number": lambda x: isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x),
          "list": lambda x: isinstance(x, list), "str": lambda x: isinstance(x, str),
          "dict": lambda x: isinstance(x, dict)}[kind](v)
    if not ok:
        raise ViewError(f"{path}: {key}: expected a {kind}, got {json.dumps(v)[:60]}")
    return v


def _vec3(v, path, key):
    if not (isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) and math.isfinite(x) for x in v)):
        raise ViewError(f"{path}: {key}: expected 3 finite numbers, got {json.dumps(v)[:60]}")
    return [float(x) for x in v]


def read_geometry(path):
    """geometry.json checked and with its robot rebuilt: (dict, cdcr.Robot)."""
    g = _read_json(path)
    if not isinstance(g, dict) or g.get("format") != FORMAT:
        raise ViewError(f"{path}: not a {FORMAT} file (format: {json.dumps(g.get('format') if isinstance(g, dict) else g)})")
    if g.get("version") != VERSION:
        raise ViewError(f"{path}: version {json.dumps(g.get('version'))} (this viewer reads version {VERSION})")
    shape = g.get("model", "constant-curvature")
    if shape not in SHAPE_MODELS:
        raise ViewError(f"{path}: model {json.dumps(shape)}: this viewer draws the shape models "
                        f"{', '.join(SHAPE_MODELS)}")
    r = _field(g, "robot", path, "dict")
    robot = _cdcr.Robot()
    robot.name = str(r.get("name", ""))
    robot.gravity = _vec3(_field(r, "gravity", path, "list"), path, "robot.gravity")
    mods = _field(r, "modules", path, "list")
    for k, m in enumerate(mods):
        mo = _cdcr.Module()
        key = f"robot.modules[{k}]"
        for name in ("length", "plane_angle", "mass", "bending_stiffness", "damping", "cable_distance"):
            setattr(mo, name, float(_field(m, name, f"{path}: {key}", "number")))
        mo.inertia = _vec3(_field(m, "inertia", f"{path}: {key}", "list"), path, key + ".inertia")
        robot.modules.append(mo)
    if shape == "cosserat" and "model" not in r:
        raise ViewError(f"{path}: a static sweep of the cosserat model: its table holds the module angles and twists of "
                        "the shooting solution, not the rod's shape, so the viewer cannot draw it (it draws the cosserat "
                        "model's dynamics runs: simulate, compare, track)")
    if shape in ("piecewise-constant-curvature", "cosserat"):
        m = _field(r, "model", path, "dict")
        n = _field(m, "segments", f"{path}: robot.model", "number")
        if n != int(n):
            raise ViewError(f"{path}: robot.model.segments: {n} is not a whole number")
        robot.model.type = _cdcr.ModelType.pcc if shape == "piecewise-constant-curvature" else _cdcr.ModelType.cosserat
        robot.model.segments = int(n)
    if shape == "cosserat":
        for k, m in enumerate(mods):
            key = f"robot.modules[{k}]"
            mo = robot.modules[k]
            for name in ("bending_stiffness_out", "torsional_stiffness"):
                setattr(mo, name, float(_field(m, name, f"{path}: {key}", "number")))
            sh = _field(m, "sheets", f"{path}: {key}", "dict")
            count = _field(sh, "count", f"{path}: {key}.sheets", "number")
            if count != int(count):
                raise ViewError(f"{path}: {key}.sheets.count: {count} is not a whole number")
            mo.sheets.count = int(count)
            mo.sheets.mass = float(_field(sh, "mass", f"{path}: {key}.sheets", "number"))
            mo.sheets.inertia = _vec3(_field(sh, "inertia", f"{path}: {key}.sheets", "list"), path, key + ".sheets.inertia")
            positions = _field(sh, "positions", f"{path}: {key}.sheets", "list")
            if not all(isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in positions):
                raise ViewError(f"{path}: {key}.sheets.positions: expected numbers, got {json.dumps(positions)[:60]}")
            mo.sheets.positions = [float(x) for x in positions]
    try:
        robot.validate()
    except ValueError as e:
        raise ViewError(f"{path}: robot: {e}") from None
    nodes = _field(g, "nodes", path, "list")
    if not nodes:
        raise ViewError(f"{path}: nodes: empty")
    if len(nodes) > MAX_NODES:
        raise ViewError(f"{path}: nodes: {len(nodes)}, above the limit of {MAX_NODES}")
    for i, n in enumerate(nodes):
        k = _field(n, "module", f"{path}: nodes[{i}]", "number")
        s = _field(n, "s", f"{path}: nodes[{i}]", "number")
        if k != int(k) or not 1 <= k <= robot.nq or not 0 <= s <= robot.modules[int(k) - 1].length * (1 + 1e-12):
            raise ViewError(f"{path}: nodes[{i}]: module {k}, s {s} m is not on the robot")
    state = _field(g, "state", path, "list")
    if not all(isinstance(c, str) for c in state):
        raise ViewError(f"{path}: state: expected column names, got {json.dumps(state)[:60]}")
    nstate = robot.nq * {"constant-curvature": 1, "piecewise-constant-curvature": robot.model.segments,
                         "cosserat": 3 * robot.model.segments}[shape]
    if len(state) != nstate:
        raise ViewError(f"{path}: state: {len(state)} columns for a model of {nstate} coordinates")

    def check_node(i, where):
        if not isinstance(i, int) or not 0 <= i < len(nodes):
            raise ViewError(f"{path}: {where}: node {json.dumps(i)} is not one of the {len(nodes)} nodes")

    for i, s in enumerate(_field(g, "sheets", path, "list")):
        check_node(s.get("node") if isinstance(s, dict) else None, f"sheets[{i}]")
    for i, c in enumerate(_field(g, "cables", path, "list")):
        _field(c, "name", f"{path}: cables[{i}]", "str")
        for h, hole in enumerate(_field(c, "holes", f"{path}: cables[{i}]", "list")):
            check_node(hole.get("node") if isinstance(hole, dict) else None, f"cables[{i}].holes[{h}]")
            _vec3(hole.get("offset"), path, f"cables[{i}].holes[{h}].offset")
    check_node(_field(g, "base", path, "dict").get("node"), "base")
    return g, robot


def detect(run_dir):
    """The kind of run in the folder: "compare", "static", "tracking", "closed_loop" or
    "response". Raises ViewError when there is none."""
    if not os.path.isdir(run_dir):
        raise ViewError(f"{run_dir}: not a folder")
    if os.path.exists(os.path.join(run_dir, "comparison.csv")):
        if not os.path.isdir(os.path.join(run_dir, "runs")):
            raise ViewError(f"{run_dir}: comparison.csv without its runs/ folder")
        return "compare"
    if os.path.exists(os.path.join(run_dir, "static.csv")):
        return "static"
    ts = os.path.join(run_dir, "timeseries.csv")
    if os.path.exists(ts):
        lines = _lines(ts)
        header = lines[0][1].strip().split(",") if lines else []
        return "tracking" if "tip_x_d" in header else "closed_loop" if "theta1_d" in header else "response"
    raise ViewError(f"{run_dir}: no run here (expected timeseries.csv, static.csv or comparison.csv)")


# --------------------------------------------------------------------------------------
# the library's frames at the nodes, and their encoding
# --------------------------------------------------------------------------------------

def _quaternions(R):
    """Unit quaternions (x, y, z, w), w >= 0, of rotation matrices R (..., 3, 3)."""
    R = np.asarray(R, dtype=float)
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    q = np.empty(R.shape[:-2] + (4,))
    q[..., 3] = np.sqrt(np.maximum(0.0, 1 + m00 + m11 + m22)) / 2
    q[..., 0] = np.copysign(np.sqrt(np.maximum(0.0, 1 + m00 - m11 - m22)) / 2, R[..., 2, 1] - R[..., 1, 2])
    q[..., 1] = np.copysign(np.sqrt(np.maximum(0.0, 1 - m00 + m11 - m22)) / 2, R[..., 0, 2] - R[..., 2, 0])
    q[..., 2] = np.copysign(np.sqrt(np.maximum(0.0, 1 - m00 - m11 + m22)) / 2, R[..., 1, 0] - R[..., 0, 1])
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def node_frames(robot, geometry, Q):
    """Positions (F, nodes, 3) [m] and rotations (F, nodes, 3, 3) at the nodes of
    geometry.json for the states Q (F, nq) [rad], in the model's own coordinates: the
    library's backbone frames (the plant's, for any model)."""
    nodes = geometry["nodes"]
    Q = np.asarray(Q, dtype=float)
    P = np.empty((len(Q), len(nodes), 3))
    R = np.empty((len(Q), len(nodes), 3, 3))
    by_module = {}
    for i, n in enumerate(nodes):
        by_module.setdefault(int(n["module"]) - 1, []).append(i)
    plant = None if robot.model.type == _cdcr.ModelType.cc else _cdcr.make_plant(robot)
    for k, idx in by_module.items():
        s = [float(nodes[i]["s"]) for i in idx]
        for f, q in enumerate(Q):
            pos, rot = _cdcr.backbone_points(robot, q, k, s) if plant is None else plant.backbone_points(q, k, s)
            P[f, idx], R[f, idx] = pos, rot
    return P, R


def _b64(data):
    return base64.b64encode(zlib.compress(data, 6)).decode("ascii")


def encode_f64(v):
    return _b64(np.ascontiguousarray(v, dtype="<f8").tobytes())


def encode_frames(P, R):
    """{"unit", "positions", "quaternions", "count", "nodes"}: positions as int32 multiples
    of unit = 2^-e m, quaternions as int16 / 32767, each zlib-compressed and base64."""
    span = float(np.max(np.abs(P))) if P.size else 1.0
    e = int(math.floor(math.log2((2**30) / max(span, 1e-9))))
    unit = 2.0 ** -e
    ints = np.rint(P / unit).astype("<i4")
    quats = np.rint(_quaternions(R) * 32767).astype("<i2")
    return {"count": int(P.shape[0]), "nodes": int(P.shape[1]), "unit": unit, "exponent": e,
            "positions": _b64(ints.tobytes()), "quaternions": _b64(quats.tobytes())}


def _frame_budget(geometry, max_frames):
    """max_frames, lowered so that frames x nodes stays within MAX_NODE_FRAMES."""
    return max(2, min(max_frames, MAX_NODE_FRAMES // len(geometry["nodes"])))


def frame_samples(n, max_frames):
    """The sample indices that get a 3D frame: all when n <= max_frames, else every m-th
    (m the smallest stride that fits) and always the last."""
    if n <= max_frames:
        return np.arange(n)
    m = -(-(n - 1) // (max_frames - 1))
    idx = np.arange(0, n, m)
    return idx if idx[-1] == n - 1 else np.append(idx, n - 1)


# --------------------------------------------------------------------------------------
# one run -> the page's data
# --------------------------------------------------------------------------------------

def _plots_time(cols, nq, cables, tip_error_label, tip_error_series):
    plots = [{"title": "Bending angles", "unit": "rad", "scale": 1.0,
              "series": [{"label": f"θ{k}", "column": f"theta{k}"} for k in range(1, nq + 1)]
              + [{"label": f"θ{k} set-point", "column": f"theta{k}_d", "dashed": True, "color": k - 1}
                 for k in range(1, nq + 1) if f"theta{k}_d" in cols]},
             {"title": "Cable tensions", "unit": "N", "scale": 1.0,
              "series": [{"label": f"F{c}", "column": f"F{c}"} for c in cables if f"F{c}" in cols]},
             {"title": tip_error_label, "unit": "mm", "scale": 1e3,
              "series": [{"label": tip_error_series, "column": "tip_error"}]}]
    return plots


def _time_run(run_dir, label, group, max_frames):
    geometry, robot = read_geometry(os.path.join(run_dir, "geometry.json"))
    state = geometry["state"]
    cols = _read_table(os.path.join(run_dir, "timeseries.csv"), required=["t", *state, *[f"theta{k}" for k in range(1, robot.nq + 1)], "tip_x", "tip_y", "tip_z"])
    t = cols["t"]
    if len(t) > 1 and not np.all(np.diff(t) > 0):
        raise ViewError(f"{run_dir}/timeseries.csv: column t is not increasing")
    nq = robot.nq
    Q = np.column_stack([cols[c] for c in state])
    tip = np.column_stack([cols["tip_x"], cols["tip_y"], cols["tip_z"]])
    err_series = "tip error"
    if "tip_error" in cols:
        err_label = "Tip error (distance to the reference)"
    elif all(f"theta{k}_d" in cols for k in range(1, nq + 1)):
        # The tip at the set-point angles, by the library's kinematics.
        Qd = np.column_stack([cols[f"theta{k}_d"] for k in range(1, nq + 1)])
        tip_d = np.array([_cdcr.tip_pose(robot, q)[0] for q in Qd])
        cols["tip_error"] = np.linalg.norm(tip - tip_d, axis=1)
        err_label = "Tip error (distance to the tip at the set-point angles)"
    else:
        cols["tip_error"] = np.linalg.norm(tip - tip[0], axis=1)
        err_label, err_series = "Tip displacement from t = 0", "|tip - tip(0)|"
    cables = [c["name"] for c in geometry["cables"]]
    keep = ["t", "tip_x", "tip_y", "tip_z", "tip_error", *[f"theta{k}" for k in range(1, nq + 1)]]
    keep += [f"theta{k}_d" for k in range(1, nq + 1) if f"theta{k}_d" in cols]
    keep += [f"F{c}" for c in cables if f"F{c}" in cols]
    keep += [c for c in ("tip_x_d", "tip_y_d", "tip_z_d") if c in cols]
    idx = frame_samples(len(t), _frame_budget(geometry, max_frames))
    P, R = node_frames(robot, geometry, Q[idx])
    run = {"label": label, "group": group, "x": "t", "x_label": "t", "x_unit": "s",
           "columns": {c: encode_f64(cols[c]) for c in dict.fromkeys(keep)}, "samples": int(len(t)),
           "frame_samples": encode_f64(idx.astype(float)), "frames": encode_frames(P, R),
           "tensions": {c: f"F{c}" for c in cables if f"F{c}" in cols},
           "plots": _plots_time(cols, nq, cables, err_label, err_series), "geometry": geometry,
           "robot_name": robot.name}
    if "tip_x_d" in cols:
        run["desired_path"] = ["tip_x_d", "tip_y_d", "tip_z_d"]
    ws = os.path.join(run_dir, "workspace.csv")
    if os.path.isfile(ws):
        w = _read_table(ws, required=["tip_x", "tip_y", "tip_z"])
        run["workspace"] = encode_f64(np.column_stack([w["tip_x"], w["tip_y"], w["tip_z"]]).ravel())
    return run


def _static_run(run_dir, max_frames):
    geometry, robot = read_geometry(os.path.join(run_dir, "geometry.json"))
    state = geometry["state"]
    angles = [f"theta{k}" for k in range(1, robot.nq + 1)]
    cols = _read_table(os.path.join(run_dir, "static.csv"), required=["tension", *angles, *state, "tip_x", "tip_y", "tip_z"])
    F = cols["tension"]
    swept = geometry.get("swept_cables", [])
    for c in geometry["cables"]:
        cols[f"F{c['name']}"] = F if c["name"] in swept else np.zeros_like(F)
    Q = np.column_stack([cols[c] for c in state])
    idx = frame_samples(len(F), _frame_budget(geometry, max_frames))
    P, R = node_frames(robot, geometry, Q[idx])
    cables = [c["name"] for c in geometry["cables"]]
    keep = ["tension", "tip_x", "tip_y", "tip_z", *angles, *[f"F{c}" for c in cables]]
    plots = [{"title": "Bending angles at equilibrium", "unit": "rad", "scale": 1.0,
              "series": [{"label": f"θ{k}", "column": c} for k, c in enumerate(angles, 1)]},
             {"title": "Tip position", "unit": "mm", "scale": 1e3,
              "series": [{"label": f"tip {a}", "column": f"tip_{a}"} for a in "xyz"]}]
    return {"label": os.path.basename(os.path.normpath(run_dir)), "group": "", "x": "tension",
            "x_label": "F", "x_unit": "N", "columns": {c: encode_f64(cols[c]) for c in keep},
            "samples": int(len(F)), "frame_samples": encode_f64(idx.astype(float)), "frames": encode_frames(P, R),
            "tensions": {c: f"F{c}" for c in cables}, "plots": plots, "geometry": geometry,
            "robot_name": robot.name, "swept_cables": swept}


def _compare_runs(run_dir, max_frames):
    path = os.path.join(run_dir, "comparison.csv")
    lines = [(n, [c.strip() for c in l.split(",")]) for n, l in _lines(path)]
    if len(lines) < 2:
        raise ViewError(f"{path}: no rows")
    header = lines[0][1]
    if "controller" not in header or "scenario" not in header:
        raise ViewError(f"{path}: needs columns controller and scenario")
    ci, si = header.index("controller"), header.index("scenario")
    pairs = []
    for n, row in lines[1:]:
        if len(row) != len(header):
            raise ViewError(f"{path}:{n}: expected {len(header)} values (as in the header), got {len(row)}")
        for name in (row[ci], row[si]):  # folder names under runs/: never a way out of it
            if name in ("", ".", "..") or "/" in name or "\\" in name or "\0" in name:
                raise ViewError(f"{path}:{n}: '{name}' is not a run's folder name")
        pairs.append((row[ci], row[si]))
    counts = []
    for c, s in pairs:
        ts = os.path.join(run_dir, "runs", c, s, "timeseries.csv")
        counts.append(len(_lines(ts)) - 1)
    # The frame budget is shared by all runs of the file, in proportion to their samples.
    total = sum(counts)
    budgets = [n if total <= max_frames else max(2, max_frames * n // total) for n in counts]
    return [_time_run(os.path.join(run_dir, "runs", c, s), c, s, b) for (c, s), b in zip(pairs, budgets)]


def page_data(run_dir, max_frames=DEFAULT_MAX_FRAMES):
    """Everything the page shows, as a JSON-able dict (runs with their layouts, encoded
    columns and frames)."""
    if not isinstance(max_frames, int) or isinstance(max_frames, bool) or not 2 <= max_frames <= MAX_FRAMES_LIMIT:
        raise ViewError(f"--max-frames: need a whole number in 2..{MAX_FRAMES_LIMIT}, got {max_frames}")
    kind = detect(run_dir)
    if kind == "compare":
        runs = _compare_runs(run_dir, max_frames)
    elif kind == "static":
        runs = [_static_run(run_dir, max_frames)]
    else:
        runs = [_time_run(run_dir, os.path.basename(os.path.normpath(run_dir)), "", max_frames)]
    summary = os.path.join(run_dir, "summary.json")
    status = None
    if kind in ("response", "closed_loop", "tracking") and os.path.exists(summary):
        s = _read_json(summary)
        status = s.get("status") if isinstance(s, dict) else None
        if not isinstance(status, (str, type(None))):
            raise ViewError(f"{summary}: status: expected a text, got {json.dumps(status)[:60]}")
    # One copy of each distinct layout; runs refer to it by index.
    geometries = []
    for r in runs:
        g = r.pop("geometry")
        if g not in geometries:
            geometries.append(g)
        r["geometry"] = geometries.index(g)
    return {"kind": kind, "title": os.path.basename(os.path.abspath(run_dir)), "status": status,
            "geometries": geometries, "runs": runs}


# --------------------------------------------------------------------------------------
# the HTML file
# --------------------------------------------------------------------------------------

PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="cdcr view">
{source}<title>{title} - cdcr view</title>
</head>
<body>
<div id="cdcr-viewer"></div>
<script type="application/json" id="cdcr-data">{data}</script>
<script>{script}</script>
</body>
</html>
"""


def source_meta(run_dir):
    """The page's record of the run folder it shows: <meta name="cdcr-source"> (its absolute
    path) and, from its provenance.json, <meta name="cdcr-provenance"> (command, cdcr's
    version and revision). Empty without a run folder."""
    if run_dir is None:
        return ""
    out = f'<meta name="cdcr-source" content="{html.escape(os.path.abspath(run_dir))}">\n'
    prov = os.path.join(run_dir, "provenance.json")
    if os.path.isfile(prov):
        try:
            p = _read_json(prov)
            made = f"cdcr {p['command']}, cdcr {p['cdcr']['version']} ({p['cdcr']['revision']})"
        except (ViewError, KeyError, TypeError):
            made = None
        if made:
            out += f'<meta name="cdcr-provenance" content="{html.escape(made)}">\n'
    return out


def render_html(data, run_dir=None):
    """The page: the data as JSON and the bundled script, both inline; ``run_dir``, the
    folder it shows, is recorded in the head (source_meta)."""
    if not os.path.isfile(BUNDLE):
        raise RuntimeError(f"{BUNDLE}: the viewer's script is not built (scripts/install-deps.sh installs its npm "
                           "packages into viewer/; then rebuild)")
    with open(BUNDLE) as f:
        script = f.read()
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    # Inside <script>, "</" would end the element early.
    text = text.replace("</", "<\\/")
    script = script.replace("</script", "<\\/script")
    return PAGE.format(title=html.escape(data["title"]), data=text, script=script, source=source_meta(run_dir))


def _write_atomically(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def check_out(out):
    """The page's file name must be usable before any work: not empty, not a folder, a
    device or another special file (only a regular file is replaced), in an existing folder
    or one that can be made. Raises ViewError."""
    if not out:
        raise ViewError("--out: an empty file name")
    if out.endswith(os.sep) or os.path.isdir(out):
        raise ViewError(f"--out {out}: a folder, not a file name")
    if os.path.lexists(out) and not stat.S_ISREG(os.lstat(out).st_mode):
        raise ViewError(f"--out {out}: exists and is not a regular file (only a regular file is replaced)")
    folder = os.path.dirname(os.path.abspath(out))
    probe = folder
    while not os.path.lexists(probe):  # the nearest existing ancestor must be a folder we can write in
        probe = os.path.dirname(probe)
    try:
        if not os.path.isdir(probe):
            raise NotADirectoryError(f"{probe} is not a folder")
        os.rmdir(tempfile.mkdtemp(prefix=".cdcr-view-probe.", dir=probe))  # permissions, read-only or pseudo file systems
    except OSError as e:
        raise ViewError(f"--out {out}: cannot create a file in {folder} ({e.strerror or e})") from None


def view(run_dir, out=None, max_frames=DEFAULT_MAX_FRAMES):
    """Writes the viewer of ``run_dir`` to ``out`` (default RUN_DIR/view.html) and returns
    its path. Raises ViewError (a ValueError) for a missing or malformed run folder or an
    unusable ``out``, before anything is written."""
    run_dir = os.fspath(run_dir)
    if not run_dir:
        raise ViewError("run_dir: an empty folder name")
    out = os.fspath(out) if out is not None else os.path.join(run_dir, "view.html")
    check_out(out)
    page = render_html(page_data(run_dir, max_frames), run_dir)
    _write_atomically(out, page)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m cdcr.viewer", description="An interactive 3D view of a run folder (one HTML file)")
    p.add_argument("run_dir")
    p.add_argument("--out", help="the HTML file (default RUN_DIR/view.html)")
    p.add_argument("--max-frames", default=str(DEFAULT_MAX_FRAMES),
                   help=f"most 3D frames in the file (default {DEFAULT_MAX_FRAMES})")
    a = p.parse_args(argv)
    try:
        if not re.fullmatch(r"[0-9]{1,12}", a.max_frames):
            raise ViewError(f"--max-frames: need a whole number in 2..{MAX_FRAMES_LIMIT}, got '{a.max_frames}'")
        max_frames = int(a.max_frames)
        path = view(a.run_dir, a.out, max_frames)
    except ViewError as e:
        print(f"cdcr: view: {e}", file=sys.stderr)
        return 2
    except (RuntimeError, OSError) as e:
        print(f"cdcr: view: {e}", file=sys.stderr)
        return 1
    size = os.path.getsize(path)
    print(f"view: {path} ({size / 1e6:.2f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
