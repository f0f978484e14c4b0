#!/usr/bin/env bash
# The Intel Research Lab benchmark: imports ../shared/datasets/intel.orig.bag (raw odometry), runs
# slam_main's full SLAM on it with its defaults (the particle-filter front end, at seeds 1-3, and at the same
# seeds with the particles on scan matching's motion, slam.scan_steps=true) and with the scan-matching
# front end (slam.front_end=scan_match, scored on its final optimised trajectory), each on one core, scores
# them and the raw odometry with relations_error against intel.relations (Kuemmerle et al. 2009), and
# prints them next to the published figures with the CPU time. SLAM_MAP and SLAM_PARTICLES are not
# recorded (output rates only: the estimates are the same).
# Usage: scripts/intel_benchmark.sh [BUILD_DIR (default build)] [OUT_DIR (default BUILD_DIR/intel_benchmark)]
#        extra slam_main flags for both runs can be passed in SLAM_FLAGS.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="${2:-$build/intel_benchmark}"
shared="${BOTLAB_SHARED_DIR:-$here/../shared}"
bag="$shared/datasets/intel.orig.bag"
rel="$shared/datasets/intel.relations"
for f in "$bag" "$rel"; do [[ -f "$f" ]] || { echo "intel_benchmark: $f not found" >&2; exit 1; }; done
for t in bag2lcm log2tum slam_main relations_error; do
  [[ -x "$build/bin/$t" ]] || { echo "intel_benchmark: $build/bin/$t missing (build it first)" >&2; exit 1; }
done
mkdir -p "$out"
log="$out/intel.log"
if [[ ! -s "$log" ]]; then "$build/bin/bag2lcm" "$bag" "$log" --quiet; fi
"$build/bin/log2tum" "$log" "$out/odometry.tum" --channel ODOMETRY
run() {  # run NAME [slam_main flags]: one core, CPU seconds to OUT/NAME/cpu_s
  local name="$1"; shift
  # shellcheck disable=SC2086
  /usr/bin/time -f %U -o "$out/$name.cpu" taskset -c 0 "$build/bin/slam_main" --log "$log" --out "$out/$name" \
    --set map.every_n_scans=0 --set particles_every_n_scans=0 --no-progress -q "$@" ${SLAM_FLAGS:-}
}
run filter
run scan_match --set slam.front_end=scan_match
# The filter is random: the defaults at two more seeds, and the particles on scan matching's motion
# (slam.scan_steps=true) at the same three.
run filter_seed2 --seed 2
run filter_seed3 --seed 3
for s in 1 2 3; do run "scan_steps_seed$s" --seed "$s" --set slam.scan_steps=true; done
"$build/bin/relations_error" "$out/odometry.tum" "$rel" --json > "$out/odometry_relations.json"
for name in filter filter_seed2 filter_seed3 scan_steps_seed1 scan_steps_seed2 scan_steps_seed3; do
  "$build/bin/relations_error" "$out/$name/trajectory.tum" "$rel" --json > "$out/${name}_relations.json"
done
"$build/bin/relations_error" "$out/scan_match/trajectory_optimized.tum" "$rel" --json > "$out/scan_match_relations.json"
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
def j(name): return json.load(open("%s/%s" % (out, name)))
def cpu(name): return float(open("%s/%s.cpu" % (out, name)).read().split()[-1])
odo = j("odometry_relations.json")
rows = [("raw odometry (this log)", odo, None, None)]
for name, label in (("filter", "slam_main defaults (filter)"), ("scan_match", "slam_main scan_match"),
                    ("filter_seed2", "defaults, --seed 2"), ("filter_seed3", "defaults, --seed 3"),
                    ("scan_steps_seed1", "scan_steps=true, --seed 1"), ("scan_steps_seed2", "scan_steps=true, --seed 2"),
                    ("scan_steps_seed3", "scan_steps=true, --seed 3")):
    s = j(name + "/summary.json")
    rows.append((label, j(name + "_relations.json"), cpu(name), 1e3 * cpu(name) / max(1, s["scans"])))
print("Intel Research Lab, relations metric (Kuemmerle et al. 2009), %d relations (%d missing)"
      % (rows[1][1]["used"], rows[1][1]["missing"]))
print("%-30s %18s %18s %9s %8s" % ("method", "translation (m)", "rotation (deg)", "CPU s", "ms/scan"))
for label, r, c, ms in rows:
    extra = "%9.1f %8.2f" % (c, ms) if c is not None else "%9s %8s" % ("-", "-")
    print("%-30s %7.3f +- %6.3f %7.3f +- %6.3f %s" % (label, r["trans_mean_m"], r["trans_std_m"], r["rot_mean_deg"],
                                                    r["rot_std_deg"], extra))
for label, tm, ts in (("scan matching (published)", 0.220, 0.296), ("GMapping RBPF (published)", 0.070, 0.083),
                      ("graph mapping (published)", 0.031, 0.026)):
    print("%-30s %7.3f +- %6.3f %18s" % (label, tm, ts, "-"))
for prefix, label in (("defaults", "slam_main defaults"), ("scan_steps", "slam.scan_steps=true")):
    e = sorted(r[1]["trans_mean_m"] for r in rows if r[0].startswith(prefix) or r[0].startswith("slam_main " + prefix))
    print("%s at seeds 1-3: median %.3f m, worst %.3f m" % (label, e[1], e[-1]))
f = rows[1][1]["trans_mean_m"]
print("slam_main defaults: target <= 0.031 m %s (%.3f m); CPU target <= 38 s on one core %s (%.1f s)"
      % ("met" if f <= 0.031 else "NOT met", f, "met" if rows[1][2] <= 38 else "NOT met", rows[1][2]))
PY
