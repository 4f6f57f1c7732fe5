#!/usr/bin/env python3
"""The recovery's reverse on ROS (CTest: RosReverse.<case>): Norma in a dead end that only a reverse gets it out
of, on the realistic model (command latency 0.05 s, motor lag 0.1 s, wheel noise 0.005 m/s).

The test writes its own map (ROS map_server format, 0.02 m/cell): a room (x in [1.9, 5.8], y in [0.2, 3.8]) with
a pocket off its west side, 0.88 m wide (y in [1.56, 2.44]) and 1.4 m deep (x in [0.5, 1.9]). Norma (0.915 x
0.635 m, padded by 0.05 m by ros/config/norma_corridor.yaml) starts at (1.1, 2.0) facing the pocket's end wall,
14 cm ahead of its front: every tentacle is blocked, and no turn on the spot is free (15 degrees already swings a
padded corner 0.486 m off the axle's line, past the pocket's half width of 0.44 m). The planner runs the
session's recovery (pivot_recovery, reverse_distance 0.3 m, reverse_speed 0.1 m/s, as a further parameter
file), and the goal is (4.5, 1.0) in the room.

  dead_end      the way back is free: the robot reverses (cmd_vel (-0.1, 0), status "recovery: reversing"), out
                of the pocket, and then arrives at the goal;
  wall_behind   the same map with a wall across the pocket 8 cm behind the robot's back (the padded footprint
                swept back is free for 3 cm, less than the shortest reverse, 5 cm, and its 5 cm stop allowance):
                no backward cmd_vel is ever sent, the robot stays where it is, and the status says that no turn
                nor a reverse is free.

Both assert that the simulator never finds the footprint in contact, that cmd_vel is safe and continuous with the
node's own bounds (rosharness.command_faults, which admits -reverse_speed only straight), and that at every
odometry pose heard while the last command was a reverse, the bare footprint moved a further 5 cm back (the
allowance the session keeps for the stop) still clears every wall of the map: the way back was free, checked on
the test's own geometry, not the planner's. Real time, 30-60 s; a hard deadline after 120 s.
"""

import math
import os
import sys
import time

import rosharness
from rosharness import Failed, wait_for

RESOLUTION = 0.02  # [m/cell]
SIZE = (6.0, 4.0)  # [m]
# The occupied boxes (x0, y0, x1, y1) [m]: their union is everything but the room and the pocket. Every edge is on
# a cell edge, so the map's occupied cells are exactly these.
WALLS = [
    (0.0, 0.0, 6.0, 0.2), (0.0, 3.8, 6.0, 4.0), (5.8, 0.0, 6.0, 4.0),  # the room's south, north and east
    (0.0, 0.2, 1.9, 1.56), (0.0, 2.44, 1.9, 3.8),  # beside the pocket
    (0.0, 1.56, 0.5, 2.44),  # the pocket's end
]
WALL_BEHIND = (1.64, 1.56, 1.7, 2.44)  # wall_behind: 8.25 cm behind the bare footprint's back (x = 1.5575)
START = (1.1, 2.0, math.pi)
GOAL = (4.5, 1.0)
TOLERANCE = 0.5  # [m], ros/config/norma_corridor.yaml's arrival_tolerance
REVERSE_SPEED = 0.1  # [m/s]
STOP_ALLOWANCE = 0.05  # [m], the session's kReverseStopAllowance
RECOVERY = {"pivot_recovery": True, "reverse_distance": 0.3, "reverse_speed": REVERSE_SPEED}
DRIVE_BOUND = 80.0  # [s] from the goal to its end (dead_end: about 35 s)


