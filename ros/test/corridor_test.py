#!/usr/bin/env python3
"""Integration test of tentacles_planner and tentacles_sim with a real ROS master (CTest: RosCorridor.<mode>).

It starts roscore on a free port (rosharness.py), then
  1. tentacles_planner alone with a bad parameter, and tentacles_sim with a parameter under its old name: each
     must exit with code 2 and a one-line error;
  2. tentacles_planner alone without a map: zero cmd_vel at the control rate, and a goal rejected for it, and
     the same goal again rejected again (every goal hears its answer);
  3. roslaunch tentacles_ros corridor.launch mode:=<mode> (tentacles_sim on ros/maps/corridor.yaml, and the
     planner), a goal inside a wall and one in an unknown frame (both rejected, with the reason), then the goal
     (9, 7) as a PoseStamped on /move_base_simple/goal. Part way, it pauses the simulator's odometry and checks
     that cmd_vel is zero within 1 s, then resumes. It asserts arrival within the tolerance in bounded time, that
     the simulator never found the true footprint in collision, and that cmd_vel was safe and continuous all the
     way (rosharness.command_faults).
Everything runs in real time (about 55 s). Every process it started is stopped on exit, whatever happens; a
hard deadline stops the test after 150 s. Exit 0: passed, 1: failed (one line per failure).
"""

import math
import subprocess
import sys
import time

import rosharness
from rosharness import Failed, wait_for

GOAL = (9.0, 7.0)  # scenarios/corridor.yaml's destination
TOLERANCE = 0.5  # [m], as ros/config/norma_corridor.yaml sets it
STALE_STOP = 1.0  # [s]: zero cmd_vel at most this long after the odometry stops
ARRIVAL_BOUND = 100.0  # [s] from the goal to the arrival (about 50 s of driving)
BRAKING_BOUND = 5.0  # [s]: from 0.25 m/s on set 0's tightest turn (0.589 rad/s) the thesis model brakes at
#   alpha/kappa = 0.2 / 2.36 = 0.085 m/s^2 along the curve: about 3 s to rest


