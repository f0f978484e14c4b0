#!/usr/bin/env python3
"""Mapping figures, rerunnable: builds each map with slam_main --mapping-only and draws it
black (confidently occupied) through grey (unknown) to white (confidently free), the true trajectory
in red.

  1. data/obstacle_10mx10m_5cm.log (simulator), against its ground-truth map
  2. the Intel Research Lab (CARMEN import of ../shared/datasets/intel-corrected.log.gz, corrected poses)
  3. the real Mbot log ../shared/botlab/logs/sweep_drive_square_10mx10m_5cm.log with its motion-capture
     TRUE_POSE, next to the course's map of the arena, with their correlation

Usage: scripts/figures_mapping.py [--build build] [--out out/figures]
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")


def load_map(path):
    """A botlab .map: header origin_x origin_y width height meters_per_cell, then rows (row 0 = lowest y)."""
    with open(path) as f:
        tok = f.read().split()
    ox, oy, w, h, res = float(tok[0]), float(tok[1]), int(tok[2]), int(tok[3]), float(tok[4])
    cells = np.array(tok[5:5 + w * h], dtype=int).reshape(h, w)
    return cells, (ox, oy, res)


def read_poses(log_path, channel, gen_python):
    sys.path.insert(0, gen_python)
    import lcm  # noqa: E402
    from pose_xyt_t import pose_xyt_t  # noqa: E402
    xy = []
    for ev in lcm.EventLog(log_path, "r"):
        if ev.channel == channel:
            m = pose_xyt_t.decode(ev.data)
            xy.append((m.x, m.y))
    return np.array(xy).reshape(-1, 2)


def run(cmd):
    print("+ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def build_map(b, log, out_dir, extra=()):
    run([b["slam_main"], "--mapping-only", "--log", log, "--out", out_dir, "--pose-channel", "TRUE_POSE",
         "--no-progress", *extra])
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


def compare(b, built, truth):
    out = subprocess.run([b["map_compare"], built, truth, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def draw(ax, cells, geo, traj=None, title="", crop=None, gain=1):
    """gain > 1 stretches the grey scale (log-odds * gain, clipped), for maps whose cells were seen few times."""
    ox, oy, res = geo
    h, w = cells.shape
    extent = [ox, ox + w * res, oy, oy + h * res]
    ax.imshow(127 - np.clip(cells * gain, -127, 127), cmap="gray", vmin=0, vmax=254, origin="lower", extent=extent, interpolation="nearest")
    if traj is not None and len(traj):
        ax.plot(traj[:, 0], traj[:, 1], "r-", lw=1.0, label="true trajectory")
        ax.legend(loc="lower right", fontsize=8)
    if crop is not None:
        ax.set_xlim(crop[0], crop[1])
        ax.set_ylim(crop[2], crop[3])
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")


def known_extent(cells, geo, margin=0.5):
    ox, oy, res = geo
    ys, xs = np.nonzero(cells != 0)
    if len(xs) == 0:
        return None
    return [ox + xs.min() * res - margin, ox + (xs.max() + 1) * res + margin,
            oy + ys.min() * res - margin, oy + (ys.max() + 1) * res + margin]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "figures"))
    args = ap.parse_args()
    b = {"slam_main": os.path.join(args.build, "bin", "slam_main"),
         "map_compare": os.path.join(args.build, "bin", "map_compare"),
         "carmen2lcm": os.path.join(args.build, "bin", "carmen2lcm")}
    gen_python = os.path.join(args.build, "gen", "python")
    for k in ("slam_main", "map_compare"):
        if not os.path.exists(b[k]):
            sys.exit(f"figures_mapping: {b[k]} is not built (scripts/build.sh, or --build DIR)")
    work = os.path.join(args.out, "mapping_work")
    os.makedirs(work, exist_ok=True)
    made = []

    # 1. The simulator's obstacle log.
    log = os.path.join(ROOT, "data", "obstacle_10mx10m_5cm.log")
    if os.path.exists(log):
        d = os.path.join(work, "obstacle")
        s = build_map(b, log, d)
        cells, geo = load_map(os.path.join(d, "map.map"))
        title = f"obstacle_10mx10m_5cm.log: {s['scans']} scans, true poses"
        truth = os.path.join(ROOT, "data", "obstacle_10mx10m_5cm.map")
        if os.path.exists(truth):
            c = compare(b, os.path.join(d, "map.map"), truth)
            title += f"\ncorrelation {c['correlation']:.3f} with the world map, coverage {c['coverage']:.3f}"
        fig, ax = plt.subplots(figsize=(7, 7))
        draw(ax, cells, geo, read_poses(log, "TRUE_POSE", gen_python), title, known_extent(cells, geo))
        path = os.path.join(args.out, "mapping_obstacle.png")
        fig.savefig(path, dpi=150, bbox_inches="tight")
        plt.close(fig)
        made.append(path)
    else:
        print("figures_mapping: no data/obstacle_10mx10m_5cm.log: figure 1 skipped")

    # 2. Intel Research Lab, corrected poses (CARMEN import by carmen2lcm).
    carmen = os.path.join(SHARED, "datasets", "intel-corrected.log.gz")
    if os.path.exists(carmen) and os.path.exists(b["carmen2lcm"]):
        ilog = os.path.join(work, "intel.log")
        run([b["carmen2lcm"], carmen, ilog])
        d = os.path.join(work, "intel")
        # The lab is ~35 m across: a 70 m map; SICK ranges up to ~50 m are returns, used up to 25 m.
        s = build_map(b, ilog, d, ["--map-width", "70", "--map-height", "70", "--set", "scan.max_range_m=50",
                                   "--set", "mapping.max_range_m=25", "--set", "map.every_n_scans=0"])
        cells, geo = load_map(os.path.join(d, "map.map"))
        fig, ax = plt.subplots(figsize=(9, 9))
        # 906 scans 0.55 m apart: most cells are seen a few times, so the grey scale is stretched 4x.
        draw(ax, cells, geo, read_poses(ilog, "TRUE_POSE", gen_python),
             f"Intel Research Lab (corrected poses): {s['scans']} scans, 5 cm cells\n"
             "grey = 127 - 4 x log-odds (clipped): black = occupied, white = free",
             known_extent(cells, geo), gain=4)
        path = os.path.join(args.out, "mapping_intel.png")
        fig.savefig(path, dpi=150, bbox_inches="tight")
        plt.close(fig)
        made.append(path)
    else:
        print("figures_mapping: no Intel log or no carmen2lcm: figure 2 skipped")

    # 3. The real Mbot drive-square log with motion-capture poses, next to the course's map.
    rlog = os.path.join(SHARED, "botlab", "logs", "sweep_drive_square_10mx10m_5cm.log")
    course = os.path.join(SHARED, "botlab", "maps", "drive_square_10mx10m_5cm.map")
    if os.path.exists(rlog) and os.path.exists(course):
        d = os.path.join(work, "real_drive_square")
        s = build_map(b, rlog, d)
        c = compare(b, os.path.join(d, "map.map"), course)
        cells, geo = load_map(os.path.join(d, "map.map"))
        ccells, cgeo = load_map(course)
        traj = read_poses(rlog, "TRUE_POSE", gen_python)
        crop = known_extent(ccells, cgeo)
        fig, axs = plt.subplots(1, 2, figsize=(13, 6.5))
        draw(axs[0], cells, geo, traj, f"real Mbot log mapped with TRUE_POSE ({s['scans']} scans)", crop)
        draw(axs[1], ccells, cgeo, traj, "course map drive_square_10mx10m_5cm.map", crop)
        fig.suptitle(f"correlation {c['correlation']:.3f} over {c['known_in_both']} cells known in both, "
                     f"coverage {c['coverage']:.3f}, disagreement {c['disagreement_share']:.3f}")
        path = os.path.join(args.out, "mapping_real_drive_square.png")
        fig.savefig(path, dpi=150, bbox_inches="tight")
        plt.close(fig)
        made.append(path)
    else:
        print("figures_mapping: no ../shared/botlab: figure 3 skipped")

    for p in made:
        print("figures_mapping: wrote " + p)


if __name__ == "__main__":
    main()
