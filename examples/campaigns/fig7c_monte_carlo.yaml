# Monte-Carlo study of Fig. 7c: +-10 % on both modules' stiffness and damping drawn log-uniformly,
# 50 points of a Latin hypercube (seed 1).
base: ../paper/fig7c_step_both.yaml
keep: none
set: [duration=0.1, output.dt=1e-3]
latin_hypercube:
  n: 50
  seed: 1
  vary:
    robot.modules[0].bending_stiffness: {relative: 0.10}
    robot.modules[1].bending_stiffness: {relative: 0.10}
    robot.modules[0].damping: {log_uniform: [1.0e-5, 1.0e-3]}   # N m s/rad
