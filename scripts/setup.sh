#!/usr/bin/env bash
# Installs sphield's build dependencies from Debian 12 packages. Idempotent: installs only what
# is missing. Run as root (or with sudo available).
# --test: also the test-only tools (clang + libFuzzer for tests/fuzz, clang-format for the format
# check, Chromium for the report's headless-browser test).
set -euo pipefail
packages=(
  build-essential cmake ninja-build git pkg-config
  libeigen3-dev libhdf5-dev libvtk9-dev libcgal-dev catch2
  libtomlplusplus-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libopenmpi-dev openmpi-bin
  xvfb xauth gnuplot-nox help2man man-db
)
if [ "${1:-}" = "--test" ]; then
  packages+=(clang clang-format libclang-rt-14-dev libomp-dev chromium)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q "${missing[@]}"
