# Distributions at the edges of double: huge bounds, a normal of huge spread, a relative of 1e300.
base: ../paper/fig7c_step_both.yaml
random:
  n: 3
  seed: 18446744073709551615
  vary:
    inputs[0].value: {uniform: [-1.0e308, 1.0e308]}
    inputs[1].value: {normal: [0, 1.0e308]}
    robot.modules[0].bending_stiffness: {relative: 1.0e300}
    robot.modules[1].damping: {log_uniform: [1.0e-300, 1.0e300]}
