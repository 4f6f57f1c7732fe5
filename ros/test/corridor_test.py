#!/usr/bin/env python3
"""Integration test of tentacles_planner and tentacles_sim with a real ROS master (CTest: RosCorridor.<mode>).

It starts roscore on a free port (ROS_HOME and ROS_LOG_DIR in a temporary folder), then
  1. tentacles_planner alone with a bad parameter: it must exit with code 2 and a one-line error;
  2. tentacles_planner alone without a map: zero cmd_vel at the control rate, and a goal rejected for it;
  3. roslaunch tentacles_ros corridor.launch mode:=<mode> (tentacles_sim on ros/maps/corridor.yaml, and the
     planner), a goal inside a wall and one in an unknown frame (both rejected, with the reason), then the goal
     (9, 7) as a PoseStamped on /move_base_simple/goal. Part way, it pauses the simulator's odometry and checks
     that cmd_vel is zero within 1 s, then resumes. It asserts arrival within the tolerance in bounded time, and
     that the simulator never found the true footprint in collision.
Everything runs in real time (about 65 s). Every process it started is stopped on exit, whatever happens; a
hard deadline stops the test after 150 s. Exit 0: passed, 1: failed (one line per failure; a missing rospy,
message module or roscore is a failure too: scripts/install-deps.sh installs them).
"""

import argparse
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import importlib.util
import threading
import time

DEADLINE = 150.0  # [s] of wall time for the whole test
GOAL = (9.0, 7.0)  # scenarios/corridor.yaml's destination
TOLERANCE = 0.5  # [m], as ros/config/norma_corridor.yaml sets it
STALE_STOP = 1.0  # [s]: zero cmd_vel at most this long after the odometry stops
ARRIVAL_BOUND = 100.0  # [s] from the goal to the arrival (about 50 s of driving)


class Failed(Exception):
    pass


class Deadline(Exception):
    pass


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def children_of(pids):
    """Every live descendant of the given processes, from /proc (roslaunch puts each node in a session of its
    own, so a process group would not hold them)."""
    parents = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
            parents[int(entry)] = int(stat[stat.rindex(")") + 2:].split()[1])
        except (OSError, ValueError, IndexError):
            continue
    found, frontier = set(), set(pids)
    while frontier:
        frontier = {pid for pid, parent in parents.items() if parent in frontier and pid not in found}
        found |= frontier
    return found


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a zombie is dead
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