def run(ctx):
    check = ctx.check
    planner_binary = ctx.binary("tentacles_planner")
    ctx.start_master()

    # --- 1: a bad parameter is one clear line and exit code 2 ----------------------------------------------
    def refused(name, argv, what, message):
        process = ctx.processes.start(name, argv + [f"__name:={name}"])
        try:
            code = process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            code = None
        log = ctx.processes.log(name)
        check(code == 2, f"{what} exited with {code}, expected 2: {log.strip()}")
        check(message in log, f"{what} did not say \"{message}\": {log.strip()}")
        ctx.processes.stop(process)

    refused("bad_planner", [planner_binary, "_speed_set:=16"], "tentacles_planner with ~speed_set 16",
            "error: ~speed_set = 16: must be in 0..15")
    # A parameter under its old name (before the library's vocabulary) is refused, naming the new one.
    refused("old_sim", [ctx.binary("tentacles_sim"), f"_map_file:={ctx.args.package}/maps/corridor.yaml",
                        "_robot_model:=realistic", "_latency:=0.05"], "tentacles_sim with ~latency",
            "error: ~latency: renamed ~command_latency")

    rospy = ctx.init_node("corridor_test")
    from geometry_msgs.msg import PoseStamped, Twist
    from std_msgs.msg import Bool, String
    rec = rosharness.Recorder(rospy)

    # --- 2: no map: zero cmd_vel at the control rate, and goals are rejected ---------------------------------
    lonely_cmd = []
    lonely_status = []
    rospy.Subscriber("/lonely/cmd_vel", Twist, lambda m: lonely_cmd.append((time.monotonic(), m.linear.x, m.angular.z)))
    rospy.Subscriber("/lonely_planner/status", String, lambda m: lonely_status.append(m.data))
    lonely_goal = rospy.Publisher("/lonely/goal", PoseStamped, queue_size=1, latch=True)
    lonely = ctx.processes.start("lonely_planner", [
        planner_binary, "__name:=lonely_planner", "map:=/lonely/map", "odom:=/lonely/odom",
        "cmd_vel:=/lonely/cmd_vel", "/move_base_simple/goal:=/lonely/goal"])
    wait_for("cmd_vel from the planner without a map", lambda: len(lonely_cmd) >= 30, 15.0)
    span = lonely_cmd[-1][0] - lonely_cmd[-30][0]
    check(all(v == 0.0 and w == 0.0 for _, v, w in lonely_cmd), "without a map the planner sent a non-zero cmd_vel")
    check(0.7 < span < 1.3, f"without a map, 30 zero commands took {span:.2f} s, expected ~1 s at 30 Hz")
    goal = PoseStamped()
    goal.header.frame_id = "map"
    goal.pose.position.x, goal.pose.position.y = GOAL
    goal.pose.orientation.w = 1.0
    lonely_goal.publish(goal)
    rejected = wait_for("the goal's rejection without a map",
                        lambda: next((s for s in lonely_status if s.startswith("rejected")), None), 10.0)
    check("no map yet" in rejected, f"without a map the goal was rejected for another reason: {rejected}")
    # The same goal again: it hears its own answer, though the reason is word for word the first one's (the
    # soak once waited ten minutes for the answer to a second goal sent before the planner had odometry).
    answers = sum(1 for s in lonely_status if s.startswith("rejected"))
    goal.header.seq += 1
    lonely_goal.publish(goal)
    wait_for("the second goal's rejection without a map",
             lambda: sum(1 for s in lonely_status if s.startswith("rejected")) > answers, 10.0)
    ctx.processes.stop(lonely)
    # Ctrl-C ends it cleanly (its callback queue once went before the subscriptions on it: abort, code -6).
    check(lonely.returncode == 0, f"the planner ended with {lonely.returncode} on SIGINT, not 0")

    # --- 3: the corridor ---------------------------------------------------------------------------------
    rec.subscribe()
    goals = rosharness.Goals(rospy, rec)
    pause = rospy.Publisher("/tentacles_sim/pause_odometry", Bool, queue_size=1, latch=True)

    launch = ctx.launch(mode=ctx.args.mode)
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the planner's status", lambda: rec.last_status(), 20.0)
    wait_for("the map", lambda: rec.counts["map"] > 0, 10.0)
    wait_for("the planner to prepare the map", lambda: any("map of 600 x 500 cells" in m for _, m in rec.infos), 20.0)
    wait_for("goal subscriber", lambda: goals.publisher.get_num_connections() > 0, 10.0)
    started = rec.now()

    def send(x, y, frame="map"):
        return goals.send(x, y, frame)[0]
    next_status = goals.next_status

    # Invalid goals: inside the block in the corner, and in a frame tf does not know.
    n = send(4.0, 6.0)
    s = next_status(n, ("rejected",), 5.0)
    check("inside an obstacle" in s, f"a goal inside a wall was rejected for another reason: {s}")
    n = send(*GOAL, frame="nowhere")
    s = next_status(n, ("rejected",), 5.0)
    check("tf cannot transform" in s, f"a goal in an unknown frame was rejected for another reason: {s}")
    check(rec.odom[4] == 0.0, "the robot moved after rejected goals")

    # The goal. The planner's odometry subscription may connect after ours (slowly under the sanitizers): a goal
    # rejected because no odometry has arrived yet is sent again, for up to 20 s.
    deadline = time.monotonic() + 20.0
    while True:
        n = send(*GOAL)
        sent = time.monotonic()
        s = next_status(n, ("driving", "rejected"), 10.0)
        if s.startswith("driving"):
            break
        if not check("no odometry" in s and time.monotonic() < deadline, f"the goal was rejected: {s}"):
            raise Failed(f"the goal was rejected: {s}")
        time.sleep(0.5)

    # Part way, the odometry goes stale.
    wait_for("the robot to pass x = 3 m", lambda: rec.odom[1] > 3.0, 40.0)
    recent = rec.commands(since=rec.now() - 0.5)
    check(recent and all(v > 0.2 for _, v, _ in recent), "before the pause, cmd_vel was not the driving command")
    paused = rec.now()
    pause.publish(Bool(data=True))
    time.sleep(1.5)
    after = rec.commands(since=paused)
    with rec.lock:
        stale_warnings = [w for t, w in rec.warnings if t > paused]
    zero_at = rosharness.first_zero_after(after, paused)
    if check(zero_at is not None, "cmd_vel never became zero after the odometry stopped"):
        stop_latency = zero_at - paused
        ctx.summary["stop after stale odometry [s]"] = round(stop_latency, 3)
        check(stop_latency <= STALE_STOP, f"cmd_vel became zero {stop_latency:.2f} s after the odometry stopped, "
                                          f"more than {STALE_STOP} s")
        check(all(v == 0.0 and w == 0.0 for t, v, w in after if t >= zero_at),
              "cmd_vel was non-zero again while the odometry was stale")
        check(len([c for c in after if c[0] >= zero_at]) >= 15,
              "the planner did not keep publishing zero cmd_vel while the odometry was stale")
    check(any("no odometry on /odom for" in w for w in stale_warnings),
          f"no warning said why the robot stopped: {stale_warnings[:3]}")
    check(any(s.startswith("stopped: no odometry") for t, s in rec.status if t > paused),
          "the status did not report the stop for stale odometry")
    resumed = rec.now()
    pause.publish(Bool(data=False))

    # Arrival.
    # "blocked" is not an end in receding_horizon mode: the chair is braked to rest, and a later step may find a
    # way on (the session's blocked status is not final). The run ends arrived, failed or rejected, or the
    # arrival bound fails it.
    arrived = next_status(n, ("arrived", "failed", "rejected"), ARRIVAL_BOUND - (time.monotonic() - sent))
    with rec.lock:
        ctx.summary["blocked statuses on the way"] = sum(1 for _, s in rec.status[n:] if s.startswith("blocked"))
    arrival_time = time.monotonic() - sent
    ctx.summary["planner"] = arrived
    ctx.summary["arrival after the goal [s]"] = round(arrival_time, 1)
    ctx.summary["of which paused [s]"] = round(resumed - paused, 1)
    check(arrived.startswith("arrived"), f"the planner did not arrive: {arrived}")
    # The chair brakes along its curvature within its limits (a stop no longer spins it on the spot), so it comes
    # to rest within a few seconds, not at once: wait for it, then check where it stands.
    braking_until = time.monotonic() + BRAKING_BOUND
    time.sleep(0.5)  # the last five commands (1/6 s at 30 Hz) are all after the arrival
    while True:
        time.sleep(0.1)
        with rec.lock:
            _, x, y, _, v, _ = rec.odom
        if v == 0.0 or time.monotonic() > braking_until:
            break
    ctx.summary["came to rest after arrival within [s]"] = round(time.monotonic() - (braking_until - BRAKING_BOUND), 1)
    last = rec.commands()[-5:]
    distance = math.hypot(GOAL[0] - x, GOAL[1] - y)
    ctx.summary["final distance to the goal [m]"] = round(distance, 3)
    check(distance <= TOLERANCE, f"the robot stopped {distance:.3f} m from the goal, tolerance {TOLERANCE} m")
    check(v == 0.0 and all(c[1] == 0.0 and c[2] == 0.0 for c in last),
          f"the robot did not stop on arrival: odometry speed {v} m/s, last cmd_vel (t, v, w) {last}")
    check(rec.collided is False, f"the simulator reports a collision of the footprint (collided = {rec.collided})")
    ctx.summary["closest approach of the footprint to a wall [m]"] = (
        None if rec.clearance is None else round(rec.clearance, 4))
    check(rec.clearance is not None and rec.clearance > 0.0, f"footprint clearance {rec.clearance}")
    for topic in ("plan", "tentacles", "footprint"):
        check(rec.counts[topic] > 0, f"nothing was published on /{topic}")
    ctx.summary["messages on /plan, /tentacles, /footprint"] = (
        rec.counts["plan"], rec.counts["tentacles"], rec.counts["footprint"])

    # cmd_vel, all the way: safe and continuous.
    rosharness.check_cmd_vel(ctx, rec, started)
    check(rec.diagnostic("missed deadlines") == "0", f"missed deadlines: {rec.diagnostic('missed deadlines')}")
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")


def add_arguments(parser):
    parser.add_argument("--mode", default="receding_horizon", choices=["receding_horizon", "thesis"])


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], add_arguments, deadline=150.0))
