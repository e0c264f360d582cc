# Test environment: open space, one person walking back and forth across the straight line
# to the goal, in view from the start.
name: crossing
bounds: {min: [-2, -6, 0], max: [12, 6, 3]}
flight_height: 1.0
start: [0.0, 0.0]
goals:
  - [9.0, 0.0]
moving:
  - {pattern: crossing, name: walker, from: [5.0, -1.5], to: [5.0, 1.5], speed: [1.0, 1.0]}
