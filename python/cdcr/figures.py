"""All figures of a folder of runs (e.g. out/paper) in one folder, with an index page.

    python3 -m cdcr.figures out/paper [--out out/paper/figures] [--format png,pdf]
    cdcr plot --index out/paper
    cdcr.figures.write_index("out/paper")

Every immediate sub-folder that ``cdcr.plot.detect_kinds`` recognises becomes a section of
``index.md``: each figure as an image with one line saying what it shows, and, for the
first open-loop response (or the one named by ``animate``), a GIF of the robot moving. A
run's ``viewer.html`` in its figures folder (``cdcr view``, written by scripts/demo.sh) is
linked from its section.
"""
import argparse
import os
import re
import sys

import matplotlib.pyplot as plt

from . import plot


def _paper_order(name):
    """fig5_* < fig7c_* < fig13_* < ... < other names (alphabetical)."""
    m = re.match(r"fig(\d+)([a-z]?)", name)
    return (0, int(m.group(1)), m.group(2), name) if m else (1, 0, "", name)


def run_folders(root):
    """Sub-folders of root holding a plottable run, in the paper's figure order (fig5 before
    fig13), then the others by name; the figures folder and hidden folders are skipped;
    root itself first if it is a run."""
    found = [root] if plot.detect_kinds(root) else []
    for name in sorted(os.listdir(root), key=_paper_order):
        p = os.path.join(root, name)
        if os.path.isdir(p) and not name.startswith(".") and name != "figures" and plot.detect_kinds(p):
            found.append(p)
    return found


def write_index(root, out=None, formats=("png", "pdf"), animate="auto", robot=None, frames=40):
    """Writes every run's figures to ``out`` (default ROOT/figures/<run>/) and
    ``out/index.md``. ``animate``: a run folder name to animate, "auto" (the first open-loop
    response) or None. Returns the index path."""
    out = out or os.path.join(root, "figures")
    os.makedirs(out, exist_ok=True)
    lines = [f"# Figures of `{root}`", "",
             "Written by `python3 -m cdcr.figures` (`cdcr plot --index`) from the runs' files; "
             "every curve is read from the run's CSV. Units as on the axes (positions and lengths in mm).", ""]
    animated = None
    for run in run_folders(root):
        name = os.path.basename(os.path.normpath(run)) if run != root else "."
        kinds = plot.detect_kinds(run)
        figs = plot.plot_run(run, os.path.join(out, name), formats, robot=robot, close=True)
        lines += [f"## {name}", "", f"`{run}` ({', '.join(kinds)})", ""]
        for f in figs:
            png = next((p for p in f["files"] if p.endswith(".png")), f["files"][0])
            rel = os.path.relpath(png, out)
            others = [os.path.relpath(p, out) for p in f["files"] if p != png]
            extra = " (" + ", ".join(f"[{os.path.splitext(o)[1][1:]}]({o})" for o in others) + ")" if others else ""
            lines += [f"![{f['name']}]({rel})", "", f"**{f['name']}**: {f['caption']}{extra}", ""]
        viewer = os.path.join(out, name, "viewer.html")
        if os.path.isfile(viewer):  # written by `cdcr view` (scripts/demo.sh)
            lines += [f"[**viewer.html**]({os.path.relpath(viewer, out)}): the run in 3D, interactive (orbit, play, time "
                      "slider, linked plots); one self-contained file that opens offline in a browser", ""]
        want = (animate == name) or (animate == "auto" and animated is None and "response" in kinds)
        if want:
            r = plot._robot_for(run, robot)
            if r is not None:
                from . import robot3d

                gif = os.path.join(out, name, "robot.gif")
                robot3d.animate_run(r, plot.read_csv(os.path.join(run, "timeseries.csv")), gif, frames=frames)
                lines += [f"![animation]({os.path.relpath(gif, out)})", "",
                          f"**robot.gif**: the robot (backbones, sheets, cables) during the run, {frames} frames", ""]
                animated = name
        plt.close("all")
    path = os.path.join(out, "index.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m cdcr.figures", description="All figures of a folder of runs and an index.md")
    p.add_argument("root")
    p.add_argument("--out", help="default ROOT/figures")
    p.add_argument("--format", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    p.add_argument("--robot", help="robot file for the 3D drawings (default: the run's inputs/robot.yaml, "
                                   "else the preset named in summary.json)")
    p.add_argument("--animate", default="auto", help="run folder to animate (GIF), 'auto' or 'none'")
    a = p.parse_args(argv)
    try:
        path = write_index(a.root, a.out, plot.parse_formats(a.format), None if a.animate == "none" else a.animate,
                           robot=a.robot)
    except ValueError as e:
        print(f"cdcr: figures: {e}", file=sys.stderr)
        return 2
    print(f"figures: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
