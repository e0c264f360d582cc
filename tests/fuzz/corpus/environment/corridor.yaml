# A long corridor (about 41 m x 5 m, 2.5 m walls, like the authors' corridor world) with
# pillars and boxes along it, and people crossing it and walking along it.
name: corridor
description: long corridor with pillars, boxes and people crossing and walking along it
bounds: {min: [-1.5, -3.0, 0.0], max: [41.5, 3.0, 3.0]}
flight_height: 1.0
wall_height: 2.5
start: [0.5, 0.0]
# Trajectory i flies from goal i-1 to goal i; goals zig-zag down the corridor.
goals:
  - [6.5, 1.2]
  - [12.0, -1.2]
  - [17.5, 1.0]
  - [23.0, -1.0]
  - [28.5, 1.2]
  - [34.0, -1.2]
  - [39.5, 0.0]
static:
  - {type: wall, name: wall_left, from: [-1.0, 2.6], to: [41.0, 2.6], thickness: 0.2}
  - {type: wall, name: wall_right, from: [-1.0, -2.6], to: [41.0, -2.6], thickness: 0.2}
  - {type: wall, name: wall_start, from: [-1.0, -2.6], to: [-1.0, 2.6], thickness: 0.2}
  - {type: wall, name: wall_end, from: [41.0, -2.6], to: [41.0, 2.6], thickness: 0.2}
  - {type: cylinder, name: pillar_1, center: [3.5, 0.6], radius: 0.3}
  - {type: box, name: box_1, center: [9.0, -0.4, 0.6], size: [0.8, 0.8, 1.2]}
  - {type: cylinder, name: pillar_2, center: [10.5, 1.4], radius: 0.25}
  - {type: box, name: box_2, center: [15.0, 0.2, 1.0], size: [0.6, 1.2, 2.0]}
  - {type: cylinder, name: pillar_3, center: [20.0, -0.2], radius: 0.35}
  - {type: box, name: box_3, center: [26.0, 0.3, 0.9], size: [1.0, 0.7, 1.8]}
  - {type: cylinder, name: pillar_4, center: [31.0, -0.5], radius: 0.3}
  - {type: box, name: box_4, center: [36.5, 0.5, 0.75], size: [0.7, 0.7, 1.5]}
  - {type: cylinder, name: pillar_5, center: [37.5, -1.6], radius: 0.25}
# People: speeds are drawn per run in the given range, phases per run too.
moving:
  - {pattern: crossing, name: person_1, from: [5.0, -2.0], to: [5.0, 2.0], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_2, from: [9.5, 2.0], to: [9.5, -2.0], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_3, from: [14.0, -2.0], to: [14.0, 2.0], speed: [0.5, 1.5]}
  - {pattern: patrol, name: person_4, waypoints: [[17.0, -1.8], [22.0, -1.8], [22.0, 1.8]], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_5, from: [24.5, 2.0], to: [24.5, -2.0], speed: [0.5, 1.5]}
  - {pattern: patrol, name: person_6, waypoints: [[27.0, 1.9], [32.0, 1.9]], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_7, from: [30.0, -2.0], to: [30.0, 2.0], speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_8, from: [35.5, 2.0], to: [35.5, -2.0], speed: [0.5, 1.5]}
  - {pattern: patrol, name: person_9, waypoints: [[33.0, 0.0], [39.0, 0.0]], speed: [0.5, 1.5]}
