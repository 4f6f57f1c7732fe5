#!/usr/bin/env python3
"""Soak run of tentacles_planner and tentacles_sim: seeded random goals, one after the other, in each map for a
given time of robot (simulated) time, faster than real time (tentacles_sim is the clock, /use_sim_time).

The maps: the corridor (ros/maps/corridor.yaml) and an MRPB office (../shared/benchmarks/mrpb/office02/map.yaml
from the repository's root, referenced where it is). In each, the robot starts at a random free pose and drives
goals drawn at random among the free cells 2-12 m away; after two goals in a row that it did not reach, it is put
at rest somewhere else (tentacles_sim ~reset; the planner sees its pose jump while idle). It asserts:
  - no collision: tentacles_sim's true footprint never met an occupied cell;
  - every goal ended (arrived, failed, rejected) with a reason, within GOAL_BOUND of robot time;
  - cmd_vel stayed safe (rosharness.command_faults without the gap test, whose receive times the wall clock
    skews at this speed) and continuous: the planner's own longest gap between two cmd_vel, in robot time over
    the speed-up, at most MAX_NODE_GAP. (A busy machine delays the whole planner process now and then, and
    simulated time makes that delay speed-up times longer; the fault tests, in real time, bound the gap at
    0.25 s.)
  - missed planning deadlines at most MAX_MISSED_PER_10K per 10,000 steps; no internal error in any callback;
  - the planner's resident memory, sampled every 10 s of robot time, grew by at most RSS_BOUND_MIB after the
    first WARM_UP s. (Under AddressSanitizer the nodes run with quarantine_size_mb=0: its quarantine of freed
    memory, 256 MB by default, would otherwise grow the resident size by 88 MiB in a minute.)

    scripts/soak.sh --hours 1                 # an hour of robot time in each map
    ros/test/soak.py --devel build/ros/devel --package ros --robot-seconds 60   # what CI runs (RosSoak.short)
"""

import math
import os
import random
import subprocess
import sys
import time

import rosharness
from rosharness import Failed, wait_for

GOAL_BOUND = 600.0  # [s] of robot time from a goal to its end; receding_horizon gives up after 30 s without progress
MAX_NODE_GAP = 0.5  # [s]: the planner's longest cmd_vel gap [s of robot time] over the speed-up
MAX_MISSED_PER_10K = 10  # missed step deadlines per 10,000 planning steps
WARM_UP = 60.0  # [s] of robot time before the memory baseline (a third of the run when that is shorter)
RSS_BOUND_MIB = 8.0  # growth of the planner's resident set after the warm-up
CLEARANCE = 0.7  # [m]: free disc around a start pose or a goal, to draw fewer goals the planner must refuse


def repository_root():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


MAPS = {
    "corridor": os.path.join(repository_root(), "ros", "maps", "corridor.yaml"),
    "office02": os.path.join(repository_root(), "..", "shared", "benchmarks", "mrpb", "office02", "map.yaml"),
}


class FreeCells:
    """The free cells of an OccupancyGrid message, to draw poses from."""

    def __init__(self, grid):
        info = grid.info
        self.width, self.height, self.resolution = info.width, info.height, info.resolution
        self.ox, self.oy = info.origin.position.x, info.origin.position.y
        data = grid.data
        reach = int(math.ceil(CLEARANCE / self.resolution))
        occupied = [v != 0 for v in data]
        # A cell is a candidate when the square of half-side `reach` around it is free: a summed-area table.
        w, h = self.width, self.height
        table = [0] * ((w + 1) * (h + 1))
        for j in range(h):
            row = 0
            for i in range(w):
                row += occupied[j * w + i]
                table[(j + 1) * (w + 1) + i + 1] = table[j * (w + 1) + i + 1] + row
        self.cells = []
        for j in range(reach, h - reach):
            for i in range(reach, w - reach):
                x0, y0, x1, y1 = i - reach, j - reach, i + reach + 1, j + reach + 1
                total = (table[y1 * (w + 1) + x1] - table[y0 * (w + 1) + x1] - table[y1 * (w + 1) + x0]
                         + table[y0 * (w + 1) + x0])
                if total == 0:
                    self.cells.append((i, j))
        if not self.cells:
            raise Failed(f"the map has no free cell with {CLEARANCE} m of room around it")

    def point(self, rng):
        i, j = rng.choice(self.cells)
        return self.ox + (i + 0.5) * self.resolution, self.oy + (j + 0.5) * self.resolution

    def goal(self, rng, x, y, near=2.0, far=12.0):
        for _ in range(1000):
            gx, gy = self.point(rng)
            if near <= math.hypot(gx - x, gy - y) <= far:
                return gx, gy
        return self.point(rng)


