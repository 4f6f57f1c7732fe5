#!/usr/bin/env python3
"""The corridor with a box that only the laser sees (CTest: RosLaser.unmapped_box).

corridor.launch on the realistic model (command latency 0.05 s, motor lag 0.1 s, wheel noise 0.005 m/s), with
tentacles_sim's laser at 10 Hz and an unmapped box BOX in the simulator's world: the planner's map (/map) does
not hold it, so the planner can know of it only from the scans (its live obstacle layer). The goal GOAL lies
beyond the box along the corridor's first leg; the box leaves 1.3 m of the corridor's 2 m free beside it.
It asserts that
  - the map has no obstacle cell where the box is, and the planner's live layer (live_obstacles) marks it;
  - a scan with a NaN angle and a stale scan are refused, each with a ROS error naming the field and value;
  - the robot arrives at the goal, or stops (blocked), and its footprint never touches the box: the simulator
    reports no contact (~collided; its ~clearance counts the box) and every odometry pose heard keeps the
    footprint clear of the box (rosharness.polygon_box_gap);
  - cmd_vel is safe and continuous (rosharness.command_faults).
The latency from a scan's arrival to the next cmd_vel that reflects it (issue 14 point 5, target 100 ms) is
measured two ways, and reported, not asserted: the planner's own figure on /diagnostics (the wall time from
each scan's arrival at its callback to the first cmd_vel published after a planning step on it), and end to
end by this test, which relays the simulator's scans to the planner (/relay/scan): while the robot drives, it
sends in their place, for 1 s, scans whose every beam ends 0.9 m from the laser (a ring that blocks every
tentacle), and times from sending the first to the first zero cmd_vel it hears.
The figures are printed and written to --output/scan_latency.txt. Real time, about 40 s; a hard deadline
after 120 s.

--recovery adds the session's recovery (RECOVERY: pivot_recovery, and the reverse), with the same assertions: the
robot arrives or stops, and never touches the box, and cmd_vel is safe with the node's own bounds (the reverse
only straight). Where the plain planner stops 7-8 cm before the box, blocked, the recovery's turn on the spot
took the robot round it to the goal in 2 of 4 runs (the others: blocked with no turn free, or no_progress).
--no-ring leaves out the ring (and the end-to-end latency), whose 1 s of blocking scans would start a recovery
of its own (CTest: RosLaser.unmapped_box_recovery runs both).
"""

import math
import os
import sys
import time

import rosharness
from rosharness import Failed, wait_for

GOAL = (6.5, 2.0)
# (x0, y0, x1, y1) [m], on the corridor's lower wall: the footprint driving straight along y = 2 (down to
# y = 1.68) would hit it.
BOX = (3.5, 1.0, 3.8, 1.7)
TOLERANCE = 0.5  # [m], ros/config/norma_corridor.yaml's arrival_tolerance
RING = 0.9  # [m]: the injected scan's every range
DRIVE_BOUND = 60.0  # [s] from the goal to its end (about 22 s of driving)
# --recovery: the planner's further parameters (reverse_test.py's).
RECOVERY = {"pivot_recovery": True, "reverse_distance": 0.3, "reverse_speed": 0.1}


