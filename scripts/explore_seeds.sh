#!/usr/bin/env bash
# Exploration robustness: explore_bench on every world under data/worlds at several seeds, default
# settings, one table row per run and the count of runs that meet all the targets (COMPLETE, coverage >= 0.95,
# correlation >= 0.85, no collision, end within 0.05 m of (0,0)).
#   scripts/explore_seeds.sh [BUILD_DIR (default build)] [SEEDS (default "1 2 3 4 5")] [OUT_DIR (default out/explore_seeds)]
#   extra explore_bench flags: EXPLORE_FLAGS="--set slam.loop.enabled=true" scripts/explore_seeds.sh
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
SEEDS="${2:-1 2 3 4 5}"
OUT="${3:-$ROOT/out/explore_seeds}"
BENCH="$BUILD/bin/explore_bench"
[[ -x "$BENCH" ]] || { echo "explore_seeds.sh: $BENCH is not built" >&2; exit 1; }
mkdir -p "$OUT"
read -r -a EXTRA <<< "${EXPLORE_FLAGS:-}"
for W in "$ROOT"/data/worlds/*.world; do
  NAME="$(basename "$W" .world)"
  for S in $SEEDS; do
    "$BENCH" "$W" --seed "$S" --json "$OUT/${NAME}_s$S.json" -q "${EXTRA[@]}" > /dev/null 2>&1 || true
  done
done
python3 -P - "$OUT" $SEEDS <<'PY'
import glob, json, os, sys
out, seeds = sys.argv[1], sys.argv[2:]
met = total = 0
print("| world | seed | final state | time s | coverage | correlation | end m | collisions | targets |")
print("|---|---|---|---|---|---|---|---|---|")
worlds = sorted({os.path.basename(f).rsplit("_s", 1)[0] for f in glob.glob(out + "/*_s*.json")})
for w in worlds:
    for s in seeds:
        f = "%s/%s_s%s.json" % (out, w, s)
        if not os.path.exists(f):
            print("| %s | %s | no result | | | | | | no |" % (w, s)); total += 1; continue
        r = json.load(open(f))
        ok = bool(r["meets_targets"])
        met += ok; total += 1
        print("| %s | %s | %s | %.1f | %.3f | %.3f | %.3f | %d | %s |" % (
            w, s, r["final_state"], r["exploration_time_s"], r["coverage"], r["correlation"], r["final_distance_m"],
            r["collisions"], "met" if ok else "NOT met"))
print("\n%d of %d runs meet every target" % (met, total))
PY
