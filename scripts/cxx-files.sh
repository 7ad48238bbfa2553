#!/usr/bin/env bash
# The project's own C++ files, one path per line relative to the project root, sorted:
# every *.cpp and *.h under lib/, formats/, cli/, tests/ and bench/. The one list that
# scripts/format.sh (make format, make lint, ctest's cli.format_lint) formats or checks.
#
# In a git checkout: the tracked files and the untracked ones git does not ignore (so
# build folders never appear, and a new file is checked before it is added). Without
# git (an unpacked source archive): the same folders searched, build* folders skipped.
#
# Not listed: lib/include/octex/version.h.in, a CMake template. clang-format would split
# its @PROJECT_VERSION_MAJOR@ placeholders ("@PROJECT_VERSION_MAJOR @"), and CMake would
# then leave them unreplaced.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

dirs=(lib formats cli tests bench)

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  specs=()
  for d in "${dirs[@]}"; do specs+=("$d/*.cpp" "$d/*.h"); done
  git ls-files --cached --others --exclude-standard -- "${specs[@]}"
else
  find "${dirs[@]}" \( -name 'build' -o -name 'build-*' -o -name 'build_*' \) -prune -o \
       -type f \( -name '*.cpp' -o -name '*.h' \) -print
fi | while IFS= read -r f; do
  # A tracked file deleted in the work tree is listed by git but cannot be formatted.
  if [ -f "$f" ]; then printf '%s\n' "$f"; fi
done | LC_ALL=C sort -u
