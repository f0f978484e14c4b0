#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (test/fuzz/corpus/<target>/): small real inputs.

Usage: python3 test/fuzz/make_seeds.py BUILD_DIR   (BUILD_DIR/gen/python holds the generated types)
The seeds are committed; run this again only when a message type changes.
"""
import math
import os
import struct
import sys

build = sys.argv[1] if len(sys.argv) > 1 else "build"
sys.path.insert(0, os.path.join(build, "gen", "python"))
import lcm  # noqa: E402
from exploration_status_t import exploration_status_t  # noqa: E402
from lidar_t import lidar_t  # noqa: E402
from mbot_encoder_t import mbot_encoder_t  # noqa: E402
from mbot_imu_t import mbot_imu_t  # noqa: E402
from mbot_motor_command_t import mbot_motor_command_t  # noqa: E402
from occupancy_grid_t import occupancy_grid_t  # noqa: E402
from odometry_t import odometry_t  # noqa: E402
from particle_t import particle_t  # noqa: E402
from particles_t import particles_t  # noqa: E402
from pose_xyt_t import pose_xyt_t  # noqa: E402
from robot_path_t import robot_path_t  # noqa: E402
from timestamp_t import timestamp_t  # noqa: E402

# lcm-gen 1.3.1 writes `import pose_xyt_t` (the module) in types that nest another type, then uses
# it as the class: point those names at the classes.
for _mod, _names in (("robot_path_t", ("pose_xyt_t",)), ("particles_t", ("particle_t",)),
                     ("particle_t", ("pose_xyt_t",))):
    for _n in _names:
        setattr(sys.modules[_mod], _n, getattr(sys.modules[_n], _n))

here = os.path.dirname(os.path.abspath(__file__))


def put(target, name, data):
    d = os.path.join(here, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def pose(utime, x, y, theta, cls=pose_xyt_t):
    p = cls()
    p.utime, p.x, p.y, p.theta = utime, x, y, theta
    return p


def scan(utime, n, step_us, ranges=None):
    m = lidar_t()
    m.utime, m.num_ranges = utime, n
    m.ranges = ranges if ranges is not None else [1.0 + 0.1 * i for i in range(n)]
    m.thetas = [2 * math.pi * (n - i) / n for i in range(n)]
    m.times = [utime + i * step_us for i in range(n)]
    m.intensities = [0.0] * n
    return m


def grid(w, h, cells):
    g = occupancy_grid_t()
    g.utime, g.origin_x, g.origin_y, g.meters_per_cell = 7, -0.1, -0.05, 0.05
    g.width, g.height, g.num_cells, g.cells = w, h, w * h, cells
    return g


# .map files
put("map_file", "tiny.map", "-0.075 -0.05 3 2 0.05\n0 -10 127\n-128 5 0\n")
put("map_file", "crlf.map", "0 0 2 2 0.05\r\n1 2\r\n3 4\r\n")
put("map_file", "walls.map", "-0.25 -0.25 10 10 0.05\n" + "".join(
    " ".join("100" if x in (0, 9) or y in (0, 9) else "-50" for x in range(10)) + "\n" for y in range(10)))
put("map_file", "short.map", "0 0 3 3 0.05\n1 2 3\n")

# messages
put("msg_lidar", "four_beams", scan(1000000, 4, 50000).encode())
put("msg_lidar", "stamped_at_once", scan(5000000, 8, 1).encode())
put("msg_lidar", "bad_ranges", scan(2000000, 5, 40000, [float("nan"), float("inf"), 0.0, 0.05, 3.0]).encode())
put("msg_lidar", "no_beams", scan(3000000, 0, 0).encode())
put("msg_occupancy_grid", "three_by_two", grid(3, 2, [0, -10, 127, -128, 5, 0]).encode())
put("msg_occupancy_grid", "one_cell", grid(1, 1, [50]).encode())
put("msg_pose", "pose", pose(123456, 1.5, -2.25, 3.0).encode())
put("msg_pose", "big_angle", pose(1, 0.0, 0.0, 100.0).encode())
put("msg_odometry", "odometry", pose(123456, 0.5, 0.25, -1.0, odometry_t).encode())
path = robot_path_t()
path.utime, path.path_length = 99, 3
path.path = [pose(0, 0.1 * i, 0.2 * i, 0.3 * i) for i in range(3)]
put("msg_robot_path", "three_poses", path.encode())
path.path_length, path.path = 1, [pose(0, 0.0, 0.0, 0.0)]
put("msg_robot_path", "no_path", path.encode())
parts = particles_t()
parts.utime, parts.num_particles = 5, 2
parts.particles = []
for i in range(2):
    p = particle_t()
    p.pose, p.parent_pose, p.weight = pose(5, i, 0, 0), pose(4, i, 0, 0), 0.5
    parts.particles.append(p)
put("msg_particles", "two", parts.encode())
cmd = mbot_motor_command_t()
cmd.utime, cmd.trans_v, cmd.angular_v = 10, 0.25, -0.5
put("msg_motor_command", "command", cmd.encode())
st = exploration_status_t()
st.utime, st.team_number, st.state, st.status = 10, 1, 1, 0
st.has_target, st.target_x, st.target_y = True, 1.0, -2.0
put("msg_exploration_status", "exploring", st.encode())
ts = timestamp_t()
ts.utime = 1234567890
put("msg_timestamp", "timesync", ts.encode())
ts.utime = -(2 ** 63)  # the most negative stamp: its offset from a local clock overflows int64
put("msg_timestamp", "most_negative", ts.encode())
ts.utime = 2 ** 63 - 1
put("msg_timestamp", "most_positive", ts.encode())
enc = mbot_encoder_t()
enc.utime, enc.leftticks, enc.rightticks, enc.left_delta, enc.right_delta = 10, 1000, -1000, 5, -5
put("msg_encoder", "encoders", enc.encode())
imu = mbot_imu_t()
imu.utime, imu.gyro, imu.accel, imu.mag, imu.tb_angles, imu.temp = 10, [0.1, 0.2, 0.3], [0, 0, 9.8], [1, 0, 0], [0, 0, 1.5], 25.0
put("msg_imu", "imu", imu.encode())

# a small LCM log: known channels, an unknown one, a scan with bad beams, a pose where a scan belongs
log_path = os.path.join(here, "corpus", "lcm_log", "small.log")
os.makedirs(os.path.dirname(log_path), exist_ok=True)
log = lcm.EventLog(log_path, "w", overwrite=True)
t = 1000000
log.write_event(t, "TRUE_POSE", pose(t, 0, 0, 0).encode())
log.write_event(t + 1, "ODOMETRY", pose(t, 0, 0, 0, odometry_t).encode())
log.write_event(t + 2, "LIDAR", scan(t, 4, 50000).encode())
log.write_event(t + 3, "LIDAR", scan(t, 3, 1, [float("nan"), 0.0, 2.0]).encode())
log.write_event(t + 4, "SOMETHING_ELSE", b"\x01\x02\x03")
log.write_event(t + 5, "LIDAR", pose(t, 1, 1, 1).encode())
log.close()
# A* poses files (botlab's *_poses.txt), one with a short line as in botlab's convex_poses.txt
put("poses_file", "three.txt", "3\n0 0 1 1 1\n-1.5 2.25 0.5 -0.5 0\n0.1 0.1 0.1 0.1 1\n")
put("poses_file", "short_line.txt", "2\n0 0 1 1 1\n0 0 1 1\n")

# CARMEN text (FLASER, ODOM, ROBOTLASER1, lines the importer ignores or does not know)
flaser = "FLASER 5 1.0 2.0 81.9 0.5 3.0 1.0 2.0 0.5 1.1 2.1 0.6 %s host %s\n"
carmen = ("# CARMEN Logfile\nPARAM robot_front_laser_max 81.9\n"
          "ODOM 0.0 0.0 0.0 0.0 0.0 0.0 100.0 host 100.0\n"
          + flaser % ("100.05", "100.05") + flaser % ("100.25", "100.25")
          + "ODOM 0.1 0.0 0.05 0.2 0.0 0.0 100.3 host 100.3\n"
          "ROBOTLASER1 0 -1.5708 3.1416 0.7854 81.9 0.01 0 5 1.0 2.0 3.0 2.0 1.0 0 "
          "0.1 0.0 0.05 0.1 0.0 0.05 0.0 0.0 0.5 0.5 0.0 100.4 host 100.4\n"
          "NEFF 3.5\nFOO 1 2 3\nFLASER 3 1.0\n")
put("carmen_import", "small.clf", carmen)
import gzip  # noqa: E402
put("gzip_lines", "small.clf.gz", gzip.compress(carmen.encode(), mtime=0))
put("gzip_lines", "plain.clf", carmen)

print("seeds written under", os.path.join(here, "corpus"))
