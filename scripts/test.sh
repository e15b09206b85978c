#!/usr/bin/env bash
# Install what is missing, build (Release) and run the whole test suite.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
cd "$build_dir"
ctest --output-on-failure -j "$(nproc)" --timeout 600
