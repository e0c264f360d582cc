# Test environment for EGO's emergency stop (tests/bench/test_ego_emergency.cpp): a straight
# lane along x, 1 m wide between walls (faces at y = +-0.5), with a doorway (x 4.1 to 4.9) in
# each wall. A tall box hidden behind the left wall steps through the left doorway into the
# middle of the lane, steps back half a step, crosses out through the right doorway and walks
# back towards the start behind the right wall.
#
# Timing: the test picks the run whose box steps into the lane when the drone is 1.6 m from
# it: inside EGO's emergency range (1.5 m at max_vel in its 1 s emergency time, plus the 0.3 m
# map inflation); at the ~1.15 m/s EGO cruises at here that is ~1.1 s before the drone would
# reach the inflated box. At 1.5 m/s the box leaves no gap for the drone 0.27 s after stepping
# in, keeps the lane closed for 1.27 s and is out of it 1.8 s after stepping in; it comes back
# only ~6.7 s later, after the drone has passed.
#
# The world bounds (the occupancy map) are the lane itself: everything outside counts as
# occupied, so no plan can go round the box through a doorway, or over or under it. EGO takes
# unseen space as free, and from 1 m away the camera sees only z of about 0.5 to 1.7 m of the
# box: with the map down to the floor EGO planned under the box's unseen lower part. Tight
# bounds also keep the failed searches cheap while the lane is closed. The floor and the walls
# themselves are unchanged.
name: estop
bounds: {min: [-1.5, -0.8, 0.5], max: [10.5, 0.8, 1.9]}
flight_height: 1.0
start: [0.0, 0.0]
goals:
  - [9.0, 0.0]
static:
  - {type: wall, name: wall_left_near, from: [-1.0, 0.6], to: [4.1, 0.6], thickness: 0.2}
  - {type: wall, name: wall_left_far, from: [4.9, 0.6], to: [10.5, 0.6], thickness: 0.2}
  - {type: wall, name: wall_right_near, from: [-1.0, -0.6], to: [4.1, -0.6], thickness: 0.2}
  - {type: wall, name: wall_right_far, from: [4.9, -0.6], to: [10.5, -0.6], thickness: 0.2}
moving:
  - {pattern: patrol, name: box_walker, size: [0.6, 0.9, 1.8], speed: [1.5, 1.5],
     waypoints: [[9.5, 1.5], [4.5, 1.5], [4.5, -0.2], [4.5, 0.2], [4.5, -1.5], [0.0, -1.5]]}
