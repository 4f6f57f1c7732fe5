#!/usr/bin/env python3
"""Rviz with ros/rviz/tentacles.rviz under a virtual X server, and the thesis's Fig. 7.2 (CTest: RosRviz.fig7_2).

corridor.launch (receding_horizon, the thesis model) drives Norma toward (9, 7), with tentacles_sim's laser and an
unmapped box in the corridor (issue 14: the scan and the planner's live layer are in the figure too); Debian's
rviz runs the package's config under xvfb-run (a 1200 x 800 screen). The test asserts that
  - every display class the config names is one that the installed rviz declares (its plugin_description.xml);
  - rviz loaded the config: its node subscribes to every topic the config's displays name (a display that failed
    to load subscribes to nothing), and its log holds no ERROR line (two are allowed, neither about the config:
    Debian's rviz always prints the rospack error about the package media_export, which it does not ship, and
    Mesa's GLSL linker refuses the Map display's palette shader under OGRE 1.12, ros2/rviz#1279, while the map
    is drawn all the same);
  - the screen, saved with xwd once the robot has driven 1.5 m, shows the map (its walls and free cells), the
    candidate tentacles (the chosen one purple, feasible green), the footprint (green polygon) and the live
    layer's marks (magenta, the costmap colours of 100): pixels of each colour.
The screenshot is written as PNG (the XWD dump converted here, with zlib) to --output/fig7_2.png. A missing rviz,
xvfb-run or xwd fails the test, naming the Debian package. Real time, about 30 s; a hard deadline after 120 s.
"""

import os
import re
import shutil
import struct
import subprocess
import sys
import time
import zlib

import rosharness
from rosharness import Failed, wait_for

GOAL = (9.0, 7.0)
WIDTH, HEIGHT = 1200, 800  # the virtual screen, and the window size tentacles.rviz asks for [px]
# Colours as the markers and displays draw them (convert.cpp's TentacleMarkers; the Map display's "map" scheme),
# and how far a rendered pixel may be from one (lighting, blending over the background, antialiasing).
PURPLE, GREEN, WALL, FREE, MAGENTA = (148, 0, 212), (25, 191, 51), (0, 0, 0), (216, 216, 216), (255, 0, 255)
BOX = (3.5, 1.0, 3.8, 1.7)  # an unmapped box, as laser_test.py's (x0, y0, x1, y1) [m]
TOLERANCE = 40


