#!/usr/bin/env bash
# Installs what the build, tests and scripts need on a Debian machine (idempotent: quiet when all is there).
set -euo pipefail

DEB_PACKAGES=(
  cmake g++ make ninja-build pkg-config git
  liblcm-dev liblcm-bin libglib2.0-dev            # lcm-gen, lcm-logger, lcm-logplayer, the C/C++ library
  libeigen3-dev libopencv-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  zlib1g-dev                          # gzip CARMEN logs (carmen2lcm)
  clang libclang-rt-14-dev            # libFuzzer targets and sanitizer runtime
  xvfb x11-apps xauth                 # the viewer's window test runs under Xvfb
  x11-utils xdotool                   # botgui window test: xwd screenshots, a scripted right click
  python3 python3-pip python3-venv
)
PY_PACKAGES=(numpy matplotlib rosbags lcm)

missing=()
for p in "${DEB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

py_missing=()
for m in "${PY_PACKAGES[@]}"; do
  python3 -c "import $m" 2>/dev/null || py_missing+=("$m")
done
if [ ${#py_missing[@]} -gt 0 ]; then
  echo "setup: installing Python packages: ${py_missing[*]}"
  python3 -m pip install -q --disable-pip-version-check "${py_missing[@]}" 2>/dev/null \
    || python3 -m pip install -q --disable-pip-version-check --break-system-packages "${py_missing[@]}"
fi
