# Paper Sec. 5.2, Figs. 8-11: a spatial tip trajectory inside the DCM-CDCR's workspace (the
# paper's own curve is not in its text; this is a figure-eight of 40 mm half-width). The
# curve is given in the horizontal plane and the IK (weights 1, 1, 0) places it on the
# robot's reachable surface, so the tip rises and falls with the workspace (Fig. 8). The
# run shows the bending angles (Fig. 10), the required tensions (Fig. 9: F<k>_<j>_d, and the
# applied F<k>_<j>) and the cable lengths (Fig. 11: L<k>_<j>) along the motion.
name: track_spatial
robot: dcm-cdcr
trajectory:
  type: path
  shape: figure_eight    # circle, figure_eight or spiral
  center: [0.0, 0.0]     # m: the figure-eight passes through the upright tip at the start
  radius: 0.04           # m
  turns: 1               # loops
  duration: 4.0          # s, minimum-jerk timing along the curve (starts and stops at rest)
  knot_spacing: 0.005    # s between IK knots
mode: feedforward_feedback
controller:
  preset: PID
duration: 5.0            # s
output: {dt: 1.0e-3}     # s
workspace: {samples: 61} # per module, for --workspace
