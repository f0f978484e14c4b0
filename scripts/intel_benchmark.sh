#!/usr/bin/env bash
# The Intel Research Lab benchmark (issue 5): imports ../shared/datasets/intel.orig.bag (raw odometry),
# runs graph_slam on it, scores the result and the raw odometry with relations_error against
# intel.relations (Kuemmerle et al. 2009), and prints them next to the published figures.
# Usage: scripts/intel_benchmark.sh [BUILD_DIR (default build)] [OUT_DIR (default BUILD_DIR/intel_benchmark)]
#        extra graph_slam flags can be passed in GRAPH_SLAM_FLAGS.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="${2:-$build/intel_benchmark}"
shared="${BOTLAB_SHARED_DIR:-$here/../shared}"
bag="$shared/datasets/intel.orig.bag"
rel="$shared/datasets/intel.relations"
for f in "$bag" "$rel"; do [[ -f "$f" ]] || { echo "intel_benchmark: $f not found" >&2; exit 1; }; done
for t in bag2lcm log2tum graph_slam relations_error; do
  [[ -x "$build/bin/$t" ]] || { echo "intel_benchmark: $build/bin/$t missing (build it first)" >&2; exit 1; }
done
mkdir -p "$out"
log="$out/intel.log"
if [[ ! -s "$log" ]]; then "$build/bin/bag2lcm" "$bag" "$log" --quiet; fi
"$build/bin/log2tum" "$log" "$out/odometry.tum" --channel ODOMETRY
start=$(date +%s.%N)
# shellcheck disable=SC2086
"$build/bin/graph_slam" --log "$log" --out "$out/graph_slam" ${GRAPH_SLAM_FLAGS:-}
end=$(date +%s.%N)
"$build/bin/relations_error" "$out/odometry.tum" "$rel" --json > "$out/odometry_relations.json"
"$build/bin/relations_error" "$out/graph_slam/trajectory.tum" "$rel" --json > "$out/graph_slam_relations.json"
python3 - "$out" "$start" "$end" <<'PY'
import json, sys
out, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
odo = json.load(open(out + "/odometry_relations.json"))
gs = json.load(open(out + "/graph_slam_relations.json"))
st = json.load(open(out + "/graph_slam/stats.json"))
rows = [("raw odometry (this log)", odo["trans_mean_m"], odo["trans_std_m"], odo["rot_mean_deg"], odo["rot_std_deg"]),
        ("graph_slam (this project)", gs["trans_mean_m"], gs["trans_std_m"], gs["rot_mean_deg"], gs["rot_std_deg"]),
        ("scan matching (published)", 0.220, 0.296, None, None),
        ("GMapping RBPF (published)", 0.070, 0.083, None, None),
        ("graph mapping (published)", 0.031, 0.026, None, None)]
print("Intel Research Lab, relations metric (Kuemmerle et al. 2009), %d relations (%d missing)" % (gs["used"], gs["missing"]))
print("%-28s %18s %18s" % ("method", "translation (m)", "rotation (deg)"))
for name, tm, ts, rm, rs in rows:
    rot = "%7.3f +- %6.3f" % (rm, rs) if rm is not None else "%18s" % "-"
    print("%-28s %7.3f +- %6.3f %18s" % (name, tm, ts, rot))
print("graph_slam: %d scans, %d nodes, %d loop closures; %.1f s SLAM (%.2f ms/scan, %.1fx real time), %.1f s wall in all"
      % (st["scans"], st["nodes"], st["loop_closures"], st["slam_s"], st["ms_per_scan"], st["real_time_factor"], end - start))
print("target <= 0.10 m: %s; GMapping's 0.070 m is %+.3f m from ours" % ("met" if gs["trans_mean_m"] <= 0.10 else "NOT met", gs["trans_mean_m"] - 0.070))
PY
