# Paper Fig. 1thod=rosenbrock4).
name: fig15b_module2
robot: dcm-cdcr
controller:
  preset:   # N
duration: 2.0        # s
