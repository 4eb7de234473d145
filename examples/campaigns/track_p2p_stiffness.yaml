# The point-to-point task of Figs. 9-11 (track_p2p.yaml), shortened to its first waypoint,
# with and without the inverse-dynamics feedforward, over the first module's bending
# stiffness: 2 x 3 = 6 points. The reference is planned on each point's own robot, so with
# the feedforward the tip follows it to round-off; the feedback alone leaves an error that
# the stiffness changes.
command: track
base: ../paper/track_p2p.yaml
keep: summary
set: [duration=1.0, "trajectory.points=[{t: 0, tip: [0, 0, 0.18]}, {t: 1.0, tip: [0.039819, 0.008970, 0.174064]}]"]
grid:
  mode: [feedforward_feedback, feedback]
  robot.modules[0].bending_stiffness: [0.12, 0.163594, 0.2]   # E I_b [N m^2] (the preset's: 0.163594)