class Processes:
    """The processes this test started, and their descendants: stopped with SIGINT, then SIGKILL."""

    def __init__(self, log_dir):
        self.log_dir = log_dir
        self.started = []  # (name, Popen)

    def start(self, name, argv, env):
        log = open(os.path.join(self.log_dir, name + ".log"), "w")
        p = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             start_new_session=True)
        self.started.append((name, p))
        return p

    def log(self, name):
        try:
            with open(os.path.join(self.log_dir, name + ".log")) as f:
                return f.read()
        except OSError:
            return ""

    def stop(self, only=None):
        chosen = [(n, p) for n, p in self.started if only is None or p is only]
        roots = [p.pid for _, p in chosen]
        everyone = set(roots) | children_of(roots)
        for _, p in chosen:
            if p.poll() is None:
                try:
                    os.kill(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        end = time.monotonic() + 10.0
        while time.monotonic() < end and any(alive(pid) for pid in everyone):
            for _, p in chosen:
                p.poll()
            time.sleep(0.1)
        for pid in everyone:
            if alive(pid):
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        for _, p in chosen:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        self.started = [(n, p) for n, p in self.started if (n, p) not in chosen]


class Recorder:
    """What the test hears, with monotonic receive times."""

    def __init__(self):
        self.lock = threading.Lock()
        self.cmd = []  # (t, v, w)
        self.odom = None  # (t, x, y, yaw, v)
        self.odom_count = 0
        self.status = []  # (t, text)
        self.collided = None
        self.clearance = None
        self.counts = {"plan": 0, "tentacles": 0, "footprint": 0, "map": 0}
        self.warnings = []  # (t, text) from the planner on /rosout, WARN and above
        self.infos = []  # (t, text) from the planner on /rosout, INFO

    def on_cmd(self, m):
        with self.lock:
            self.cmd.append((time.monotonic(), m.linear.x, m.angular.z))

    def on_odom(self, m):
        q = m.pose.pose.orientation
        yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
        with self.lock:
            self.odom = (time.monotonic(), m.pose.pose.position.x, m.pose.pose.position.y, yaw, m.twist.twist.linear.x)
            self.odom_count += 1

    def on_status(self, m):
        with self.lock:
            self.status.append((time.monotonic(), m.data))

    def on_collided(self, m):
        with self.lock:
            self.collided = m.data

    def on_clearance(self, m):
        with self.lock:
            self.clearance = m.data

    def counter(self, name):
        def count(_):
            with self.lock:
                self.counts[name] += 1
        return count

    def on_log(self, m):
        if m.name != "/tentacles_planner":
            return
        with self.lock:
            (self.warnings if m.level >= 4 else self.infos).append((time.monotonic(), m.msg))  # 4: Log.WARN

    def last_status(self):
        with self.lock:
            return self.status[-1][1] if self.status else ""


def wait_for(what, predicate, timeout, step=0.02):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    raise Failed(f"timed out after {timeout:.0f} s waiting for {what}")


def run(args, processes, tmp, failures, summary):
    import rosgraph
    import rospy
    from geometry_msgs.msg import PolygonStamped, PoseStamped, Twist
    from nav_msgs.msg import OccupancyGrid, Odometry, Path
    from rosgraph_msgs.msg import Log
    from std_msgs.msg import Bool, Float64, String

    env = os.environ.copy()
    planner_binary = os.path.join(args.devel, "lib", "tentacles_ros", "tentacles_planner")
    for binary in (planner_binary, os.path.join(args.devel, "lib", "tentacles_ros", "tentacles_sim")):
        if not os.access(binary, os.X_OK):
            raise Failed(f"{binary}: not built")

    def check(condition, message):
        if not condition:
            failures.append(message)
        return condition

    # --- the master --------------------------------------------------------------------------------------
    processes.start("roscore", ["roscore", "-p", str(args.port)], env)
    master = rosgraph.Master("/corridor_test")

    def master_up():
        try:
            master.getPid()
            return True
        except Exception:
            return False
    wait_for("roscore to answer", master_up, 20.0)

    # --- 1: a bad parameter is one clear line and exit code 2 ----------------------------------------------
    bad = processes.start("bad_planner", [planner_binary, "__name:=bad_planner", "_speed_set:=16"], env)
    try:
        code = bad.wait(timeout=20)
    except subprocess.TimeoutExpired:
        code = None
    bad_log = processes.log("bad_planner")
    check(code == 2, f"tentacles_planner with ~speed_set 16 exited with {code}, expected 2: {bad_log.strip()}")
    check("error: ~speed_set = 16: must be in 0..15" in bad_log,
          f"tentacles_planner with ~speed_set 16 did not say why: {bad_log.strip()}")
    processes.stop(bad)

    rospy.init_node("corridor_test", anonymous=True, disable_signals=True)
    rec = Recorder()
    rospy.Subscriber("/rosout", Log, rec.on_log, queue_size=100)

    # --- 2: no map: zero cmd_vel at the control rate, and goals are rejected ---------------------------------
    lonely_cmd = []
    lonely_status = []
    rospy.Subscriber("/lonely/cmd_vel", Twist, lambda m: lonely_cmd.append((time.monotonic(), m.linear.x, m.angular.z)))
    rospy.Subscriber("/lonely_planner/status", String, lambda m: lonely_status.append(m.data))
    lonely_goal = rospy.Publisher("/lonely/goal", PoseStamped, queue_size=1, latch=True)
    lonely = processes.start("lonely_planner", [
        planner_binary, "__name:=lonely_planner", "map:=/lonely/map", "odom:=/lonely/odom",
        "cmd_vel:=/lonely/cmd_vel", "/move_base_simple/goal:=/lonely/goal"], env)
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
    processes.stop(lonely)

    # --- 3: the corridor ---------------------------------------------------------------------------------
    rospy.Subscriber("/cmd_vel", Twist, rec.on_cmd, queue_size=100)
    rospy.Subscriber("/odom", Odometry, rec.on_odom, queue_size=10)
    rospy.Subscriber("/tentacles_planner/status", String, rec.on_status, queue_size=100)
    rospy.Subscriber("/tentacles_sim/collided", Bool, rec.on_collided)
    rospy.Subscriber("/tentacles_sim/clearance", Float64, rec.on_clearance)
    rospy.Subscriber("/plan", Path, rec.counter("plan"))
    rospy.Subscriber("/tentacles", rospy.AnyMsg, rec.counter("tentacles"))  # visualization_msgs/MarkerArray
    rospy.Subscriber("/footprint", PolygonStamped, rec.counter("footprint"))
    rospy.Subscriber("/map", OccupancyGrid, rec.counter("map"))
    goals = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=10)
    pause = rospy.Publisher("/tentacles_sim/pause_odometry", Bool, queue_size=1, latch=True)

    launch = processes.start("roslaunch", ["roslaunch", "--wait", "tentacles_ros", "corridor.launch",
                                           f"mode:={args.mode}"], env)
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the planner's status", lambda: rec.last_status(), 20.0)
    wait_for("the map", lambda: rec.counts["map"] > 0, 10.0)
    wait_for("the planner to prepare the map", lambda: any("map of 600 x 500 cells" in m for _, m in rec.infos), 20.0)
    wait_for("goal subscriber", lambda: goals.get_num_connections() > 0, 10.0)

    def send(x, y, frame="map"):
        g = PoseStamped()
        g.header.frame_id = frame
        g.header.stamp = rospy.Time.now()
        g.pose.position.x, g.pose.position.y = x, y
        g.pose.orientation.w = 1.0
        n = len(rec.status)
        goals.publish(g)
        return n

    def next_status(after, prefixes, timeout):
        def find():
            with rec.lock:
                return next((s for _, s in rec.status[after:] if s.startswith(prefixes)), None)
        return wait_for(f"a status starting with {prefixes}", find, timeout)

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
    with rec.lock:
        recent = [c for c in rec.cmd if c[0] > time.monotonic() - 0.5]
    check(recent and all(v > 0.2 for _, v, _ in recent), "before the pause, cmd_vel was not the driving command")
    paused = time.monotonic()
    pause.publish(Bool(data=True))
    time.sleep(1.5)
    with rec.lock:
        after = [c for c in rec.cmd if c[0] > paused]
        stale_warnings = [w for t, w in rec.warnings if t > paused]
    zero_at = next((t for t, v, w in after if v == 0.0 and w == 0.0), None)
    if check(zero_at is not None, "cmd_vel never became zero after the odometry stopped"):
        stop_latency = zero_at - paused
        summary["stop after stale odometry [s]"] = round(stop_latency, 3)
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
    resumed = time.monotonic()
    pause.publish(Bool(data=False))

    # Arrival.
    arrived = next_status(n, ("arrived", "failed", "blocked", "rejected"), ARRIVAL_BOUND - (time.monotonic() - sent))
    arrival_time = time.monotonic() - sent
    summary["planner"] = arrived
    summary["arrival after the goal [s]"] = round(arrival_time, 1)
    summary["of which paused [s]"] = round(resumed - paused, 1)
    check(arrived.startswith("arrived"), f"the planner did not arrive: {arrived}")
    time.sleep(0.5)
    with rec.lock:
        _, x, y, _, v = rec.odom
        last = rec.cmd[-5:]
    distance = math.hypot(GOAL[0] - x, GOAL[1] - y)
    summary["final distance to the goal [m]"] = round(distance, 3)
    check(distance <= TOLERANCE, f"the robot stopped {distance:.3f} m from the goal, tolerance {TOLERANCE} m")
    check(v == 0.0 and all(c[1] == 0.0 and c[2] == 0.0 for c in last), "the robot did not stop on arrival")
    check(rec.collided is False, f"the simulator reports a collision of the footprint (collided = {rec.collided})")
    summary["closest approach of the footprint to a wall [m]"] = (
        None if rec.clearance is None else round(rec.clearance, 4))
    check(rec.clearance is not None and rec.clearance > 0.0, f"footprint clearance {rec.clearance}")
    for topic in ("plan", "tentacles", "footprint"):
        check(rec.counts[topic] > 0, f"nothing was published on /{topic}")
    summary["messages on /plan, /tentacles, /footprint"] = (
        rec.counts["plan"], rec.counts["tentacles"], rec.counts["footprint"])
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--devel", required=True, help="the build's devel space (build/ros/devel)")
    parser.add_argument("--package", required=True, help="the tentacles_ros package folder (ros/)")
    parser.add_argument("--mode", default="receding_horizon", choices=["receding_horizon", "thesis"])
    args = parser.parse_args()

    for module in ("rospy", "rosgraph", "geometry_msgs", "nav_msgs", "std_msgs", "rosgraph_msgs"):
        if importlib.util.find_spec(module) is None:
            print(f"corridor_test: FAILED: {sys.executable} has no Python module {module} "
                  "(scripts/install-deps.sh installs Debian's python3-* ROS packages)")
            return 1
    for tool in ("roscore", "roslaunch"):
        if shutil.which(tool) is None:
            print(f"corridor_test: FAILED: {tool} is not installed (Debian: ros-core)")
            return 1

    tmp = tempfile.mkdtemp(prefix="tentacles-ros-test-")
    args.port = free_port()
    os.environ.update({
        "ROS_MASTER_URI": f"http://127.0.0.1:{args.port}",
        "ROS_IP": "127.0.0.1",
        "ROS_HOME": os.path.join(tmp, "home"),
        "ROS_LOG_DIR": os.path.join(tmp, "log"),
        "ROS_PACKAGE_PATH": os.pathsep.join(p for p in (args.package, os.environ.get("ROS_PACKAGE_PATH")) if p),
        "CMAKE_PREFIX_PATH": os.pathsep.join(p for p in (args.devel, os.environ.get("CMAKE_PREFIX_PATH")) if p),
        "PYTHONUNBUFFERED": "1",
    })
    os.environ.pop("ROS_HOSTNAME", None)
    os.makedirs(os.environ["ROS_HOME"])
    processes = Processes(tmp)
    failures, summary = [], {}

    def on_signal(number, _frame):
        if number == signal.SIGALRM:
            raise Deadline(f"hard deadline of {DEADLINE:.0f} s passed")
        raise Deadline(f"stopped by signal {number}")
    for number in (signal.SIGALRM, signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(number, on_signal)
    signal.alarm(int(DEADLINE))

    started = time.monotonic()
    try:
        run(args, processes, tmp, failures, summary)
    except (Failed, Deadline) as e:
        failures.append(str(e))
    except Exception as e:  # a bug in the test, or rospy failing: still clean up and say so
        failures.append(f"{type(e).__name__}: {e}")
    finally:
        signal.alarm(0)
        for number in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
            signal.signal(number, signal.SIG_IGN)
        try:
            import rospy
            if rospy.core.is_initialized():
                rospy.signal_shutdown("test over")
        except Exception:  # rospy half started: the processes below are stopped all the same
            pass
        launch_log = processes.log("roslaunch")
        processes.stop()

    summary["test wall time [s]"] = round(time.monotonic() - started, 1)
    print(f"corridor_test ({args.mode}):")
    for key, value in summary.items():
        print(f"  {key}: {value}")
    if failures:
        print("--- roslaunch output (last 40 lines) ---")
        print("\n".join(launch_log.splitlines()[-40:]))
        for f in failures:
            print(f"corridor_test: FAILED: {f}")
        print(f"corridor_test: logs kept in {tmp}")
        return 1
    shutil.rmtree(tmp, ignore_errors=True)
    print("corridor_test: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
