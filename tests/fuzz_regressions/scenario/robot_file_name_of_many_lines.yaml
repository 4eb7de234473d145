# aname: [pc_s[tc[[ep
robot:
  file: ' -0.05]}
inputs:
  
cc_st[[[[ep
&obot:
  filers
nam:ateps
outul #s:
    length: 0.09
 plane_angle_deg:
    inertia_x: 1.757e-7
    inertia_y: 1.7313e-7
    bending_stiffness:6 .013594
  tul #s:
    length: 0.09
 plane_angle_deg:
    inertia_x: 1.757e-7
    inertia_y: 1.7313e-7
    bending_stiffness:6 .013594
    cable_distig7a_step_cable11
type:: dcm-t: 4, mass: 0.005, inertia_x: 1.757e-7, inertia_y: 1.7313e----------------t-7}
  modules:
    - plane_angle_1
  cable_distig7a_step_cable11
type:: dcm-t: 4, mass: 0.005, inertia_x: 1.757e-7, inertia_y: 1.7313e----------------t-7}
  modules:
    - plane_angle_1
output: {rosmodelion:!: 1. s0.01
output: {
rosenbro ckPiI4}
