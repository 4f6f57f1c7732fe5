"""What the ROS integration tests share (corridor_test.py, fault_test.py, soak.py): a real roscore on a free port
with ROS_HOME and ROS_LOG_DIR in a temporary folder, the processes started and always stopped, a recorder of what
a subscriber hears, and the numeric checks on cmd_vel.

A test is a function body(ctx) run by main(): ctx.processes, ctx.failures (one line each), ctx.summary (printed),
ctx.check(condition, message), ctx.args. main() returns 0 when it passed, 1 when it failed (a missing rospy, message
module or roscore is a failure too: scripts/install-deps.sh installs them); a hard deadline stops the test.
"""

import argparse
import importlib
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

# What a subscriber may hear on cmd_vel from tentacles_planner with ros/config/norma_corridor.yaml.
SPEED = 0.25  # v_k of speed set 0 [m/s]: every command is 0 or this
ALPHA = 0.2  # rotational_acceleration [rad/s^2]: the yaw rate ramps at most this fast, stops excepted
CONTROL_RATE = 30.0  # [Hz]
# The longest gap between two cmd_vel messages a subscriber may hear on the CI machine (2 cores, shared, and
# under the sanitizers): 7.5 control periods [s]. The node itself reports its own longest gap on /diagnostics.
MAX_CMD_GAP = 0.25
NORMA = ((-0.4575, -0.3175), (0.4575, -0.3175), (0.4575, 0.3175), (-0.4575, 0.3175))  # footprint [m]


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


