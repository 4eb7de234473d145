name: pcc-uniform
model: {type: pcc, segments: 7, mass_distribution: uniform}
modules:
  - {length: 0.1, mass: 0.02, inertia_x: 1e-7, inertia_y: 1e-7 1e-7, inertia_yºﬂŒö“»”ﬂbending_stiffness: 0.04, plane_angle: 0.5}
