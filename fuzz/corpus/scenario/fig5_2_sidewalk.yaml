# Thesis Fig. 5.2: prerequisite selection on a sidewalk: one boundary, the drivable side above it.
name: fig5_2_sidewalk
description: A sidewalk with one boundary (thesis Fig. 5.2)
map:
  source: geometry
  width: 100
  height: 60
  resolution: 0.02
boundaries:
  - points: [[0, 27], [100, 27]]
    drivable: left
start: {x: 10, y: 30, theta: 0, yaw_rate: 0}
destination: {x: 90, y: 40}
robot: point
planner:
  method: modified
  speed_set: 0
  arrival_tolerance: 5
