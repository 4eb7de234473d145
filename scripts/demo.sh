#!/usr/bin/env bash
# The main job: the paper's studies with the built-in DCM-CDCR, as far as the library goes.
# Writes every run under out/paper/ and prints a summary table.
set -euo pipefail
CDCR=${1:-build/bin/cdcr}
OUT=${2:-out/paper}
PY=/usr/bin/python3
mkdir -p "$OUT"

echo "== The DCM-CDCR of Djedili, Amouri, Belkhir (2025), Table 1 in SI =="
"$CDCR" info
echo
echo "== Open-loop runs (Figs. 5-7) =="
for f in examples/paper/fig5_free_theta1.yaml examples/paper/fig6_free_theta2.yaml \
         examples/paper/fig7a_step_cable11.yaml examples/paper/fig7b_step_cable21.yaml \
         examples/paper/fig7c_step_both.yaml; do
  "$CDCR" simulate "$f" --out "$OUT/$(basename "$f" .yaml)"
done
echo
echo "== Statics (the analogue of Figs. 13-14): module 1 alone, module 2 alone =="
"$CDCR" static --cables 1_1 --tension 0:40:0.5 --out "$OUT/fig13_static_module1"
"$CDCR" static --cables 2_1 --tension 0:40:0.5 --out "$OUT/fig14_static_module2"
echo
echo "== Controllers on the Fig. 15 set-point tasks (continuous, sampled at 1 ms and 0.1 ms; with and without feedforward) =="
# Exit 1 means some loops diverged (the 1 ms sampled ones are expected to): a finding, not a failure.
"$CDCR" compare examples/paper/fig15_compare.yaml --out "$OUT/fig15_compare" ||
  echo "(the diverged runs are marked in the table; see docs/studies.md, \"Controllers on the Fig. 15 tasks\")"
echo
echo "== PSO tuning of the OPID and FOPID on the three Fig. 15 tasks (the paper's procedure; pagmo2 pso_gen, both cores) =="
for c in opid fopid; do
  "$CDCR" tune "examples/paper/tune_$c.yaml" --out "$OUT/tune_$c"
  "$CDCR" compare "$OUT/tune_$c/tuned_compare.yaml" --out "$OUT/tune_$c/compare" >/dev/null
done
echo "-- beyond the paper: how robust are these controllers? 20 perturbed robots each (the full study: 1000, docs/studies.md) --"
"$PY" scripts/study_robustness.py "$CDCR" "$OUT/robustness" --n 20 --tuned-opid "$OUT/tune_opid" --tuned-fopid "$OUT/tune_fopid" | sed -n '/^| controller/,$p'
echo "-- beyond the paper: ITAE against control effort for the OPID, a Pareto front by NSGA-II --"
"$CDCR" tune examples/paper/tune_opid_pareto.yaml --out "$OUT/tune_opid_pareto"
echo "== Trajectory tracking (Sec. 5.2, Figs. 8-11): tip waypoints point-to-point, and a figure-eight on the workspace =="
"$CDCR" track examples/paper/track_p2p.yaml --out "$OUT/track_p2p"
"$CDCR" track examples/paper/track_spatial.yaml --out "$OUT/track_spatial" --workspace
echo
echo "== Beyond the paper: its model (cc) against the sheet-resolved pcc model and the Cosserat rod, and cdcr verify =="
"$CDCR" verify --quick
"$PY" scripts/study_models.py "$CDCR" "$OUT/study_models" | sed -n '/Natural frequencies/,/^## Fig. 7/p;/Fig. 15 controllers/,$p' | grep -v '^## Fig. 7'
echo "(the whole study: $OUT/study_models/report.md)"
echo
echo "== Calibration on synthetic bench data (known answer: E I_b = 0.179953 N m^2, m = 0.023589 kg, offset (2, -1, 3) mm) =="
"$CDCR" calibrate --data examples/calibration/bench_synthetic.csv --fit bending_stiffness,mass,offset \
  --out "$OUT/calibration"
echo
"$PY" - "$OUT" <<'PYEOF'
import csv, json, os, sys
out = sys.argv[1]
print("Summary")
print(f"{'run':<22}{'status':>9}{'steps':>8}{'f-evals':>9}{'ms':>8}{'theta1(T)':>12}{'theta2(T)':>12}"
      f"{'tip1 max':>10}{'tip2 max':>10}{'E drift':>10}")
