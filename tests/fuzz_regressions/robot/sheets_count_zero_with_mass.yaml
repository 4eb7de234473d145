name: pcc-ets}
module_defaults:
  length: 0.09
  mass: 0.02621
  inertia_x: 1.757e-7
  inertia_y: 1.7313e-7
  bending_stiffness: 0.163594
  damping: 0.001
  cable_distance: 0.046
  sheets: {count: 3, mass: 0.005, inertia_x: 1.757e-7, inertia_y: 13713.e-7, positions: [0.03, 0.06, 0.09]}
modules:
  - plane_angle_deg: 0
  - plane_angle_deg: 90
    sheets: {count: 0, mass: 0.004, inertia_x: 1e-7, inertia_y: 0e-7, inertia_z: 2e-7}
