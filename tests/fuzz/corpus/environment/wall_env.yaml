# Test environment: a flat wall whose face is at x = 5.0, tall and wide enough to fill the
# view of a camera at z = 4, and a small box in front of it for the pinhole test.
name: wall
bounds: {min: [-2, -10, 0], max: [8, 10, 10]}
flight_height: 4.0
start: [0.0, 0.0, 4.0]
goals:
  - [3.0, 0.0, 4.0]
static:
  - {type: wall, name: far_wall, from: [5.1, -12], to: [5.1, 12], thickness: 0.2, height: 9.5}
