# The sample time of each controller of a comparison: 2 x 2 = 4 points, each point the four
# runs of bases/fig15_sampled.yaml (the PID without and with feedforward on two Fig. 15
# tasks). Module 2's loop is too fast for a 1 ms hold (docs/errata.md, 10): those cells diverge.
command: compare
base: bases/fig15_sampled.yaml
keep: summary
grid:
  controllers[0].set[1]: [controller.sample_time=1e-4, controller.sample_time=1e-3]   # PID's hold [s]
  controllers[1].set[1]: [controller.sample_time=1e-4, controller.sample_time=1e-3]   # PID+ff's hold [s]
