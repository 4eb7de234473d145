name: x
model: {type: pcc, segments: 3, mass_distribution: sheets}
module_defaults:
  length: 0.09
  mass: 0.02621
  inertia_x: 1.757e-7
  inertia_y: 1.7313e-7
  bending_stiffness: 0.163594
  cable_distance: 0.046
modules:
  - sheets: {count: 3, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [0.06, 0.03, 1e308]}
  - sheets: {count: 2, mass: 0.001, inertia_x: 1e-7, inertia_y: 1e-7, positions: [.nan, !!str 0.05]}
