#!/usr/bin/env python3
"""move_base's action on tentacles_planner, driven by actionlib's own Python client (CTest: RosAction.move_base).

corridor.launch (both nodes, the thesis model), then, with actionlib.SimpleActionClient("move_base",
move_base_msgs/MoveBaseAction), as an existing move_base client would drive it:
  1. a goal inside a wall: ABORTED, the status text saying why ("inside an obstacle");
  2. the goal (9, 7): ACTIVE, feedback whose base_position (frame map) follows the simulator's pose; once the
     robot has driven 0.3 m, cancel_goal(): PREEMPTED, cmd_vel zero within 0.2 s and zero afterwards;
  3. the goal (9, 7) from one client, then from a second client a goal 2.5 m ahead: the first ends PREEMPTED
     ("preempted by a new MoveBase goal"), the second SUCCEEDED with the robot within the tolerance of it;
  4. the goal (9, 7), then a PoseStamped on /move_base_simple/goal: the action goal ends PREEMPTED ("preempted
     by a goal on /move_base_simple/goal") and the simple goal drives; ~cancel stops it.
All along cmd_vel is safe and continuous (rosharness.command_faults) and the true footprint never collides.
The run is launched with record:=true (issue 14 point 4): once roslaunch has ended, the bag it wrote is read with
python3-rosbag and must hold /cmd_vel and /odom (as many messages as their rates give over the run, the odometry
showing the drive), /tf, /map and the action's topics.
Real time, about 30 s; a hard deadline stops the test after 100 s. Exit 0: passed, 1: failed.
"""

import math
import os
import sys
import time

import rosharness
from rosharness import Failed, wait_for

GOAL = (9.0, 7.0)
TOLERANCE = 0.5  # [m], ros/config/norma_corridor.yaml's arrival_tolerance
EVENT_STOP = 0.2  # [s]: zero cmd_vel at most this long after a cancel (6 control periods), as fault_test's
FEEDBACK_ERROR = 0.05  # [m]: feedback and odometry heard within 0.05 s of each other, at 0.25 m/s: 1.25 cm apart


