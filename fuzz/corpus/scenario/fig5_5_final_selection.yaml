# Thesis Fig. 5.5: final selection with h = 4 d_g + 1 t_path among seven random obstacles, speed set 0.
name: fig5_5_final_selection
description: Seven random obstacles, alpha1 = 4, alpha2 = 1 (thesis Fig. 5.5)
map:
  source: random
  width: 100
  height: 100
  resolution: 0.02
  obstacles: 7
  seed: 505
start: {x: 20, y: 25, theta: 0.5, yaw_rate: 0}
destination: {x: 65, y: 55}
robot: point
planner:
  method: modified
  speed_set: 0
  goal_weight: 4
  time_weight: 1
  arrival_tolerance: 5
