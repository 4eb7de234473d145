# Paper Sec. 5.2, second example ("trajectory tracking using a point-to-point approach",
# Figs. 9-11): the tip visits three points of the workspace and returns upright. Each tip
# waypoint is mapped to bending angles by the IK; between waypoints the angles follow
# rest-to-rest minimum-jerk (quintic) profiles. The tensions that realise the motion come
# from the inverse dynamics (F<k>_<j>_d), the PID with feedforward corrects the rest.
# The waypoints are tips of theta = (0.3, 0.2), (0.5, -0.3), (-0.2, -0.5) rad rounded to
# 1 um, so the IK reports them as nearest points at < 1 um (summary.json, trajectory.ik).
name: track_p2p
robot: dcm-cdcr
trajectory:
  type: waypoints
  points:
    - {t: 0.0, tip: [0.0, 0.0, 0.18]}                  # upright [m]
    - {t: 1.0, tip: [0.039819, 0.008970, 0.174064]}
    - {t: 2.0, tip: [0.064539, -0.013399, 0.164100]}
    - {t: 3.0, tip: [-0.026115, -0.022035, 0.173978]}
    - {t: 4.0, tip: [0.0, 0.0, 0.18]}
ik:
  limits: [1.5, 1.5]     # rad: the IK stays on the branch |theta| <= 1.5
mode: feedforward_feedback
controller:
  preset: PID            # Table 2 gains; derivative on the error (the default for tracking)
duration: 5.0            # s: 1 s at rest after the last waypoint
output: {dt: 1.0e-3}     # s
