robot: dcm-cdcr
duration: 1e-300
output: {dt: 1e-310}
inputs:
  - {cable: 1_1, type: ramp, t0: 5e-324, t1: 1e-323, to: 1e308}
