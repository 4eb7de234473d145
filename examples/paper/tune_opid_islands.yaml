# The paper's OPID tuning (tune_opid.yaml) as four islands with algorithms of their own: two
# particle swarms (pagmo's PSO defaults, and one with the global-best neighbourhood), a CMA-ES
# and a differential evolution, each with the swarm's 30 individuals and 50 generations and a
# seed of its own (island 0 the file's). The best island is kept; best.json lists every
# island's algorithm, seed, cost and evaluations (docs/tuning-file.md, "Algorithms per island").
#   cdcr tune examples/paper/tune_opid_islands.yaml --out out/paper/tune_opid_islands
#   python3 -m cdcr.islands examples/paper/tune_opid_islands.yaml --out out/paper/tune_opid_islands   # on a Dask cluster
name: tune_opid_islands
scenarios:
  - fig15a_module1.yaml
  - fig15b_module2.yaml
  - fig15c_both.yaml
set: [controller.preset=OPID, integrator.method=rosenbrock4, integrator.rtol=1e-6, integrator.atol=1e-8,
      integrator.max_steps=3000]
parameters:
  kp: [0.0, 60.0]    # N/rad       (Table 2 OPID: 1.0964)
  ki: [0.0, 120.0]   # N/(rad s)   (0.7885)
  kd: [0.5, 10.0]    # N s/rad     (5.7056)
cost:
  metric: itae       # rad s^2, summed over modules and scenarios
  diverged: 1000
algorithm:
  name: pso
  population: 30
islands: 4
island_algorithms:
  - {name: pso}
  - {name: pso, pso: {neighbourhood: gbest}}
  - {name: cmaes, cmaes: {sigma0: 0.3}}
  - {name: de}
budget:
  generations: 50
seed: 1