print(f"{'':<22}{'':>9}{'':>8}{'':>9}{'':>8}{'[rad]':>12}{'[rad]':>12}{'[mm]':>10}{'[mm]':>10}{'[J]':>10}")
for name in ["fig5_free_theta1", "fig6_free_theta2", "fig7a_step_cable11", "fig7b_step_cable21", "fig7c_step_both"]:
    s = json.load(open(os.path.join(out, name, "summary.json")))
    q = s["final"]["q"]
    tips = [t["max_displacement"] * 1e3 for t in s["module_tips"]]
    drift = f"{s['energy']['max_drift']:.1e}" if s["energy"]["conservative"] else "-"
    print(f"{name:<22}{s['status']:>9}{s['integrator']['steps']:>8}{s['integrator']['rhs_evaluations']:>9}"
          f"{s['wall_time']*1e3:>8.1f}{q[0]:>12.6f}{q[1]:>12.6f}{tips[0]:>10.3f}{tips[1]:>10.3f}{drift:>10}")
print()
print(f"{'static sweep':<22}{'F [N]':>8}{'theta1':>11}{'theta2':>11}{'tip_x [mm]':>12}{'tip_y [mm]':>12}{'tip_z [mm]':>12}{'status':>8}")
for name in ["fig13_static_module1", "fig14_static_module2"]:
    for r in csv.DictReader(open(os.path.join(out, name, "static.csv"))):
        if float(r["tension"]) in (2.0, 10.0, 20.0, 40.0):
            print(f"{name:<22}{float(r['tension']):>8.1f}{float(r['theta1']):>11.5f}{float(r['theta2']):>11.5f}"
                  f"{float(r['tip_x'])*1e3:>12.3f}{float(r['tip_y'])*1e3:>12.3f}{float(r['tip_z'])*1e3:>12.3f}{r['status']:>8}")
print()
print(f"{'tuning (ITAE, 3 tasks)':<24}{'Table 2 cost':>13}{'tuned cost':>12}  tuned gains")
for name in ["opid", "fopid"]:
    b = json.load(open(os.path.join(out, f"tune_{name}", "best.json")))
    rows = list(csv.DictReader(open(os.path.join(out, f"tune_{name}", "compare", "comparison.csv"))))
    start = sum(float(r["ITAE"]) for r in rows if not r["controller"].endswith("-tuned"))
    gains = ", ".join(f"{k} {v:.4g}" for k, v in b["params"].items())
    print(f"{name.upper():<24}{start:>13.5f}{b['cost']:>12.5f}  {gains}")
print(f"{'tracking run':<22}{'status':>9}{'mode':>22}{'tip rms [mm]':>14}{'tip max [mm]':>14}{'peak F [N]':>12}{'min L [mm]':>12}{'ms':>8}")
for name in ["track_p2p", "track_spatial"]:
    s = json.load(open(os.path.join(out, name, "summary.json")))
    print(f"{name:<22}{s['status']:>9}{s['mode']:>22}{s['tip_rms_error']*1e3:>14.3g}{s['tip_max_error']*1e3:>14.3g}"
          f"{s['peak_tension']:>12.2f}{min(s['cable_length_min'])*1e3:>12.2f}{s['wall_time']*1e3:>8.0f}")
c = json.load(open(os.path.join(out, "calibration", "calibration.json")))
print()
print("calibration: " + ", ".join(f"{p['name']} = {p['value']:.6g} +- {p['std_error']:.2g}" for p in c["parameters"]))
print(f"\nAll outputs under {out}/")
PYEOF
echo
echo "== Interactive 3D viewers (cdcr view, three.js): one HTML file per run in $OUT/figures/<run>/viewer.html =="
for d in "$OUT"/*/; do
  name=$(basename "$d")
  run="$d"
  [ -d "$d/compare" ] && [ ! -f "$d/geometry.json" ] && run="$d/compare"   # a tuning: its comparison
  if [ -f "$run/geometry.json" ] || [ -f "$run/comparison.csv" ]; then
    "$CDCR" view "$run" --out "$OUT/figures/$name/viewer.html"
  fi
done
echo
echo "== Figures (matplotlib): every run above into $OUT/figures/, with an index page =="
"$CDCR" plot --index "$OUT" --out "$OUT/figures"
echo
echo "What these tables show, study by study: docs/studies.md (conventions: docs/conventions.md; the paper's errata: docs/errata.md)."
