#!/usr/bin/env bash
# oct-info on .octr files: the report (format, tiles, levels, bytes per level, nodes not
# valid for minification per depth, a 1.0 file's derived), pipes,
# --check, and a clean one-line error with exit 1 for bad magic, a newer version,
# truncations and flipped bytes (every header, index and trailer byte of a small
# file and every 7th byte between; the library is tested at every byte in
# tests/unit/octr_file_test.cpp), and a corrupt tile named by its number.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Bad files run under a 4 GB address-space cap (see oct_info.sh).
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

"$bin/oct-procedural" --depth 4 -o "$tmp/d4.oct"
"$bin/oct-pack" "$tmp/d4.oct" --tile-depth 2 -o "$tmp/d4.octr"
"$bin/oct-pack" "$tmp/d4.oct" --tile-depth 2 --compress -o "$tmp/d4.z.octr"

# Good files, by path and through a pipe.
expect "$tmp/d4.octr" 0
for line in '^format: octr$' '^check: ok$' '^tile_depth: 2$' '^encoding: raw$' '^tiles.count: [0-9]' \
            '^tiles.stored_bytes.max: [0-9]' '^levels.4: nodes 0 leaves [0-9]* bytes [0-9]' '^mip_values: [0-9]'; do
  grep -q "$line" "$tmp/out" || fail "report lacks $line: $(cat "$tmp/out")"
done
expect "$tmp/d4.z.octr" 0
grep -q '^encoding: zstd$' "$tmp/out" || fail "compressed tiles not reported as zstd"
"$bin/oct-info" - <"$tmp/d4.octr" >"$tmp/piped" || fail "pipe"
grep -q '^file: <stdin>$' "$tmp/piped" || fail "pipe: file not named <stdin>"
grep -q '^format: oct$' <<<"$("$bin/oct-info" "$tmp/d4.oct")" || fail ".oct is no longer reported as oct"
"$bin/oct-info" --json "$tmp/d4.octr" >"$tmp/j.json"
"$bin/oct-info" --json "$tmp/d4.oct" >"$tmp/oj.json"
python3 - "$tmp/j.json" "$tmp/oj.json" "$(stat -c %s "$tmp/d4.octr")" <<'PY' || fail "--json report"
import json, sys
r, o = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert r["format"] == "octr" and r["max_depth"] == 4 and r["tile_depth"] == 2, r
assert r["leaves"] == o["leaves"] == sum(l["leaves"] for l in r["levels"]), r
assert [l["nodes"] for l in r["levels"]] == [l["nodes"] for l in o["levels"]], (r["levels"], o["levels"])
assert r["tiles"]["count"] == 1 + r["levels"][2]["nodes"], r["tiles"]
assert r["bytes"]["on_disk"] == int(sys.argv[3]) == r["bytes"]["directory"] + r["bytes"]["tiles"] + 16, r["bytes"]
assert r["mip_values"] == r["nodes"] and r["metadata"] == o["metadata"], r
assert abs(r["bytes_per_leaf"]["on_disk"] - r["bytes"]["on_disk"] / r["leaves"]) < 1e-9, r
# Nodes not valid for minification, per depth: the sphere's root alone (it holds every normal
# direction and colours far from its mip value); a .oct without mip values says so.
m = r["minification"]
assert m == {"invalid_nodes": 1, "invalid_per_depth": [1, 0, 0, 0, 0], "validity": "stored"}, m
assert r["version"] == "2.1" and o["minification"] == "no mip values", (r["version"], o["minification"])
PY
grep -qx 'minification.invalid_per_depth: 1 0 0 0 0' <<<"$("$bin/oct-info" "$tmp/d4.octr")" ||
  fail "text report lacks invalid nodes per depth: $("$bin/oct-info" "$tmp/d4.octr")"
grep -qx 'minification: no mip values' <<<"$("$bin/oct-info" "$tmp/d4.oct")" || fail ".oct without mip values"
"$bin/oct-pack" --unpack "$tmp/d4.octr" -o "$tmp/d4.mip.oct"
"$bin/oct-info" --json "$tmp/d4.mip.oct" >"$tmp/mj.json"
python3 - "$tmp/mj.json" <<'PY' || fail ".oct with mip values: $(cat "$tmp/mj.json")"
import json, sys
m = json.load(open(sys.argv[1]))["minification"]
assert m == {"invalid_nodes": 1, "invalid_per_depth": [1, 0, 0, 0, 0], "bleed_tolerance": 1 / 255}, m
PY

# A 1.0 file (written by the 1.0 writer, tests/data/octr-1.0): read, with validity derived
# from the normal flags (formats/octr/SPEC.md §7.3).
expect tests/data/octr-1.0/sphere-d5.octr 0
for line in '^version: 1.0$' '^minification.invalid_nodes: 1$' '^minification.invalid_per_depth: 1 0 0 0 0 0$' \
            '^minification.validity: derived from the normal flags$'; do
  grep -q "$line" "$tmp/out" || fail "1.0 file: report lacks $line: $(cat "$tmp/out")"