def xwd_to_rgb(data):
    """The pixels of an X window dump (xwd's XWD version 7, a ZPixmap of 24 or 32 bits per pixel, TrueColor):
    (width, height, rows of RGB bytes)."""
    header = struct.unpack(">25I", data[:100])
    (header_size, version, pixmap_format, _depth, width, height, _xoffset, byte_order, _unit, _bit_order, _pad,
     bits_per_pixel, bytes_per_line, _visual, red_mask, green_mask, blue_mask, _bits, _entries, colours) = header[:20]
    if version != 7 or pixmap_format != 2 or bits_per_pixel not in (24, 32):
        raise Failed(f"xwd wrote an unexpected dump (version {version}, format {pixmap_format}, "
                     f"{bits_per_pixel} bits per pixel)")
    offset = header_size + 12 * colours
    n = bits_per_pixel // 8
    # Each channel's mask is one byte wide: the byte of the pixel it sits in.
    lanes = []
    for mask in (red_mask, green_mask, blue_mask):
        shift = (mask & -mask).bit_length() - 1
        lanes.append(shift // 8 if byte_order == 0 else n - 1 - shift // 8)
    rows = []
    for y in range(height):
        line = data[offset + y * bytes_per_line:offset + y * bytes_per_line + n * width]
        rgb = bytearray(3 * width)
        for k, lane in enumerate(lanes):
            rgb[k::3] = line[lane::n]
        rows.append(bytes(rgb))
    return width, height, rows


def png(width, height, rows):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + row for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def pixels_near(rows, colour, tolerance=TOLERANCE):
    count = 0
    r0, g0, b0 = colour
    for row in rows:
        for i in range(0, len(row), 3):
            if abs(row[i] - r0) <= tolerance and abs(row[i + 1] - g0) <= tolerance and abs(row[i + 2] - b0) <= tolerance:
                count += 1
    return count


def config_displays(path):
    """(class, topic) of every display in an rviz config, read from its YAML."""
    import yaml
    with open(path) as f:
        config = yaml.safe_load(f)
    found = []

    def walk(displays):
        for d in displays or []:
            found.append((d.get("Class"), d.get("Topic") or d.get("Marker Topic")))
            walk(d.get("Displays"))
    walk(config["Visualization Manager"]["Displays"])
    return found


def declared_classes():
    """The display classes the installed rviz declares."""
    import rospkg
    path = os.path.join(rospkg.RosPack().get_path("rviz"), "plugin_description.xml")
    with open(path) as f:
        return set(re.findall(r'<class\s+name="([^"]+)"', f.read()))


def display_of(pid):
    """The display number of the Xvfb that xvfb-run (process `pid`) started, from its command line; None yet."""
    for child in rosharness.children_of([pid]):
        try:
            with open(f"/proc/{child}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if argv and os.path.basename(argv[0]) == b"Xvfb" and len(argv) > 1 and argv[1].startswith(b":"):
            return int(argv[1][1:])
    return None


def run(ctx):
    check = ctx.check
    for tool, package in (("rviz", "rviz"), ("xvfb-run", "xvfb"), ("xauth", "xauth"), ("xwd", "x11-apps")):
        if shutil.which(tool) is None:
            raise Failed(f"{tool} is not on PATH: install Debian's {package} (scripts/install-deps.sh does)")
    config = os.path.join(ctx.args.package, "rviz", "tentacles.rviz")
    os.makedirs(ctx.args.output, exist_ok=True)
    shot = os.path.join(ctx.args.output, "fig7_2.png")
    if os.path.exists(shot):
        os.remove(shot)

    # The config against the installed rviz: every class it names exists.
    displays = config_displays(config)
    known = declared_classes()
    unknown = [c for c, _ in displays if c not in known]
    check(not unknown, f"{config} names display classes that rviz does not declare: {unknown}")
    topics = sorted({t for _, t in displays if t} | {"/tf"})
    ctx.summary["displays"] = len(displays)

    master = ctx.start_master()
    rospy = ctx.init_node("rviz_test")
    rec = rosharness.Recorder(rospy)
    rec.subscribe()
    goals = rosharness.Goals(rospy, rec)
    launch = ctx.launch(scan_rate=10, unmapped_boxes="[[%g, %g, %g, %g]]" % BOX)
    auth = os.path.join(ctx.tmp, "xauthority")
    # --auto-servernum: the first free display from 90 on.
    rviz = ctx.processes.start("rviz", [
        "xvfb-run", "--auto-servernum", "--server-num=90", "-f", auth, "-s", f"-screen 0 {WIDTH}x{HEIGHT}x24",
        "rviz", "-d", config, "__name:=rviz"])
    display = wait_for("the virtual X server", lambda: display_of(rviz.pid), 20.0)
    ctx.summary["X display"] = f":{display}"
    wait_for("odometry from tentacles_sim", lambda: rec.odom_count > 10, 30.0)
    wait_for("the planner to prepare the map", lambda: any("map of 600 x 500 cells" in m for _, m in rec.infos), 20.0)

    def subscribed():
        _, subscribers, _ = master.getSystemState()
        return [t for t in topics if not any(t == topic and "/rviz" in nodes for topic, nodes in subscribers)]

    started = time.monotonic()
    wait_for("rviz to subscribe to its displays' topics", lambda: not subscribed() or None, 60.0, step=0.2)
    ctx.summary["rviz subscribed to its displays' topics after [s]"] = round(time.monotonic() - started, 1)

    goals.drive(*GOAL)
    x0 = rec.odom[1]
    wait_for("the robot to drive 1.5 m", lambda: rec.odom[1] - x0 > 1.5, 30.0)
    time.sleep(0.5)  # a few frames with the latest tentacles

    dump = os.path.join(ctx.tmp, "screen.xwd")
    env = dict(os.environ, DISPLAY=f":{display}", XAUTHORITY=auth)
    result = subprocess.run(["xwd", "-root", "-silent", "-out", dump], env=env, capture_output=True, text=True,
                            timeout=20)
    if not check(result.returncode == 0 and os.path.exists(dump), f"xwd failed ({result.returncode}): {result.stderr}"):
        return
    with open(dump, "rb") as f:
        width, height, rows = xwd_to_rgb(f.read())
    with open(shot, "wb") as f:
        f.write(png(width, height, rows))
    ctx.summary["screenshot"] = f"{shot} ({width} x {height}, {os.path.getsize(shot)} bytes)"
    counts = {name: pixels_near(rows, colour) for name, colour in
              (("purple (the chosen tentacle)", PURPLE), ("green (feasible tentacles, footprint)", GREEN),
               ("black (the map's walls)", WALL), ("light grey (the map's free cells)", FREE),
               ("magenta (the live layer's marks)", MAGENTA))}
    ctx.summary["pixels"] = counts
    for name, count in counts.items():
        check(count >= 50, f"the screenshot shows hardly any {name}: {count} pixels")

    check(rviz.poll() is None, f"rviz ended early with {rviz.poll()}")
    check(launch.poll() is None, f"roslaunch ended early with {launch.poll()}")
    check(rec.collided is False, f"the simulator reports a collision of the footprint (collided = {rec.collided})")
    ctx.processes.stop(rviz)
    log = ctx.processes.log("rviz")
    errors, lines = [], log.splitlines()
    for i, line in enumerate(lines):
        if not re.search(r"\berror\b", line, re.IGNORECASE) or "no such package media_export" in line:
            continue
        # Mesa's GLSL linker refuses the Map display's palette shader under OGRE 1.12 (ros2/rviz#1279,
        # OGRECave/ogre#1252), whatever the config; the map is drawn all the same (its pixels are checked above).
        if "glsl120/indexed_8bit_image.vert" in line:
            continue
        if line.startswith("[librospack]: error while executing command") and i > 0 and \
                "no such package media_export" in lines[i - 1]:
            continue
        errors.append(line)
    check(not errors, f"rviz reported errors: {errors[:3]}")


def add_arguments(parser):
    parser.add_argument("--output", required=True, help="where the screenshot goes (fig7_2.png)")


if __name__ == "__main__":
    sys.exit(rosharness.main(run, __doc__.splitlines()[0], add_arguments, deadline=120.0))
