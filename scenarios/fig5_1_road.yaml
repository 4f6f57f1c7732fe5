# Thesis Fig. 5.1: prerequisite selection on a road. Two boundary lines 10 m apart; the robot may drive between them.
name: fig5_1_road
description: A straight road with two boundaries (thesis Fig. 5.1)
map:
  source: geometry
  width: 100        # [m]
  height: 60        # [m]
  resolution: 0.02  # [m/cell], 50 cells/m
boundaries:
  - points: [[0, 25], [100, 25]]
    drivable: left   # above the lower line, looking along +x
  - points: [[0, 35], [100, 35]]
    drivable: right  # below the upper line
start: {x: 10, y: 30, theta: 0, yaw_rate: 0}
destination: {x: 90, y: 30}
robot: {name: point, rotational_acceleration: 0.2}   # α [rad/s^2], the robot's
planner:
  method: modified
  speed_set: 0
  goal_weight: 4
  time_weight: 1
  arrival_tolerance: 5
