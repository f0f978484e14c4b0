#!/usr/bin/env python3
"""Calibrates the synthetic odometry noise of the corrected Intel benchmark against the real robot.

Fits the alphas of the odometry motion model (Probabilistic Robotics table 5.6) to the raw Intel
odometry, taking slam_main's scan-matching full SLAM trajectory on the raw bag as the truth.
Steps are cut where the robot has moved 0.5 m or turned 0.3 rad, as the corrected CARMEN log is. The
truth's own error inflates the fit a little, so the real odometry is at most this noisy.

Usage: scripts/intel_odometry_noise.py ODOMETRY.tum SLAM_TRAJECTORY.tum
       (both written by scripts/intel_benchmark.sh: OUT/odometry.tum, OUT/slam/trajectory_optimized.tum)
"""
import math
import sys

import numpy as np


def load_tum(path):
    a = np.loadtxt(path, ndmin=2)
    if a.shape[1] != 8:
        sys.exit("%s: expected 8 columns (TUM), got %d" % (path, a.shape[1]))
    return a[:, 0], a[:, 1], a[:, 2], np.unwrap(2 * np.arctan2(a[:, 6], a[:, 7]))


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def motion(p, q, min_trans=0.05):
    """(rot1, trans, rot2) of PR table 5.5; short moves are turns in place; backward is trans < 0."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    tr = math.hypot(dx, dy)
    r1 = wrap(math.atan2(dy, dx) - p[2]) if tr > min_trans else 0.0
    if abs(r1) > math.pi / 2:
        r1, tr = wrap(r1 + math.pi), -tr
    return r1, tr, wrap(q[2] - p[2] - r1)


def fit(y, x):
    keep = y < np.percentile(y, 98)  # a few wrong matches of the truth would dominate squares
    coef, *_ = np.linalg.lstsq(x[keep], y[keep], rcond=None)
    return np.maximum(coef, 0.0)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    to, xo, yo, tho = load_tum(sys.argv[1])
    tg, xg, yg, thg = load_tum(sys.argv[2])
    odo = lambda t: (np.interp(t, to, xo), np.interp(t, to, yo), np.interp(t, to, tho))
    truth, meas, i = [], [], 0
    while i < len(tg) - 1:
        j = i + 1
        while j < len(tg) and math.hypot(xg[j] - xg[i], yg[j] - yg[i]) < 0.5 and abs(thg[j] - thg[i]) < 0.3:
            j += 1
        if j >= len(tg):
            break
        truth.append(motion((xg[i], yg[i], thg[i]), (xg[j], yg[j], thg[j])))
        meas.append(motion(odo(tg[i]), odo(tg[j])))
        i = j
    g, o = np.array(truth), np.array(meas)
    e = o - g
    e[:, 0], e[:, 2] = wrap(e[:, 0]), wrap(e[:, 2])
    t2, r1, r2 = g[:, 1] ** 2, g[:, 0] ** 2, g[:, 2] ** 2
    # The heading error of a step, not rot1 and rot2 apart: the split of a short step between its two
    # turns is set by the direction of travel, which truth and odometry see differently, so the parts
    # scatter while their sum (what drifts the heading) does not. Its variance under table 5.6 is
    # alpha1 (rot1^2 + rot2^2) + 2 alpha2 trans^2.
    dth = wrap(e[:, 0] + e[:, 2])
    a1, a2 = fit(dth ** 2, np.c_[r1 + r2, 2 * t2])
    a3, a4 = fit(e[:, 1] ** 2, np.c_[t2, r1 + r2])
    print("%d steps: median %.2f m and %.2f rad each" % (len(g), np.median(abs(g[:, 1])), np.median(abs(g[:, 0] + g[:, 2]))))
    print("raw odometry error per step: translation median %.3f m (95%% %.3f), heading median %.2f deg (95%% %.2f)"
          % (np.median(abs(e[:, 1])), np.percentile(abs(e[:, 1]), 95), math.degrees(np.median(abs(dth))),
             math.degrees(np.percentile(abs(dth), 95))))
    print("fitted alphas (PR table 5.6): %.4f,%.4f,%.4f,%.4f   (carmen2lcm --odometry-noise)" % (a1, a2, a3, a4))


if __name__ == "__main__":
    main()
