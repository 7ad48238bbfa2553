#!/usr/bin/env bash
# oct-pack: .oct -> .octr -> .oct round trips give identical bytes (byte for byte
# once the mip values are in), at several tile depths, raw and compressed, through
# pipes and for any --threads; the --json report; bad flags (exit 2), a missing file
# (exit 3), and a corrupt, truncated or wrong-kind input (exit 1, one line, no output left).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
pack() { "$bin/oct-pack" "$@"; }

"$bin/oct-procedural" --depth 5 -o "$tmp/a.oct"

# Packing computes the mip values; unpacking writes them back: from then on both
# directions are the identity on bytes.
pack "$tmp/a.oct" -o "$tmp/a.octr" || fail "pack"
pack --unpack "$tmp/a.octr" -o "$tmp/b.oct" || fail "unpack"
"$bin/oct-info" --check "$tmp/b.oct" | grep -q '^mip_values: [1-9]' || fail "unpacked file has no mip values"
cmp -s "$tmp/a.oct" "$tmp/b.oct" && fail "the input had no mip values, the output should"
for depth in 1 3 5; do
  for z in "" --compress; do
    pack "$tmp/b.oct" -o "$tmp/b.octr" --tile-depth "$depth" $z || fail "pack --tile-depth $depth $z"
    pack --unpack "$tmp/b.octr" -o "$tmp/c.oct" || fail "unpack --tile-depth $depth $z"
    cmp -s "$tmp/b.oct" "$tmp/c.oct" || fail "round trip at tile depth $depth $z changed the bytes"
    pack "$tmp/a.oct" -o "$tmp/a2.octr" --tile-depth "$depth" $z || fail "pack a.oct"
    cmp -s "$tmp/a2.octr" "$tmp/b.octr" || fail "packing with and without mip values differs ($depth $z)"
  done
done
pack "$tmp/b.oct" -o "$tmp/b.octr"
cmp -s "$tmp/b.octr" "$tmp/a.octr" || fail "automatic tile depth: .octr of the unpacked file differs"

# --unpack --compress writes a compressed .oct holding the same tree.
pack --unpack "$tmp/a.octr" -o "$tmp/z.oct" --compress || fail "unpack --compress"
"$bin/oct-info" "$tmp/z.oct" | grep -q '^encoding: zstd$' || fail "unpack --compress is not compressed"
pack "$tmp/z.oct" -o "$tmp/z.octr" && cmp -s "$tmp/z.octr" "$tmp/a.octr" || fail "compressed .oct packs differently"

# Pipes, both ways, and the same bytes for any --threads.
cat "$tmp/a.oct" | pack - -o - | pack --unpack - -o - >"$tmp/p.oct" || fail "pipe"
cmp -s "$tmp/p.oct" "$tmp/b.oct" || fail "pipe output differs"
pack "$tmp/a.oct" -o "$tmp/t1.octr" --threads 1 --compress
pack "$tmp/a.oct" -o - --threads 2 --compress >"$tmp/t2.octr"
cmp -s "$tmp/t1.octr" "$tmp/t2.octr" || fail "--threads 1 and 2 (or file and stdout) differ"

# --json: on stdout when the output is a file, on stderr when it is stdout.
pack "$tmp/a.oct" -o "$tmp/j.octr" --json >"$tmp/j.json" || fail "--json"
python3 - "$tmp/j.json" "$(stat -c %s "$tmp/j.octr")" <<'PY' || fail "--json report: $(cat "$tmp/j.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["format"] == "octr" and r["bytes"] == int(sys.argv[2]), r
assert r["tile_depth_from"] == "auto" and 1 <= r["tile_depth"] <= 5, r
assert r["mip_values_computed"] == r["nodes"] > 0 and r["tiles"] >= 1, r
assert abs(r["bytes_per_leaf"] - r["bytes"] / r["leaves"]) < 1e-9, r
PY
pack "$tmp/a.oct" -o - --json 2>"$tmp/j2.json" >/dev/null
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["output"] == "<stdout>"' "$tmp/j2.json" ||
  fail "--json with -o - not on stderr"

# Usage errors: exit 2, one line naming the problem, no output file.
usage() {
  local rc=0
  pack "$@" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" = 2 ] || fail "oct-pack $*: exit $rc, wanted 2: $(cat "$tmp/err")"
  [ ! -e "$tmp/u.octr" ] || fail "oct-pack $*: left an output file"
  grep -q '^oct-pack: error: ' "$tmp/err" || fail "oct-pack $*: no error line"
}
usage "$tmp/a.oct" -o "$tmp/u.octr" --tile-depth 0
usage "$tmp/a.oct" -o "$tmp/u.octr" --tile-depth 21
usage "$tmp/a.oct" -o "$tmp/u.octr" --tile-depth 6
grep -q 'maximum depth 5' "$tmp/err" || fail "--tile-depth over the depth: $(cat "$tmp/err")"
usage --unpack "$tmp/a.octr" -o "$tmp/u.octr" --tile-depth 2
usage "$tmp/a.oct" -o "$tmp/u.octr" --bogus
usage "$tmp/a.oct"

# Invalid inputs: exit 1, one line naming the file, no output left, an existing output untouched.
invalid() {
  local want=$1; shift
  local rc=0
  echo keep >"$tmp/out.x"
  pack "$@" -o "$tmp/out.x" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" = "$want" ] || fail "oct-pack $*: exit $rc, wanted $want: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "oct-pack $*: wanted one line, got: $(cat "$tmp/err")"
  [ "$(cat "$tmp/out.x")" = keep ] || fail "oct-pack $*: touched its output"
  [ "$(ls -A "$tmp" | grep -c '^\.out\.x\.tmp')" = 0 ] || fail "oct-pack $*: left a temporary file"
}
invalid 1 "$tmp/a.octr"
grep -q 'render file' "$tmp/err" || fail "a .octr to pack not named as such: $(cat "$tmp/err")"
invalid 1 --unpack "$tmp/a.oct"
grep -q 'editing file' "$tmp/err" || fail "a .oct to unpack not named as such: $(cat "$tmp/err")"
size=$(stat -c %s "$tmp/a.octr")
head -c $((size - 1)) "$tmp/a.octr" >"$tmp/cut.octr"
invalid 1 --unpack "$tmp/cut.octr"
grep -q 'cut.octr: truncated' "$tmp/err" || fail "truncation: $(cat "$tmp/err")"
cp "$tmp/a.octr" "$tmp/flip.octr"
printf '\x55' | dd of="$tmp/flip.octr" bs=1 seek=$((size - 40)) conv=notrunc status=none
invalid 1 --unpack "$tmp/flip.octr"
grep -q 'flip.octr: tile [0-9]*: checksum mismatch' "$tmp/err" || fail "corrupt tile: $(cat "$tmp/err")"
invalid 1 --unpack - <"$tmp/flip.octr"
grep -q '<stdin>: tile' "$tmp/err" || fail "corrupt tile on stdin: $(cat "$tmp/err")"
invalid 3 "$tmp/missing.oct"
grep -q 'missing.oct' "$tmp/err" || fail "missing file not named"
invalid 3 --unpack "$tmp/missing.octr"
echo "oct_pack: ok"
