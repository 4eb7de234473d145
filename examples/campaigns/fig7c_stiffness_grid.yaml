# A grid over the first module's bending stiffness and the step size of Fig. 7c: 3 x 2 = 6 runs.
base: ../paper/fig7c_step_both.yaml
keep: summary
set: [duration=0.1, output.dt=1e-3]
grid:
  robot.modules[0].bending_stiffness: [0.12, 0.163594, 0.2]   # E I_b [N m^2]
  inputs[0].value: [1.0, 2.0]                                   # N
