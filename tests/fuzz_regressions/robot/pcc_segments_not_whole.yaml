name: x
model: {type: pcc, segments: 4096.5, mass_distribution: uniform}
module_defaults:
  length: 0.09
  mass: 0.02621
  inertia_x: 1.757e-7
  inertia_y: 1.7313e-7
  bending_stiffness: 0.163594
  cable_distance: 0.046
modules: [{}]
