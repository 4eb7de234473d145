# A small tuning for campaigns/tune_seeds.yaml: K_P and K_D of the Table-2 PID on the first
# Fig. 15 task (0.5 s), by PSO with 8 particles over 5 generations (48 evaluations).
#   cdcr tune examples/campaigns/bases/tune_pid_small.yaml --out DIR
name: tune_pid_small
scenarios: [../../paper/fig15a_module1.yaml]
set: [controller.preset=PID, duration=0.5]
parameters:
  kp: [1.0, 30.0]    # N/rad    (Table 2 PID: 6.186)
  kd: [0.2, 5.0]     # N s/rad  (1.175)
cost: {metric: itae, diverged: 1000}
algorithm: {name: pso, population: 8}
budget: {generations: 5}
seed: 1
