#!/usr/bin/env bash
# Short libFuzzer runs of every fuzz target (test/fuzz), in their own clang tree (build-fuzz).
#   scripts/fuzz.sh [TARGET...]      targets without the fuzz_ prefix (default: all), e.g. map_file msg_lidar
# Environment: FUZZ_SECONDS (per target, default 10), FUZZ_JOBS (targets run at once, default nproc),
#   FUZZ_BUILD_DIR (default build-fuzz).
# Each target starts from its seeds in test/fuzz/corpus/<target>/ (plus what earlier runs found, kept in
# BUILD/fuzz-work/<target>/corpus). A crash, leak, timeout or out-of-memory is copied to
# test/fuzz/crashes/<target>/ (replayed from then on by the fuzz_replay_<target> CTest) and fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FUZZ_BUILD_DIR:-build-fuzz}
seconds=${FUZZ_SECONDS:-10}
jobs=${FUZZ_JOBS:-$(nproc)}
start=$(date +%s)

if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz.sh: clang++ is needed (scripts/setup.sh installs clang and libclang-rt-14-dev)" >&2
  exit 1
fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  gen=()
  command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
  CC=clang CXX=clang++ cmake -S . -B "$build" "${gen[@]}" -DBOTLAB_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target fuzz_all

if [ $# -gt 0 ]; then
  targets=("$@")
else
  mapfile -t targets < <(cd "$build/bin" && find . -maxdepth 1 -type f -executable -name 'fuzz_*' |
                         sed 's|^\./fuzz_||' | sort)
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Runs one target; writes BUILD/fuzz-work/<t>/status (ok or FAILED) and log.
run_one() {
  local t=$1 work="$build/fuzz-work/$1"
  mkdir -p "$work/corpus" "$work/artifacts"
  rm -f "$work/artifacts"/*
  local dict=() seeds=()
  [ -f "test/fuzz/$t.dict" ] && dict=(-dict="test/fuzz/$t.dict")
  [ -d "test/fuzz/corpus/$t" ] && seeds=("test/fuzz/corpus/$t")
  if "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$work/artifacts/" "${dict[@]}" "$work/corpus" "${seeds[@]}" >"$work/log" 2>&1; then
    echo ok >"$work/status"
  else
    echo FAILED >"$work/status"
    mkdir -p "test/fuzz/crashes/$t"
    for f in "$work"/artifacts/*; do
      case $(basename "$f") in slow-unit-*) ;; *) if [ -f "$f" ]; then cp "$f" "test/fuzz/crashes/$t/"; fi ;; esac
    done
  fi
  return 0
}

running=0
for t in "${targets[@]}"; do
  [ -x "$build/bin/fuzz_$t" ] || { echo "fuzz.sh: no target fuzz_$t" >&2; exit 1; }
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

failed=0
for t in "${targets[@]}"; do
  work="$build/fuzz-work/$t"
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$work/log" | tail -1 || true)
  runs=$(grep -E '^stat::number_of_executed_units' "$work/log" | awk '{print $2}' || true)
  if [ "$(cat "$work/status")" = ok ]; then
    printf '%-26s ok      %8s runs  %s\n' "$t" "${runs:-?}" "$(echo "$done_line" | grep -oE 'cov: [0-9]+' || true)"
  else
    failed=1
    printf '%-26s FAILED  (inputs kept in test/fuzz/crashes/%s/)\n' "$t" "$t"
    grep -E 'ERROR|FUZZ_CHECK|runtime error|SUMMARY|==[0-9]+==' "$work/log" | head -15 | sed 's/^/    /'
  fi
done
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, ${jobs} at a time, $(( $(date +%s) - start )) s in all"
exit "$failed"
