#!/usr/bin/python3
"""How robust are the paper's controllers to an imperfect model? Monte-Carlo campaigns on Fig. 15c.

    study_robustness.py CDCR OUT [--n N] [--threads T] [--tuned-opid DIR] [--tuned-fopid DIR]

For every controller (Table 2's PID, OPID and FOPID, and the PSO-tuned OPID and FOPID of the
`cdcr tune` folders given), continuous and sampled at 0.1 ms, runs `cdcr campaign` with the
design of examples/campaigns/robustness/pid_continuous.yaml at N points (the same N robots,
seed 1, for every controller: +-10 % on each module's E I, mass and inertias, +-1 mm on each
cable's offset) and writes OUT/report.md (the table), OUT/robustness.png (box plots) and one
campaign folder per controller and mode (runs.csv, provenance, inputs/: `cdcr rerun` checks
them). A point whose loop leaves the model's range is unstable; the metrics are those of
`cdcr compare` (docs/cli.md), over the 2 s of the task.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
STUDY = os.path.join(ROOT, "examples", "campaigns", "robustness")
ROSENBROCK = ["integrator.method=rosenbrock4", "integrator.rtol=1e-8", "integrator.atol=1e-10"]
SAMPLED = ["controller.sample_time=1e-4"]


def tuned_gains(folder):
    """controller.gains of a `cdcr tune` folder's best.json: one mapping per module."""
    with open(os.path.join(folder, "best.json")) as f:
        gains = json.load(f)["gains"]
    flow = ", ".join("{" + ", ".join(f"{k}: {float(g[k])!r}" for k in ("kp", "ki", "kd", "lambda", "mu")) + "}" for g in gains)
    return f"controller.gains=[{flow}]"


def controllers(args):
    """(label, continuous sets, sampled sets) of every controller of the study."""
    out = [("PID", ["controller.preset=PID"], ["controller.preset=PID"]),
           ("OPID", ["controller.preset=OPID"], ["controller.preset=OPID"]),
           ("FOPID", ["controller.preset=FOPID"] + ROSENBROCK, ["controller.preset=FOPID"])]
    for label, folder, fractional in (("OPID (PSO)", args.tuned_opid, False), ("FOPID (PSO)", args.tuned_fopid, True)):
        if folder:
            g = tuned_gains(folder)
            out.append((label, [g] + (ROSENBROCK if fractional else []), [g]))
    return out


def campaign_file(path, n, sets):
    """The study's campaign with n points and the controller's `set`, written to path."""
    with open(os.path.join(STUDY, "pid_continuous.yaml")) as f:
        text = f.read()
    text = text.replace("base: fig15c_robust.yaml", f"base: {os.path.join(STUDY, 'fig15c_robust.yaml')}", 1)
    text = text.replace("keep: none", "keep: none\nset: [" + ", ".join("'" + s.replace("'", "''") + "'" for s in sets) + "]", 1)
    text = text.replace("  n: 20\n", f"  n: {n}\n", 1)
    with open(path, "w") as f:
        f.write(text)


def run_campaign(args, path, folder, nominal, sets):
    """The campaign of one controller and mode into folder, and its nominal robot into nominal."""
    if os.path.isdir(folder) and os.listdir(folder):
        if not os.path.exists(os.path.join(folder, "runs.csv")):
            sys.exit(f"study_robustness: {folder} exists and is not a campaign folder of this study: not replaced")
        shutil.rmtree(folder)  # an earlier run of this study: cdcr campaign starts in an empty folder
    r = subprocess.run([args.cdcr, "campaign", path, "--out", folder, "--threads", str(args.threads)], capture_output=True, text=True)
    if r.returncode not in (0, 1):  # 1: some points diverged, a finding
        sys.exit(f"study_robustness: cdcr campaign {path} failed ({r.returncode}):\n{r.stderr}")
    cmd = [args.cdcr, "simulate", os.path.join(STUDY, "fig15c_robust.yaml"), "--out", nominal]
    for x in sets:
        cmd += ["--set", x]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"study_robustness: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")


def number(v):
    try:
        x = float(v)
    except ValueError:
        return math.nan
    return x