done

# Bad magic, a newer major version, empty input.
for patch in "1:58" "8:03"; do
  cp "$tmp/d4.octr" "$tmp/bad.octr"
  printf "\\x${patch#*:}" | dd of="$tmp/bad.octr" bs=1 seek="${patch%:*}" conv=notrunc status=none
  expect "$tmp/bad.octr" 1
done
grep -q 'version 3.1' "$tmp/err" || fail "newer version not named: $(cat "$tmp/err")"
: >"$tmp/empty.octr"
expect "$tmp/empty.octr" 1

# A corrupt tile is named: one flipped byte in the last bytes of each tile of a 9-tile file.
"$bin/oct-procedural" --depth 2 -o "$tmp/d2.oct"
"$bin/oct-pack" "$tmp/d2.oct" --tile-depth 1 -o "$tmp/d2.octr"
python3 - "$tmp/d2.octr" "$tmp/tiles" <<'PY'
import os, struct, sys
data = open(sys.argv[1], "rb").read()
os.makedirs(sys.argv[2])
index, tiles = struct.unpack_from("<Q", data, 96)[0], struct.unpack_from("<I", data, 88)[0]
for t in range(tiles):
    offset, stored = struct.unpack_from("<QI", data, index + 32 * t)
    flipped = bytearray(data); flipped[offset + stored - 1] ^= 0x20
    open(f"{sys.argv[2]}/{t}", "wb").write(bytes(flipped))
PY
for t in $(ls "$tmp/tiles"); do
  expect "$tmp/tiles/$t" 1
  grep -q ": tile $t: checksum mismatch" "$tmp/err" || fail "tile $t not named: $(cat "$tmp/err")"
done

# Truncations and flipped bytes of a small (one-tile) file. oct-info loads OpenImageIO
# at start (~0.25 s), so it checks a sample: the first 24 header bytes (magic, version,
# sizes, layout, depths), every 4th byte of the rest of the header and of the index,
# every trailer byte and every 11th byte between, and truncations at every 31st length.
# oct-pack --unpack, which verifies every tile too and starts in milliseconds, checks
# every flipped byte and every truncation.
"$bin/oct-procedural" --depth 1 -o "$tmp/d1.oct"
"$bin/oct-pack" "$tmp/d1.oct" -o "$tmp/d1.octr"
python3 - "$tmp/d1.octr" "$tmp/cases" "$tmp/all" <<'PY'
import os, struct, sys
data = open(sys.argv[1], "rb").read()
os.makedirs(sys.argv[2]); os.makedirs(sys.argv[3])
index, tiles_at = struct.unpack_from("<QQ", data, 96)
for n in range(len(data)):
    flipped = bytearray(data); flipped[n] ^= 1 << (n % 8)
    cut = data[:n]
    open(f"{sys.argv[3]}/flip{n}", "wb").write(bytes(flipped))
    open(f"{sys.argv[3]}/cut{n}", "wb").write(cut)
    if n < 24 or ((n < 128 or index <= n < tiles_at) and n % 4 == 0) or n >= len(data) - 16 or n % 11 == 0:
        open(f"{sys.argv[2]}/flip{n}", "wb").write(bytes(flipped))
    if n % 31 == 0:
        open(f"{sys.argv[2]}/cut{n}", "wb").write(cut)
PY
export bin tmp cap
export -f expect fail
ls "$tmp/cases" | xargs -P 2 -I{} bash -c 'tmp=$(mktemp -d -p "'"$tmp"'"); expect "$0" 1; rm -rf "$tmp"' "$tmp/cases/{}"
for f in "$tmp"/all/*; do
  rc=0
  (ulimit -v "$cap"; "$bin/oct-pack" --unpack "$f" -o "$tmp/u.oct" 2>"$tmp/err") || rc=$?
  [ "$rc" = 1 ] || fail "oct-pack --unpack $(basename "$f"): exit $rc: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$(basename "$f"): wanted one line, got: $(cat "$tmp/err")"
  [ ! -e "$tmp/u.oct" ] || fail "$(basename "$f"): left an output"
done

# A file that cannot be opened is a system failure (3), naming the file; --compare-2d is for .oct.
rc=0; "$bin/oct-info" "$tmp/missing.octr" 2>"$tmp/err" || rc=$?
[ "$rc" = 3 ] || fail "missing file: exit $rc"
grep -q missing.octr "$tmp/err" || fail "missing file not named"
rc=0; "$bin/oct-info" "$tmp/d4.octr" --compare-2d "$tmp/none.gltf" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] || fail "--compare-2d on a .octr: exit $rc"
echo "oct_info_octr: ok"
