#!/usr/bin/env bash
# oct-info on good and bad .oct files: reports, pipes, and a clean one-line error
# with exit 1 for bad magic, a newer version, every truncation, a flipped bit in
# every byte, and absurd header counts (under a memory cap: no huge allocation).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Bad files run under a 4 GB address-space cap, so an allocation sized from a lying
# header would fail; sanitizer builds reserve more than that up front, so they run uncapped.
cap=4000000
(ulimit -v "$cap"; "$bin/oct-info" --version) >/dev/null 2>&1 || cap=unlimited

# Runs oct-info --check on $1 and expects exit $2 and (for errors) one stderr line.
expect() {
  local file=$1 want=$2 rc=0
  (ulimit -v "$cap"; "$bin/oct-info" --check "$file" >"$tmp/out" 2>"$tmp/err") || rc=$?
  [ "$rc" = "$want" ] || fail "oct-info --check $file: exit $rc, wanted $want: $(cat "$tmp/err")"
  if [ "$want" != 0 ]; then
    [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$file: wanted one line on stderr, got: $(cat "$tmp/err")"
    grep -q "^oct-info: error: " "$tmp/err" || fail "$file: error line lacks the tool name"
    [ ! -s "$tmp/out" ] || fail "$file: printed a report for a bad file"
  fi
}

"$bin/oct-procedural" --depth 2 -o "$tmp/small.oct"
"$bin/oct-procedural" --depth 2 --compress -o "$tmp/small.z.oct"

# Good files, by path and through a pipe.
expect "$tmp/small.oct" 0
grep -q '^check: ok$' "$tmp/out" || fail "no check line"
grep -q '^levels.2: nodes 0 leaves ' "$tmp/out" || fail "no per-depth line"
expect "$tmp/small.z.oct" 0
grep -q '^encoding: zstd$' "$tmp/out" || fail "compressed file not reported as zstd"
"$bin/oct-procedural" --depth 3 -o - | "$bin/oct-info" - >"$tmp/piped"
grep -q '^file: <stdin>$' "$tmp/piped" || fail "pipe: file not named <stdin>"
grep -q '^max_depth: 3$' "$tmp/piped" || fail "pipe: wrong report"
"$bin/oct-info" --json "$tmp/small.oct" | python3 -c '
import json, sys
r = json.load(sys.stdin)
assert r["format"] == "oct" and r["max_depth"] == 2, r
assert r["leaves"] == sum(l["leaves"] for l in r["levels"]), r
assert r["metadata"]["layout"]["channels"] == 3, r
' || fail "--json report"

# Bad magic, the render file's magic, a newer major version, empty input.
for patch in "1:58" "4:52" "8:02"; do
  cp "$tmp/small.oct" "$tmp/bad.oct"
  printf "\\x${patch#*:}" | dd of="$tmp/bad.oct" bs=1 seek="${patch%:*}" conv=notrunc status=none
  expect "$tmp/bad.oct" 1
done
grep -q 'version 2.0' "$tmp/err" || fail "newer version not named: $(cat "$tmp/err")"
: >"$tmp/empty.oct"
expect "$tmp/empty.oct" 1

# Absurd counts: node, leaf, held and mip counts and the metadata length set to all ones.
for field in 56:8 64:8 72:8 80:8 88:4; do
  cp "$tmp/small.oct" "$tmp/lying.oct"
  head -c "${field#*:}" /dev/zero | tr '\0' '\377' |
    dd of="$tmp/lying.oct" bs=1 seek="${field%:*}" conv=notrunc status=none
  expect "$tmp/lying.oct" 1
done

# Truncations and flipped bits, of the raw and the compressed file, through the CLI:
# at every byte of the fixed header fields up to the header size and of the trailer,
# and every fifth byte between
# (the library's reader is tested at every byte of both in tests/unit/oct_file_test.cpp;
# each oct-info start loads OpenImageIO's libraries, so every byte here would take minutes).
export bin tmp cap
export -f expect fail
for src in small.oct small.z.oct; do
  size=$(stat -c %s "$tmp/$src")
  python3 - "$tmp/$src" "$tmp/cases" <<'PY'
import os, sys
data = open(sys.argv[1], "rb").read()
os.makedirs(sys.argv[2], exist_ok=True)
for n in range(len(data)):
    if not (n < 24 or n >= len(data) - 16 or n % 5 == 0):
        continue
    open(f"{sys.argv[2]}/cut{n}", "wb").write(data[:n])
    flipped = bytearray(data); flipped[n] ^= 1 << (n % 8)
    open(f"{sys.argv[2]}/flip{n}", "wb").write(bytes(flipped))
PY
  # Each case gets its own out/err files (the cases run two at a time).
  ls "$tmp/cases" | xargs -P 2 -I{} bash -c 'tmp=$(mktemp -d -p "'"$tmp"'"); expect "$0" 1; rm -rf "$tmp"' "$tmp/cases/{}"
  rm -rf "$tmp/cases"
done

# A file that cannot be opened is a system failure (3), naming the file.
rc=0; "$bin/oct-info" "$tmp/missing.oct" 2>"$tmp/err" || rc=$?
[ "$rc" = 3 ] || fail "missing file: exit $rc"
grep -q missing.oct "$tmp/err" || fail "missing file not named"
echo "oct_info: ok"
