"""The robot drawn in 3D at a state: the backbone of every module (the library's
backbonePose), the cross-shaped sheets along it and the cables; and animations of runs.

    fig = cdcr.robot3d.fig_robot(cdcr.preset(), [0.5, -0.3])
    cdcr.robot3d.animate_run(robot, cdcr.plot.read_csv("run/timeseries.csv"), "run.gif")

Geometry (docs/conventions.md, "Signs: gravity, cables, generalized forces"): cable (k, 1) runs at +d_k/2 along Rz(phi_k) x of the backbone frame
through modules 1..k, cable (k, 2) at -d_k/2; the sheets are crosses whose arms (length
d_k/2 plus a margin) lie along Rz(phi_k) x and Rz(phi_k) y of the frame at their arc length.
The number of sheets per module is a drawing choice (the paper's robot has 15). All
coordinates in the figures are in mm.
"""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

from . import _cdcr  # noqa: E402

MM = 1e3
BACKBONE_SAMPLES = 31


def _rz(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def robot_geometry(robot, q, sheets=15, samples=BACKBONE_SAMPLES):
    """The drawing's polylines [m]: dict with
    ``backbones``: list per module of (samples, 3) points;
    ``sheets``: list of (2, 2, 3) arrays (two arms, two end points each);
    ``cables``: dict name "k_j" -> (points, 3) polyline through modules 1..k."""
    q = np.asarray(q, dtype=float)
    n = robot.nq
    mods = robot.modules
    backbones, frames = [], []
    for k in range(n):
        s = np.linspace(0.0, mods[k].length, samples)
        pos, rot = _cdcr.backbone_points(robot, q, k, s)
        backbones.append(pos)
        frames.append((pos, rot))
    sheet_arms = []
    for k in range(n):
        s = np.linspace(0.0, mods[k].length, sheets + 1)[1:]
        pos, rot = _cdcr.backbone_points(robot, q, k, s)
        rz = _rz(mods[k].plane_angle)
        half = 0.6 * mods[k].cable_distance
        for p, R in zip(pos, rot):
            ex, ey = R @ rz[:, 0], R @ rz[:, 1]
            sheet_arms.append(np.array([[p - half * ex, p + half * ex], [p - half * ey, p + half * ey]]))
    cables = {}
    for k in range(n):
        rz = _rz(mods[k].plane_angle)
        for j, sign in ((1, 1.0), (2, -1.0)):
            off = sign * 0.5 * mods[k].cable_distance * rz[:, 0]
            pts = [pos + np.einsum("nab,b->na", rot, off) for pos, rot in frames[: k + 1]]
            cables[f"{k + 1}_{j}"] = np.vstack(pts)
    return {"backbones": backbones, "sheets": sheet_arms, "cables": cables}


def draw_robot(ax, robot, q, sheets=15, alpha=1.0, cables=True):
    """Draws the robot at state q into a 3D axes [mm]; returns the geometry drawn."""
    g = robot_geometry(robot, q, sheets)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, b in enumerate(g["backbones"]):
        ax.plot(b[:, 0] * MM, b[:, 1] * MM, b[:, 2] * MM, color=colors[k % len(colors)], linewidth=2.5, alpha=alpha,
                label=f"module {k + 1}" if alpha == 1.0 else None)
    # all sheets as one collection (one artist instead of two lines per sheet: fast to draw)
    segments = [arm * MM for arm_pair in g["sheets"] for arm in arm_pair]
    ax.add_collection3d(Line3DCollection(segments, colors="0.45", linewidths=1.0, alpha=alpha))
    if cables:
        for name, c in g["cables"].items():
            ax.plot(c[:, 0] * MM, c[:, 1] * MM, c[:, 2] * MM, color="tab:red" if name.endswith("_1") else "tab:purple",
                    linewidth=0.8, alpha=0.8 * alpha)
    return g


def _square_axes(ax, robot):
    reach = sum(m.length for m in robot.modules) * MM
    ax.set_xlim(-0.6 * reach, 0.6 * reach)
    ax.set_ylim(-0.6 * reach, 0.6 * reach)
    ax.set_zlim(0, 1.05 * reach)
    try:
        ax.set_box_aspect((1.2, 1.2, 1.05))
    except AttributeError:
        pass
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")


def fig_robot(robot, q, sheets=15, title=None):
    """A figure of the robot at state q (bending angles [rad])."""
    fig = plt.figure(figsize=(5.6, 5.6))
    ax = fig.add_subplot(projection="3d")
    draw_robot(ax, robot, q, sheets)
    _square_axes(ax, robot)
    ax.set_title(title or "θ = (" + ", ".join(f"{v:.3g}" for v in np.asarray(q, float)) + ") rad")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def _state_at(ts, i, n):
    return np.array([ts[f"theta{k}"][i] for k in range(1, n + 1)])


def snapshot_indices(ts, count=4):
    """Sample indices of the snapshots: the start, the sample of largest bending, the end and
    evenly spaced ones in between."""
    n = len(ts["t"])
    k = 1
    amp = np.zeros(n)
    while f"theta{k}" in ts:
        amp += np.abs(ts[f"theta{k}"])
        k += 1
    idx = set(np.linspace(0, n - 1, max(2, count - 1)).astype(int).tolist())
    idx.add(int(np.argmax(amp)))
    return sorted(idx)


def fig_run_snapshots(robot, ts, count=4, title=None):
    """The robot at a few instants of a run (timeseries columns), faded by time, and the
    path of its tip."""
    fig = plt.figure(figsize=(5.6, 5.6))
    ax = fig.add_subplot(projection="3d")
    idx = snapshot_indices(ts, count)
    for m, i in enumerate(idx):
        draw_robot(ax, robot, _state_at(ts, i, robot.nq), sheets=15, alpha=1.0 if m == len(idx) - 1 else 0.35)
    if "tip_x" in ts:
        ax.plot(ts["tip_x"] * MM, ts["tip_y"] * MM, ts["tip_z"] * MM, "k:", linewidth=0.8, label="tip path")
    _square_axes(ax, robot)
    ax.set_title(title or "the robot during the run")
    ax.text2D(0.02, 0.02, "t = " + ", ".join(f"{ts['t'][i]:.3g}" for i in idx) + " s", transform=ax.transAxes,
              fontsize="small")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def animate_run(robot, ts, path, frames=60, fps=15, sheets=15):
    """Writes a GIF of the run (matplotlib's PillowWriter; Pillow from Debian) with
    ``frames`` evenly spaced samples. Returns the sample indices shown."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    n = len(ts["t"])
    idx = np.unique(np.linspace(0, n - 1, min(frames, n)).astype(int))
    fig = plt.figure(figsize=(4.8, 4.8))
    ax = fig.add_subplot(projection="3d")

    def update(f):
        ax.cla()
        i = idx[f]
        draw_robot(ax, robot, _state_at(ts, i, robot.nq), sheets)
        _square_axes(ax, robot)
        ax.set_title(f"t = {ts['t'][i]:.3f} s")
        return []

    anim = FuncAnimation(fig, update, frames=len(idx), blit=False)
    anim.save(path, writer=PillowWriter(fps=fps), dpi=70)
    plt.close(fig)
    return idx
