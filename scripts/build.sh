#!/usr/bin/env bash
# Configures and builds one build tree with Ninja on every core.
#   scripts/build.sh [BUILD_DIR] [TARGET ...]
# BUILD_DIR defaults to build/; with no TARGET it builds everything. Every executable lands in BUILD_DIR/bin.
# With BOTLAB_SANITIZE=1 in the environment it configures the tree with ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-build}
shift || true
targets=()
[ $# -gt 0 ] && targets=(--target "$@")
gen=()
command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
san=()
[ "${BOTLAB_SANITIZE:-0}" = 1 ] && san=(-DBOTLAB_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1")
if [ ! -f "$dir/CMakeCache.txt" ]; then
  echo "build.sh: configuring $dir" >&2
  cmake -S . -B "$dir" "${gen[@]}" "${san[@]}" >/dev/null
fi
echo "build.sh: building ${*:-everything} in $dir on $(nproc) cores" >&2
cmake --build "$dir" -j "$(nproc)" "${targets[@]}"
