#!/usr/bin/env bash
# Every "SPEC §N" step comment in formats/ and cli/ sources (.cpp, .h) names a section
# its format's SPEC.md has: a heading "## N." or "### N.M" in formats/oct/SPEC.md or
# formats/octr/SPEC.md. Which SPEC a reference names:
#  - explicitly, as "oct SPEC §N", "octr SPEC §N", "formats/oct/SPEC.md §N" or
#    "formats/octr/SPEC.md §N";
#  - otherwise ("SPEC §N", "SPEC.md §N") by the file: under formats/oct/ or named
#    oct_*, the .oct SPEC; under formats/octr/ or named octr_*, the .octr SPEC. A bare
#    reference in any other file names no SPEC and fails.
# Lists and ranges after a reference count every number: "SPEC §3.1-§3.3", "SPEC §7, §9".
# Fails naming file:line for each reference that does not resolve.
# Run from the project root; $1 (the tools' folder, as for every CLI test) is unused.
set -euo pipefail
fail() { echo "FAIL: $*" >&2; exit 1; }

[ -f CMakeLists.txt ] || fail "run from the project root (no CMakeLists.txt in $(pwd))"

# The sections a SPEC has: "## N." gives N, "### N.M" gives N.M.
heads() {
    { sed -n 's/^## \([0-9][0-9]*\)\.\( .*\)\{0,1\}$/\1/p' "$1"
      sed -n 's/^### \([0-9][0-9]*\.[0-9][0-9]*\)\( .*\)\{0,1\}$/\1/p' "$1"; } | tr '\n' ' '
}
oct_heads=" $(heads formats/oct/SPEC.md) "
octr_heads=" $(heads formats/octr/SPEC.md) "
[[ $oct_heads == *" 3 "* && $octr_heads == *" 9.1 "* ]] || fail "the SPECs' headings were not found"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Every reference as "FILE:LINE:FORMAT:N[.M]", FORMAT oct, octr or "?" (the file names none).
find formats cli -type f \( -name '*.cpp' -o -name '*.h' \) -print0 | sort -z |
xargs -0 awk '
    function fileFormat(file,   base) {
        base = file; sub(/.*\//, "", base)
        if (file ~ /^formats\/octr\// || base ~ /^octr_/) return "octr"
        if (file ~ /^formats\/oct\// || base ~ /^oct_/) return "oct"
        return "?"
    }
    {
        s = $0
        while (match(s, /((formats\/)?octr?\/SPEC\.md|octr? SPEC|SPEC(\.md)?) §[0-9]+(\.[0-9]+)?/)) {
            m = substr(s, RSTART, RLENGTH)
            rest = substr(s, RSTART + RLENGTH)
            fmt = fileFormat(FILENAME)
            if (m ~ /^(formats\/)?octr\/SPEC|^octr SPEC/) fmt = "octr"
            else if (m ~ /^(formats\/)?oct\/SPEC|^oct SPEC/) fmt = "oct"
            num = m; sub(/^.*§/, "", num)
            print FILENAME ":" FNR ":" fmt ":" num
            # A list or range after it: ", §12", " and §5", "-§3.3".
            while (match(rest, /^(, *|,? and |\/|–|-)§[0-9]+(\.[0-9]+)?/)) {
                m = substr(rest, RSTART, RLENGTH)
                num = m; sub(/^.*§/, "", num)
                print FILENAME ":" FNR ":" fmt ":" num
                rest = substr(rest, RSTART + RLENGTH)
            }
            s = rest
        }
    }
' >"$tmp/refs"
[ -s "$tmp/refs" ] || fail "found no SPEC references at all: the scan is broken"
grep -q '^formats/oct/oct_reader.cpp:' "$tmp/refs" || fail "no SPEC step comments in formats/oct/oct_reader.cpp"
grep -q '^formats/octr/octr_directory.cpp:' "$tmp/refs" || fail "no SPEC step comments in formats/octr/octr_directory.cpp"

bad=0
while IFS= read -r ref; do
    num=${ref##*:}
    rest=${ref%:*}
    fmt=${rest##*:}
    where=${rest%:*}
    case $fmt in
        oct) have=$oct_heads ;;
        octr) have=$octr_heads ;;
        *)
            echo "FAIL: $where: SPEC §$num: which SPEC? write 'oct SPEC §$num' or 'octr SPEC §$num'" >&2
            bad=$((bad + 1))
            continue
            ;;
    esac
    if [[ $have != *" $num "* ]]; then
        if [[ $num == *.* ]]; then want="### $num"; else want="## $num."; fi
        echo "FAIL: $where: SPEC §$num: formats/$fmt/SPEC.md has no heading '$want'" >&2
        bad=$((bad + 1))
    fi
done <"$tmp/refs"
[ "$bad" -eq 0 ] || fail "$bad SPEC reference(s) to sections the SPECs do not have"
echo "spec_refs: $(wc -l <"$tmp/refs") references resolve"