def read_map_server(yaml_path):
    """The free cells of a map_server map (YAML and PGM, negate 0, trinary), as an OccupancyGrid-like value."""
    import types
    entries = {}
    with open(yaml_path) as f:
        for line in f:
            if ":" in line:
                key, value = line.split(":", 1)
                entries[key.strip()] = value.split("#")[0].strip()
    image = os.path.join(os.path.dirname(yaml_path), entries["image"])
    with open(image, "rb") as f:
        raw = f.read()
    fields, at = [], 0
    while len(fields) < 4:
        while raw[at:at + 1].isspace():
            at += 1
        if raw[at:at + 1] == b"#":
            while raw[at:at + 1] != b"\n":
                at += 1
            continue
        end = at
        while not raw[end:end + 1].isspace():
            end += 1
        fields.append(raw[at:end])
        at = end
    width, height, top = int(fields[1]), int(fields[2]), int(fields[3])
    pixels = raw[at + 1:at + 1 + width * height]
    occupied, free = float(entries["occupied_thresh"]), float(entries["free_thresh"])
    data = []
    for j in range(height):  # row 0 at the bottom
        row = pixels[(height - 1 - j) * width:(height - j) * width]
        for v in row:
            p = (top - v) / top
            data.append(100 if p > occupied else (0 if p < free else -1))
    origin = [float(v) for v in entries["origin"].strip("[]").split(",")]
    info = types.SimpleNamespace(width=width, height=height, resolution=float(entries["resolution"]),
                                 origin=types.SimpleNamespace(position=types.SimpleNamespace(x=origin[0], y=origin[1])))
    return types.SimpleNamespace(info=info, data=data)


