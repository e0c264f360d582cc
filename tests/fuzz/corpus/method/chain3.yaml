base: fz1
description: a chain of three
planner: {replan_period_s: 0.2}
#---
base: fz2
perception: {mode: map_only}
#---
base: vigo
