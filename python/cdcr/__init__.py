"""cdcr: cable-driven continuum robots from Python (SI units throughout).

The compiled extension ``cdcr._cdcr`` binds the C++ library thinly (no physics here);
this package re-exports it and adds result objects, figures (``cdcr.plot``), 3D drawings
(``cdcr.robot3d``), the figures index (``cdcr.figures``), the 3D viewer (``cdcr.view``) and
campaigns on a Dask cluster (``cdcr.campaign``, imported on its own).

    import cdcr, numpy as np
    robot = cdcr.preset("dcm-cdcr")                  # or cdcr.load_robot("robot.yaml")
    M, c, K = cdcr.compute_all(robot, [0.3, -0.2], [1.0, 0.5])
    qdd = cdcr.forward_dynamics(robot, [0.3, -0.2], [1.0, 0.5], tensions=[2, 0, 0, 0])
    run = cdcr.simulate("examples/paper/fig7a_step_cable11.yaml")
    run["theta1"], run.summary["status"]

Arrays of many states are batch-first, one state per row as in numpy, PyTorch and JAX:
``forward_dynamics_batch(robot, q, qd)`` with q, qd of shape (S, N) returns qdd (S, N).
Python counts modules and cables from 0 (``robot.modules[0]`` is module 1 of the files);
``robot.module(1)`` and ``robot.cable_index("1_1")`` take the files' 1-based names. Errors in a robot or scenario raise ``cdcr.InvalidParameter``
(a ``ValueError``) with the library's message, which names the field and the value.
See docs/python.md.
"""
import json as _json
import os as _os

from . import _cdcr
from ._cdcr import *  # noqa: F401,F403  (the bound library: Robot, preset, forward_dynamics, ...)
from ._cdcr import InvalidParameter, ScenarioFile, Scenario, ClosedLoopScenario
from ._cdcr import __version__  # the project's version (CMakeLists.txt), as `cdcr --version`

__all__ = [n for n in dir(_cdcr) if not n.startswith("_")] + ["Run", "load_run", "simulate", "simulate_closed_loop", "compare", "view"]


class Run:
    """One simulated run: ``columns`` (dict name -> 1-D array, the columns of the CLI's
    timeseries.csv in the same order and units), ``summary`` (the dict of its summary.json)
    and ``provenance`` (a dict: for a run folder (:func:`load_run`) its provenance.json, keys
    in docs/cli.md "Provenance"; for a run made here, cdcr's version and revision, the
    scenario and its overrides).

    ``run[name]`` is ``run.columns[name]``; ``run.status`` is "ok" or "diverged".
    """

    def __init__(self, columns, summary_json, provenance=None):
        self.columns = columns
        self.summary = _json.loads(summary_json)
        self.provenance = provenance if provenance is not None else _here()

    @property
    def status(self):
        return self.summary["status"]

    @property
    def names(self):
        return list(self.columns)

    def __getitem__(self, name):
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns

    def __repr__(self):
        n = len(next(iter(self.columns.values()))) if self.columns else 0
        return f"Run({self.summary.get('scenario', '')!r}, {self.status}, {n} samples, columns={self.names})"


def _here(**what):
    """The provenance of a run made in this process: cdcr's version and build, "command"
    (the function: simulate, compare, track) and what it ran."""
    b = _cdcr.build_info()
    out = {"cdcr": {"version": b["version"], "revision": b["revision"], "dirty": b["dirty"]}, "command": "simulate",
           "build": {"compiler": b["compiler"], "build_type": b["build_type"]}}
    out.update(what)
    return out


def load_run(run_dir):
    """A run folder of ``cdcr simulate`` or ``cdcr track`` (or one run of a comparison,
    RUN_DIR/runs/<label>/<scenario>) as a :class:`Run`: timeseries.csv, summary.json and
    provenance.json (that of the enclosing comparison for its runs; None when the folder was
    written by a cdcr without provenance), and ``robot``: the robot the run used
    (RUN_DIR/inputs/robot.yaml, None when the folder has none)."""
    run_dir = _os.fspath(run_dir)
    with open(_os.path.join(run_dir, "timeseries.csv")) as f:
        columns = _csv_columns(f.read())
    with open(_os.path.join(run_dir, "summary.json")) as f:
        summary = f.read()
    provenance = None
    for d in (run_dir, _os.path.join(run_dir, "..", "..")):
        p = _os.path.join(d, "provenance.json")
        if _os.path.isfile(p):
            with open(p) as f:
                provenance = _json.load(f)
            break
    run = Run(columns, summary)
    run.provenance = provenance
    used = _os.path.join(run_dir, "inputs", "robot.yaml")
    run.robot = _cdcr.load_robot(used) if _os.path.isfile(used) else None
    return run


