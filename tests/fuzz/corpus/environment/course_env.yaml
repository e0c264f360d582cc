# Test environment: a short course with a wall across the straight line at x = 4, a clear
# side path, and one person crossing far from the line.
name: course
bounds: {min: [-2, -6, 0], max: [12, 6, 3]}
flight_height: 1.0
start: [0.0, 0.0]
goals:
  - [8.0, 0.0]     # straight line blocked by the wall: the straight follower collides
  - [8.0, 4.5]     # clear: the straight follower succeeds
static:
  - {type: wall, name: blocking_wall, from: [4.0, -2.0], to: [4.0, 2.0], thickness: 0.2}
moving:
  - {pattern: crossing, name: person_1, from: [10.5, -5.0], to: [10.5, 1.0], speed: [0.5, 1.5]}
