#!/usr/bin/env python3
"""Plot helpers for scripts/figures.sh.

  slam_plots.py errors EVAL_DIR OUT.png --title T
      position and heading error against time, one point per scan, from slam_eval's DIR/eval/truth.tum
      and DIR/eval/trajectory.tum (the start-aligned estimate and the truth at the same times), with raw
      odometry (DIR/eval/odometry.tum) for comparison.
  slam_plots.py map MAP.map EVAL_DIR OUT.png --title T
      the map (black occupied, white free, grey unknown) with the estimate in blue and the truth in red
      (the fallback when botgui is not built).
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_tum(path):
    a = np.atleast_2d(np.loadtxt(path))
    yaw = 2.0 * np.arctan2(a[:, 6], a[:, 7])
    return a[:, 0], a[:, 1], a[:, 2], yaw


def load_map(path):
    with open(path) as f:
        head = f.readline().split()
        ox, oy, w, h, res = float(head[0]), float(head[1]), int(head[2]), int(head[3]), float(head[4])
        cells = np.array(f.read().split(), dtype=np.int16)[: w * h].reshape(h, w)
    return ox, oy, res, cells


def errors(args):
    t, x, y, th = load_tum(os.path.join(args.eval_dir, "truth.tum"))
    _, ex, ey, eth = load_tum(os.path.join(args.eval_dir, "trajectory.tum"))
    t0 = t[0]
    pos = np.hypot(ex - x, ey - y) * 100
    head = np.degrees(np.abs(np.angle(np.exp(1j * (eth - th)))))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    a1.plot(t - t0, pos, ".", ms=3, color="tab:blue", label="SLAM estimate")
    a2.plot(t - t0, head, ".", ms=3, color="tab:blue", label="SLAM estimate")
    odo = os.path.join(args.eval_dir, "odometry.tum")
    if os.path.exists(odo) and os.path.getsize(odo) > 0 and args.odometry:
        ot, ox, oy, oth = load_tum(odo)
        idx = np.searchsorted(t, ot).clip(0, len(t) - 1)
        a1.plot(ot - t0, np.hypot(ox - x[idx], oy - y[idx]) * 100, ".", ms=2, color="tab:orange",
                label="raw odometry")
        a2.plot(ot - t0, np.degrees(np.abs(np.angle(np.exp(1j * (oth - th[idx]))))), ".", ms=2,
                color="tab:orange", label="raw odometry")
    a1.set_ylabel("position error (cm)")
    a2.set_ylabel("heading error (deg)")
    a2.set_xlabel("time since first scan (s)")
    a1.set_title(f"{args.title}: mean {pos.mean():.2f} cm, RMSE {np.sqrt((pos ** 2).mean()):.2f} cm, "
                 f"max {pos.max():.2f} cm")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)


def map_fig(args):
    ox, oy, res, cells = load_map(args.map)
    img = np.full(cells.shape, 0.5)
    img[cells > 0] = 0.0
    img[cells < 0] = 1.0
    h, w = cells.shape
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.imshow(img, cmap="gray", vmin=0, vmax=1, origin="lower", extent=[ox, ox + w * res, oy, oy + h * res])
    _, x, y, _ = load_tum(os.path.join(args.eval_dir, "truth.tum"))
    _, ex, ey, _ = load_tum(os.path.join(args.eval_dir, "trajectory.tum"))
    ax.plot(x, y, "-", color="red", lw=1.2, label="ground truth (TRUE_POSE)")
    ax.plot(ex, ey, "-", color="blue", lw=1.0, label="SLAM estimate (start aligned)")
    known = np.argwhere(cells != 0)
    if len(known):
        (r0, c0), (r1, c1) = known.min(0), known.max(0)
        ax.set_xlim(ox + (c0 - 5) * res, ox + (c1 + 5) * res)
        ax.set_ylim(oy + (r0 - 5) * res, oy + (r1 + 5) * res)
    ax.set_title(args.title)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("errors")
    e.add_argument("eval_dir")
    e.add_argument("out")
    e.add_argument("--title", default="")
    e.add_argument("--no-odometry", dest="odometry", action="store_false")
    m = sub.add_parser("map")
    m.add_argument("map")
    m.add_argument("eval_dir")
    m.add_argument("out")
    m.add_argument("--title", default="")
    args = ap.parse_args()
    errors(args) if args.cmd == "errors" else map_fig(args)


if __name__ == "__main__":
    main()
