# Beyond the paper: the trade-off between tracking (ITAE over the three Fig. 15 tasks) and
# control effort (integral of u^2) for the OPID structure, as a Pareto front by NSGA-II.
# Same tasks, bounds and integration as tune_opid.yaml; pareto.csv holds the front.
#   cdcr tune examples/paper/tune_opid_pareto.yaml --out out/paper/tune_opid_pareto
name: tune_opid_pareto
scenarios:
  - fig15a_module1.yaml
  - fig15b_module2.yaml
  - fig15c_both.yaml
set: [controller.preset=OPID, integrator.method=rosenbrock4, integrator.rtol=1e-6, integrator.atol=1e-8,
      integrator.max_steps=3000]
parameters:
  kp: [0.0, 60.0]    # N/rad
  ki: [0.0, 120.0]   # N/(rad s)
  kd: [0.5, 10.0]    # N s/rad
cost:
  metric: itae
  diverged: 1000
objectives: [cost, control_effort]   # rad s^2, N^2 s
algorithm:
  name: nsga2
  population: 32
budget:
  generations: 40
seed: 1