def simulate(scenario, overrides=()):
    """Simulates a scenario like ``cdcr simulate`` and returns a :class:`Run`.

    ``scenario``: a scenario file path (open- or closed-loop; ``overrides`` are ``--set``
    assignments such as ``"integrator.rtol=1e-8"``), a :class:`ScenarioFile`, a
    :class:`Scenario` (open loop) or a :class:`ClosedLoopScenario`. Releases the GIL while
    integrating.
    """
    what = {}
    if isinstance(scenario, (str, _os.PathLike)):
        what = {"scenario": _os.path.abspath(_os.fspath(scenario)), "overrides": list(overrides)}
        scenario = _cdcr.load_scenario(_os.fspath(scenario), list(overrides))
    elif overrides:
        raise ValueError("overrides: only with a scenario file path")
    if isinstance(scenario, ScenarioFile):
        scenario = scenario.closed_loop if scenario.is_closed_loop else scenario.plant
    if isinstance(scenario, ClosedLoopScenario):
        return Run(*_cdcr._simulate_closed_loop(scenario), provenance=_here(**what))
    if isinstance(scenario, Scenario):
        return Run(*_cdcr._simulate(scenario), provenance=_here(**what))
    raise TypeError(f"simulate: expected a path, ScenarioFile, Scenario or ClosedLoopScenario, got {type(scenario).__name__}")


def simulate_closed_loop(scenario):
    """Simulates a :class:`ClosedLoopScenario` (see :func:`simulate`)."""
    return Run(*_cdcr._simulate_closed_loop(scenario))


def compare(path):
    """Runs a comparison study like ``cdcr compare`` (every controller on every closed-loop
    scenario). Returns a dict: ``name``, ``rows`` (a list of dicts with ``controller``,
    ``scenario``, ``status``, ``metrics`` (a :class:`ControlMetrics`), ``wall_time`` [s] and
    ``run`` (a :class:`Run`: the columns and summary the CLI writes under runs/)), and ``csv``
    and ``markdown``, the texts of comparison.csv and comparison.md. Releases the GIL."""
    d = _cdcr._compare(_os.fspath(path))
    what = {"command": "compare", "comparison": _os.path.abspath(_os.fspath(path))}
    for row in d["rows"]:
        row["run"] = Run(row.pop("columns"), row.pop("summary_json"),
                         provenance=_here(**what, controller=row["controller"], scenario=row["scenario"]))
    return d


def _csv_columns(text):
    import numpy as _np
    lines = [l for l in text.splitlines() if l]
    if not lines:
        return {}
    names = lines[0].split(",")
    rows = [[float(c) for c in l.split(",")] for l in lines[1:]]
    data = _np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {n: data[:, j] for j, n in enumerate(names)}


def tune(path, overrides=()):
    """Runs a tuning file (docs/tuning-file.md) like ``cdcr tune``, without writing files.
    Returns a dict: ``best`` (best.json parsed: ``params`` by name, ``cost``, ``gains``,
    per-scenario metrics), ``history`` (history.csv as name -> array: generation,
    evaluations, best_cost, mean_cost, wall_time_s), ``pareto`` (pareto.csv likewise, NSGA-II;
    else empty) and ``wall_time`` [s]. ``overrides`` are ``key.path=value`` strings (as --set).
    Releases the GIL while the swarm runs."""
    from . import _tuning  # pagmo2 and TBB: loaded only when tuning
    d = _tuning._tune(_os.fspath(path), list(overrides))
    return {"best": _json.loads(d["best_json"]), "history": _csv_columns(d["history_csv"]),
            "pareto": _csv_columns(d["pareto_csv"]), "wall_time": d["wall_time"]}


def tune_islands(file, out, client=None, workers=None, overrides=(), log=None, argv=None):
    """Runs a tuning file with every island a task on a Dask cluster and writes the folder
    ``out`` as ``cdcr tune FILE --out OUT`` does (best.json byte for byte); see
    :func:`cdcr.islands.tune_islands` and docs/tuning-file.md, "Islands on a Dask cluster".
    client: a ``distributed.Client`` (None: a local cluster of ``workers`` processes)."""
    from .islands import tune_islands as _tune_islands
    return _tune_islands(file, out, client=client, workers=workers, overrides=overrides, log=log, argv=argv)


def evaluate_candidate(path, values, overrides=()):
    """The cost of one candidate of a tuning file: ``values`` in the order of its
    ``parameters``. Returns ``cost``, ``parameters`` and per-scenario ``scenarios`` (status,
    cost, ITAE, IAE, ISE, ITSE, control_effort, peak_tension). Releases the GIL."""
    from . import _tuning
    return _tuning._evaluate_candidate(_os.fspath(path), [float(v) for v in values], list(overrides))


def track(path, overrides=()):
    """Runs a tracking file (docs/scenario-file.md, "Tracking files") like ``cdcr track``.
    Returns a :class:`Run`: the columns of timeseries.csv (theta<k>_d, theta<k>, tip_x_d...,
    tip_x..., F<k>_<j>, L<k>_<j>, tip_error, ...) and the parsed summary.json. Releases the GIL."""
    what = {"command": "track", "tracking_file": _os.path.abspath(_os.fspath(path)), "overrides": list(overrides)}
    return Run(*_cdcr._track(_os.fspath(path), list(overrides)), provenance=_here(**what))


def view(run_dir, out=None, max_frames=12000):
    """Writes the interactive 3D viewer of a run folder (simulate, closed loop, compare,
    track, static sweep) as one self-contained HTML file, like ``cdcr view``; returns its
    path (default RUN_DIR/view.html). A missing or malformed folder raises
    ``cdcr.viewer.ViewError`` (a ValueError) before anything is written. See docs/viewer.md."""
    from . import viewer as _viewer
    return _viewer.view(run_dir, out, max_frames)
