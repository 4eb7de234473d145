# 2 x 60000 sheets: beyond the limit of 100000 sheets of a robot
name: x
model: {type: pcc, segments: 2, mass_distribution: sheets}
module_defaults:
  length: 0.09
  mass: 0.02621
  inertia_x: 1.757e-7
  inertia_y: 1.7313e-7
  bending_stiffness: 0.163594
  cable_distance: 0.046
  sheets: {count: 60000, mass: 1e-9, inertia_x: 1e-12, inertia_y: 1e-12}
modules: [{}, {}]
