# Norma (Permobil C300) at wheelchair scale, as scenarios/corridor.yaml plans it: speed set 0 (0.25 m/s), the
# pattern's lengths and radii at a tenth of the car-sized defaults (set 0: 0.8-2.8 m tentacles, tightest radius
# 0.42 m), alpha = 0.2 rad/s^2, alpha2 = 0.25. Loaded into tentacles_planner's private namespace by
# corridor.launch and robot.launch; the node's own defaults stay the library's.
method: modified
speed_set: 0
rotational_acceleration: 0.2
speed_scale: 1.0
length_scale: 0.1
sigma: 0.4
goal_weight: 4.0
time_weight: 0.25        # at 0.25 m/s the thesis's 1 would cost as much per metre as d_g gains
arrival_tolerance: 0.5
max_iterations: 300
robot: norma             # 0.915 x 0.635 m, centred on the drive axle
footprint: [[-0.4575, -0.3175], [0.4575, -0.3175], [0.4575, 0.3175], [-0.4575, 0.3175]]
track_width: 0.54        # the library's assumption for Norma: measure yours
# Beyond the scenario: the tentacles are checked with the footprint grown by this much on every side. The
# thesis's selection accepts a tentacle that grazes a wall, and a real robot (or the simulator fed by 50 Hz
# odometry) strays a few millimetres from it; 0 gives the scenario's footprint exactly.
footprint_padding: 0.05
