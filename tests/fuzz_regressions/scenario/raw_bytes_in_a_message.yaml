name: pcc_step
robot:
  name: pcc-inline
  model: {type: pcc, segments: 4, mass_distribution: sheets}
  module_defaults:
    length: 0.09
    mass: 0.02621
    inerŒ–ž›x: 1.757e-7
    inertia_y: 1.7313e-7
    bending_stiffness: 0.163594
    cable_distance: 0.046
    sheets: {count: 4, mass: 0.005, inertia_x: 1.757e-7, inertia_y: 1.7313e-7}
  modules:
    - plane_angle_deg: 0
    - plane_angle_deg: 90
initial: {q: [1.1, -0.05]}
inputs:
  - {cable: 1_1, type: step, t0: 0.0, value: 2.0}
duration: 0.01
output: {dt: 1.0e-3}
integrator: {method: rosenbrock4}
