# Thesis Fig. 5.4: prerequisite selection among ten random obstacles (circles of radius 5-10 m, rectangles with
# sides 5-10 m) on a 100 x 100 m map.
name: fig5_4_obstacles
description: Ten random obstacles (thesis Fig. 5.4)
map:
  source: random
  width: 100
  height: 100
  resolution: 0.02
  obstacles: 10
  seed: 401
start: {x: 20, y: 25, theta: 0.5, yaw_rate: 0}
destination: {x: 80, y: 80}
robot: point
planner:
  method: modified
  speed_set: 0
  arrival_tolerance: 5