def write_map(folder, walls):
    """The map as map_server reads it: a cell is occupied when its centre lies in a wall."""
    width, height = round(SIZE[0] / RESOLUTION), round(SIZE[1] / RESOLUTION)

    def occupied(x, y):
        return any(x0 <= x <= x1 and y0 <= y <= y1 for x0, y0, x1, y1 in walls)
    rows = []
    for row in range(height):  # row 0 is the picture's top: the largest y
        y = (height - 1 - row + 0.5) * RESOLUTION
        rows.append(bytes(0 if occupied((i + 0.5) * RESOLUTION, y) else 254 for i in range(width)))
    with open(os.path.join(folder, "dead_end.pgm"), "wb") as f:
        f.write(f"P5\n{width} {height}\n255\n".encode() + b"".join(rows))
    path = os.path.join(folder, "dead_end.yaml")
    with open(path, "w") as f:
        f.write(f"image: dead_end.pgm\nresolution: {RESOLUTION}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
    return path


def run(ctx):
    check = ctx.check
    case = ctx.args.case
    walls = WALLS + ([WALL_BEHIND] if case == "wall_behind" else [])
    map_file = write_map(ctx.tmp, walls)
    extra = os.path.join(ctx.tmp, "recovery.yaml")
    with open(extra, "w") as f:
        f.write("".join(f"{k}: {str(v).lower()}\n" for k, v in RECOVERY.items()))

    ctx.start_master()
    rospy = ctx.init_node("reverse_test")
    from nav_msgs.msg import Odometry
    rec = rosharness.Recorder(rospy)
    rec.subscribe()
    goals = rosharness.Goals(rospy, rec)
    poses = []  # (t, x, y, theta, the last command's v) at every odometry message

    def on_odom(m):
        last = rec.cmd[-1][1] if rec.cmd else 0.0
        p = m.pose.pose
        poses.append((rec.now(), p.position.x, p.position.y, rosharness.yaw_of(p.orientation), last))
    rospy.Subscriber("/odom", Odometry, on_odom, queue_size=50)

    launch = ctx.launch(map_file=map_file, extra_config=extra, start_x=START[0], start_y=START[1],
                        start_theta=START[2], robot_model="realistic", command_latency=0.05,
                        motor_time_constant=0.1, wheel_speed_noise=0.005)
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the planner to prepare the map", lambda: any("map of 300 x 200 cells" in m for _, m in rec.infos),
             20.0)
    # The node says so on /diagnostics (once a second), not only in its start-up log line, which /rosout does
    # not latch: a subscriber that connects after the node has logged it never hears it (so it was lost in
    # the sanitizer build, whose node starts sooner relative to the test's subscriptions).
    wait_for("the node's reverse bound on /diagnostics",
             lambda: rec.diagnostic("max command reverse speed [m/s]") == "0.1", 20.0)
    started = rec.now()
    n = goals.drive(*GOAL)
    sent = rec.now()

    if case == "dead_end":
        end = goals.next_status(n, ("arrived", "failed"), DRIVE_BOUND)
        ctx.summary["planner"] = end
        check(end.startswith("arrived"), f"the goal was not reached: {end}")
        x, y = rec.odom[1], rec.odom[2]
        ctx.summary["final distance to the goal [m]"] = round(math.hypot(GOAL[0] - x, GOAL[1] - y), 3)
        reversing = [c for c in rec.commands(since=sent) if c[1] < 0.0]
        ctx.summary["reverse commands heard"] = len(reversing)
        check(len(reversing) >= 10, f"only {len(reversing)} reverse commands were heard")
        with rec.lock:
            reverses = [s for _, s in rec.status[n:] if s.startswith("recovering") and "reversing" in s]
        ctx.summary["reversing statuses"] = len(reverses)
        check(reverses, "no status said that the robot reverses")
        # Out of the pocket backwards: the axle passed its mouth while still facing into it.
        backed = [p for p in poses if p[0] >= sent and math.cos(p[3]) < -0.9]
        ctx.summary["farthest east while facing west [m]"] = round(max(p[1] for p in backed), 3) if backed else None
        check(backed and max(p[1] for p in backed) > 1.9, "the robot did not back out of the pocket")
    else:
        def refused():
            with rec.lock:
                return next((s for _, s in rec.status[n:] if s.startswith("blocked") and "nor a reverse" in s),
                            None)
        end = wait_for("the status that no turn nor reverse is free", refused, 20.0)
        ctx.summary["planner"] = end
        time.sleep(5.0)  # the planner goes on trying at 10 Hz: still nothing backwards
        check(not [c for c in rec.commands(since=sent) if c[1] < 0.0], "a reverse was sent with a wall behind")
        check(rec.diagnostic("reverse commands") == "0",
              f"the planner counts {rec.diagnostic('reverse commands')} reverse commands")
        moved = max(math.hypot(p[1] - START[0], p[2] - START[1]) for p in poses)
        ctx.summary["farthest from the start [m]"] = round(moved, 4)
        check(moved < 0.02, f"the robot moved {moved:.3f} m with nowhere to go")

    # Every pose heard while reversing: the bare footprint moved a further STOP_ALLOWANCE back is clear.
    least = math.inf
    for t, x, y, theta, v in poses:
        if v < 0.0:
            back = (x - STOP_ALLOWANCE * math.cos(theta), y - STOP_ALLOWANCE * math.sin(theta), theta)
            least = min(least, min(rosharness.polygon_box_gap(rosharness.footprint_at(*back), w) for w in walls))
    if math.isfinite(least):
        ctx.summary["least gap behind a reversing footprint, 5 cm further back [m]"] = round(least, 4)
        check(least > 0.0, f"the robot reversed where the way back was not free (gap {least:.3f} m)")
    gaps = [min(rosharness.polygon_box_gap(rosharness.footprint_at(x, y, th), w) for w in walls)
            for _, x, y, th, _ in poses]
    ctx.summary["least gap between the footprint and a wall, from odometry [m]"] = round(min(gaps), 4)
    check(min(gaps) > 0.0, f"the footprint touched a wall (gap {min(gaps):.3f} m)")
    check(rec.collided is False, f"the simulator reports a contact of the footprint (collided = {rec.collided})")
    rosharness.check_cmd_vel(ctx, rec, started)
    check(rec.diagnostic("max command reverse speed [m/s]") == "0.1",
          f"the node's reverse bound is {rec.diagnostic('max command reverse speed [m/s]')}")
    check(rec.diagnostic("callback errors") == "0", f"callback errors: {rec.diagnostic('callback errors')}")
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")


def add_arguments(parser):
    parser.add_argument("--case", required=True, choices=("dead_end", "wall_behind"))


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], add_arguments, deadline=120.0))
