#!/usr/bin/env python3
"""Faults injected into tentacles_planner, one per run (CTest: RosFault.<fault>).

corridor.launch runs the simulated robot and the planner with the pose taken from the odometry (odom_frame:=map),
and the planner listening to /faulty/odom and /faulty/map: this test sits in between, relays the simulator's
odometry and map, and injects the fault once the robot drives toward (9, 7). Each fault asserts, from what a
subscriber hears, that cmd_vel stays safe (finite, 0 or v_k, within the node's yaw-rate bound, a yaw rate ramped at
alpha, zero when it must be) and continuous (no gap over rosharness.MAX_CMD_GAP), and that the node keeps running
(it still publishes at the control rate, reports no internal error, and drives a goal again afterwards).

  odom_stops          the odometry stops for 1.5 s: zero within ~odom_timeout + 0.2 s, driving again after
  odom_jump           one message 10 m off is refused (the robot drives on); then the odometry stays 10 m off:
                      the goal fails within 0.25 s ("jumped"), zero after; back to normal, a goal drives again
  odom_out_of_order   for 2 s pairs of messages swapped and some repeated: refused, the robot drives on unstopped
  odom_nan            for 1 s NaN or inf in the yaw rate, the speed, the position, the orientation: zero within
                      ~odom_timeout + 0.2 s and while they last, driving again after (odom_nan_thesis: in thesis
                      mode, which used to drive on blind)
  odom_huge_yaw_rate  a 0.2 s burst of twist.angular.z = 1e4 (which froze the node for 7.4 s): refused, no gap in
                      cmd_vel, the robot drives on
  map_obstacle        the map is replaced by one with a wall across the corridor 2.5 m ahead: the robot stops
                      before its footprint reaches the wall, and stays stopped
  map_obstacle_partial  ... by one with a block 1.8 m ahead, across the robot's way but with room above it: the
                      robot re-plans around it, and its footprint never touches it
  map_huge            a 4000 x 4000 map holding the corridor: the planning thread takes seconds to prepare it,
                      cmd_vel goes on at its rate meanwhile (zero once the last plan is 0.5 s old), and the
                      robot drives on on the new map
  goal_replaced       a new goal 2.5 m ahead replaces (9, 7): the robot arrives at the new one
  goal_rejected       goals inside a wall, with a NaN coordinate, in an unknown frame, each sent while driving:
                      rejected with the reason, and each stops the robot within 0.2 s
  goal_cancelled      ~cancel while driving: zero within 0.2 s, status cancelled
  step_deadline       ~step_deadline 0.1 ms, which every step misses: the robot never moves, the misses are
                      counted on /diagnostics and reported on ~status
  plan_deadline       thesis mode, ~plan_deadline 0.1 ms: the goal fails with the reason, zero throughout
Real time, 8-20 s each; a hard deadline stops a run after 90 s.
"""

import copy
import io
import math
import re
import struct
import sys
import threading
import time

import rosharness
from rosharness import Failed, wait_for

GOAL = (9.0, 7.0)
ODOM_TIMEOUT = 0.5  # [s], corridor.launch's
STALE_STOP = ODOM_TIMEOUT + 0.2  # [s]: zero cmd_vel at most this long after the last good odometry
EVENT_STOP = 0.2  # [s]: zero cmd_vel at most this long after a cancel or a rejected goal (6 control periods)
JUMP_STOP = 0.25  # [s]: zero cmd_vel at most this long after the odometry jumps for good
RESUME = 1.5  # [s]: driving again at most this long after the inputs are good again

FAULTS = ("odom_stops", "odom_jump", "odom_out_of_order", "odom_nan", "odom_nan_thesis", "odom_huge_yaw_rate",
          "map_obstacle", "map_obstacle_partial", "map_huge", "goal_replaced", "goal_rejected", "goal_cancelled",
          "step_deadline", "plan_deadline")


