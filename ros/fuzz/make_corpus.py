#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz target ros_messages (ros/fuzz/ros_messages.cpp) to fuzz/corpus/ros_messages/:
each file is one byte that picks the message (0 odometry, 1 map, 2 goal, 3 a run of odometry, 4 a transform, 5 a
laser scan) and
the message's ROS serialisation, as genpy (rospy) writes it on the wire. Good messages and the bad ones the node
must refuse, stamped about t = 1000 s (the target's now). Run from anywhere:

    /usr/bin/python3 ros/fuzz/make_corpus.py
"""

import io
import math
import os
import shutil

from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry
import rospy
from sensor_msgs.msg import LaserScan

ODOMETRY, MAP, GOAL, RUN, TRANSFORM, SCAN = range(6)
NOW = 1000.0


def quaternion(yaw):
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


def odometry(x=1.0, y=2.0, yaw=0.3, v=0.25, w=0.1, stamp=NOW, frame="odom"):
    m = Odometry()
    m.header.frame_id = frame
    m.header.stamp = rospy.Time.from_sec(stamp) if stamp else rospy.Time()
    m.child_frame_id = "base_link"
    m.pose.pose.position.x, m.pose.pose.position.y = x, y
    o = m.pose.pose.orientation
    o.x, o.y, o.z, o.w = quaternion(yaw)
    m.twist.twist.linear.x, m.twist.twist.angular.z = v, w
    return m


def grid(width=6, height=4, resolution=0.05, cells=None, frame="map", yaw=0.0, ox=0.0, oy=0.0):
    m = OccupancyGrid()
    m.header.frame_id = frame
    m.header.stamp = rospy.Time.from_sec(NOW)
    m.info.width, m.info.height, m.info.resolution = width, height, resolution
    m.info.origin.position.x, m.info.origin.position.y = ox, oy
    o = m.info.origin.orientation
    o.x, o.y, o.z, o.w = quaternion(yaw)
    m.data = cells if cells is not None else [0] * (width * height)
    return m


def goal(x=5.0, y=2.0, frame="map", w=1.0):
    m = PoseStamped()
    m.header.frame_id = frame
    m.pose.position.x, m.pose.position.y = x, y
    m.pose.orientation.w = w
    return m


def transform(x=1.0, y=2.0, yaw=0.2, stamp=NOW - 0.1):
    m = TransformStamped()
    m.header.frame_id, m.child_frame_id = "map", "base_link"
    m.header.stamp = rospy.Time.from_sec(stamp) if stamp else rospy.Time()
    m.transform.translation.x, m.transform.translation.y = x, y
    r = m.transform.rotation
    r.x, r.y, r.z, r.w = quaternion(yaw)
    return m


def scan(beams=541, stamp=NOW - 0.05, angle_min=-2.35619449, increment=0.00872665, range_max=10.0, ranges=None):
    m = LaserScan()
    m.header.frame_id = "laser"
    m.header.stamp = rospy.Time.from_sec(stamp) if stamp else rospy.Time()
    m.angle_min, m.angle_increment = angle_min, increment
    m.angle_max = angle_min + (beams - 1) * increment
    m.range_min, m.range_max = 0.05, range_max
    m.ranges = ranges if ranges is not None else [1.0 + 0.004 * i for i in range(beams)]
    return m


def serialized(*messages):
    out = io.BytesIO()
    for m in messages:
        m.serialize(out)
    return out.getvalue()


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    folder = os.path.join(root, "fuzz", "corpus", "ros_messages")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    seeds = {}

    def seed(name, kind, payload):
        seeds[f"{kind}-{name}"] = bytes([kind]) + payload

    seed("good", ODOMETRY, serialized(odometry()))
    seed("at_rest", ODOMETRY, serialized(odometry(v=0.0, w=0.0)))
    seed("nan_yaw_rate", ODOMETRY, serialized(odometry(w=math.nan)))
    seed("inf_speed", ODOMETRY, serialized(odometry(v=math.inf)))
    seed("nan_position", ODOMETRY, serialized(odometry(x=math.nan)))
    seed("huge_yaw_rate", ODOMETRY, serialized(odometry(w=1e4)))
    seed("far_away", ODOMETRY, serialized(odometry(x=9.9e5, y=-9.9e5)))
    seed("unstamped", ODOMETRY, serialized(odometry(stamp=0)))
    seed("stale", ODOMETRY, serialized(odometry(stamp=NOW - 5)))
    seed("other_frame", ODOMETRY, serialized(odometry(frame="world")))
    zero_q = odometry()
    zero_q.pose.pose.orientation.w = 0.0
    zero_q.pose.pose.orientation.z = 0.0
    seed("zero_quaternion", ODOMETRY, serialized(zero_q))
    seed("truncated", ODOMETRY, serialized(odometry())[:-20])

    room = [0] * (20 * 16)
    for j in range(6, 10):
        for i in range(12, 15):
            room[j * 20 + i] = 100
    room[0] = -1
    seed("small", MAP, serialized(grid()))
    seed("room", MAP, serialized(grid(20, 16, 0.25, room)))
    seed("unknown", MAP, serialized(grid(8, 8, 0.5, [-1] * 64)))
    seed("turned", MAP, serialized(grid(10, 6, 0.2, [0] * 60, yaw=0.7, ox=-1.0, oy=2.0)))
    seed("bad_cell", MAP, serialized(grid(3, 3, 0.1, [0, 0, 0, 0, 101, 0, 0, 0, 0])))
    seed("short_data", MAP, serialized(grid(4, 4, 0.1, [0] * 15)))
    seed("tiny_resolution", MAP, serialized(grid(4, 4, 1e-5)))
    seed("nan_origin", MAP, serialized(grid(4, 4, 0.1, ox=math.nan)))
    seed("other_frame", MAP, serialized(grid(frame="odom")))
    liar = bytearray(serialized(grid(2, 2, 0.1, [0, 0, 0, 0])))
    liar[-8:-4] = (4000000000).to_bytes(4, "little")  # the data's length claim
    seed("lying_length", MAP, bytes(liar))

    seed("good", GOAL, serialized(goal()))
    seed("pillar", GOAL, serialized(goal(3.75, 2.0)))
    seed("nan", GOAL, serialized(goal(x=math.nan)))
    seed("far", GOAL, serialized(goal(x=5e6)))
    seed("no_orientation", GOAL, serialized(goal(w=0.0)))
    seed("odom_frame", GOAL, serialized(goal(frame="odom")))

    drive = [odometry(x=1.0 + 0.005 * i, stamp=NOW - 0.4 + 0.02 * i) for i in range(8)]
    seed("in_order", RUN, serialized(*drive))
    seed("out_of_order", RUN, serialized(drive[0], drive[2], drive[1], drive[3], drive[3], drive[4]))
    jumped = [odometry(x=11.0 + 0.005 * i, stamp=NOW - 0.3 + 0.02 * i) for i in range(3)]
    seed("jump", RUN, serialized(*drive[:3], *jumped))
    seed("glitch", RUN, serialized(drive[0], drive[1], jumped[0], drive[3], drive[4]))

    seed("good", TRANSFORM, serialized(transform()))
    seed("static", TRANSFORM, serialized(transform(stamp=0)))
    seed("stale", TRANSFORM, serialized(transform(stamp=NOW - 3)))
    seed("nan", TRANSFORM, serialized(transform(x=math.nan)))

    seed("good", SCAN, serialized(scan()))
    seed("no_readings", SCAN, serialized(scan(ranges=[math.nan, math.inf, -math.inf, 0.0, 50.0] * 108 + [1.0])))
    seed("nan_angle", SCAN, serialized(scan(angle_min=math.nan)))
    seed("zero_increment", SCAN, serialized(scan(increment=0.0)))
    seed("short", SCAN, serialized(scan(ranges=[2.0] * 100)))
    seed("stale", SCAN, serialized(scan(stamp=NOW - 3)))
    seed("unstamped", SCAN, serialized(scan(stamp=0)))
    seed("far_range", SCAN, serialized(scan(range_max=1e6, ranges=[5e5] * 541)))
    seed("truncated", SCAN, serialized(scan())[:-40])

    for name, payload in sorted(seeds.items()):
        with open(os.path.join(folder, name), "wb") as f:
            f.write(payload)
    print(f"make_corpus: {len(seeds)} inputs in {folder}, {sum(map(len, seeds.values()))} bytes")


if __name__ == "__main__":
    main()
