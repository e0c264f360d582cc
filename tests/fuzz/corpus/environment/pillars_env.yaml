# Test environment: a short static course through a row of pillars, no moving obstacles.
name: pillars
bounds: {min: [-2, -5, 0], max: [12, 5, 3]}
flight_height: 1.0
start: [0.0, 0.0]
goals:
  - [9.0, 0.0]
static:
  - {type: cylinder, name: p1, center: [3.0, 0.4], radius: 0.3}
  - {type: cylinder, name: p2, center: [5.0, -0.6], radius: 0.3}
  - {type: cylinder, name: p3, center: [7.0, 0.3], radius: 0.3}
  - {type: wall, name: side_a, from: [-1, 3.5], to: [11, 3.5], thickness: 0.2}
  - {type: wall, name: side_b, from: [-1, -3.5], to: [11, -3.5], thickness: 0.2}
