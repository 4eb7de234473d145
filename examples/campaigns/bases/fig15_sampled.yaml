# A small comparison for campaigns/compare_sample_time.yaml: the Table-2 PID without and with
# the static feedforward, sampled with a zero-order hold, on the first two Fig. 15 set-point
# tasks, 0.5 s each.   cdcr compare examples/campaigns/bases/fig15_sampled.yaml --out DIR
name: fig15_sampled
scenarios: [../../paper/fig15a_module1.yaml, ../../paper/fig15b_module2.yaml]
controllers:
  - {label: PID,    set: [controller.preset=PID, controller.sample_time=1e-4, duration=0.5]}
  - {label: PID+ff, set: [controller.preset=PID, controller.sample_time=1e-4, duration=0.5, controller.feedforward=true]}
