#!/usr/bin/env bash
# Install what is missing, build, and run graspx's main job on built-in data:
# a small grasp-experience database, a grasp query in a cluttered scene, and
# a pose-error robustness table. Files go to build/demo/ (GRASPX_DEMO_DIR).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
graspx="$build_dir/cli/graspx"
out="${GRASPX_DEMO_DIR:-$build_dir/demo}"
mkdir -p "$out"
db="$out/experience.db"

echo "== built-in objects and hands"
"$graspx" objects
"$graspx" hands
echo
echo "== 1. offline: building the grasp-experience database $db"
# The seed's power-grasp grid (9 x 17 x 9 = 1377 approaches) for the rice box
# and the bottle; Robonaut's grasp types of the mug on a coarser grid. (The
# open Barrett hand spans 31 cm: on the short mug, orange and zip disc box
# its fingers mostly meet the table, so most of those approaches end as table
# collisions: docs/reproduction.md.)
"$graspx" build --db "$db" --object rice_box --hand barrett --grasp wrap
"$graspx" build --db "$db" --object bottle --hand barrett --grasp wrap
"$graspx" build --db "$db" --object rice_box --hand robonaut --grasp thumb_wrap
"$graspx" build --db "$db" --object mug --hand robonaut --grasp all --grid 5x9x5x3
"$graspx" export --db "$db" --format csv --output "$out/experience.csv"
echo
echo "== 2. online: the best applicable grasp of the rice box in a cluttered scene"
"$graspx" query --db "$db" --scene "$here/docs/examples/scene.json" --top 3 \
  --export "$out/query_scene.obj"
echo "   (scene with the chosen grasp: $out/query_scene.obj)"
echo
echo "== 3. evaluation: success rate of the stored grasps under pose error"
"$graspx" robustness --db "$db" --object rice_box --hand barrett --grasp wrap --top 10 \
  --errors 0,0.01,0.02,0.03,0.04 --trials 50 --rotations \
  --csv "$out/robustness.csv" --svg "$out/robustness.svg"
echo "   (table: $out/robustness.csv, chart: $out/robustness.svg)"
