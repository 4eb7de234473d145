# Paper Fig. 5 (Sec. 5.1, "static response"): released from theta = (pi/4, 0) at rest, no
# cable tension. Module 2 stays exactly straight (docs/errata.md, 2): the paper's "minor
# oscillations" of module 2 come from its 0.002 rad substitution.
name: fig5_free_theta1
robot: dcm-cdcr
initial:
  q: [0.7853981633974483, 0.0]     # rad
  qd: [0.0, 0.0]                   # rad/s
duration: 0.5                      # s
output: {dt: 1.0e-4}               # s