def rss_kib(pid, field="VmRSS"):
    """The resident set size of a process [KiB] (VmHWM: its peak), None when it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


class Processes:
    """The processes a test started, and their descendants: stopped with SIGINT, then SIGKILL."""

    def __init__(self, log_dir):
        self.log_dir = log_dir
        self.started = []  # (name, Popen)

    def start(self, name, argv, env=None):
        log = open(os.path.join(self.log_dir, name + ".log"), "w")
        p = subprocess.Popen(argv, env=env or os.environ.copy(), stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True)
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
            time.sleep(0.05)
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


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def footprint_at(x, y, theta, outline=NORMA):
    c, s = math.cos(theta), math.sin(theta)
    return [(x + c * px - s * py, y + s * px + c * py) for px, py in outline]


def polygon_box_gap(polygon, box):
    """The distance between a convex polygon and an axis-aligned box (x0, y0, x1, y1); 0 when they overlap."""
    x0, y0, x1, y1 = box
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]

    def inside(p, poly):
        sign = 0
        for i in range(len(poly)):
            (ax, ay), (bx, by) = poly[i], poly[(i + 1) % len(poly)]
            cross = (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax)
            if cross != 0:
                if sign and (cross > 0) != (sign > 0):
                    return False
                sign = cross
        return True

    def segment_distance(p, a, b):
        dx, dy = b[0] - a[0], b[1] - a[1]
        t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)))
        return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)

    def crosses(a, b, c, d):
        def orient(p, q, r):
            return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
        return (orient(a, b, c) * orient(a, b, d) < 0) and (orient(c, d, a) * orient(c, d, b) < 0)

    if any(inside(p, corners) for p in polygon) or any(inside(c, polygon) for c in corners):
        return 0.0
    best = math.inf
    for i in range(len(polygon)):
        a, b = polygon[i], polygon[(i + 1) % len(polygon)]
        for j in range(4):
            c, d = corners[j], corners[(j + 1) % 4]
            if crosses(a, b, c, d):
                return 0.0
            best = min(best, segment_distance(a, c, d), segment_distance(c, a, b))
    return best


class Recorder:
    """What the test hears, with receive times in ROS time (the simulated clock under /use_sim_time)."""

    def __init__(self, rospy):
        self.rospy = rospy
        self.lock = threading.Lock()
        self.cmd = []  # (t, v, w)
        self.odom = None  # (t, x, y, yaw, v, w)
        self.odom_count = 0
        self.status = []  # (t, text)
        self.collided = None
        self.clearance = None
        self.diagnostics = {}  # key -> value, the planner's latest
        self.diagnostics_count = 0
        self.counts = {"plan": 0, "tentacles": 0, "footprint": 0, "map": 0}
        self.warnings = []  # (t, text) from the planner on /rosout, WARN and above
        self.infos = []  # (t, text) from the planner on /rosout, INFO

    def now(self):
        return self.rospy.get_time()

    def on_cmd(self, m):
        with self.lock:
            self.cmd.append((self.now(), m.linear.x, m.angular.z))

    def on_odom(self, m):
        p = m.pose.pose
        with self.lock:
            self.odom = (self.now(), p.position.x, p.position.y, yaw_of(p.orientation), m.twist.twist.linear.x,
                         m.twist.twist.angular.z)
            self.odom_count += 1

    def on_status(self, m):
        with self.lock:
            self.status.append((self.now(), m.data))

    def on_collided(self, m):
        with self.lock:
            self.collided = m.data

    def on_clearance(self, m):
        with self.lock:
            self.clearance = m.data

    def on_diagnostics(self, m):
        for status in m.status:
            if status.hardware_id == "tentacles_planner":
                with self.lock:
                    self.diagnostics = {kv.key: kv.value for kv in status.values}
                    self.diagnostics["level"] = status.level
                    self.diagnostics["message"] = status.message
                    self.diagnostics_count += 1

    def counter(self, name):
        def count(_):
            with self.lock:
                self.counts[name] += 1
        return count

    def on_log(self, m):
        if m.name != "/tentacles_planner":
            return
        with self.lock:
            (self.warnings if m.level >= 4 else self.infos).append((self.now(), m.msg))  # 4: Log.WARN

    def clear(self):
        """Forgets what it heard (a new launch: its clock starts again)."""
        with self.lock:
            self.cmd, self.status, self.warnings, self.infos = [], [], [], []
            self.odom, self.odom_count, self.collided, self.clearance = None, 0, None, None
            self.diagnostics, self.diagnostics_count = {}, 0

    def last_status(self):
        with self.lock:
            return self.status[-1][1] if self.status else ""

    def commands(self, since=-math.inf, until=math.inf):
        with self.lock:
            return [c for c in self.cmd if since <= c[0] <= until]

    def diagnostic(self, key, default=None):
        with self.lock:
            return self.diagnostics.get(key, default)

    def subscribe(self, planner_odom="/odom"):
        """The topics of corridor.launch. `planner_odom`: the odometry the planner hears (for the pose)."""
        rospy = self.rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PolygonStamped, Twist
        from nav_msgs.msg import OccupancyGrid, Odometry, Path
        from rosgraph_msgs.msg import Log
        from std_msgs.msg import Bool, Float64, String
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=100)
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd, queue_size=100)
        rospy.Subscriber("/odom", Odometry, self.on_odom, queue_size=10)
        rospy.Subscriber("/tentacles_planner/status", String, self.on_status, queue_size=100)
        rospy.Subscriber("/tentacles_sim/collided", Bool, self.on_collided)
        rospy.Subscriber("/tentacles_sim/clearance", Float64, self.on_clearance)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=10)
        rospy.Subscriber("/plan", Path, self.counter("plan"))
        rospy.Subscriber("/tentacles", rospy.AnyMsg, self.counter("tentacles"))  # visualization_msgs/MarkerArray
        rospy.Subscriber("/footprint", PolygonStamped, self.counter("footprint"))
        rospy.Subscriber("/map", OccupancyGrid, self.counter("map"))


class Goals:
    """Goals for the planner on /move_base_simple/goal, and its answers on ~status."""

    def __init__(self, rospy, rec):
        from geometry_msgs.msg import PoseStamped
        self.rospy, self.rec, self.PoseStamped = rospy, rec, PoseStamped
        self.publisher = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=10)

    def send(self, x, y, frame="map"):
        """Publishes the goal; returns how many statuses came before it, and when (ROS time)."""
        g = self.PoseStamped()
        g.header.frame_id = frame
        g.header.stamp = self.rospy.Time.now()
        g.pose.position.x, g.pose.position.y = x, y
        g.pose.orientation.w = 1.0
        n = len(self.rec.status)
        self.publisher.publish(g)
        return n, self.rec.now()

    def drive(self, x, y, retry_for=20.0):
        """Sends the goal until the planner drives it: its odometry subscription and its tf listener may connect
        after ours, and a goal rejected for want of odometry or of a pose from tf is sent again, for up to
        `retry_for` seconds. Returns how many statuses came before the goal that drives."""
        deadline = time.monotonic() + retry_for
        while True:
            n, _ = self.send(x, y)
            s = self.next_status(n, ("driving", "rejected"), 10.0)
            if s.startswith("driving"):
                return n
            if not ("no odometry" in s or "no pose from tf" in s) or time.monotonic() > deadline:
                raise Failed(f"the goal ({x}, {y}) was rejected: {s}")
            time.sleep(0.5)

    def next_status(self, after, prefixes, timeout):
        """The first status after the first `after` that starts with one of the prefixes."""
        def find():
            with self.rec.lock:
                return next((s for _, s in self.rec.status[after:] if s.startswith(prefixes)), None)
        return wait_for(f"a status starting with {prefixes}", find, timeout)


def check_cmd_vel(ctx, rec, since):
    """The checks every integration test ends with: what was heard on cmd_vel since `since` is safe and
    continuous (command_faults, with the node's yaw-rate bound from /diagnostics), and the counts in the summary."""
    heard = rec.commands(since=since)
    gaps = [b[0] - a[0] for a, b in zip(heard, heard[1:])]
    ctx.summary["cmd_vel messages, longest gap heard [s]"] = (len(heard), round(max(gaps, default=0.0), 3))
    ctx.summary["planner's own longest cmd_vel gap [s]"] = rec.diagnostic("max cmd_vel gap [s]")
    ctx.check(rec.diagnostics_count > 0, "the planner published nothing on /diagnostics")
    bound = float(rec.diagnostic("max command yaw rate [rad/s]", "inf"))
    reverse = float(rec.diagnostic("max command reverse speed [m/s]", "0"))
    pivots = rec.diagnostic("turns on the spot") == "yes"
    faults = command_faults(heard, max_yaw_rate=bound, reverse_speed=reverse or None, turns_on_the_spot=pivots)
    ctx.check(not faults, f"cmd_vel was not safe and continuous ({len(faults)} faults), e.g. {faults[:3]}")


def wait_for(what, predicate, timeout, step=0.02, clock=time.monotonic):
    end = clock() + timeout
    while clock() < end:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    raise Failed(f"timed out after {timeout:.0f} s waiting for {what}")


def command_faults(commands, max_gap=MAX_CMD_GAP, speed=SPEED, alpha=ALPHA, rate=CONTROL_RATE, max_yaw_rate=None,
                   reverse_speed=None, turns_on_the_spot=False):
    """Why the commands a subscriber heard are not safe and continuous, one line each (empty: they are):
    finite; v either 0 or v_k, or -reverse_speed straight (omega = 0) when the node reverses (`reverse_speed`,
    its bound from /diagnostics); a stop is total (v = 0 with omega = 0), unless the node turns on the spot
    (`turns_on_the_spot`, the recovery's and the goal's turns, from /diagnostics); |omega| within `max_yaw_rate` (the
    node's bound, from /diagnostics) when given; the yaw rate ramps by at most alpha per control period between
    two driving commands (a stop is never ramped; the first command after one starts from the measured yaw rate,
    which a subscriber does not hear); no gap over max_gap."""
    faults = []
    step = alpha / rate * (1 + 1e-6) + 1e-12
    previous = None
    for t, v, w in commands:
        where = f"at t = {t:.3f} s: (v, omega) = ({v!r}, {w!r})"
        if not (math.isfinite(v) and math.isfinite(w)):
            faults.append(f"cmd_vel not finite {where}")
        elif v < 0.0 and reverse_speed is not None and math.isclose(v, -reverse_speed, rel_tol=1e-9):
            if w != 0.0:
                faults.append(f"cmd_vel reverses while turning {where}")
        elif v not in (0.0, speed) and not math.isclose(v, speed, rel_tol=1e-9):
            reverse = f", nor -{reverse_speed} m/s (the reverse)" if reverse_speed is not None else ""
            faults.append(f"cmd_vel speed is neither 0 nor v_k = {speed} m/s{reverse} {where}")
        elif v == 0.0 and w != 0.0 and not turns_on_the_spot:
            faults.append(f"cmd_vel turns without driving {where}")
        elif max_yaw_rate is not None and abs(w) > max_yaw_rate * (1 + 1e-9):
            faults.append(f"cmd_vel yaw rate beyond {max_yaw_rate} rad/s {where}")
        if previous is not None:
            pt, pv, pw = previous
            if t - pt > max_gap:
                faults.append(f"no cmd_vel for {t - pt:.3f} s (more than {max_gap} s) before t = {t:.3f} s")
            if v != 0.0 and pv != 0.0 and abs(w - pw) > step:
                faults.append(f"cmd_vel yaw rate jumped by {abs(w - pw):.4f} rad/s in one message "
                              f"(ramp alpha / rate = {alpha / rate:.4f}) {where}")
        previous = (t, v, w)
    return faults


def first_zero_after(commands, t0):
    """The time of the first zero command at or after t0; None when there is none."""
    return next((t for t, v, w in commands if t >= t0 and v == 0.0 and w == 0.0), None)


class Context:
    def __init__(self, args, processes, tmp):
        self.args = args
        self.processes = processes
        self.tmp = tmp
        self.failures = []
        self.summary = {}
        self.rospy = None

    def check(self, condition, message):
        if not condition:
            self.failures.append(message)
        return condition

    def binary(self, name):
        path = os.path.join(self.args.devel, "lib", "tentacles_ros", name)
        if not os.access(path, os.X_OK):
            raise Failed(f"{path}: not built")
        return path

    def start_master(self, attempts=3):
        """Starts this test's own roscore and waits for it. Tests run in parallel (ctest -j), each with its own
        master on a port that free_port() found free a moment ago: another test's node may have taken that port
        since, or another test's master may answer on it. A master counts only when its process is a
        descendant of the roscore started here; otherwise the roscore is stopped and another port tried."""
        import rosgraph
        for attempt in range(attempts):
            if attempt:
                self.args.port = free_port()
                os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{self.args.port}"
            roscore = self.processes.start("roscore", ["roscore", "-p", str(self.args.port)])
            master = rosgraph.Master("/rosharness", master_uri=os.environ["ROS_MASTER_URI"])

            def master_up():
                if roscore.poll() is not None:
                    return "exited"
                previous = socket.getdefaulttimeout()
                socket.setdefaulttimeout(2.0)  # something on the port that accepts and never answers
                try:
                    pid = master.getPid()
                except Exception:
                    return False
                finally:
                    socket.setdefaulttimeout(previous)
                return "ours" if pid == roscore.pid or pid in children_of([roscore.pid]) else "another"
            try:
                verdict = wait_for("roscore to answer", master_up, 20.0)
            except Failed:
                verdict = "no answer within 20 s"
            if verdict == "ours":
                return master
            self.processes.stop(only=roscore)
        raise Failed(f"no roscore of this test's own came up on {attempts} free ports (the last on "
                     f"{self.args.port}: {verdict}); its log: {self.processes.log('roscore')[-300:]!r}")

    def init_node(self, name, sim_time=False):
        import rospy
        if sim_time:
            rospy.set_param("/use_sim_time", True)
        rospy.init_node(name, anonymous=True, disable_signals=True)
        self.rospy = rospy
        return rospy

    def launch(self, name="roslaunch", **arguments):
        """roslaunch tentacles_ros corridor.launch with the given arguments."""
        argv = ["roslaunch", "--wait", "tentacles_ros", "corridor.launch"]
        argv += [f"{key}:={value}" for key, value in arguments.items()]
        return self.processes.start(name, argv)

    def node_pid(self, node):
        """The process id of a ROS node, from its own XML-RPC server."""
        import rosgraph
        import xmlrpc.client
        try:
            uri = rosgraph.Master("/rosharness").lookupNode(node)
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/rosharness")
        except (rosgraph.MasterError, OSError, xmlrpc.client.Error):
            return None
        return pid if code == 1 else None


# The Python modules the tests use, with the Debian 12 package of each (scripts/install-deps.sh installs them).
REQUIRED_MODULES = (
    ("rospy", "python3-rospy"),
    ("rosgraph", "python3-rosgraph"),
    ("geometry_msgs.msg", "python3-geometry-msgs"),
    ("nav_msgs.msg", "python3-nav-msgs"),
    ("std_msgs.msg", "python3-std-msgs"),
    ("rosgraph_msgs.msg", "python3-rosgraph-msgs"),
    ("diagnostic_msgs.msg", "python3-diagnostic-msgs"),
    # Issue 14 point 4: move_base's action, laser scans and markers, and the bags a launch records.
    ("actionlib", "python3-actionlib"),
    ("actionlib_msgs.msg", "python3-actionlib-msgs"),
    ("move_base_msgs.msg", "python3-move-base-msgs"),
    ("sensor_msgs.msg", "python3-sensor-msgs"),
    ("visualization_msgs.msg", "python3-visualization-msgs"),
    ("rosbag", "python3-rosbag"),
)


def main(body, description, add_arguments=None, deadline=150.0):
    """Runs body(ctx) with a master environment set up; prints the summary and the failures; returns 0 or 1.
    `deadline`: the hard limit of wall time [s], or a function of the parsed arguments that gives it."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--devel", required=True, help="the build's devel space (build/ros/devel)")
    parser.add_argument("--package", required=True, help="the tentacles_ros package folder (ros/)")
    if add_arguments:
        add_arguments(parser)
    args = parser.parse_args()
    name = os.path.basename(sys.argv[0]).removesuffix(".py")
    if callable(deadline):
        deadline = deadline(args)

    # Everything the tests import, imported here: a missing or broken one fails the test in one line that names
    # the module and its Debian package, never a skip. (importlib.util.find_spec alone would pass a package
    # whose .msg module is missing.)
    for module, package in REQUIRED_MODULES:
        try:
            importlib.import_module(module)
        except ImportError as e:
            print(f"{name}: FAILED: {sys.executable} cannot import the Python module {module} ({e}): install "
                  f"Debian's {package} (scripts/install-deps.sh does)")
            return 1
    for tool, package in (("roscore", "python3-roslaunch"), ("roslaunch", "python3-roslaunch")):
        if shutil.which(tool) is None:
            print(f"{name}: FAILED: {tool} is not on PATH: install Debian's {package} "
                  "(scripts/install-deps.sh does)")
            return 1

    tmp = tempfile.mkdtemp(prefix=f"tentacles-{name}-")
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
    ctx = Context(args, processes, tmp)

    def on_signal(number, _frame):
        if number == signal.SIGALRM:
            raise Deadline(f"hard deadline of {deadline:.0f} s passed")
        raise Deadline(f"stopped by signal {number}")
    for number in (signal.SIGALRM, signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(number, on_signal)
    signal.alarm(int(deadline))

    started = time.monotonic()
    logs = {}
    try:
        body(ctx)
    except (Failed, Deadline) as e:
        ctx.failures.append(str(e))
    except Exception as e:  # a bug in the test, or rospy failing: still clean up and say so
        import traceback
        where = traceback.extract_tb(e.__traceback__)[-1]
        ctx.failures.append(f"{type(e).__name__}: {e} (at {os.path.basename(where.filename)}:{where.lineno})")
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
        logs = {n: processes.log(n) for n, _ in processes.started if n.startswith("roslaunch")}
        processes.stop()

    ctx.summary["test wall time [s]"] = round(time.monotonic() - started, 1)
    title = " ".join(f"{k}={v}" for k, v in vars(args).items() if k not in ("devel", "package", "port"))
    print(f"{name} ({title}):")
    for key, value in ctx.summary.items():
        print(f"  {key}: {value}")
    if ctx.failures:
        for log_name, text in logs.items():
            print(f"--- {log_name} output (last 40 lines) ---")
            print("\n".join(text.splitlines()[-40:]))
        for f in ctx.failures:
            print(f"{name}: FAILED: {f}")
        print(f"{name}: logs kept in {tmp}")
        return 1
    shutil.rmtree(tmp, ignore_errors=True)
    print(f"{name}: passed")
    return 0
