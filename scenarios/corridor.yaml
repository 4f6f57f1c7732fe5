# A wheelchair-scale L-shaped hallway, 2 m wide, like the thesis's LIDAR corridor (Fig. 7.1). The pattern is scaled
# to a tenth of the car-sized lengths (set 0: 0.8-2.8 m tentacles, tightest radius 0.42 m) at 0.25 m/s.
name: corridor
description: An L-shaped hallway, 2 m wide, for Norma at 0.25 m/s
map:
  source: geometry
  width: 12
  height: 10
  resolution: 0.02
  shapes:
    - rectangle: {x: 6, y: 0.5, length: 12, width: 1}      # below the first leg
    - rectangle: {x: 4, y: 6.5, length: 8, width: 7}       # inside the corner
    - rectangle: {x: 11, y: 5, length: 2, width: 10}       # outside the second leg
    - rectangle: {x: 9, y: 9.5, length: 2, width: 1}       # the hallway's far end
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
