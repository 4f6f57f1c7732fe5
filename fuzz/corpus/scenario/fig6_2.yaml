# Thesis Fig. 6.2 (and the chapter 6 experiment): start (20, 25), destination (65, 55), ten random obstacles on a
# 100 x 100 m map at 50 cells/m, alpha = 0.2 rad/s^2, sigma = 0.4, arrival tolerance 5 m.
name: fig6_2
description: The thesis's simulation setting (Fig. 6.2)
map:
  source: random
  width: 100
  height: 100
  resolution: 0.02
  obstacles: 10
  seed: 62
start: {x: 20, y: 25, theta: 0.6, yaw_rate: 0}
destination: {x: 65, y: 55}
robot: {name: norma, rotational_acceleration: 0.2}   # α [rad/s^2], the robot's
planner:
  method: modified
  speed_set: 0
  sigma: 0.4
  goal_weight: 4
  time_weight: 1
  arrival_tolerance: 5
  max_iterations: 500
