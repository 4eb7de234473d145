# One campaign of the robustness study: Table 2's PID, continuous, on the Fig. 15c task with
# the robot's parameters drawn at random: +-10 % on each module's E I, mass and inertias
# (uniform), +-1 mm on each cable's offset d/2 from the backbone (d uniform on 46 +- 2 mm).
# scripts/study_robustness.py runs it for every controller, continuous and sampled at 0.1 ms.
base: fig15c_robust.yaml
keep: none
random:
  n: 20
  seed: 1
  vary:
    robot.modules[0].bending_stiffness: {relative: 0.10}
    robot.modules[1].bending_stiffness: {relative: 0.10}
    robot.modules[0].mass: {relative: 0.10}
    robot.modules[1].mass: {relative: 0.10}
    robot.modules[0].inertia_x: {relative: 0.10}
    robot.modules[0].inertia_y: {relative: 0.10}
    robot.modules[1].inertia_x: {relative: 0.10}
    robot.modules[1].inertia_y: {relative: 0.10}
    robot.modules[0].cable_distance: {uniform: [0.044, 0.048]}   # m
    robot.modules[1].cable_distance: {uniform: [0.044, 0.048]}   # m
