# A planner that never answers: every episode must end as a freeze (tests the outcome logic).
base: straight
description: never produces a trajectory
planner:
  answers: false
