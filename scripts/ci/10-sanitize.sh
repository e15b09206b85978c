#!/usr/bin/env bash
# CI stage: the whole test suite built with AddressSanitizer +
# UndefinedBehaviorSanitizer (LeakSanitizer on) and run.
#
# Its own build directory (GRASPX_SANITIZE_BUILD_DIR, default build-sanitize),
# -O1 -g1 (line tables: reports keep file:line, the build is much lighter
# than with full debug information), only graspx and the test executables
# (no benchmarks), and not geometry_fcl_accuracy_test: it compiles FCL's
# headers, the slowest file of the tree under ASan, to compare graspx's GJK
# with FCL (third party) -- the Release suite runs it, and the GJK code is
# exercised under the sanitizers by every geometry, objects and planner test. Any ASan,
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

flags="-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
excluded_targets=" geometry_fcl_accuracy_test "
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
start=$SECONDS
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DGRASPX_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
targets=(graspx)
for t in $(cmake --build "$build_dir" --target help | sed -n 's/^\.\.\. \([A-Za-z0-9_]*_test\)$/\1/p'); do
  [[ "$excluded_targets" == *" $t "* ]] || targets+=("$t")
done
cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}"
echo "sanitize: built in $((SECONDS - start)) s"
start=$SECONDS
cd "$build_dir"
# The targets not built show up as <target>_NOT_BUILT.
# python_graspx imports the Python module, which this stage does not build: an
# ASan-instrumented extension needs libasan preloaded into /usr/bin/python3
# and CPython's own allocations suppressed; the Release suite runs it, and the
# module is a thin layer over the same libraries the C++ tests run here.
if [ "$#" -eq 0 ]; then set -- -E '^Corpus/Hostile|^HostileCorpus|^MachineFailures|^python_|_NOT_BUILT'; fi
ctest --output-on-failure -j "$jobs" --timeout 900 "$@"
echo "sanitize: tests ran in $((SECONDS - start)) s"
