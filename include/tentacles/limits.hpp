#pragma once

// The library's range: every numeric input is checked against these before any work starts, and the sizes
// that inputs imply (panels, samples, points, poses, cells, runs) against the work bounds, so that no input
// can make the library hang, exhaust memory or wrap an integer. docs/limits.md explains each choice.

namespace tentacles {

// Motion: what a wheelchair, a robot or a car can do, with room to spare.
inline constexpr double kMaxCoordinate = 1e8;  // |x|, |y| of any position, pose or map corner [m] (UTM fits)
inline constexpr double kMinSpeed = 0.01;      // the slowest tentacle or speed set [m/s]
inline constexpr double kMaxSpeed = 50.0;      // the fastest tentacle, speed set or command [m/s]
inline constexpr double kMaxYawRate = 10.0;    // |ω| of any state, tentacle or command [rad/s]
inline constexpr double kMinRotationalAcceleration = 0.01;   // α [rad/s^2]
inline constexpr double kMaxRotationalAcceleration = 100.0;  // α [rad/s^2]
inline constexpr double kMaxTentacleLength = 1000.0;         // [m]
inline constexpr double kMinZoom = 0.01;                     // β and σ [-]

// The pattern and the planner.
inline constexpr int kMaxSpeedSets = 100;
inline constexpr int kMaxTentaclesPerSet =
    201;  // odd; beyond ~100 a side the radii only repeat the straight one
inline constexpr double kMaxExponent = 10.0;           // speed_exponent, seed_radius_exponent [-]
inline constexpr double kMaxRadiusGrowth = 10.0;       // ρ [-]
inline constexpr double kMaxScale = 100.0;             // speed_scale, length_scale [-]
inline constexpr double kMaxArrivalTolerance = 100.0;  // [m]
inline constexpr int kMaxIterations = 10000;           // tentacles in one plan (and the progress window)
inline constexpr double kMinControlPeriod = 0.001;     // [s], when quantising lengths (0 = off)
inline constexpr double kMaxControlPeriod = 1.0;       // [s]
inline constexpr double kMaxWeight = 1e6;              // of a critic
// Issue 13 points 3 and 4 (d): the stopping distance that partial tentacles and the braking check keep free.
inline constexpr double kMaxStopMargin = 10.0;             // [m]
inline constexpr double kMinBrakingDeceleration = 0.01;    // when set (0 = no braking check) [m/s^2]
inline constexpr double kMaxBrakingDeceleration = 1000.0;  // as a robot model's braking [m/s^2]
inline constexpr double kMaxBrakingLatency = 10.0;         // [s]

// The robot.
inline constexpr int kMaxFootprintVertices = 64;
inline constexpr double kMaxFootprintExtent = 50.0;  // |x|, |y| of a footprint vertex in the body frame [m]
inline constexpr double kMinTrackWidth = 0.01;       // [m]
inline constexpr double kMaxTrackWidth = 10.0;       // [m]
inline constexpr double kMaxTopSpeed = kMaxSpeed;    // a robot's top speed, 0 = none [m/s]

// The map.
inline constexpr double kMinResolution = 0.001;  // [m/cell]
inline constexpr double kMaxResolution = 10.0;   // [m/cell]
inline constexpr double kMaxCells = 1e9;         // width x height of one grid
inline constexpr double kMaxShapeSize = 1e9;     // a circle's radius, a rectangle's sides [m]
inline constexpr int kMaxRandomObstacles = 1000;

// The simulator and the experiments.
inline constexpr double kMinControlRate = 1.0;            // [Hz]
inline constexpr double kMaxControlRate = 1000.0;         // [Hz]
inline constexpr int kMaxSubsteps = 100000;               // recorded poses per control tick
inline constexpr double kMaxAdvance = 10.0;               // one DifferentialDriveSimulator::advance [s]
inline constexpr double kMaxDelay = 10.0;                 // command latency and motor time constant [s]
inline constexpr double kMaxWheelAcceleration = 1000.0;   // [m/s^2]
inline constexpr double kMaxLinearAcceleration = 1000.0;  // a robot model's acceleration and braking [m/s^2]
inline constexpr double kMaxWheelSpeedNoise = 10.0;       // standard deviation [m/s]
inline constexpr int kMaxSweepMaps = 100000;
inline constexpr int kMaxSweepJobs = 256;
inline constexpr double kMaxSweepRuns = 1e6;  // maps x speed sets x 2 methods

// The closed loop and the safety experiment.
inline constexpr int kMaxTicksPerReplan = 1000;
inline constexpr double kMaxLoopTime =
    1e4;  // robot time of one closed-loop run, and its progress timeout [s]
inline constexpr double kMaxLoopTicks = 1e7;         // control ticks of one closed-loop run
inline constexpr double kMaxClearanceLimit = 10.0;   // how far the closest approach is measured [m]
inline constexpr double kMaxSafetyMapSide = 1000.0;  // [m]
inline constexpr int kMaxSafetyWalls = 100;
inline constexpr int kMaxSafetyCases = kMaxSweepMaps;  // each case's seed is sweep_map_seed's
inline constexpr double kMaxSafetyRuns = 1e6;          // cases x methods x models x robots

// A planning session.
inline constexpr double kMaxCommitmentTolerance = 10.0;  // off the committed tentacle [m]
// Issue 13 points 2 and 5: the footprint's safety margin, the turn on the spot, the final approach.
inline constexpr double kMaxFootprintMargin = 1.0;          // PlannerConfig::footprint_margin [m]
inline constexpr double kMaxFinalApproachDistance = 100.0;  // PlannerConfig::final_approach_distance [m]
inline constexpr double kMaxYawTolerance = 1.0;             // PlannerConfig::yaw_tolerance [rad]
// Issue 13 point 7 (MRPB): the footprint's growth between a sweep's samples, when set.
inline constexpr double kMinSweepMargin = 0.001;  // PlannerConfig::sweep_margin [m]
inline constexpr double kMaxSweepMargin = 1.0;    // [m]
// Issue 13 points 5 and 7: the recovery's straight reverse (PlannerConfig::reverse_distance) [m].
inline constexpr double kMaxReverseDistance = 10.0;
// The loop modes (replanning.hpp).
inline constexpr double kMaxReplanDeviation = 10.0;  // D, the path error that triggers a re-plan [m]
inline constexpr int kMaxReplans = 100000;           // re-plans of one run
inline constexpr double kMaxFollowerGain = 100.0;    // PlanFollower's lateral [1/m^2] and heading [1/m] gains

// Method::dwa, the dynamic window approach (issue 13, point 6's peer; dwa.hpp)
inline constexpr int kMaxDwaSamples = 100;           // vx_samples, vth_samples each
inline constexpr double kMaxDwaSimTime = 60.0;       // sim_time [s]
inline constexpr double kMinDwaGranularity = 0.001;  // sim_granularity [m]
inline constexpr double kMaxDwaGranularity = 1.0;    // [m]
inline constexpr double kMaxDwaInflation = 10.0;     // inflation_radius [m]
inline constexpr double kMaxDwaCostScaling = 100.0;  // cost_scaling_factor [1/m]
inline constexpr double kMaxDwaForwardPoint = 10.0;  // forward_point_distance [m]

// Work bounds: what one call may cost at most; a request beyond them is an InvalidArgument.
inline constexpr int kMaxQuadraturePanels = 65536;  // of one clothoid advance (8 nodes each)

// Issue 13 point 4 (a): the speed transient of a modified tentacle.
inline constexpr double kMinLinearAcceleration = 0.01;  // its linear acceleration and deceleration [m/s^2]
inline constexpr double kMaxStartCurvature = 1000.0;    // |ω0| / v0 at its start, a radius of 1 mm [1/m]

inline constexpr double kMaxSweepSamples = 1e6;     // lattice samples of one collision sweep
inline constexpr double kMaxTentacleSamples = 1e6;  // points of one Tentacle::sample
inline constexpr double kMaxPathPoints = 1e7;       // points of one path_points
inline constexpr double kMaxExecutionPoses = 1e7;   // recorded poses (ticks x sub-steps) of one execution
inline constexpr double kMinArrivalStep =
    1e-4;  // first_arrival's least step: <= L / 1e-4 + 2 evaluations [m]

// The navigation benchmarks' rules (nav_metrics.hpp, issue 13 point 6).
inline constexpr double kMaxGoalRadius = kMaxArrivalTolerance;    // NavRules::goal_radius [m]
inline constexpr double kMaxSafetyDistance = kMaxClearanceLimit;  // NavRules::safety_distance [m]

// Issue 14 point 2: the simulator's crowd and laser (crowd.hpp).
inline constexpr int kMaxCrowd = 1000;                  // CrowdParams::people, unmapped
inline constexpr double kMaxPersonRadius = 5.0;         // [m]
inline constexpr double kMaxPersonSpeed = 10.0;         // [m/s]
inline constexpr double kMaxCrowdDistance = 1000.0;     // path lengths, keep_clear [m]
inline constexpr double kMaxCrowdObstacleSize = 100.0;  // obstacle sizes, route_offset, keep_passable [m]
inline constexpr int kMaxLidarBeams = 100000;           // LidarParams::beams
inline constexpr double kMaxLidarRange = 1000.0;        // range_max [m]
inline constexpr double kMaxLidarNoise = 10.0;          // range_noise, a standard deviation [m]
inline constexpr double kMaxMovingSpeed = 10.0;         // CrowdLoopParams::moving_speed [m/s]
inline constexpr double kMaxPause = 3600.0;             // CrowdParams::max_pause, yield_time [s]

// Issue 14 point 1: range scans and the live obstacle layer (range_scan.hpp, live_layer.hpp).
inline constexpr int kMaxScanBeams = 100000;      // ranges of one RangeScan (a 0.0036° LIDAR over 360°)
inline constexpr double kMaxScanRange = 1000.0;   // RangeScan::range_max, the layer's ranges [m]
inline constexpr double kMaxDecayTime = 3600.0;   // LiveLayerParams::decay_time [s]
inline constexpr double kMaxDistanceCap = 100.0;  // LiveLayerParams::distance_cap [m]
inline constexpr int kMaxDistanceCapCells = 256;  // LiveLayerParams::distance_cap on the map's cells
inline constexpr double kMaxScanRayCells = 1e8;   // cells that one scan's beams may cross (a work bound)
inline constexpr double kMaxSegmentCells = 4e6;   // |dx| + |dy| of one cells_crossed segment [cells]

}  // namespace tentacles
