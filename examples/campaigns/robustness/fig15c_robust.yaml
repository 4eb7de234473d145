# The Fig. 15c task for the robustness study (scripts/study_robustness.py, docs/campaigns.md,
# "The robustness study"): both modules driven to the angles that 2 N on cables 1_1 and 2_1
# give the nominal robot, from the upright rest, 2 s. The set-point is fixed in radians, so
# that every perturbed robot is asked for the same angles; the robot is the DCM-CDCR of
# examples/robots/dcm_cdcr.yaml written inline and without inertia_z, which then follows
# inertia_x + inertia_y (the thin-plate rule), so that perturbing those keeps a physical body.
name: fig15c_robust
robot:
  name: dcm-cdcr (perturbed)
  gravity: [0, 0, -9.81]        # m/s^2
  modules:
    - {length: 0.09, plane_angle_deg: 0, mass: 0.02621, inertia_x: 1.757e-7, inertia_y: 1.7313e-7,
       bending_stiffness: 0.163594, damping: 0.0, cable_distance: 0.046}    # m, deg, kg, kg m^2, N m^2, N m s/rad, m
    - {length: 0.09, plane_angle_deg: 90, mass: 0.02621, inertia_x: 1.757e-7, inertia_y: 1.7313e-7,
       bending_stiffness: 0.163594, damping: 0.0, cable_distance: 0.046}
controller:
  preset: PID                   # the study sets each controller in turn
reference:
  theta: [0.025605326964326994, 0.025333417723446786]   # rad: the nominal equilibrium of {1_1: 2 N, 2_1: 2 N}
duration: 2.0                   # s
output: {dt: 1.0e-3}            # s
