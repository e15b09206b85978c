#!/usr/bin/env bash
# Install the Debian packages graspx needs (only those missing), then configure
# and build in ./build (Release). Safe to run again: it does nothing it need not.
#   scripts/setup.sh            install + build
#   GRASPX_BUILD_DIR=dir        build elsewhere
#   GRASPX_JOBS=N               parallel build jobs (default: number of cores)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
jobs="${GRASPX_JOBS:-$(nproc)}"

packages=(
  build-essential cmake pkg-config
  libbullet-dev libbullet-extras-dev
  libfcl-dev libccd-dev
  liburdfdom-dev liburdfdom-headers-dev
  libassimp-dev libeigen3-dev
  libsqlite3-dev sqlite3
  libqhull-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-pytest python3-numpy
  clang libclang-rt-14-dev clang-format  # the fuzz (libFuzzer) and format CI stages
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "graspx setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j "$jobs"
