# Test environment: one small box in front of a far wall (pinhole projection test).
name: box
bounds: {min: [-2, -10, 0], max: [12, 10, 10]}
flight_height: 4.0
start: [0.0, 0.0, 4.0]
goals:
  - [2.0, 0.0, 4.0]
static:
  - {type: box, name: target_box, center: [4.09, 1.0, 4.595], size: [0.2, 0.4, 0.4]}
  - {type: wall, name: far_wall, from: [10.1, -12], to: [10.1, 12], thickness: 0.2, height: 9.5}
