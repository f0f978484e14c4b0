#!/usr/bin/env python3
"""Figures of exploration runs (explore_bench --out DIR): the final SLAM map in grey with the SLAM trajectory
in blue and the true trajectory in red.

  plot_explore.py map DIR --out OUT.png [--title T]          one run
  plot_explore.py limits DIR... --out OUT.png                 one panel per run (limits study), titled by result.json
"""
import argparse
import json
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load_map(path):
    with open(path) as f:
        ox, oy, w, h, res = f.readline().split()
        cells = np.array(f.read().split(), dtype=np.int16).reshape(int(h), int(w))
    return float(ox), float(oy), int(w), int(h), float(res), cells


def load_tum(path):
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        return np.zeros((0, 3))
    a = np.loadtxt(path, comments="#", ndmin=2)
    return a[:, 1:3]


def draw(ax, d, title):
    ox, oy, w, h, res, cells = load_map(os.path.join(d, "map.map"))
    # log-odds -> grey: unknown mid-grey, free white, occupied black (row 0 = lowest y: origin="lower")
    img = 0.5 - np.clip(cells / 127.0, -1, 1) * 0.5
    ax.imshow(img, cmap="gray", vmin=0, vmax=1, origin="lower", extent=[ox, ox + w * res, oy, oy + h * res])
    truth = load_tum(os.path.join(d, "truth.tum"))
    slam = load_tum(os.path.join(d, "trajectory.tum"))
    if len(truth):
        ax.plot(truth[:, 0], truth[:, 1], "r-", lw=1.0, label="truth")
    if len(slam):
        ax.plot(slam[:, 0], slam[:, 1], "b-", lw=1.0, label="SLAM")
    ax.plot([0], [0], "go", ms=4)
    known = np.argwhere(cells != 0)
    if len(known):
        (y0, x0), (y1, x1) = known.min(0), known.max(0)
        ax.set_xlim(ox + (x0 - 5) * res, ox + (x1 + 5) * res)
        ax.set_ylim(oy + (y0 - 5) * res, oy + (y1 + 5) * res)
    ax.set_title(title, fontsize=8)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)


def title_of(d):
    p = os.path.join(d, "result.json")
    if not os.path.exists(p):
        return os.path.basename(d)
    r = json.load(open(p))
    k = r.get("odometry_error_scale", 1.0)
    state = "COMPLETE" if r["completed"] else r["final_state"]
    return (f"{os.path.basename(os.path.normpath(d))} (odometry error x{k:g}): {state}\n"
            f"{r['exploration_time_s']:.0f} s, coverage {r['coverage']:.2f}, corr {r['correlation']:.2f}, "
            f"max pose err {r['max_pose_error_m']:.2f} m")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("kind", choices=["map", "limits"])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default=None)
    ap.add_argument("--truth-world", default=None)
    a = ap.parse_args()
    if a.kind == "map":
        fig, ax = plt.subplots(figsize=(5, 5))
        draw(ax, a.dirs[0], a.title or title_of(a.dirs[0]))
        ax.legend(fontsize=6, loc="lower right")
    else:
        n = len(a.dirs)
        cols = min(3, n)
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 4 * rows), squeeze=False)
        for i, d in enumerate(a.dirs):
            draw(axes[i // cols][i % cols], d, title_of(d))
        for j in range(n, rows * cols):
            axes[j // cols][j % cols].axis("off")
        axes[0][0].legend(fontsize=6, loc="lower right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=130)
    print(a.out)


if __name__ == "__main__":
    main()