def band(x, scale=1.0, digits=3):
    x = np.asarray(x, dtype=float) * scale
    x = x[np.isfinite(x)]
    if len(x) == 0:
        return "–"
    lo, med, hi = np.percentile(x, [5, 50, 95])
    return f"{med:.{digits}g} [{lo:.{digits}g}, {hi:.{digits}g}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cdcr")
    ap.add_argument("out")
    ap.add_argument("--n", type=int, default=1000, help="points per campaign (default 1000)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--tuned-opid", help="a `cdcr tune` folder of the OPID (examples/paper/tune_opid.yaml)")
    ap.add_argument("--tuned-fopid", help="a `cdcr tune` folder of the FOPID (examples/paper/tune_fopid.yaml)")
    ap.add_argument("--report-only", action="store_true", help="only the report and figure, from the folders of an earlier run")
    args = ap.parse_args()
    os.makedirs(os.path.join(args.out, "campaigns"), exist_ok=True)

    rows, boxes = [], []
    for label, continuous, sampled in controllers(args):
        for mode, sets in (("continuous", continuous), ("sampled 0.1 ms", sampled + SAMPLED)):
            tag = (label.replace(" (PSO)", "_pso") + ("" if mode == "continuous" else "_sampled")).lower()
            path = os.path.join(args.out, "campaigns", tag + ".yaml")
            campaign_file(path, args.n, sets)
            folder = os.path.join(args.out, tag)
            nominal = os.path.join(args.out, "nominal", tag)
            if not args.report_only:
                run_campaign(args, path, folder, nominal, sets)
            with open(os.path.join(folder, "runs.csv")) as f:
                runs = list(csv.DictReader(f))
            with open(os.path.join(nominal, "summary.json")) as f:
                nom = json.load(f)
            nominal_text = f"{nom['metrics']['ITAE']:.3g}" if nom["status"] == "ok" else nom["status"]
            ok = [p for p in runs if p["status"] == "ok"]
            unstable = sum(p["status"] == "diverged" for p in runs)
            failed = len(runs) - len(ok) - unstable
            itae = [number(p["ITAE"]) for p in ok]
            over = [number(p["overshoot"]) for p in ok]
            settle = [number(p["settling_time"]) for p in ok]
            settled = [s for s in settle if math.isfinite(s)]
            rows.append([label, mode, nominal_text, f"{100.0 * unstable / len(runs):.1f} %" + (f" ({failed} failed)" if failed else ""),
                         band(itae), band(over), f"{100.0 * len(settled) / max(1, len(ok)):.0f} %", band(settled)])
            boxes.append((f"{label}\n{'cont.' if mode == 'continuous' else '0.1 ms'}", itae, 100.0 * unstable / len(runs)))

    head = ["controller", "mode", "nominal robot: ITAE", "unstable", "ITAE [rad s²]: median [5 %, 95 %]", "overshoot [%]",
            "settled (2 %) in 2 s", "settling time [s]"]
    lines = ["# Robustness of the controllers on the Fig. 15c task", "",
             f"`scripts/study_robustness.py`, {args.n} robots per controller and mode (the same robots for every "
             "controller: seed 1), each module's E I, mass, I_x and I_y uniform within ±10 %, each cable offset within "
             "±1 mm (d on 46 ± 2 mm); set-point fixed at the nominal robot's angles. Metrics over the 2 s of the run, "
             "of the stable points.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    report = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write(report)
    print(report)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(boxes)), 4.4))
    data = [[x for x in b[1] if math.isfinite(x) and x > 0] or [math.nan] for b in boxes]
    ax.boxplot(data, whis=(5, 95), showfliers=False)
    for i, b in enumerate(boxes):
        ax.annotate(f"unstable\n{b[2]:.1f} %", (i + 1, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2),
                    textcoords="offset points", ha="center", va="bottom", fontsize=6.5,
                    color="firebrick" if b[2] > 0 else "0.35")
    ax.set_xticks(range(1, len(boxes) + 1), [b[0] for b in boxes], fontsize=7)
    ax.set_yscale("log")
    ax.set_ylabel("ITAE over 2 s [rad s²] (stable points)")
    ax.set_title(f"Fig. 15c, {args.n} perturbed robots: ±10 % E I, mass, inertia; ±1 mm cable offset", fontsize=9, pad=26)
    ax.grid(True, which="both", axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "robustness.png"), dpi=120)


if __name__ == "__main__":
    main()
