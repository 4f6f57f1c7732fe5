# The corridor of corridor.yaml, loaded from the map_server files that the ROS nodes use (ros/maps/corridor.yaml +
# corridor.pgm, 0.02 m/cell, written by ros/maps/make_corridor.py). They hold the cells that corridor.yaml's shapes
# rasterise to, so both scenarios plan the same chain.
name: corridor_map
description: The L-shaped hallway of corridor.yaml as a map_server map, for Norma at 0.25 m/s
map:
  source: file
  file: ../ros/maps/corridor.yaml
start: {x: 1.0, y: 2.0, theta: 0, yaw_rate: 0}
destination: {x: 9.0, y: 7.0}
robot: {name: norma, rotational_acceleration: 0.2}   # α [rad/s^2], the robot's
planner:
  method: modified
  speed_set: 0
  length_scale: 0.1
  goal_weight: 4
  time_weight: 0.25   # at 0.25 m/s the thesis's 1 would cost as much per metre as d_g gains
  arrival_tolerance: 0.5
  max_iterations: 300
