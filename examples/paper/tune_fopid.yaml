# The paper's FOPID tuning (Sec. 4, Table 2): K_P, K_I, K_D and the orders lambda, mu of
# a PI^lambda D^mu controller, the same on both modules, by particle swarm optimisation
# over the three Fig. 15 set-point tasks. Cost, bounds and swarm as in tune_opid.yaml; the
# fractional operators are Oustaloup filters ([1e-3, 1e6] rad/s, order 5), which make the
# loop stiff: Rosenbrock integration. rtol 1e-6 (fig15_compare.yaml uses 1e-8): the ITAE of
# the Table-2 FOPID on task c changes by 9e-9 relative (0.0835460601 vs 0.0835460607) at a
# third of the steps (176 vs 548).
#   cdcr tune examples/paper/tune_fopid.yaml --out out/paper/tune_fopid
# integrator.max_steps=3000: a well-damped candidate needs 100-600 Rosenbrock steps for the
# 2 s; one with K_D near 0 rings at the backbone's natural frequencies for the whole run and
# needs 10 000 (2.7 s of simulation for one task). Such a candidate is useless, and capping
# it (it then costs like a diverged run, >= 1000) keeps the swarm's time for the rest.
name: tune_fopid
scenarios:
  - fig15a_module1.yaml
  - fig15b_module2.yaml
  - fig15c_both.yaml
set: [controller.preset=FOPID, integrator.method=rosenbrock4, integrator.rtol=1e-6, integrator.atol=1e-8,
      integrator.max_steps=3000]
parameters:
  kp: [0.0, 60.0]      # N/rad       (Table 2 FOPID: 2.1635)
  ki: [0.0, 120.0]     # N/(rad s)   (11.2252)
  kd: [0.5, 10.0]      # N s/rad     (5.2320; below ~0.5 the loop rings all run long)
  lambda: [0.5, 1.5]   # integral order (0.778)
  mu: [0.5, 1.5]       # derivative order (0.712)
cost:
  metric: itae
  diverged: 1000
algorithm:
  name: pso
  population: 30
budget:
  generations: 50
seed: 1