def run(ctx):
    check = ctx.check
    ctx.start_master()
    rospy = ctx.init_node("laser_test")
    from nav_msgs.msg import OccupancyGrid
    from sensor_msgs.msg import LaserScan

    rec = rosharness.Recorder(rospy)
    rec.subscribe()
    goals = rosharness.Goals(rospy, rec)
    scans, live = [], []
    rospy.Subscriber("/live_obstacles", OccupancyGrid, lambda m: live.append(m), queue_size=2)
    fake = rospy.Publisher("/relay/scan", LaserScan, queue_size=5)
    relay = {"ring": None}

    def on_scan(m):
        if len(scans) < 3:
            scans.append(m)
        ring = relay["ring"]
        if ring is None:
            fake.publish(m)
        else:  # the ring in the real scan's place, stamped as it
            ring.header.stamp = m.header.stamp
            fake.publish(ring)
    rospy.Subscriber("/scan", LaserScan, on_scan, queue_size=5)
    poses = []  # every odometry pose heard
    from nav_msgs.msg import Odometry
    rospy.Subscriber("/odom", Odometry, lambda m: poses.append(
        (m.pose.pose.position.x, m.pose.pose.position.y, rosharness.yaw_of(m.pose.pose.orientation))), queue_size=50)

    box = "[[%g, %g, %g, %g]]" % BOX
    extra = {}
    if ctx.args.recovery:  # the session's recovery: turns on the spot, and the straight reverse
        extra["extra_config"] = os.path.join(ctx.tmp, "recovery.yaml")
        with open(extra["extra_config"], "w") as f:
            f.write("".join(f"{k}: {str(v).lower()}\n" for k, v in RECOVERY.items()))
    launch = ctx.launch(scan_rate=10, unmapped_boxes=box, robot_model="realistic", command_latency=0.05,
                        motor_time_constant=0.1, wheel_speed_noise=0.005, planner_scan="/relay/scan", **extra)
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the planner to prepare the map", lambda: any("map of 600 x 500 cells" in m for _, m in rec.infos), 20.0)
    wait_for("laser scans", lambda: len(scans) >= 3, 10.0)
    wait_for("the planner to use the scans", lambda: any("laser scans on /relay/scan" in m for _, m in rec.infos), 10.0)
    started = rec.now()

    # The map does not hold the box.
    grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=10.0)

    def cells_in_box(g):
        res, ox, oy, w = g.info.resolution, g.info.origin.position.x, g.info.origin.position.y, g.info.width
        i0, i1 = int(math.ceil((BOX[0] - ox) / res)), int((BOX[2] - ox) / res)
        j0, j1 = int(math.ceil((BOX[1] - oy) / res)) + 1, int((BOX[3] - oy) / res)  # off the wall's cells
        return [g.data[j * w + i] for j in range(j0, j1) for i in range(i0, i1)]
    in_map = cells_in_box(grid)
    check(in_map and all(v == 0 for v in in_map), "the planner's map holds the box: it must be unmapped")

    # Bad scans: refused, each with an error naming the field and the value.
    template = scans[-1]

    def scan_like(stamp, ranges=None, angle_min=None):
        m = LaserScan()
        m.header.frame_id = template.header.frame_id
        m.header.stamp = stamp
        m.angle_min = template.angle_min if angle_min is None else angle_min
        m.angle_max, m.angle_increment = template.angle_max, template.angle_increment
        m.range_min, m.range_max = template.range_min, template.range_max
        m.ranges = list(template.ranges) if ranges is None else ranges
        return m
    time.sleep(1.1)  # the planner reports refused scans at most once a second (its first may have lacked tf)
    fake.publish(scan_like(rospy.Time.now(), angle_min=float("nan")))
    wait_for("the NaN scan's error", lambda: any("scan refused" in w and "angle_min = nan: must be finite" in w
                                                 for _, w in rec.warnings), 5.0)
    time.sleep(1.1)  # the planner warns about one input at most once a second
    fake.publish(scan_like(rospy.Time.now() - rospy.Duration(2.0)))
    wait_for("the stale scan's error", lambda: any("scan refused" in w and "stale" in w for _, w in rec.warnings),
             5.0)
    with rec.lock:
        ctx.summary["refused scans"] = [w for _, w in rec.warnings if "scan refused" in w][:2]

    # The goal.
    n = goals.drive(*GOAL)

    # End to end: a ring of returns 0.9 m from the laser, while the robot drives straight before the box.
    end_to_end = None
    if ctx.args.no_ring:  # only the box: what the recovery makes of it
        sent, sent_wall = rec.now(), time.monotonic()
    else:
        wait_for("the robot to pass x = 1.6 m", lambda: rec.odom[1] > 1.6, 20.0)
        wait_for("a driving command", lambda: any(v > 0.0 for _, v, _ in rec.commands(since=rec.now() - 0.1)), 5.0)
        ring = scan_like(rospy.Time.now() - rospy.Duration(0.03), ranges=[RING] * len(template.ranges))
        sent = rec.now()
        sent_wall = time.monotonic()
        fake.publish(ring)
        relay["ring"] = ring  # and in the place of the simulator's scans, for 1 s
        try:
            zero_at = wait_for("zero cmd_vel after the ring", lambda: rosharness.first_zero_after(rec.commands(), sent),
                               3.0)
        except Failed:
            with rec.lock:
                after = [c for c in rec.cmd if c[0] >= sent - 0.1][:8]
                statuses = [(round(t - sent, 3), s) for t, s in rec.status if t >= sent - 1.0]
            raise Failed(f"no zero cmd_vel within 3 s of the ring scan; cmd_vel from 0.1 s before it {after}, "
                         f"statuses {statuses}")
        end_to_end = zero_at - sent
        time.sleep(max(0.0, 1.0 - (time.monotonic() - sent_wall)))
        relay["ring"] = None
        check(any(s.startswith("blocked") for t, s in rec.status if t >= sent),
              "the ring did not block the planner (no blocked status)")

    # On to the goal, or a stop; the footprint never touches the box.
    def ended():
        with rec.lock:
            last = rec.status[-1][1] if rec.status else ""
        if last.startswith(("arrived", "failed")):
            return last
        recent = rec.commands(since=rec.now() - 3.0)
        if last.startswith("blocked") and rec.now() - sent > 4.0 and recent and all(v == 0.0 for _, v, _ in recent):
            return last  # stopped for good before the box
        return None
    end = wait_for("the goal to end, or the robot to stop", ended, DRIVE_BOUND - (time.monotonic() - sent_wall))
    ctx.summary["planner"] = end
    ctx.summary["reverse commands heard"] = sum(1 for c in rec.commands(since=sent) if c[1] < 0.0)
    time.sleep(0.5)
    x, y = rec.odom[1], rec.odom[2]
    distance = math.hypot(GOAL[0] - x, GOAL[1] - y)
    ctx.summary["final distance to the goal [m]"] = round(distance, 3)
    check(end.startswith("arrived") or abs(rec.odom[4]) < 0.01, f"the run ended without arriving or stopping: {end}")
    if end.startswith("arrived"):
        check(distance <= TOLERANCE, f"arrived {distance:.3f} m from the goal")
    gaps = [rosharness.polygon_box_gap(rosharness.footprint_at(*p), BOX) for p in list(poses)]
    least = min(gaps)
    ctx.summary["least gap between the footprint and the box, from odometry [m]"] = round(least, 3)
    ctx.summary["odometry poses checked"] = len(gaps)
    check(least > 0.0, f"the footprint touched the box (gap {least:.3f} m)")
    check(rec.collided is False, f"the simulator reports a contact of the footprint (collided = {rec.collided})")
    ctx.summary["simulator's least clearance (walls and box) [m]"] = (
        None if rec.clearance is None else round(rec.clearance, 4))
    passing = [p for p in poses if BOX[0] - 0.5 <= p[0] <= BOX[2] + 0.5]
    if passing:
        ctx.summary["lowest y of the axle beside the box [m]"] = round(min(p[1] for p in passing), 3)

    # What the laser showed the planner: the box in its live layer.
    if check(live, "nothing on /live_obstacles"):
        seen = max(sum(1 for v in cells_in_box(g) if v == 100) for g in live)
        ctx.summary["live layer: most box cells marked at once"] = seen
        check(seen >= 5, f"the live layer never marked the box ({seen} cells)")

    rosharness.check_cmd_vel(ctx, rec, started)
    check(rec.diagnostic("callback errors") == "0", f"callback errors: {rec.diagnostic('callback errors')}")
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")

    # The latency (issue 14 point 5): reported, not asserted.
    keys = ("scans integrated", "mean scan integration [ms]", "max scan integration [ms]", "scan to cmd_vel count",
            "mean scan to cmd_vel [ms]", "max scan to cmd_vel [ms]", "max step [ms]", "mean step [ms]")
    internal = {k: rec.diagnostic(k) for k in keys}
    check(int(internal["scan to cmd_vel count"] or 0) > 0, "the planner measured no scan-to-cmd_vel latency")
    lines = [f"scan arrival -> next cmd_vel that reflects it (issue 14 point 5, target <= 100 ms)",
             "end to end (this test publishes a blocking scan, hears the first zero cmd_vel): " +
             ("not measured (--no-ring)" if end_to_end is None else f"{end_to_end * 1000:.1f} ms")]
    lines += [f"planner's /diagnostics: {k}: {v}" for k, v in internal.items()]
    ctx.summary["latency"] = lines
    os.makedirs(ctx.args.output, exist_ok=True)
    with open(os.path.join(ctx.args.output, "scan_latency.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")


def add_arguments(parser):
    parser.add_argument("--output", required=True, help="where scan_latency.txt goes")
    parser.add_argument("--no-ring", action="store_true", help="without the ring scan (and its latency)")
    parser.add_argument("--recovery", action="store_true",
                        help="with the session's recovery (turns on the spot, the reverse): RECOVERY")


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], add_arguments, deadline=120.0))
