#!/usr/bin/env python3
"""bag2lcm IN.bag OUT.log: imports a ROS 1 bag's sensor_msgs/LaserScan and nav_msgs/Odometry topics
into an LCM log (LIDAR as lidar_t, botlab convention; ODOMETRY as odometry_t), keeping the original
header stamps as each message's utime and as the log's event timestamps.

Conventions (docs/design.md section 3):
  - LaserScan angles are counter-clockwise; botlab's thetas are clockwise:
    theta_i = -(angle_min + i * angle_increment).
  - Ranges outside [range_min, range_max], NaN or inf become 0 (no return).
  - Beam times: header.stamp is the first beam's time (the ROS convention); beam i is at
    stamp + i * time_increment, or, when the scan has no time_increment, all at the stamp (the scan is
    stamped at once: slam_main then takes a partial turn as instantaneous and spreads a full turn over the
    interval between scans), or spread over --sweep-time when given.
  - Odometry: x, y of pose.pose.position, theta = yaw of the orientation quaternion.

Run through the build's wrapper (BUILD/bin/bag2lcm), which puts the generated Python message
modules (BUILD/gen/python) on PYTHONPATH; or set PYTHONPATH yourself / pass --lcmtypes DIR.
"""
import argparse
import math
import os
import sys
import time


