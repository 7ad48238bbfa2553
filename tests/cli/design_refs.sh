#!/usr/bin/env bash
# Every "DESIGN.md §N" or "DESIGN.md §N.M" reference in the tree (sources, headers,
# scripts, CMake, markdown; build folders and docs/DESIGN.md itself excluded) names a
# section docs/DESIGN.md has: a heading "## N." or "### N.M". Lists such as
# "DESIGN.md §N, §M" count every number, and a reference broken across two lines
# ("(DESIGN.md" at the end of one, "§N)" at the start of the next) counts too.
# Fails naming file:line for each reference that does not resolve.
# Run from the project root; $1 (the tools' folder, as for every CLI test) is unused.
set -euo pipefail
fail() { echo "FAIL: $*" >&2; exit 1; }

doc=docs/DESIGN.md
[ -f "$doc" ] || fail "$doc is missing"
[ -f CMakeLists.txt ] || fail "run from the project root (no CMakeLists.txt in $(pwd))"

# The sections the document has: "## N." gives N, "### N.M" gives N.M.
heads=$( { sed -n 's/^## \([0-9][0-9]*\)\.\( .*\)\{0,1\}$/\1/p' "$doc"
           sed -n 's/^### \([0-9][0-9]*\.[0-9][0-9]*\)\( .*\)\{0,1\}$/\1/p' "$doc"; } | tr '\n' ' ')
[ -n "$heads" ] || fail "$doc has no numbered section headings"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The files to scan.
find . \( -name .git -o -name 'build' -o -name 'build-*' -o -name 'build_*' -o -name '_build' \
          -o -name node_modules \) -prune -o -type f \
       \( -name '*.cpp' -o -name '*.cc' -o -name '*.h' -o -name '*.hpp' -o -name '*.in' \
          -o -name '*.sh' -o -name '*.cmake' -o -name 'CMakeLists.txt' -o -name '*.md' \
          -o -name '*.txt' -o -name 'Makefile' -o -name '*.py' -o -name '*.yml' -o -name '*.yaml' \) \
       ! -path "./$doc" -print0 | sort -z >"$tmp/files"
[ -s "$tmp/files" ] || fail "no files to scan"

# Every reference as "FILE:LINE:N[.M]" (LINE: where "DESIGN.md" is written).
xargs -0 awk '
    function scan(s, file, line,   m, rest, num) {
        while (match(s, /DESIGN\.md §[0-9]+(\.[0-9]+)?/)) {
            m = substr(s, RSTART, RLENGTH)
            rest = substr(s, RSTART + RLENGTH)
            num = m; sub(/^DESIGN\.md §/, "", num)
            print file ":" line ":" num
            # A list after it: ", §12", " and §5", "/§3", "–§4".
            while (match(rest, /^(, *|,? and |\/|–|-)§[0-9]+(\.[0-9]+)?/)) {
                m = substr(rest, RSTART, RLENGTH)
                num = m; sub(/^.*§/, "", num)
                print file ":" line ":" num
                rest = substr(rest, RSTART + RLENGTH)
            }
            s = rest
        }
    }
    FNR == 1 { carry = 0 }
    {
        if (carry) {
            t = $0
            sub(/^[ \t\/#*>;|-]*/, "", t)
            scan("DESIGN.md " t, FILENAME, carryLine)
        }
        scan($0, FILENAME, FNR)
        carry = ($0 ~ /DESIGN\.md[ \t]*$/)
        carryLine = FNR
    }
' <"$tmp/files" | sed 's|^\./||' | sort -u >"$tmp/refs"
[ -s "$tmp/refs" ] || fail "found no DESIGN.md references at all: the scan is broken"

bad=0
while IFS= read -r ref; do
    num=${ref##*:}
    where=${ref%:*}
    case " $heads " in
        *" $num "*) ;;
        *)
            if [[ $num == *.* ]]; then want="### $num"; else want="## $num."; fi
            echo "FAIL: $where: DESIGN.md §$num: $doc has no heading '$want'" >&2
            bad=$((bad + 1))
            ;;
    esac
done <"$tmp/refs"
[ "$bad" -eq 0 ] || fail "$bad reference(s) to sections $doc does not have"
echo "design_refs: $(wc -l <"$tmp/refs") references in $(tr -cd '\0' <"$tmp/files" | wc -c) files resolve"
