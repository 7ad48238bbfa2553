#!/usr/bin/env bash
# make lint inside ctest: every C++ file of the project (scripts/cxx-files.sh) is as
# clang-format lays it out with .clang-format, checked by the same script as make lint
# (scripts/format.sh --check). Fails naming each file that differs (make format fixes
# them). Skips, passing with a message, when there is no clang-format 14 (the version
# .clang-format was tuned with; make deps installs it): another version formats the
# same code differently, so its verdict would mean nothing.
# Run from the project root; $1 (the tools' folder, as for every CLI test) is unused.
set -euo pipefail
fail() { echo "FAIL: $*" >&2; exit 1; }

[ -f CMakeLists.txt ] && [ -f scripts/format.sh ] || fail "run from the project root (in $(pwd))"

rc=0
out=$(bash scripts/format.sh --check 2>&1) || rc=$?
case $rc in
  0) printf '%s\n' "$out"; echo "format_lint: ok" ;;
  3) printf '%s\n' "$out"; echo "format_lint: SKIPPED: no usable clang-format (see above)" ;;
  *) printf '%s\n' "$out" >&2; fail "C++ files differ from .clang-format (run make format)" ;;
esac
