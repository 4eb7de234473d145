# How much a small PSO tuning depends on its seed and on the cost's metric: 3 seeds x 2
# metrics = 6 points, each point a whole optimisation of bases/tune_pid_small.yaml (on one
# thread; the points run in parallel). runs.csv: the best cost, the cost of Table 2's gains,
# and the best kp and kd of every point.
command: tune
base: bases/tune_pid_small.yaml
keep: summary
grid:
  seed: [1, 2, 3]
  cost.metric: [itae, iae]
