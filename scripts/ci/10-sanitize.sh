#!/usr/bin/env bash
# CI stage: the whole test suite built with AddressSanitizer +
# UndefinedBehaviorSanitizer (LeakSanitizer on) and run.
#
# Its own build directory (GRASPX_SANITIZE_BUILD_DIR, default build-sanitize),
# -O1 -g, no benchmarks (they are not tests and double the build). Any ASan,
# UBSan or LSan report fails the test that produced it: UBSan is built
# -fno-sanitize-recover, ASan/LSan exit non-zero. The only suppressions are
# third-party leaks, listed and explained in scripts/sanitizers/lsan.supp.
#   bash scripts/ci/10-sanitize.sh             build + run the suite
#   bash scripts/ci/10-sanitize.sh -R Build    extra arguments go to ctest
# Without arguments the hostile corpus and the machine-failure tests are
# left out (-E): they spawn graspx hundreds of times (~3 s each under ASan)
# and would double the stage; stage 20 replays the same corpus through the
# fuzz targets under ASan in process, and stage 40 runs the failure tests.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build_dir="${GRASPX_SANITIZE_BUILD_DIR:-$here/build-sanitize}"
jobs="${GRASPX_JOBS:-$(nproc)}"
source "$here/scripts/sanitizers/env.sh"

flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
start=$SECONDS
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DGRASPX_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j "$jobs"
echo "sanitize: built in $((SECONDS - start)) s"
start=$SECONDS
cd "$build_dir"
if [ "$#" -eq 0 ]; then set -- -E '^Corpus/Hostile|^HostileCorpus|^MachineFailures'; fi
ctest --output-on-failure -j "$jobs" --timeout 900 "$@"
echo "sanitize: tests ran in $((SECONDS - start)) s"
