#!/usr/bin/env bash
# CI stage: the machine's failures during builds, many rounds
# (tests/hostile/machine_test.cpp): SIGKILL at random moments of threaded and
# MPI builds (GRASPX_KILL_ROUNDS, default 30 here; for MPI, one rank or the
# whole job), after each kill a reader and PRAGMA integrity_check,
# concurrent builds into one database, a full disk and a read-only
# filesystem (tmpfs mounts; skipped with a message when not root).
# Uses the Release build of scripts/test.sh (build/, or GRASPX_BUILD_DIR).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build_dir="${GRASPX_BUILD_DIR:-$here/build}"
[ -x "$build_dir/tests/hostile_machine_test" ] || "$here/scripts/setup.sh"
start=$SECONDS
GRASPX_MACHINE_TESTS=1 GRASPX_KILL_ROUNDS="${GRASPX_KILL_ROUNDS:-30}" \
  "$build_dir/tests/hostile_machine_test" --gtest_brief=1 --gtest_filter='MachineFailures.*'
echo "machine: $((SECONDS - start)) s"
