# Paper Fig. 15 (Sec. 5.4): PID, OPID and FOPID with the Table-2 gains on the three
# set-point tasks (2 N equilibrium of module 1, module 2, both), continuous mode, with and
# without the static feedforward. cdcr compare examples/paper/fig15_compare.yaml --out DIR
# Continuous mode, and sampled at 1 ms and 0.1 ms.
name: fig15_compare
scenarios:
  - fig15a_module1.yaml
  - fig15b_module2.yaml
  - fig15c_both.yaml
controllers:
  - {label: PID,      set: [controller.preset=PID]}
  - {label: OPID,     set: [controller.preset=OPID]}
  - {label: FOPID,    set: [controller.preset=FOPID, integrator.method=rosenbrock4, integrator.rtol=1e-8, integrator.atol=1e-10]}
  - {label: PID+ff,   set: [controller.preset=PID, controller.feedforward=true]}
  - {label: OPID+ff,  set: [controller.preset=OPID, controller.feedforward=true]}
  - {label: FOPID+ff, set: [controller.preset=FOPID, controller.feedforward=true, integrator.method=rosenbrock4, integrator.rtol=1e-8, integrator.atol=1e-10]}
  # Sampled at 1 ms and 0.1 ms (zero-order hold; fractional terms as Grunwald-Letnikov sums
  # over the whole run, docs/fractional.md). Module 2's loop is too fast for 1 ms (docs/errata.md, 10).
  - {label: PID@1ms,      set: [controller.preset=PID, controller.sample_time=1e-3]}
  - {label: OPID@1ms,     set: [controller.preset=OPID, controller.sample_time=1e-3]}
  - {label: FOPID@1ms,    set: [controller.preset=FOPID, controller.sample_time=1e-3]}
  - {label: PID@0.1ms,    set: [controller.preset=PID, controller.sample_time=1e-4]}
  - {label: OPID@0.1ms,   set: [controller.preset=OPID, controller.sample_time=1e-4]}
  - {label: FOPID@0.1ms,  set: [controller.preset=FOPID, controller.sample_time=1e-4]}
  - {label: PID+ff@0.1ms,   set: [controller.preset=PID, controller.sample_time=1e-4, controller.feedforward=true]}
  - {label: OPID+ff@0.1ms,  set: [controller.preset=OPID, controller.sample_time=1e-4, controller.feedforward=true]}
  - {label: FOPID+ff@0.1ms, set: [controller.preset=FOPID, controller.sample_time=1e-4, controller.feedforward=true]}
