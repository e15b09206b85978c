#!/usr/bin/env bash
# CI stage: every C++ file under version control is formatted by the
# repository's .clang-format (clang-format 14, Debian's `clang-format`,
# installed by scripts/setup.sh). Fails listing the files that are not;
# `clang-format -i FILE` formats one.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$here"
command -v clang-format >/dev/null || bash scripts/setup.sh >/dev/null
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp' '*.cc')
mapfile -t unformatted < <(clang-format --dry-run "${files[@]}" 2>&1 |
  sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: warning: .*-Wclang-format-violations.*/\1/p' | sort -u)
if [ "${#unformatted[@]}" -gt 0 ]; then
  echo "graspx format: ${#unformatted[@]} file(s) not clang-formatted:" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "graspx format: ${#files[@]} files formatted"
