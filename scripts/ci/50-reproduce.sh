#!/usr/bin/env bash
# CI stage: the seed's evaluation (docs/reproduction.md) at a reduced size.
# Runs scripts/reproduce.py --quick against the build: every graspx command
# of the full reproduction (kinematic builds of every object, model and grasp
# type, robustness sweeps with rotation search, kinematic vs dynamic, a
# dynamic build, primitive- vs full-trained) on coarse grids and few trials,
# and checks that the report and its figures were written.
#   GRASPX_BUILD_DIR=dir   the build to use (default: ./build, built by setup.sh)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
out="$(mktemp -d "${TMPDIR:-/tmp}/graspx-reproduce.XXXXXX")"
trap 'rm -rf "$out"' EXIT
/usr/bin/python3 "$here/scripts/reproduce.py" --quick --graspx "$build_dir/cli/graspx" --out "$out"
for f in reproduction.md reproduction/fig13_bottle.svg reproduction/fig14_mug.svg \
         reproduction/fig15_orange.svg reproduction/fig16_zip_disc_box.svg \
         reproduction/fig17_rice_box_barrett_wrap.svg; do
  [ -s "$out/$f" ] || { echo "50-reproduce: FAIL: $f missing or empty" >&2; exit 1; }
done
grep -q "| seed | 1377 | 1035 | 342 | 171 |" "$out/reproduction.md" ||
  { echo "50-reproduce: FAIL: the 342 / 171 table is missing" >&2; exit 1; }
grep -q "first failure of the best-ranked grasp" "$out/reproduction.md" ||
  { echo "50-reproduce: FAIL: Table II has no replay of the first rotation failure" >&2; exit 1; }
echo "50-reproduce: OK"
