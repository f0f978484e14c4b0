#!/usr/bin/env bash
# Installs what the build, tests and scripts need on a Debian machine (idempotent: quiet when all is there):
#  - Debian packages with apt-get, waiting for another apt's or dpkg's lock up to BOTLAB_APT_LOCK_TIMEOUT
#    seconds (default 600) instead of failing at once;
#  - the Python packages Debian does not ship, pinned in scripts/requirements.txt, in the project's virtual
#    environment .venv/ (git-ignored; it also sees Debian's python3-numpy and python3-matplotlib), never in
#    the system's Python. Scripts and tests run Python through scripts/python.sh, which uses .venv/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

DEB_PACKAGES=(
  cmake g++ make ninja-build pkg-config git
  liblcm-dev liblcm-bin libglib2.0-dev            # lcm-gen, lcm-logger, lcm-logplayer, the C/C++ library
  libeigen3-dev libopencv-dev libcli11-dev nlohmann-json3-dev
  libyaml-cpp-dev                     # the programs' configuration files (YAML)
  libgtest-dev libbenchmark-dev
  zlib1g-dev                          # gzip CARMEN logs (carmen2lcm)
  clang libclang-rt-14-dev            # libFuzzer targets and sanitizer runtime
  xvfb x11-apps xauth                 # the viewer's window test runs under Xvfb
  x11-utils xdotool                   # botgui window test: xwd screenshots, a scripted right click
  python3 python3-venv python3-pip    # the project's virtual environment
  python3-numpy python3-matplotlib    # plots and the bag test (Debian's builds, seen from .venv/)
)
LOCK_TIMEOUT="${BOTLAB_APT_LOCK_TIMEOUT:-600}"
RETRY_S="${BOTLAB_APT_RETRY_S:-5}"   # between tries while the lock is held
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"

# apt-get, output shown only when it fails. DPkg::Lock::Timeout makes apt wait for the dpkg frontend lock
# itself; the lists lock of `apt-get update` is retried here until the same deadline.
apt_get() {
  local deadline=$(( $(date +%s) + LOCK_TIMEOUT )) out rc told=0
  while :; do
    rc=0
    out=$($SUDO env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout="$LOCK_TIMEOUT" "$@" 2>&1) || rc=$?
    [ "$rc" -eq 0 ] && return 0
    if grep -qiE 'could not get lock|unable to acquire|unable to lock|is another process using it' <<<"$out" \
        && [ "$(date +%s)" -lt "$deadline" ]; then
      [ "$told" -eq 0 ] && echo "setup: another apt or dpkg holds its lock: waiting up to ${LOCK_TIMEOUT} s"
      told=1
      sleep "$RETRY_S"
      continue
    fi
    printf '%s\n' "$out" >&2
    echo "setup: apt-get $* failed (exit status $rc)" >&2
    return "$rc"
  done
}

missing=()
for p in "${DEB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  apt_get update -qq
  apt_get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The virtual environment, from Debian's interpreter (whose numpy and matplotlib it sees).
VENV="$ROOT/.venv"
REQ="$ROOT/scripts/requirements.txt"
STAMP="$VENV/requirements.installed"   # the requirements last installed: reinstall when they change
BASE_PY=/usr/bin/python3
[ -x "$BASE_PY" ] || BASE_PY="$(command -v python3)"
if [ ! -x "$VENV/bin/python" ]; then
  echo "setup: creating the project's Python environment $VENV"
  "$BASE_PY" -m venv --system-site-packages "$VENV"
fi
if ! cmp -s "$REQ" "$STAMP"; then
  echo "setup: installing the pinned Python packages of scripts/requirements.txt into $VENV"
  if ! out=$("$VENV/bin/python" -m pip install -q --disable-pip-version-check -r "$REQ" 2>&1); then
    printf '%s\n' "$out" >&2
    echo "setup: pip install -r scripts/requirements.txt failed" >&2
    exit 1
  fi
  cp "$REQ" "$STAMP"
fi
if ! out=$("$VENV/bin/python" -c "import numpy, matplotlib, rosbags, lcm" 2>&1); then
  printf '%s\n' "$out" >&2
  echo "setup: $VENV lacks a package the scripts need (delete $VENV and run setup.sh again)" >&2
  exit 1
fi
