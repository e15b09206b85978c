#!/usr/bin/env bash
# CI stage: build the libFuzzer targets (clang, ASan + UBSan, build-fuzz/),
# replay every regression case and seed of tests/fuzz/ and the hostile corpus,
# then fuzz each target for a short bounded time (GRASPX_FUZZ_SECONDS, default
# 20 s per target). Any crash, hang, leak or out-of-memory fails the stage;
# the input is left in build-fuzz/findings/<target>/ (see scripts/fuzz.sh).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${GRASPX_FUZZ_SECONDS:-20}"
targets=($(bash "$here/scripts/fuzz.sh" -l))
bash "$here/scripts/fuzz.sh" -r "${targets[@]}"
bash "$here/scripts/fuzz.sh" -t "$seconds" "${targets[@]}"