def soak_map(ctx, rec, name, rng, robot_seconds, totals):
    check = ctx.check
    rospy = ctx.rospy
    from geometry_msgs.msg import Pose2D
    path = os.path.normpath(MAPS[name])
    if not os.path.exists(path):
        raise Failed(f"{path}: no such map (the MRPB benchmarks are expected in ../shared/benchmarks/mrpb)")
    cells = FreeCells(read_map_server(path))
    start = cells.point(rng)
    rec.clear()
    goals = rosharness.Goals(rospy, rec)
    reset = rospy.Publisher("/tentacles_sim/reset", Pose2D, queue_size=1)
    launch = ctx.launch(name=f"roslaunch_{name}", mode=ctx.args.mode, map_file=path, start_x=start[0],
                        start_y=start[1], start_theta=rng.uniform(-math.pi, math.pi),
                        time_scale=ctx.args.time_scale, output="log")
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 60.0)
    wait_for("the planner to prepare the map", lambda: any(m.startswith("tentacles_planner: map of") for _, m in
                                                             rec.infos), 60.0)
    wait_for("the planner's subscriptions", lambda: goals.publisher.get_num_connections() > 0
             and reset.get_num_connections() > 0, 20.0)
    pid = wait_for("the planner's process id", lambda: ctx.node_pid("/tentacles_planner"), 20.0)
    began, wall_began = rec.now(), time.monotonic()
    stats = {"goals": 0, "arrived": 0, "failed": 0, "rejected": 0, "resets": 0, "endless": 0}
    reasons = {}
    rss = []  # (robot time, KiB)
    misses_in_a_row = 0
    last_sample = -math.inf

    def robot_time():
        return rec.now() - began

    def sample():
        nonlocal last_sample
        if robot_time() - last_sample >= 10.0:
            last_sample = robot_time()
            kib = rosharness.rss_kib(pid)
            if kib is not None:
                rss.append((last_sample, kib))
        if rec.collided:
            raise Failed(f"{name}: the footprint collided (tentacles_sim ~collided); the pose is in its log")

    while robot_time() < robot_seconds and not ctx.failures:
        with rec.lock:
            x, y = rec.odom[1], rec.odom[2]
        gx, gy = cells.goal(rng, x, y)
        n, sent = goals.send(gx, gy)
        stats["goals"] += 1
        outcome = None
        while outcome is None:
            time.sleep(0.05)
            sample()
            with rec.lock:
                outcome = next((s for _, s in rec.status[n:]
                                if s.startswith(("arrived", "failed", "rejected", "cancelled"))), None)
            if outcome is None and rec.now() - sent > GOAL_BOUND:
                check(False, f"{name}: the goal ({gx:.2f}, {gy:.2f}) neither arrived nor ended in "
                             f"{GOAL_BOUND:.0f} s of robot time; last status: {rec.last_status()}")
                outcome = "endless"
            if launch.poll() is not None:
                raise Failed(f"{name}: roslaunch ended with {launch.poll()} (a node died)")
        kind, _, why = outcome.partition(": ")
        check(kind == "endless" or why.strip(), f"{name}: a goal ended without a reason: {outcome!r}")
        stats[kind] = stats.get(kind, 0) + 1
        if kind != "arrived":
            # The reason's kind: its words up to the first number.
            words = []
            for word in why.split()[:6]:
                if any(c.isdigit() for c in word):
                    break
                words.append(word)
            key = kind + ": " + " ".join(words)
            reasons[key] = reasons.get(key, 0) + 1
        misses_in_a_row = 0 if kind == "arrived" else misses_in_a_row + 1
        if misses_in_a_row >= 2:
            misses_in_a_row = 0
            for _ in range(20):  # the simulator refuses a pose where the footprint collides
                px, py = cells.point(rng)
                pose = Pose2D(x=px, y=py, theta=rng.uniform(-math.pi, math.pi))
                reset.publish(pose)
                try:
                    wait_for("the reset", lambda: math.hypot(rec.odom[1] - px, rec.odom[2] - py) < 0.05, 2.0)
                    stats["resets"] += 1
                    break
                except Failed:
                    continue
            time.sleep(0.3)

    # The totals for this map.
    wait_for("the planner's diagnostics", lambda: rec.diagnostics_count > 0, 10.0)
    time.sleep(1.2 / max(ctx.args.time_scale, 1.0))
    steps = int(rec.diagnostic("planning steps", "0"))
    missed = int(rec.diagnostic("missed deadlines", "0"))
    node_gap = float(rec.diagnostic("max cmd_vel gap [s]", "inf"))
    heard = rec.commands()
    faults = rosharness.command_faults(heard, max_gap=math.inf,
                                       max_yaw_rate=float(rec.diagnostic("max command yaw rate [rad/s]", "inf")))
    check(not faults, f"{name}: cmd_vel was not safe ({len(faults)} faults), e.g. {faults[:3]}")
    wall = time.monotonic() - wall_began
    speed_up = robot_time() / wall
    check(node_gap / speed_up <= MAX_NODE_GAP,
          f"{name}: the planner's longest cmd_vel gap was {node_gap} s of robot time, {node_gap / speed_up:.2f} s "
          f"at the speed-up of {speed_up:.2f}, more than {MAX_NODE_GAP} s")
    check(missed * 10000 <= MAX_MISSED_PER_10K * max(steps, 1),
          f"{name}: {missed} missed deadlines in {steps} steps, more than {MAX_MISSED_PER_10K} per 10,000")
    check(rec.diagnostic("callback errors") == "0", f"{name}: callback errors: {rec.diagnostic('message')}")
    check(rec.collided is False, f"{name}: the footprint collided")
    warm_up = min(WARM_UP, robot_seconds / 3.0)
    base = [kib for t, kib in rss if t >= warm_up]
    growth = (max(base) - base[0]) / 1024.0 if len(base) >= 2 else 0.0
    check(len(base) >= 2, f"{name}: too few memory samples after the warm-up ({len(base)})")
    check(growth <= RSS_BOUND_MIB, f"{name}: the planner's resident memory grew by {growth:.1f} MiB after the "
                                   f"warm-up, more than {RSS_BOUND_MIB} MiB")
    ctx.summary[name] = {
        "robot time [s]": round(robot_time(), 1), "wall time [s]": round(wall, 1),
        "speed-up": round(robot_time() / wall, 2), **stats, "not reached, by reason": reasons,
        "planning steps": steps, "missed deadlines": missed,
        "max step [ms]": rec.diagnostic("max step [ms]"), "mean step [ms]": rec.diagnostic("mean step [ms]"),
        "planner's longest cmd_vel gap [s robot time], at [s]": (node_gap, rec.diagnostic("max cmd_vel gap at [s]")),
        "control loop late (gaps over 3 periods, warnings)": sum("ran late" in m for _, m in rec.warnings),
        "cmd_vel messages": len(heard),
        "RSS at the warm-up, at the end, growth [MiB]": (round(base[0] / 1024, 1) if base else None,
                                                         round(rss[-1][1] / 1024, 1) if rss else None,
                                                         round(growth, 2)),
        "least clearance of the footprint [m]": rec.clearance,
        "refused (odometry, transform, map, goal), pose jumps": tuple(
            rec.diagnostic(k) for k in ("refused odometry", "refused transform", "refused map", "refused goal",
                                        "pose jumps")),
    }
    totals["robot time"] += robot_time()
    ctx.processes.stop(launch)