def run(ctx):
    check = ctx.check
    ctx.start_master()
    rospy = ctx.init_node("action_test")
    import actionlib
    from actionlib_msgs.msg import GoalStatus
    from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
    from std_msgs.msg import Empty
    state_name = {getattr(GoalStatus, k): k for k in dir(GoalStatus) if k.isupper() and isinstance(getattr(GoalStatus, k), int)}

    rec = rosharness.Recorder(rospy)
    rec.subscribe()
    goals = rosharness.Goals(rospy, rec)
    cancel = rospy.Publisher("/tentacles_planner/cancel", Empty, queue_size=1)
    bag_path = os.path.join(ctx.tmp, "run.bag")
    launch = ctx.launch(record="true", bag=bag_path)
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the planner to prepare the map", lambda: any("map of 600 x 500 cells" in m for _, m in rec.infos), 20.0)
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    other = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    check(client.wait_for_server(rospy.Duration(20.0)) and other.wait_for_server(rospy.Duration(10.0)),
          "no MoveBase action server on move_base")
    started = rec.now()

    feedback = []  # (t, x, y, frame)

    def on_feedback(f):
        p = f.base_position
        feedback.append((rec.now(), p.pose.position.x, p.pose.position.y, p.header.frame_id))

    def goal_at(x, y):
        g = MoveBaseGoal()
        g.target_pose.header.frame_id = "map"
        g.target_pose.header.stamp = rospy.Time.now()
        g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
        g.target_pose.pose.orientation.w = 1.0
        return g

    def result_of(c, timeout):
        if not c.wait_for_result(rospy.Duration(timeout)):
            raise Failed(f"no result within {timeout} s (state {state_name.get(c.get_state())})")
        return state_name.get(c.get_state()), c.get_goal_status_text()

    def send_until_active(c, x, y, **callbacks):
        """The planner's odometry subscription and tf listener may connect after ours: a goal aborted for no
        odometry or no pose from tf is sent again, for up to 20 s."""
        end = time.monotonic() + 20.0
        while True:
            n = len(rec.status)
            c.send_goal(goal_at(x, y), **callbacks)
            # Driving on ~status, or the goal's end (its status text is the reason).
            wait_for("the goal to be driven or to end", lambda: c.get_state() not in (
                GoalStatus.PENDING, GoalStatus.ACTIVE) or any(
                    s.startswith("driving") for _, s in rec.status[n:]), 10.0)
            if c.get_state() == GoalStatus.ACTIVE:
                return
            text = c.get_goal_status_text()
            if not ("no odometry" in text or "no pose from tf" in text) or time.monotonic() > end:
                raise Failed(f"the goal ({x}, {y}) was not driven: {state_name.get(c.get_state())}: {text}")
            time.sleep(0.3)

    def moved(distance, timeout):
        x0, y0 = rec.odom[1], rec.odom[2]
        wait_for(f"the robot to drive {distance} m", lambda: math.hypot(rec.odom[1] - x0, rec.odom[2] - y0) > distance,
                 timeout)

    # --- 1: an invalid goal is aborted, saying why -----------------------------------------------------------
    client.send_goal(goal_at(4.0, 6.0))  # inside the block in the corridor's corner
    state, text = result_of(client, 10.0)
    ctx.summary["goal inside a wall"] = f"{state}: {text}"
    check(state == "ABORTED" and "inside an obstacle" in text, f"a goal inside a wall ended {state}: {text}")

    # --- 2: feedback, and a cancel stops the robot -------------------------------------------------------------
    send_until_active(client, *GOAL, feedback_cb=on_feedback)
    moved(0.3, 15.0)
    wait_for("feedback", lambda: len(feedback) > 10, 5.0)
    with rec.lock:
        odom_t, ox, oy = rec.odom[0], rec.odom[1], rec.odom[2]
        near = [f for f in feedback if abs(f[0] - odom_t) < 0.05]
    check(all(f[3] == "map" for f in feedback), f"feedback not in the map frame: {feedback[-1]}")
    if check(near, "no feedback heard within 0.05 s of an odometry message"):
        error = min(math.hypot(f[1] - ox, f[2] - oy) for f in near)
        ctx.summary["feedback vs odometry [m]"] = round(error, 4)
        check(error <= FEEDBACK_ERROR, f"the feedback's position is {error:.3f} m from the odometry's")
    check(feedback[-1][1] - feedback[0][1] > 0.2, f"the feedback did not follow the robot: {feedback[0]} -> {feedback[-1]}")
    cancelled_at = rec.now()
    client.cancel_goal()
    state, text = result_of(client, 5.0)
    ctx.summary["cancelled goal"] = f"{state}: {text}"
    check(state == "PREEMPTED", f"a cancelled goal ended {state}: {text}")
    zero_at = wait_for("zero cmd_vel after the cancel",
                       lambda: rosharness.first_zero_after(rec.commands(), cancelled_at), EVENT_STOP + 1.0)
    ctx.summary["zero cmd_vel after cancel_goal() [s]"] = round(zero_at - cancelled_at, 3)
    check(zero_at - cancelled_at <= EVENT_STOP, f"cmd_vel zero {zero_at - cancelled_at:.3f} s after the cancel")
    time.sleep(0.7)
    moving = [c for c in rec.commands(since=zero_at) if c[1] != 0.0 or c[2] != 0.0]
    check(not moving, f"cmd_vel not zero after the cancel: {moving[:3]}")

    # --- 3: a second goal preempts the first; the second arrives -----------------------------------------------
    send_until_active(client, *GOAL)
    moved(0.2, 15.0)
    target = (rec.odom[1] + 2.5, 2.0)
    other.send_goal(goal_at(*target))
    state, text = result_of(client, 5.0)
    ctx.summary["first goal"] = f"{state}: {text}"
    check(state == "PREEMPTED" and "preempted by a new MoveBase goal" in text, f"the first goal ended {state}: {text}")
    state, text = result_of(other, 30.0)
    ctx.summary["second goal"] = f"{state}: {text}"
    check(state == "SUCCEEDED", f"the second goal ended {state}: {text}")
    time.sleep(0.3)
    distance = math.hypot(rec.odom[1] - target[0], rec.odom[2] - target[1])
    ctx.summary["distance to the second goal [m]"] = round(distance, 3)
    check(distance <= TOLERANCE, f"the second goal succeeded {distance:.3f} m from it")

    # --- 4: a simple goal preempts the action's ----------------------------------------------------------------
    send_until_active(client, *GOAL)
    n, _ = goals.send(*GOAL)
    state, text = result_of(client, 5.0)
    ctx.summary["action goal after a simple goal"] = f"{state}: {text}"
    check(state == "PREEMPTED" and "preempted by a goal on /move_base_simple/goal" in text,
          f"the action goal ended {state}: {text}")
    s = goals.next_status(n, ("driving", "rejected", "failed"), 5.0)
    check(s.startswith("driving"), f"the simple goal was not driven: {s}")
    cancel.publish(Empty())
    goals.next_status(n, ("cancelled",), 5.0)

    time.sleep(0.3)
    rosharness.check_cmd_vel(ctx, rec, started)
    check(rec.collided is False, f"the simulator reports a collision of the footprint (collided = {rec.collided})")
    check(rec.diagnostic("callback errors") == "0", f"callback errors: {rec.diagnostic('callback errors')}")
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")
    ended = rec.now()

    # --- the bag of the run ------------------------------------------------------------------------------------
    ctx.processes.stop(launch)  # SIGINT: rosbag record closes the bag
    import rosbag
    if not check(os.path.exists(bag_path), f"record:=true wrote no bag at {bag_path}"):
        return
    with rosbag.Bag(bag_path) as bag:
        info = bag.get_type_and_topic_info().topics
        xs = [m.pose.pose.position.x for _, m, _ in bag.read_messages(topics=["/odom"])]
    counts = {topic: info[topic].message_count for topic in sorted(info)}
    ctx.summary["bag: messages per topic"] = {t: n for t, n in counts.items() if t in (
        "/cmd_vel", "/odom", "/tf", "/map", "/move_base/goal", "/move_base/feedback", "/move_base/result")}
    for topic, kind in (("/cmd_vel", "geometry_msgs/Twist"), ("/odom", "nav_msgs/Odometry"),
                        ("/tf", "tf2_msgs/TFMessage"), ("/map", "nav_msgs/OccupancyGrid"),
                        ("/move_base/goal", "move_base_msgs/MoveBaseActionGoal"),
                        ("/move_base/feedback", "move_base_msgs/MoveBaseActionFeedback"),
                        ("/move_base/result", "move_base_msgs/MoveBaseActionResult")):
        check(topic in info and info[topic].msg_type == kind, f"the bag holds no {kind} on {topic}")
    span = ended - started
    # The recorder subscribes as the nodes start; the test's span is the least it can hold, at 30 and 50 Hz.
    check(counts.get("/cmd_vel", 0) >= 0.8 * 30 * span, f"{counts.get('/cmd_vel')} cmd_vel in a {span:.0f} s run")
    check(counts.get("/odom", 0) >= 0.8 * 50 * span, f"{counts.get('/odom')} odom in a {span:.0f} s run")
    check(xs and max(xs) - xs[0] > 2.0, "the bag's odometry does not show the drive")


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], deadline=100.0))
