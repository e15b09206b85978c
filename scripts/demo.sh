#!/usr/bin/env bash
# Install what is missing, build, and run graspx's main job on built-in data.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
graspx="$build_dir/cli/graspx"
out="${GRASPX_DEMO_DIR:-$here/build/demo}"
mkdir -p "$out"
echo "== built-in objects and hands"
"$graspx" objects
"$graspx" hands
