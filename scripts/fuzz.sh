#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/, clang + ASan + UBSan) and fuzz them.
#   scripts/fuzz.sh [-t SECONDS] [-j JOBS] [TARGET...]
#     -t SECONDS   fuzzing time per target (default 60)
#     -j JOBS      parallel fuzzing processes per target (default 1)
#     TARGET       e.g. mesh_obj urdf (default: all, see `scripts/fuzz.sh -l`)
#     -l           list the targets and exit
#     -r           only replay the regression cases and seeds (tests/fuzz/), no fuzzing
# Environment: GRASPX_FUZZ_BUILD_DIR (default build-fuzz), GRASPX_JOBS (build).
#
# The corpus of a target starts from tests/fuzz/<target>/ (seeds and every
# input that once crashed or hung a target: they are regression cases) and
# the hostile inputs of tests/hostile/ of the same kind; new inputs the
# fuzzer finds stay in $GRASPX_FUZZ_BUILD_DIR/corpus/<target>. A crash,
# hang (> 10 s per input), leak or out-of-memory (> 2 GB) leaves the input in
# $GRASPX_FUZZ_BUILD_DIR/findings/<target>/ and makes the script fail: copy
# it to tests/fuzz/<target>/ (and tests/hostile/) once fixed.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${GRASPX_FUZZ_BUILD_DIR:-$here/build-fuzz}"
seconds=60
fuzz_jobs=1
replay_only=0
list_only=0
while getopts "t:j:rl" o; do
  case "$o" in
    t) seconds="$OPTARG" ;;
    j) fuzz_jobs="$OPTARG" ;;
    r) replay_only=1 ;;
    l) list_only=1 ;;
    *) sed -n 2,10p "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))

# Kinds of input of each target: which tests/hostile files seed it.
declare -A seeds=(
  [mesh_obj]="*.obj" [mesh_stl]="*.stl" [mesh_ply]="*.ply" [mesh_off]="*.off"
  [mesh_dae]="*.dae" [mesh_gltf]="*.gltf" [mesh_glb]="*.glb"
  [object]="*.object.json" [hand_json]="*.hand.json" [urdf]="*.urdf"
  [scene]="*.scene.json" [manifest]="*.manifest.*" [quality]="*.quality.json"
)
all_targets=(mesh_obj mesh_stl mesh_ply mesh_off mesh_dae mesh_gltf mesh_glb object hand_json urdf
             scene manifest quality)
if [ "$list_only" = 1 ]; then printf '%s\n' "${all_targets[@]}"; exit 0; fi
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=("${all_targets[@]}")

source "$here/scripts/sanitizers/env.sh"
# The import time limit (objects/src/isolated.cpp, 10 s by default) must stay
# below libFuzzer's hang bound (-timeout=10): inputs that make assimp loop
# (lying PLY/OFF headers in the seeds) are refused after 3 s, as in the
# hostile corpus (tests/hostile/hostile_test.cpp).
export GRASPX_IMPORT_TIMEOUT="${GRASPX_IMPORT_TIMEOUT:-3}"
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
start=$SECONDS
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DGRASPX_BUILD_TESTS=OFF -DGRASPX_BUILD_BENCH=OFF -DGRASPX_WITH_MPI=OFF \
  -DGRASPX_BUILD_FUZZERS=ON "${launcher[@]}" >/dev/null
# Every target at once ("fuzzers") when all are asked for: make builds the
# goals of one invocation one after the other, so a list of targets would
# leave a core idle at every link.
if [ "${targets[*]}" = "${all_targets[*]}" ]; then
  build_targets=(fuzzers)
else
  build_targets=($(printf 'fuzz_%s ' "${targets[@]}"))
fi
cmake --build "$build_dir" -j "${GRASPX_JOBS:-$(nproc)}" --target "${build_targets[@]}"
echo "fuzz: built in $((SECONDS - start)) s"

failed=()
for t in "${targets[@]}"; do
  exe="$build_dir/fuzz/fuzz_$t"
  corpus="$build_dir/corpus/$t"
  findings="$build_dir/findings/$t"
  mkdir -p "$corpus" "$findings"
  regressions="$here/tests/fuzz/$t"
  replay=()
  [ -d "$regressions" ] && replay+=("$regressions")
  # Seeds from the hostile corpus of the same kind.
  if [ -d "$here/tests/hostile" ]; then
    while IFS= read -r -d '' f; do cp -f "$f" "$corpus/"; done \
      < <(find "$here/tests/hostile" -type f -name "${seeds[$t]}" -print0)
  fi
  [ -d "$regressions" ] && cp -f "$regressions"/* "$corpus/" 2>/dev/null || true
  common=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -artifact_prefix="$findings/"
          -print_final_stats=1)
  log="$build_dir/fuzz-$t.log"
  if [ "$replay_only" = 1 ]; then
    echo "== fuzz $t: replaying $(find "$corpus" -type f | wc -l) inputs"
    if ! "$exe" "${common[@]}" -runs=0 "$corpus" >"$log" 2>&1; then
      failed+=("$t"); tail -40 "$log"
    fi
    continue
  fi
  echo "== fuzz $t: $seconds s, $(find "$corpus" -type f | wc -l) inputs to start from"
  ok=1
  if [ "$fuzz_jobs" -gt 1 ]; then
    "$exe" "${common[@]}" -max_total_time="$seconds" -fork="$fuzz_jobs" -ignore_crashes=1 \
      "$corpus" >"$log" 2>&1 || ok=0
  else
    "$exe" "${common[@]}" -max_total_time="$seconds" "$corpus" >"$log" 2>&1 || ok=0
  fi
  grep -E '^stat::number_of_executed_units' "$log" | tail -1 || true
  # The mesh importer runs in a forked child (objects/src/isolated.cpp),
  # which inherits libFuzzer's crash, leak and malloc-limit handlers: when
  # assimp crashes or over-allocates there, the child writes an artifact and
  # dies, and the parent refuses the input cleanly (exit 2), as designed.
  # Such artifacts are kept apart (findings/<target>/child/) and reported;
  # only a failure of the fuzzer process itself (its exit status, with the
  # artifact named in its log) fails the stage.
  child_findings=0
  if [ "$ok" = 1 ]; then
    mkdir -p "$findings/child"
    while IFS= read -r -d '' f; do
      mv -f "$f" "$findings/child/" && child_findings=$((child_findings + 1))
    done < <(find "$findings" -maxdepth 1 -type f -print0)
    [ "$child_findings" = 0 ] ||
      echo "   $child_findings input(s) crashed or over-allocated in the isolated importer (refused cleanly): $findings/child/"
  fi
  if [ "$ok" = 0 ]; then
    failed+=("$t")
    tail -60 "$log"
  fi
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs in $build_dir/findings/)" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} target(s) clean"