class Injector:
    """Relays the simulator's /odom and /map to the planner's /faulty/odom and /faulty/map, through `fault`: a
    function of the message that returns the messages to send instead (none, it, a changed copy, several)."""

    def __init__(self, rospy):
        from nav_msgs.msg import OccupancyGrid, Odometry
        self.rospy = rospy
        self.lock = threading.Lock()
        self.fault = None
        self.relayed = 0
        self.map = None
        self.odom_pub = rospy.Publisher("/faulty/odom", Odometry, queue_size=20)
        self.map_pub = rospy.Publisher("/faulty/map", OccupancyGrid, queue_size=1, latch=True)
        rospy.Subscriber("/odom", Odometry, self.on_odom, queue_size=20)
        rospy.Subscriber("/map", OccupancyGrid, self.on_map, queue_size=1)

    def on_odom(self, m):
        with self.lock:
            out = [m] if self.fault is None else self.fault(m)
            try:
                for message in out:
                    self.odom_pub.publish(message)
            except self.rospy.ROSException:  # the test is over and rospy shutting down
                return
            self.relayed += 1

    def on_map(self, m):
        with self.lock:
            if self.map is None:
                self.map = m
                self.map_pub.publish(m)

    def set(self, fault):
        with self.lock:
            self.fault = fault


def cycle(corruptions):
    """A fault that applies the corruptions in turn, one per message, to a copy."""
    count = [0]

    def fault(m):
        bad = copy.deepcopy(m)
        corruptions[count[0] % len(corruptions)](bad)
        count[0] += 1
        return [bad]
    return fault


