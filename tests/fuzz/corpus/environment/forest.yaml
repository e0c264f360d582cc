# A seeded random forest of pillars with people wandering and crossing between the trees.
# The forest is generated once from its own seed, so every run sees the same trees; the
# people's speeds and phases change per run.
name: forest
description: seeded random forest of pillars with wandering and crossing people
bounds: {min: [-2.0, -7.0, 0.0], max: [38.0, 7.0, 3.0]}
flight_height: 1.0
start: [0.0, 0.0]
goals:
  - [5.5, 3.0]
  - [11.0, -2.5]
  - [16.5, 2.5]
  - [22.0, -3.0]
  - [27.0, 2.0]
  - [32.0, -2.0]
  - [36.0, 1.5]
forest:
  region: {min: [1.5, -6.0], max: [35.0, 6.0]}
  density: 0.09          # pillars per square metre (about 36 pillars)
  radius: [0.15, 0.35]
  height: [2.0, 3.0]
  min_spacing: 1.4       # free gap between pillar surfaces (m)
  keep_clear: 1.0        # around the start and every goal
  seed: 11
moving:
  - {pattern: wander, name: person_1, region: {min: [2.0, -5.0], max: [10.0, 5.0]}, speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_2, from: [8.0, -5.5], to: [8.0, 5.5], speed: [0.5, 1.5]}
  - {pattern: wander, name: person_3, region: {min: [12.0, -5.0], max: [20.0, 5.0]}, speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_4, from: [19.5, 5.5], to: [19.5, -5.5], speed: [0.5, 1.5]}
  - {pattern: wander, name: person_5, region: {min: [22.0, -5.0], max: [30.0, 5.0]}, speed: [0.5, 1.5]}
  - {pattern: crossing, name: person_6, from: [30.0, -5.5], to: [30.0, 5.5], speed: [0.5, 1.5]}
