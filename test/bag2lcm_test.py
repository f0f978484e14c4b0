#!/usr/bin/env python3
"""bag2lcm on a tiny ROS 1 bag written here with rosbags: clockwise thetas, no-returns, beam times,
odometry yaw, original stamps as utime and event time, topic and channel flags, clear errors.
Usage: bag2lcm_test.py BUILD_DIR (runs BUILD_DIR/bin/bag2lcm; messages from BUILD_DIR/gen/python)."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else "build"
sys.path.insert(0, os.path.join(BUILD, "gen", "python"))

import lcm  # noqa: E402
import numpy as np  # noqa: E402
from rosbags.rosbag1 import Writer  # noqa: E402
from rosbags.typesys import Stores, get_typestore  # noqa: E402

from lidar_t import lidar_t  # noqa: E402
from odometry_t import odometry_t  # noqa: E402

TS = get_typestore(Stores.ROS1_NOETIC)
T = TS.types
STAMP0 = 976052857  # seconds, like the Intel bag


def header(sec, nsec, frame="laser"):
    return T["std_msgs/msg/Header"](seq=0, stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec),
                                    frame_id=frame)


def scan(sec, nsec, time_increment):
    ranges = np.array([1.0, 0.01, 2.0, 100.0, float("nan"), 3.0], dtype=np.float32)
    return T["sensor_msgs/msg/LaserScan"](
        header=header(sec, nsec), angle_min=-math.pi / 2, angle_max=math.pi / 2, angle_increment=math.pi / 5,
        time_increment=time_increment, scan_time=0.2, range_min=0.1, range_max=80.0, ranges=ranges,
        intensities=np.array([], dtype=np.float32))


def odom(sec, nsec, x, y, yaw):
    pose = T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))
    twist = T["geometry_msgs/msg/Twist"](linear=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                                         angular=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0))
    return T["nav_msgs/msg/Odometry"](
        header=header(sec, nsec, "odom"), child_frame_id="base_link",
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)))


def write_bag(path, scan_topic="/scan", odom_topic="/odom"):
    with Writer(path) as w:
        sc = w.add_connection(scan_topic, "sensor_msgs/msg/LaserScan", typestore=TS)
        oc = w.add_connection(odom_topic, "nav_msgs/msg/Odometry", typestore=TS)
        items = [(0, sc, scan(STAMP0, 500000000, 0.0)), (1, oc, odom(STAMP0, 600000000, 1.0, 2.0, 0.5)),
                 (2, sc, scan(STAMP0 + 1, 0, 0.001)), (3, oc, odom(STAMP0 + 1, 100000000, 1.5, 2.0, -3.0))]
        for i, conn, msg in items:
            # Bag (receive) time 50 ms after the stamp: the import must keep the stamps.
            stamp = msg.header.stamp
            w.write(conn, stamp.sec * 10**9 + stamp.nanosec + 50 * 10**6, TS.serialize_ros1(msg, conn.msgtype))


def read_log(path):
    out = []
    for e in lcm.EventLog(path, "r"):
        if e.channel in ("LIDAR", "ODOMETRY", "SCAN2", "ODOM2"):
            m = (lidar_t if e.channel in ("LIDAR", "SCAN2") else odometry_t).decode(e.data)
            out.append((e.channel, e.timestamp, m))
    return out


def run(*args):
    return subprocess.run([os.path.join(BUILD, "bin", "bag2lcm"), "--quiet"] + list(args),
                          capture_output=True, text=True, timeout=120)


class Bag2LcmTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.bag = os.path.join(self.dir.name, "tiny.bag")
        self.out = os.path.join(self.dir.name, "tiny.log")

    def tearDown(self):
        self.dir.cleanup()

    def test_scans_and_odometry(self):
        write_bag(self.bag)
        r = run(self.bag, self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 scans", r.stdout)
        ev = read_log(self.out)
        self.assertEqual([e[0] for e in ev], ["LIDAR", "ODOMETRY", "LIDAR", "ODOMETRY"])
        _, ts, s = ev[0]
        utime0 = STAMP0 * 10**6 + 500000
        self.assertEqual(s.utime, utime0)
        self.assertEqual(ts, utime0)
        self.assertEqual(s.num_ranges, 6)
        # Clockwise: theta_i = -(angle_min + i * increment).
        self.assertAlmostEqual(s.thetas[0], math.pi / 2, places=5)
        self.assertAlmostEqual(s.thetas[5], -math.pi / 2, places=5)
        # Below range_min, above range_max and NaN are no-returns.
        self.assertEqual([round(v, 3) for v in s.ranges], [1.0, 0.0, 2.0, 0.0, 0.0, 3.0])
        # No time_increment: stamped at once; with one: i * time_increment.
        self.assertEqual(s.times[0], utime0)
        self.assertEqual(s.times[5], utime0)
        s2 = ev[2][2]
        self.assertEqual(s2.times[5] - s2.times[0], 5000)
        _, ts, o = ev[1]
        self.assertEqual(ts, STAMP0 * 10**6 + 600000)
        self.assertEqual(o.utime, ts)
        self.assertAlmostEqual(o.x, 1.0, places=5)
        self.assertAlmostEqual(o.y, 2.0, places=5)
        self.assertAlmostEqual(o.theta, 0.5, places=5)
        self.assertAlmostEqual(ev[3][2].theta, -3.0, places=5)

    def test_topic_and_channel_flags(self):
        write_bag(self.bag, "/base_scan", "/wheel_odom")
        r = run(self.bag, self.out, "--scan-topic", "/base_scan", "--odom-topic", "/wheel_odom",
                "--lidar-channel", "SCAN2", "--odometry-channel", "ODOM2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual([e[0] for e in read_log(self.out)], ["SCAN2", "ODOM2", "SCAN2", "ODOM2"])
        # Default topics are not in this bag: nothing to import is an error that lists the topics.
        r = run(self.bag, self.out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("/base_scan", r.stderr)

    def test_bad_inputs(self):
        r = run(os.path.join(self.dir.name, "missing.bag"), self.out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("missing.bag", r.stderr)
        with open(self.bag, "wb") as f:
            f.write(b"#ROSBAG V2.0\n" + b"\x00garbage" * 10)
        r = run(self.bag, self.out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("tiny.bag", r.stderr)
        self.assertNotIn("Traceback", r.stderr)


    def test_inputs_that_are_not_bags_are_named(self):
        # A directory, a ROS 2 bag directory, a PNG, /dev/zero, an empty file, text: each refused with
        # what it is, exit status 1, no traceback, nothing written.
        png = os.path.join(self.dir.name, "map.png")
        with open(png, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 4)
        ros2 = os.path.join(self.dir.name, "ros2_bag")
        os.mkdir(ros2)
        with open(os.path.join(ros2, "metadata.yaml"), "w") as f:
            f.write("rosbag2_bagfile_information:\n")
        empty = os.path.join(self.dir.name, "empty.bag")
        open(empty, "wb").close()
        text = os.path.join(self.dir.name, "notes.bag")
        with open(text, "w") as f:
            f.write("caf\u00e9 \u00ff not a bag\n")
        cases = [(self.dir.name, "is a directory"), (ros2, "ROS 2"), (png, "PNG image"),
                 ("/dev/zero", "not a regular file"), (empty, "empty file"), (text, "not a ROS 1 bag")]
        for path, what in cases:
            r = run(path, self.out)
            self.assertEqual(r.returncode, 1, (path, r.stderr))
            self.assertIn(path, r.stderr)
            self.assertIn(what, r.stderr)
            self.assertNotIn("Traceback", r.stderr)
            self.assertNotIn("no such file", r.stderr)
            self.assertFalse(os.path.exists(self.out), path)

    def test_output_is_written_whole_or_not_at_all(self):
        write_bag(self.bag)
        # A directory that does not exist: an error naming the output, no traceback.
        bad_out = os.path.join(self.dir.name, "no", "such", "dir", "x.log")
        r = run(self.bag, bad_out)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("x.log", r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        # A successful import leaves no temporary beside the output.
        r = run(self.bag, self.out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(self.dir.name)), ["tiny.bag", "tiny.log"])


if __name__ == "__main__":
    unittest.main()