def run(ctx):
    fault = ctx.args.fault
    check = ctx.check
    thesis = fault in ("odom_nan_thesis", "plan_deadline")
    ctx.binary("tentacles_planner")
    ctx.binary("tentacles_sim")
    ctx.start_master()
    rospy = ctx.init_node("fault_test")
    from std_msgs.msg import Empty
    injector = Injector(rospy)  # the first to subscribe /map: rospy hands a latched message to the first callback
    rec = rosharness.Recorder(rospy)
    rec.subscribe()
    goals = rosharness.Goals(rospy, rec)
    cancel = rospy.Publisher("/tentacles_planner/cancel", Empty, queue_size=1)

    extra = {}
    if fault == "step_deadline":
        extra = {"step_deadline": 0.0001}
    elif fault == "plan_deadline":
        extra = {"plan_deadline": 0.0001}
    arguments = {"mode": "thesis" if thesis else "receding_horizon", "odom_frame": "map",
                 "planner_odom": "/faulty/odom", "planner_map": "/faulty/map", "odom_timeout": ODOM_TIMEOUT}
    if extra:
        path = f"{ctx.tmp}/extra.yaml"
        with open(path, "w") as f:
            f.write("".join(f"{key}: {value}\n" for key, value in extra.items()))
        arguments["extra_config"] = path
    launch = ctx.launch(**arguments)
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the map relayed to the planner", lambda: injector.map is not None, 10.0)
    wait_for("the planner to prepare the map", lambda: any("map of 600 x 500 cells" in m for _, m in rec.infos), 30.0)
    wait_for("the planner's subscriptions", lambda: goals.publisher.get_num_connections() > 0
             and injector.odom_pub.get_num_connections() > 0 and cancel.get_num_connections() > 0, 10.0)
    wait_for("odometry relayed to the planner", lambda: injector.relayed > 10, 10.0)
    started = rec.now()

    send, next_status = goals.send, goals.next_status

    def drive(goal=GOAL, timeout=10.0):
        """Sends the goal until the planner accepts it (its odometry subscription may connect late)."""
        end = time.monotonic() + timeout
        while True:
            n, at = send(*goal)
            s = next_status(n, ("driving", "rejected", "failed"), 10.0)
            if s.startswith("driving"):
                return n, at
            if time.monotonic() > end or "no odometry" not in s:
                raise Failed(f"the goal {goal} was not accepted: {s}")
            time.sleep(0.3)

    def moving_after(t0, within=RESUME):
        return wait_for(f"cmd_vel driving again within {within} s",
                        lambda: any(v != 0.0 for _, v, _ in rec.commands(since=t0)), within, clock=rec.now)

    def stop_latency(t0, bound, what):
        """Zero within `bound` of t0: the latency, also in the summary."""
        zero_at = wait_for(f"zero cmd_vel after {what}",
                           lambda: rosharness.first_zero_after(rec.commands(), t0), bound + 1.0, clock=rec.now)
        latency = zero_at - t0
        ctx.summary[f"zero cmd_vel after {what} [s]"] = round(latency, 3)
        check(latency <= bound, f"cmd_vel became zero {latency:.3f} s after {what}, more than {bound} s")
        return zero_at

    def all_zero(t0, t1, what):
        heard = rec.commands(t0, t1)
        check(len(heard) >= 0.8 * rosharness.CONTROL_RATE * (t1 - t0) - 1,
              f"only {len(heard)} cmd_vel messages in the {t1 - t0:.2f} s {what}")
        moving = [c for c in heard if c[1] != 0.0 or c[2] != 0.0]
        check(not moving, f"cmd_vel was not zero {what}: {moving[:3]}")

    def all_driving(t0, t1, what):
        heard = rec.commands(t0, t1)
        stopped = [c for c in heard if c[1] == 0.0]
        check(heard and not stopped, f"the robot stopped {what}: {len(stopped)} of {len(heard)} commands zero")

    def refused(kind="odometry"):
        return int(rec.diagnostic(f"refused {kind}", "0"))

    def wait_diagnostics(predicate, what, timeout=3.0):
        return wait_for(what, predicate, timeout, clock=rec.now)

    def until_x(x, timeout=20.0):
        wait_for(f"the robot to pass x = {x} m", lambda: rec.odom and rec.odom[1] > x, timeout, clock=rec.now)

    # --- the fault -------------------------------------------------------------------------------------------
    if fault == "step_deadline":
        n, at = send(*GOAL)
        s = next_status(n, ("stopped", "rejected", "failed"), 10.0)
        check("missed ~step_deadline" in s, f"the status did not report the missed deadline: {s}")
        time.sleep(2.0)
        all_zero(at, rec.now(), "while every step missed its deadline")
        missed = wait_diagnostics(lambda: int(rec.diagnostic("missed deadlines", "0")) >= 10 and
                                  int(rec.diagnostic("missed deadlines", "0")), "10 missed deadlines counted")
        ctx.summary["missed deadlines counted in 2 s"] = missed
        check(rec.odom[4] == 0.0 and math.hypot(rec.odom[1] - 1.0, rec.odom[2] - 2.0) < 1e-6,
              f"the robot moved: {rec.odom}")
    elif fault == "plan_deadline":
        n, at = send(*GOAL)
        s = next_status(n, ("failed", "rejected", "arrived"), 10.0)
        check(s.startswith("failed: planning has run for") and "~plan_deadline" in s,
              f"the goal did not fail for the missed deadline: {s}")
        time.sleep(1.0)
        all_zero(at, rec.now(), "with a plan past its deadline")
        wait_diagnostics(lambda: int(rec.diagnostic("missed deadlines", "0")) >= 1, "the missed deadline counted")
    else:
        n, at = drive()
        until_x(1.6)
        t0 = rec.now()
        if fault == "odom_stops":
            injector.set(lambda m: [])
            zero_at = stop_latency(t0, STALE_STOP, "the odometry stopped")
            time.sleep(1.5 - (rec.now() - t0))
            all_zero(zero_at, rec.now(), "while the odometry was stopped")
            check(any(s.startswith("stopped: no odometry on /faulty/odom") for t, s in rec.status if t > t0),
                  "the status did not say why the robot stopped")
            back = rec.now()
            injector.set(None)
            moving_after(back)
        elif fault == "odom_jump":
            count = [0]

            def glitch(m):
                count[0] += 1
                if count[0] > 1:
                    return [m]
                bad = copy.deepcopy(m)
                bad.pose.pose.position.x += 10.0
                return [bad]
            before = refused()
            injector.set(glitch)
            time.sleep(0.6)
            all_driving(t0, rec.now(), "for one message 10 m off")
            wait_diagnostics(lambda: refused() > before, "the glitch refused")
            check("jumped" in rec.diagnostic("last refused odometry", ""),
                  f"the glitch was refused for another reason: {rec.diagnostic('last refused odometry')}")

            def offset(m):
                bad = copy.deepcopy(m)
                bad.pose.pose.position.x += 10.0
                return [bad]
            t1 = rec.now()
            n1 = len(rec.status)
            injector.set(offset)
            zero_at = stop_latency(t1, JUMP_STOP, "the odometry jumped 10 m")
            s = next_status(n1, ("failed", "blocked", "arrived"), 2.0)
            jumped = re.match(r"failed: the pose from odometry jumped ([0-9.]+) m", s)
            check(jumped and abs(float(jumped.group(1)) - 10.0) < 0.1,
                  f"the status did not say that the pose jumped 10 m: {s}")
            time.sleep(1.0)
            all_zero(zero_at, rec.now(), "after the jump")
            check(int(rec.diagnostic("pose jumps", "0")) >= 1, "the jump was not counted on /diagnostics")
            injector.set(None)  # the odometry jumps back; the planner, idle, takes the new baseline
            time.sleep(0.5)
            n2, back = drive()
            moving_after(back)
        elif fault == "odom_out_of_order":
            held = [None]
            count = [0]

            def reorder(m):
                count[0] += 1
                if count[0] % 5 == 0:
                    return [m, m]  # repeated
                if held[0] is None:
                    held[0] = m
                    return []
                out, held[0] = [m, held[0]], None  # the older one after the newer
                return out
            before = refused()
            injector.set(reorder)
            time.sleep(2.0)
            injector.set(None)
            t1 = rec.now()
            all_driving(t0, t1, "while the odometry arrived out of order")
            after = wait_diagnostics(lambda: refused() - before >= 30 and refused() - before,
                                     "the reordered and repeated messages refused")
            ctx.summary["odometry messages refused in 2 s"] = after
            check("repeated or out of order" in rec.diagnostic("last refused odometry", ""),
                  f"refused for another reason: {rec.diagnostic('last refused odometry')}")
        elif fault in ("odom_nan", "odom_nan_thesis"):
            def yaw_rate(m): m.twist.twist.angular.z = math.nan
            def speed(m): m.twist.twist.linear.x = math.inf
            def position(m): m.pose.pose.position.x = math.nan
            def orientation(m): m.pose.pose.orientation.w = math.nan
            injector.set(cycle([yaw_rate, speed, position, orientation]))
            zero_at = stop_latency(t0, STALE_STOP, "NaN odometry began")
            time.sleep(max(0.0, 1.0 - (rec.now() - t0)))
            all_zero(zero_at, rec.now(), "while the odometry was NaN")
            back = rec.now()
            injector.set(None)
            with rec.lock:
                warned = [w for t, w in rec.warnings if t > t0 and "odometry refused" in w]
            check(any("must be finite" in w for w in warned), f"no warning said why: {warned[:2]}")
            moving_after(back)
        elif fault == "odom_huge_yaw_rate":
            def huge(m):
                bad = copy.deepcopy(m)
                bad.twist.twist.angular.z = 1e4
                return [bad]
            before = refused()
            injector.set(huge)
            time.sleep(0.2)
            injector.set(None)
            time.sleep(1.0)
            all_driving(t0, rec.now(), "for a 0.2 s burst of yaw rate 1e4")
            wait_diagnostics(lambda: refused() - before >= 5, "the burst refused")
            check("~max_yaw_rate" in rec.diagnostic("last refused odometry", ""),
                  f"refused for another reason: {rec.diagnostic('last refused odometry')}")
        elif fault in ("map_obstacle", "map_obstacle_partial"):
            grid = injector.map
            x_robot = rec.odom[1]
            if fault == "map_obstacle":
                box = (x_robot + 2.5, 1.0, x_robot + 2.7, 3.0)  # across the corridor's first leg [m]
            else:
                box = (x_robot + 1.8, 1.0, x_robot + 2.1, 1.7)  # in the way, with room above it
            ctx.summary["new obstacle (x0, y0, x1, y1) [m]"] = tuple(round(b, 3) for b in box)
            res, ox, oy = grid.info.resolution, grid.info.origin.position.x, grid.info.origin.position.y
            data = list(grid.data)
            for j in range(int((box[1] - oy) / res), int(math.ceil((box[3] - oy) / res))):
                for i in range(int((box[0] - ox) / res), int(math.ceil((box[2] - ox) / res))):
                    data[j * grid.info.width + i] = 100
            walled = copy.deepcopy(grid)
            walled.data = data
            walled.header.stamp = rospy.Time.now()
            injector.map_pub.publish(walled)
            wait_for("the planner to prepare the new map",
                     lambda: sum("map of 600 x 500 cells" in m for _, m in rec.infos) >= 2, 5.0)
            gaps = []

            def gap():
                with rec.lock:
                    gaps.append(rosharness.polygon_box_gap(rosharness.footprint_at(*rec.odom[1:4]), box))
                    return rec.odom

            def past():
                return gap()[1] > box[2] + 0.6

            def stationary():
                gap()
                recent = rec.commands(since=rec.now() - 1.0)
                return len(recent) > 20 and all(v == 0.0 for _, v, _ in recent)
            if fault == "map_obstacle_partial":
                wait_for("the robot to drive past the new obstacle", past, 20.0, step=0.01, clock=rec.now)
                least = min(gaps)
                ctx.summary["least gap between the footprint and the new obstacle [m]"] = round(least, 3)
                check(least > 0.0, f"the footprint reached the new obstacle (gap {least:.3f} m)")
            else:
                wait_for("the robot to stop before the new wall", stationary, 12.0, step=0.01, clock=rec.now)
                least = min(gaps)
                ctx.summary["least gap between the footprint and the new wall [m]"] = round(least, 3)
                check(least > 0.0, f"the footprint reached the new wall (gap {least:.3f} m)")
                check(rec.last_status().startswith(("blocked", "failed")), f"status: {rec.last_status()}")
                time.sleep(0.5)
                final = rosharness.polygon_box_gap(rosharness.footprint_at(*rec.odom[1:4]), box)
                check(final > 0.0 and rec.odom[4] == 0.0, f"the robot did not stay stopped ({final} m from the wall)")
            cancel.publish(Empty())
        elif fault == "map_huge":
            # The corridor in the corner of a 4000 x 4000 map (the rest unknown, so occupied), as raw bytes: the
            # planning thread takes seconds to check and prepare 16 M cells, and the control loop goes on.
            grid = injector.map
            side = 4000
            rows = bytes(v & 0xFF for v in grid.data)
            w = grid.info.width
            body = b"".join(rows[j * w:(j + 1) * w] + b"\xff" * (side - w) for j in range(grid.info.height))
            body += b"\xff" * (side * (side - grid.info.height))
            huge = copy.deepcopy(grid)
            huge.header.stamp = rospy.Time.now()
            huge.info.width = huge.info.height = side
            huge.data = []
            head = io.BytesIO()
            huge.serialize(head)  # everything up to the cells, then the empty data's length
            raw = head.getvalue()[:-4] + struct.pack("<I", len(body)) + body

            class Raw(type(grid)):
                def serialize(self, buff):
                    buff.write(raw)
            message = Raw()
            pid = ctx.node_pid("/tentacles_planner")
            before = rosharness.rss_kib(pid, "VmHWM")
            t1 = rec.now()
            injector.map_pub.publish(message)
            prepared = wait_for("the planner to prepare the huge map",
                                lambda: next((m for _, m in rec.infos if f"map of {side} x {side}" in m), None), 60.0)
            t2 = rec.now()
            ctx.summary["the planner"] = prepared
            ctx.summary["from the map sent to the map prepared [s]"] = round(t2 - t1, 2)
            peak = rosharness.rss_kib(pid, "VmHWM")
            if before is not None and peak is not None:
                ctx.summary["planner's peak memory before, after [MiB]; per cell [bytes]"] = (
                    round(before / 1024, 1), round(peak / 1024, 1), round((peak - before) * 1024 / side**2, 2))
            check(t2 - t1 > 0.5, f"the map took {t2 - t1:.2f} s: too short to show that the control loop goes on")
            all_heard = rec.commands(t1, t2)
            ctx.summary["cmd_vel messages meanwhile"] = len(all_heard)
            check(len(all_heard) >= 0.8 * rosharness.CONTROL_RATE * (t2 - t1) - 1,
                  f"only {len(all_heard)} cmd_vel messages in the {t2 - t1:.2f} s the map took")
            moving_after(t2, within=3.0)
        elif fault == "goal_replaced":
            target = (rec.odom[1] + 2.5, 2.0)
            n1, t1 = send(*target)
            s = next_status(n1, ("arrived", "failed", "blocked", "rejected"), 20.0)
            check(s.startswith("arrived"), f"the robot did not arrive at the new goal: {s}")
            time.sleep(0.3)
            distance = math.hypot(rec.odom[1] - target[0], rec.odom[2] - target[1])
            ctx.summary["distance to the new goal on arrival [m]"] = round(distance, 3)
            check(distance <= 0.5 and rec.odom[4] == 0.0, f"stopped {distance:.3f} m from the new goal")
        elif fault == "goal_rejected":
            for bad, reason in (((4.0, 6.0, "map"), "inside an obstacle"), ((math.nan, 2.0, "map"), "must be finite"),
                                ((5.0, 2.0, "nowhere"), "tf cannot transform")):
                if not rec.last_status().startswith("driving"):  # driving again before the next bad goal
                    _, again = drive()
                    moving_after(again)
                    time.sleep(0.3)
                t1 = rec.now()
                n1, _ = send(*bad)
                s = next_status(n1, ("rejected", "driving"), 3.0)
                check(s.startswith("rejected") and reason in s, f"the goal {bad} was not rejected for {reason}: {s}")
                zero_at = stop_latency(t1, EVENT_STOP, f"a rejected goal ({reason})")
                time.sleep(0.3)
                all_zero(zero_at, rec.now(), f"after the rejected goal ({reason})")
            n2, back = drive()
            moving_after(back)
        elif fault == "goal_cancelled":
            n1 = len(rec.status)
            cancel.publish(Empty())
            zero_at = stop_latency(t0, EVENT_STOP, "~cancel")
            s = next_status(n1, ("cancelled",), 2.0)
            time.sleep(1.0)
            all_zero(zero_at, rec.now(), "after ~cancel")
            n2, back = drive()
            moving_after(back)

    # --- always: safe, continuous, alive -------------------------------------------------------------------
    time.sleep(0.3)
    rosharness.check_cmd_vel(ctx, rec, started)
    recent = rec.commands(since=rec.now() - 0.5)
    check(len(recent) >= 10, f"the planner no longer publishes at its rate ({len(recent)} in the last 0.5 s)")
    check(rec.diagnostic("callback errors") == "0", f"callback errors: {rec.diagnostic('callback errors')} "
                                                    f"({rec.diagnostic('message')})")
    check(rec.collided is False, f"the simulator reports a collision of the footprint (collided = {rec.collided})")
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")
    ctx.summary["diagnostics"] = {k: v for k, v in rec.diagnostics.items()
                                  if k.startswith(("refused", "missed", "pose", "callback", "planning", "max step"))}


def add_arguments(parser):
    parser.add_argument("--fault", required=True, choices=FAULTS)


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], add_arguments, deadline=90.0))
