#!/usr/bin/env bash
# CI stage: the installed package (docs/package.md). Installs the build into
# a temporary prefix, moves the prefix elsewhere (installed programs find
# their models relative to it), then checks that
#  - the package files are there and name no source, build or staging path;
#  - the installed graspx uses the installed models (a model added to the
#    prefix is listed; GRASPX_DATA_DIR still overrides);
#  - examples/consumer configures with find_package(graspx) against the
#    prefix alone, builds, runs, and agrees with the installed graspx;
#  - the installed Python module imports from the prefix and agrees with it.
# Fails (exit 1) at the first thing that is wrong.
#   GRASPX_BUILD_DIR=dir   the build to install (default: ./build, built by setup.sh)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
work="$(mktemp -d "${TMPDIR:-/tmp}/graspx-package.XXXXXX")"
trap 'rm -rf "$work"' EXIT
fail() {
  echo "30-package: FAIL: $*" >&2
  exit 1
}
step() { echo "== 30-package: $*"; }

step "install into a temporary prefix and move it"
cmake --install "$build_dir" --prefix "$work/staged" >"$work/install.log"
mv "$work/staged" "$work/prefix"
prefix="$work/prefix"
cmake_dir="$prefix/lib/cmake/graspx"
for f in graspxConfig.cmake graspxConfigVersion.cmake graspxTargets.cmake; do
  [ -f "$cmake_dir/$f" ] || fail "missing lib/cmake/graspx/$f"
done
[ -x "$prefix/bin/graspx" ] || fail "missing bin/graspx"
for m in objects/models/rice_box.json hands/models/barrett/barrett.hand.json \
  hands/models/barrett/barrett.urdf hands/models/robonaut/robonaut.urdf; do
  [ -f "$prefix/share/graspx/$m" ] || fail "missing share/graspx/$m"
done
if grep -rl -e "$here" -e "$build_dir" -e "$work/staged" "$cmake_dir"; then
  fail "the package files above name the source, build or staging directory"
fi

step "the installed graspx uses the installed models"
unset GRASPX_DATA_DIR
models="$prefix/share/graspx/objects/models"
sed 's/"name": "rice_box"/"name": "ci_probe_box"/' "$models/rice_box.json" >"$models/ci_probe_box.json"
"$prefix/bin/graspx" objects --json >"$work/objects.json"
grep -q '"ci_probe_box"' "$work/objects.json" ||
  fail "graspx objects does not list a model added to the installed prefix: $(cat "$work/objects.json")"
mkdir -p "$work/override/objects/models"
cp "$models/orange.json" "$work/override/objects/models/"
GRASPX_DATA_DIR="$work/override" "$prefix/bin/graspx" objects --json >"$work/override.json"
if grep -q '"rice_box"' "$work/override.json" || ! grep -q '"orange"' "$work/override.json"; then
  fail "GRASPX_DATA_DIR does not override the installed models: $(cat "$work/override.json")"
fi

step "build examples/consumer against the prefix"
cmake -S "$here/examples/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >"$work/consumer-configure.log" ||
  fail "consumer configure: $(cat "$work/consumer-configure.log")"
cmake --build "$work/consumer" >"$work/consumer-build.log" 2>&1 ||
  fail "consumer build: $(cat "$work/consumer-build.log")"
grep -q "$prefix/include" "$work/consumer/CMakeFiles/graspx_consumer.dir/flags.make" ||
  fail "the consumer does not compile against $prefix/include"
if grep -q -e "$here" "$work/consumer/CMakeFiles/graspx_consumer.dir/flags.make"; then
  fail "the consumer compiles against the source tree"
fi

step "run the consumer and compare with the installed graspx"
consumer="$work/consumer/graspx_consumer"
"$consumer" >"$work/consumer.txt" || fail "consumer exited $?: $(cat "$work/consumer.txt")"
cat "$work/consumer.txt"
status="$(sed -n 's/^status //p' "$work/consumer.txt")"
[ "$status" = "force_closure" ] || fail "consumer: status '$status', expected force_closure"
"$prefix/bin/graspx" simulate --object rice_box --hand barrett --grasp wrap \
  --approach 1.5707963267948966,1.5707963267948966,0 --json >"$work/simulate.json"
grep -q "\"status\": \"$status\"" "$work/simulate.json" ||
  fail "the installed graspx disagrees with the consumer: $(grep '"status"' "$work/simulate.json")"
"$consumer" ci_probe_box | grep -q "^status force_closure" ||
  fail "the consumer does not load a model added to the installed prefix"
set +e
"$consumer" no_such_object >/dev/null 2>"$work/bad.txt"
code=$?
set -e
[ "$code" -eq 2 ] && grep -q "no_such_object" "$work/bad.txt" ||
  fail "consumer with an unknown object: exit $code, '$(cat "$work/bad.txt")'"

step "the installed Python module (docs/python.md)"
module="$(find "$prefix" -name 'graspx.cpython-*.so' | head -n 1)"
[ -n "$module" ] || fail "no Python module graspx.cpython-*.so under the prefix (pybind11?)"
(cd "$work" && env -u GRASPX_DATA_DIR PYTHONPATH="$(dirname "$module")" \
  GRASPX_EXE="$prefix/bin/graspx" /usr/bin/python3 "$here/python/tests/check_installed.py" \
  ci_probe_box) || fail "the installed Python module (above)"

step "OK"
