# The paper's OPID tuning (Sec. 4, Table 2): K_P, K_I, K_D of an integer PID, the same on
# both modules, by particle swarm optimisation over the three Fig. 15 set-point tasks.
# The paper gives neither the cost, nor the bounds, nor the swarm settings: we take the
# ITAE summed over the three tasks (continuous mode, no feedforward, 2 s each), bounds a
# decade around Table 2's gains, and pagmo's PSO defaults with 30 particles x 50 generations.
# Rosenbrock integration: high-gain candidates make the loop stiff (a K_D = 9 candidate takes
# 21 000 dopri5 steps and 323 Rosenbrock steps for the same 2 s).
#   cdcr tune examples/paper/tune_opid.yaml --out out/paper/tune_opid
# integrator.max_steps=3000: a well-damped candidate needs 100-600 Rosenbrock steps for the
# 2 s; one with K_D near 0 rings at the backbone's natural frequencies for the whole run and
# needs 10 000 (2.7 s of simulation for one task). Such a candidate is useless, and capping
# it (it then costs like a diverged run, >= 1000) keeps the swarm's time for the rest.
name: tune_opid
scenarios:
  - fig15a_module1.yaml
  - fig15b_module2.yaml
  - fig15c_both.yaml
set: [controller.preset=OPID, integrator.method=rosenbrock4, integrator.rtol=1e-6, integrator.atol=1e-8,
      integrator.max_steps=3000]
parameters:
  kp: [0.0, 60.0]    # N/rad       (Table 2 OPID: 1.0964)
  ki: [0.0, 120.0]   # N/(rad s)   (0.7885)
  kd: [0.5, 10.0]    # N s/rad     (5.7056; below ~0.5 the loop rings all run long)
cost:
  metric: itae       # rad s^2, summed over modules and scenarios
  diverged: 1000     # an unstable candidate costs 1000..2000
algorithm:
  name: pso
  population: 30
budget:
  generations: 50
seed: 1
