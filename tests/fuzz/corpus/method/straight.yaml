# Straight-line follower: flies the line to the goal and ignores obstacles. It exercises the
# simulator and the outcome logic; it is not a navigation method.
description: straight line to the goal, no obstacle avoidance
planner:
  type: straight
  cruise_speed: 1.0
  max_acc: 1.0
perception:
  mode: none