def sanitized(binary):
    """Whether a binary is built with AddressSanitizer (it links libasan)."""
    try:
        return "libasan" in subprocess.run(["ldd", binary], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return False


def run(ctx):
    if sanitized(ctx.binary("tentacles_planner")):
        options = os.environ.get("ASAN_OPTIONS", "")
        os.environ["ASAN_OPTIONS"] = (options + ":" if options else "") + "quarantine_size_mb=0"
        ctx.summary["AddressSanitizer"] = "the nodes run with quarantine_size_mb=0, so that RSS is memory in use"
    ctx.binary("tentacles_planner")
    ctx.binary("tentacles_sim")
    ctx.start_master()
    rospy = ctx.init_node("soak", sim_time=True)
    rec = rosharness.Recorder(rospy)
    rec.subscribe()
    rng = random.Random(ctx.args.seed)
    robot_seconds = ctx.args.robot_seconds if ctx.args.robot_seconds else ctx.args.hours * 3600.0
    totals = {"robot time": 0.0}
    for name in ctx.args.maps.split(","):
        if name not in MAPS:
            raise Failed(f"--maps: unknown map {name} (known: {', '.join(MAPS)})")
        soak_map(ctx, rec, name, rng, robot_seconds, totals)
        if ctx.failures:
            break
    ctx.summary["robot time, all maps [h]"] = round(totals["robot time"] / 3600.0, 3)


def add_arguments(parser):
    parser.add_argument("--hours", type=float, default=1.0, help="robot time in each map [h] (default 1)")
    parser.add_argument("--robot-seconds", type=float, default=0.0, help="robot time in each map [s], instead")
    parser.add_argument("--maps", default="corridor,office02", help=f"comma-separated, of {', '.join(MAPS)}")
    parser.add_argument("--time-scale", type=float, default=4.0, help="simulated time per wall time (default 4)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--mode", default="receding_horizon", choices=["receding_horizon", "thesis"])


def deadline(args):
    """Three times the wall time the robot time takes at the speed-up, plus two minutes per map to start."""
    robot_seconds = args.robot_seconds if args.robot_seconds else args.hours * 3600.0
    maps = len(args.maps.split(","))
    return maps * (3.0 * robot_seconds / max(args.time_scale, 1.0) + 120.0)


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], add_arguments, deadline=deadline))
