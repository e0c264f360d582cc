# An open warehouse hall: rows of shelves with aisles between them, a partition wall with a
# doorway, and people patrolling the aisles. Structure differs from the corridor (open space,
# long obstacles that block the straight line) and from the forest (few large obstacles).
name: hall
description: warehouse hall with shelf rows, a partition wall with a doorway and people in the aisles
bounds: {min: [-1.0, -11.0, 0.0], max: [31.0, 11.0, 3.0]}
flight_height: 1.0
wall_height: 2.8
start: [1.0, -8.0]
goals:
  - [7.0, -4.0]
  - [3.0, 2.0]
  - [9.5, 7.5]
  - [15.0, 2.0]
  - [20.5, 7.0]
  - [25.5, 1.0]
  - [28.0, -7.0]
static:
  - {type: wall, name: hall_north, from: [-0.5, 10.5], to: [30.5, 10.5], thickness: 0.2}
  - {type: wall, name: hall_south, from: [-0.5, -10.5], to: [30.5, -10.5], thickness: 0.2}
  - {type: wall, name: hall_west, from: [-0.5, -10.5], to: [-0.5, 10.5], thickness: 0.2}
  - {type: wall, name: hall_east, from: [30.5, -10.5], to: [30.5, 10.5], thickness: 0.2}
  # shelf rows (long boxes)
  - {type: box, name: shelf_1, center: [5.0, -1.0, 1.0], size: [6.0, 0.6, 2.0]}
  - {type: box, name: shelf_2, center: [5.0, 5.0, 1.0], size: [6.0, 0.6, 2.0]}
  - {type: box, name: shelf_3, center: [12.5, 4.8, 1.0], size: [0.6, 5.0, 2.0]}
  - {type: box, name: shelf_4, center: [17.5, -1.5, 1.0], size: [5.0, 0.6, 2.0]}
  - {type: box, name: shelf_5, center: [23.0, 4.5, 1.0], size: [0.6, 5.0, 2.0]}
  # partition with a doorway between y = -4.5 and y = -2.0
  - {type: wall, name: partition_a, from: [27.0, -10.5], to: [27.0, -4.5], thickness: 0.2}
  - {type: wall, name: partition_b, from: [27.0, -2.0], to: [27.0, 4.0], thickness: 0.2}
  - {type: box, name: crate_1, center: [10.0, -6.0, 0.5], size: [1.0, 1.0, 1.0]}
  - {type: box, name: crate_2, center: [21.0, -5.5, 0.6], size: [1.2, 1.2, 1.2]}
  - {type: cylinder, name: column_1, center: [15.0, -6.0], radius: 0.3}
  - {type: cylinder, name: column_2, center: [9.0, 1.5], radius: 0.3}
moving:
  - {pattern: patrol, name: person_1, waypoints: [[2.0, -3.5], [9.0, -3.5]], speed: [0.5, 1.5]}
  - {pattern: patrol, name: person_2, waypoints: [[1.5, 2.0], [8.5, 2.0]], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_3, from: [11.0, 9.5], to: [11.0, 0.5], speed: [0.5, 1.5]}
  - {pattern: wander, name: person_4, region: {min: [14.0, 0.5], max: [21.0, 9.0]}, speed: [0.5, 1.5]}
  - {pattern: patrol, name: person_5, waypoints: [[24.5, 0.0], [24.5, 9.0]], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_6, from: [25.0, -3.2], to: [29.5, -3.2], speed: [0.5, 1.5]}
  - {pattern: patrol, name: person_7, waypoints: [[13.0, -3.5], [24.0, -3.5]], speed: [0.5, 1.5]}
