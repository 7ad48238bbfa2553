#!/usr/bin/env bash
# clang-format over the project's C++ files (the list is scripts/cxx-files.sh), with the
# style in .clang-format:
#   scripts/format.sh           rewrite every file in place                  (make format)
#   scripts/format.sh --check   change nothing; name each file that differs  (make lint,
#                               ctest's cli.format_lint)
# The binary: $CLANG_FORMAT if set, else clang-format-14, else clang-format (make deps
# installs Debian's). It must be major version 14, the version .clang-format was tuned with:
# other versions lay out the same code differently, so the check would fail on a formatted
# tree, and formatting would churn it.
# Exit: 0 done / every file matches; 1 (--check) some files differ, or clang-format failed
# on one; 2 usage; 3 no usable clang-format (absent, or another major version): nothing done.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

readonly tuned_major=14

mode=format
case "${1:-}" in
  "") ;;
  --check) mode=check ;;
  -h|--help) sed -n '2,13s/^# \{0,1\}//p' "$0"; exit 0 ;;
  *) echo "format.sh: error: unknown argument '$1' (usage: scripts/format.sh [--check])" >&2; exit 2 ;;
esac

[ -f .clang-format ] || { echo "format.sh: error: no .clang-format at the project root" >&2; exit 2; }

cf=${CLANG_FORMAT:-}
if [ -z "$cf" ]; then
  for candidate in "clang-format-$tuned_major" clang-format; do
    if command -v "$candidate" >/dev/null 2>&1; then cf=$candidate; break; fi
  done
fi
if [ -z "$cf" ] || ! command -v "$cf" >/dev/null 2>&1; then
  echo "format.sh: clang-format not found${cf:+ ($cf)}: install it with make deps, or set CLANG_FORMAT" >&2
  exit 3
fi
version=$("$cf" --version 2>/dev/null || true)
major=$(printf '%s\n' "$version" | sed -n 's/.*clang-format version \([0-9][0-9]*\)\..*/\1/p' | head -n 1)
if [ "$major" != "$tuned_major" ]; then
  echo "format.sh: $cf is ${version:-of an unknown version}, not clang-format $tuned_major," \
       "the version .clang-format was tuned with; set CLANG_FORMAT to a clang-format $tuned_major" >&2
  exit 3
fi

files=()
while IFS= read -r f; do files+=("$f"); done < <(bash scripts/cxx-files.sh)
[ ${#files[@]} -gt 0 ] || { echo "format.sh: error: scripts/cxx-files.sh listed no file" >&2; exit 2; }
jobs=$(nproc 2>/dev/null || echo 2)

if [ "$mode" = format ]; then
  printf '%s\n' "${files[@]}" | xargs -d '\n' -P "$jobs" -n 16 "$cf" -i --style=file
  echo "format.sh: formatted ${#files[@]} files with $cf ($version)"
  exit 0
fi

# --check: one line per file that differs, its first difference as file:line:col.
differ=$(printf '%s\n' "${files[@]}" | xargs -d '\n' -P "$jobs" -n 8 bash -c '
  cf=$1; shift
  for f; do
    if ! out=$("$cf" --dry-run -Werror --ferror-limit=1 --style=file "$f" 2>&1); then
      first=$(printf "%s\n" "$out" | head -n 1)
      case $first in
        "$f":*) printf "%s\n" "${first%%: error: *}: not formatted" ;;
        *) printf "%s: clang-format failed: %s\n" "$f" "$first" ;;
      esac
    fi
  done' _ "$cf" | LC_ALL=C sort)

if [ -n "$differ" ]; then
  n=$(printf '%s\n' "$differ" | wc -l)
  printf '%s\n' "$differ" >&2
  echo "format.sh: $n of ${#files[@]} files differ from .clang-format ($cf, version $major);" \
       "make format rewrites them, and 'clang-format FILE | diff FILE -' shows the changes" >&2
  exit 1
fi
echo "format.sh: all ${#files[@]} files match .clang-format ($cf, version $major)"
