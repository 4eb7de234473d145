# 10^12 points: refused up front by the point limit, not enumerated.
base: ../paper/fig7c_step_both.yaml
grid:
  duration: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  inputs[0].value: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  inputs[1].value: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  robot.modules[0].bending_stiffness: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[1].bending_stiffness: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[0].damping: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[1].damping: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[0].mass: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[1].mass: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[0].length: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  robot.modules[1].length: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  output.dt: [1.0e-3, 2.0e-3]