def parse_args(argv):
    p = argparse.ArgumentParser(prog="bag2lcm", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bag", help="ROS 1 bag (.bag)")
    p.add_argument("output", help="LCM log to write")
    p.add_argument("--scan-topic", default="/scan", help="sensor_msgs/LaserScan topic (default /scan)")
    p.add_argument("--odom-topic", default="/odom", help="nav_msgs/Odometry topic (default /odom)")
    p.add_argument("--lidar-channel", default="LIDAR", help="LCM channel for scans (default LIDAR)")
    p.add_argument("--odometry-channel", default="ODOMETRY", help="LCM channel for odometry (default ODOMETRY)")
    p.add_argument("--sweep-time", type=float, default=0.0,
                   help="seconds one scan takes, for scans without time_increment (default 0: stamped at once, "
                        "as ROS means it; the reader decides what that implies)")
    p.add_argument("--bag-time", action="store_true",
                   help="use the bag's record times instead of the header stamps")
    p.add_argument("--max-messages", type=int, default=0, help="stop after this many imported messages (0: all)")
    p.add_argument("--lcmtypes", default=None, help="directory of the generated Python lcmtypes (BUILD/gen/python)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    return p.parse_args(argv)


def fail(msg):
    sys.stderr.write("bag2lcm: %s\n" % msg)
    sys.exit(1)


ROSBAG1_MAGIC = b"#ROSBAG V2.0\n"
# What a file that is not a ROS 1 bag may be, by its first bytes (to name the mistake).
KNOWN_MAGICS = [
    (b"\x89PNG\r\n\x1a\n", "a PNG image"),
    (b"\xff\xd8\xff", "a JPEG image"),
    (b"\x1f\x8b", "a gzip file"),
    (b"\xed\xa1\xda\x01", "an LCM log"),
    (b"SQLite format 3\x00", "an SQLite database (a ROS 2 bag's .db3?)"),
    (b"\x89MCAP", "an MCAP file (a ROS 2 bag?)"),
    (b"#ROSBAG V1.2", "a ROS bag of format 1.2 (only 2.0 is read)"),
]


def bag_problem(path):
    """Why `path` cannot be read as a ROS 1 bag, or None. Reads at most a few bytes (never a device's
    endless stream)."""
    if os.path.isdir(path):
        if os.path.exists(os.path.join(path, "metadata.yaml")):
            return "is a directory (a ROS 2 bag?), not a ROS 1 bag file (.bag)"
        return "is a directory, not a ROS 1 bag file (.bag)"
    if not os.path.exists(path):
        return "no such file"
    if not os.path.isfile(path):
        return "not a regular file (a ROS 1 bag is read from a file, not a device or pipe)"
    try:
        with open(path, "rb") as f:
            head = f.read(len(ROSBAG1_MAGIC))
    except OSError as e:
        return "cannot read: %s" % e.strerror
    if head == ROSBAG1_MAGIC:
        return None
    if not head:
        return "empty file, not a ROS 1 bag"
    for magic, what in KNOWN_MAGICS:
        if head[:len(magic)] == magic[:len(head)]:
            return "not a ROS 1 bag: it is %s" % what
    return "not a ROS 1 bag (it does not start with %r)" % ROSBAG1_MAGIC.decode().strip()


class AtomicOutput:
    """The LCM log is written to a temporary beside the output and renamed when complete, so a failed
    or killed import leaves nothing under the output's name (as the C++ tools do, common/atomic_file.hpp)."""

    def __init__(self, path):
        self.path = path
        self.temp = "%s.partial-%d-0" % (path, os.getpid())

    def commit(self):
        with open(self.temp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(self.temp, self.path)

    def discard(self):
        try:
            os.remove(self.temp)
        except OSError:
            pass


def write_event(log, target, utime, channel, data):
    try:
        log.write_event(utime, channel, data)
    except (IOError, OSError) as e:  # a full disk
        target.discard()
        fail("%s: cannot write: %s" % (target.path, e))


def stamp_utime(stamp):
    return int(stamp.sec) * 1000000 + int(round(int(stamp.nanosec) / 1000.0))


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def scan_to_lidar(msg, utime, sweep_time, lidar_t):
    ranges = [float(r) for r in msg.ranges]
    n = len(ranges)
    lo, hi = float(msg.range_min), float(msg.range_max)
    out = lidar_t()
    out.utime = utime
    out.num_ranges = n
    out.ranges = [r if (math.isfinite(r) and lo <= r <= hi and r > 0.0) else 0.0 for r in ranges]
    a0, da = float(msg.angle_min), float(msg.angle_increment)
    out.thetas = [-(a0 + i * da) for i in range(n)]
    dt_us = float(msg.time_increment) * 1e6
    if not (dt_us > 0.0 and math.isfinite(dt_us)):
        dt_us = sweep_time * 1e6 / (n - 1) if n > 1 else 0.0
    out.times = [utime + int(round(i * dt_us)) for i in range(n)]
    intens = list(msg.intensities)
    out.intensities = [float(v) for v in intens] if len(intens) == n else [0.0] * n
    return out


def odom_to_msg(msg, utime, odometry_t):
    out = odometry_t()
    out.utime = utime
    out.x = float(msg.pose.pose.position.x)
    out.y = float(msg.pose.pose.position.y)
    out.theta = yaw_of(msg.pose.pose.orientation)
    return out


def main(argv):
    args = parse_args(argv)
    if args.lcmtypes:
        sys.path.insert(0, args.lcmtypes)
    try:
        from lidar_t import lidar_t
        from odometry_t import odometry_t
    except ImportError:
        fail("cannot import the generated lcmtypes (lidar_t, odometry_t): run BUILD/bin/bag2lcm, "
             "or pass --lcmtypes BUILD/gen/python")
    try:
        import lcm
        from rosbags.rosbag1 import Reader
        from rosbags.typesys import Stores, get_typestore
    except ImportError as e:
        fail("missing Python package (%s): run scripts/setup.sh (PyPI rosbags and lcm)" % e)
    problem = bag_problem(args.bag)
    if problem:
        fail("%s: %s" % (args.bag, problem))

    typestore = get_typestore(Stores.ROS1_NOETIC)
    t0 = time.monotonic()
    counts = {"scans": 0, "odometry": 0}
    first = last = None
    beams = set()
    try:
        reader = Reader(args.bag)
        reader.open()
    except Exception as e:  # rosbags raises its own error types for unreadable bags
        fail("%s: cannot read the bag: %s" % (args.bag, e))
    try:
        wanted = {}
        for c in reader.connections:
            if c.topic == args.scan_topic and c.msgtype.endswith("LaserScan"):
                wanted[c.topic] = "scan"
            elif c.topic == args.odom_topic and c.msgtype.endswith("Odometry"):
                wanted[c.topic] = "odom"
        topics = {c.topic: c.msgtype for c in reader.connections}
        for topic, kind in ((args.scan_topic, "scan"), (args.odom_topic, "odom")):
            if topic not in wanted:
                have = ", ".join("%s (%s)" % t for t in sorted(topics.items()))
                sys.stderr.write("bag2lcm: warning: no %s topic %s in the bag; topics: %s\n"
                                 % ("LaserScan" if kind == "scan" else "Odometry", topic, have))
        if not wanted:
            fail("nothing to import")
        conns = [c for c in reader.connections if c.topic in wanted]
        total = sum(c.msgcount for c in conns)
        target = AtomicOutput(args.output)
        try:
            out = lcm.EventLog(target.temp, "w", overwrite=True)
        except (IOError, OSError) as e:
            fail("%s: cannot write: %s" % (args.output, e))
        done = 0
        for conn, bag_time, raw in reader.messages(connections=conns):
            try:
                msg = typestore.deserialize_ros1(raw, conn.msgtype)
            except Exception as e:  # a corrupt message: rosbags raises struct, Unicode or its own errors
                target.discard()
                fail("%s: message %d on %s does not decode as %s (%s: %s): a corrupt bag?"
                     % (args.bag, done + 1, conn.topic, conn.msgtype, type(e).__name__, e))
            utime = int(bag_time // 1000) if args.bag_time else stamp_utime(msg.header.stamp)
            if wanted[conn.topic] == "scan":
                m = scan_to_lidar(msg, utime, args.sweep_time, lidar_t)
                write_event(out, target, utime, args.lidar_channel, m.encode())
                counts["scans"] += 1
                beams.add(m.num_ranges)
            else:
                m = odom_to_msg(msg, utime, odometry_t)
                write_event(out, target, utime, args.odometry_channel, m.encode())
                counts["odometry"] += 1
            first = utime if first is None else min(first, utime)
            last = utime if last is None else max(last, utime)
            done += 1
            if not args.quiet and done % 5000 == 0:
                sys.stderr.write("bag2lcm: %d / %d messages\n" % (done, total))
            if args.max_messages and done >= args.max_messages:
                break
        out.close()
        try:
            target.commit()
        except OSError as e:
            target.discard()
            fail("%s: cannot write: %s" % (args.output, e.strerror or e))
    except Exception as e:  # anything rosbags raises while reading: name the file, no traceback
        if "target" in locals():
            target.discard()
        fail("%s: cannot read the bag: %s: %s" % (args.bag, type(e).__name__, e))
    finally:
        reader.close()
    elapsed = time.monotonic() - t0
    print("%s -> %s: %d scans on %s (%s beams), %d odometry on %s, %.3f s .. %.3f s, in %.1f s"
          % (args.bag, args.output, counts["scans"], args.lidar_channel,
             ",".join(str(b) for b in sorted(beams)) or "-", counts["odometry"], args.odometry_channel,
             (first or 0) * 1e-6, (last or 0) * 1e-6, elapsed))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
