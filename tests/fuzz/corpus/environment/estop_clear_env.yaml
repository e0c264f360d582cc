# Control for estop_env.yaml (see there): the same lane, walls, doorways and box, but the box
# only walks behind the left wall up to the left doorway and back, never into the lane.
name: estop_clear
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
     waypoints: [[9.5, 1.5], [4.5, 1.5]]}
