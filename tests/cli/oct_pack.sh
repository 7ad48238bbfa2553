#!/usr/bin/env bash
# oct-pack: .oct -> .octr -> .oct round trips give identical bytes (byte for byte
# once the mip values are in), at several tile depths, raw and compressed, through
# pipes and for any --threads; the --json report; validity for minification and
# --bleed-tolerance; bad flags (exit 2), a missing file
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
grep -q '^mip_values: [1-9]' <<<"$("$bin/oct-info" --check "$tmp/b.oct")" || fail "unpacked file has no mip values"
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
grep -q '^encoding: zstd$' <<<"$("$bin/oct-info" "$tmp/z.oct")" || fail "unpack --compress is not compressed"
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

# Validity for minification (formats/octr/SPEC.md §7.3, flags bit 7). The sphere's root holds
# every normal direction and colours far from its mip value: at the default tolerance it alone
# is invalid; at 1 (the whole range) or inf none is. The metadata's "bleed_tolerance" (set by
# oct-mip) is the default, --bleed-tolerance overrides it, and unpacking restores every mip value.
valid() {  # FILE.octr INVALID_NODES: oct-info's per-depth count
  grep -qx "minification.invalid_per_depth: $2" <<<"$("$bin/oct-info" "$1")" ||
    fail "$1: wanted invalid nodes per depth '$2': $("$bin/oct-info" "$1" | grep minification)"
}
invalidNodes() {  # JSON INVALID TOLERANCE
  python3 - "$@" <<'PY' || fail "--json report of validity: $(cat "$1")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["invalid_nodes"] == int(sys.argv[2]), r
assert str(r["bleed_tolerance"]) == sys.argv[3], r
PY
}
pack "$tmp/b.oct" -o "$tmp/v.octr" --json >"$tmp/v.json"
invalidNodes "$tmp/v.json" 1 0.00392156862745098
valid "$tmp/v.octr" "1 0 0 0 0 0"
grep -qx 'minification.validity: stored' <<<"$("$bin/oct-info" "$tmp/v.octr")" || fail "validity not reported as stored"
pack "$tmp/b.oct" -o "$tmp/v1.octr" --bleed-tolerance 0.00392156862745098
cmp -s "$tmp/v.octr" "$tmp/v1.octr" || fail "--bleed-tolerance 1/255 differs from the default"
pack "$tmp/b.oct" -o "$tmp/vinf.octr" --bleed-tolerance inf --json >"$tmp/vinf.json"
invalidNodes "$tmp/vinf.json" 0 inf
valid "$tmp/vinf.octr" "0 0 0 0 0 0"
pack "$tmp/b.oct" -o "$tmp/vone.octr" --bleed-tolerance 1 --json >"$tmp/vone.json"
invalidNodes "$tmp/vone.json" 0 1.0
cmp -s "$tmp/vinf.octr" "$tmp/vone.octr" || fail "tolerance 1 and inf mark different nodes on a u8 texture"
cmp -s "$tmp/v.octr" "$tmp/vinf.octr" && fail "--bleed-tolerance inf changed no byte"
for f in v vinf; do
  pack --unpack "$tmp/$f.octr" -o "$tmp/$f.oct" || fail "unpack $f.octr"
  cmp -s "$tmp/$f.oct" "$tmp/b.oct" || fail "unpacking $f.octr lost mip values or changed bytes"
done
"$bin/oct-mip" "$tmp/b.oct" -o "$tmp/m.oct" --bleed-tolerance inf
pack "$tmp/m.oct" -o "$tmp/m.octr" --json >"$tmp/m.json"
invalidNodes "$tmp/m.json" 0 inf
valid "$tmp/m.octr" "0 0 0 0 0 0"
pack "$tmp/m.oct" -o "$tmp/m0.octr" --bleed-tolerance 0 --json >"$tmp/m0.json"
invalidNodes "$tmp/m0.json" 1 0.0
pack --unpack "$tmp/m.octr" -o "$tmp/m2.oct"
cmp -s "$tmp/m.oct" "$tmp/m2.oct" || fail "the metadata's bleed_tolerance did not round-trip"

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
for t in nan -1 -inf 1e999 INF '' abc 0x; do
  usage "$tmp/a.oct" -o "$tmp/u.octr" --bleed-tolerance "$t"
  grep -q "bleed-tolerance: must be a finite number >= 0 or 'inf', not '$t'" "$tmp/err" ||
    fail "--bleed-tolerance '$t': $(cat "$tmp/err")"
done
usage --unpack "$tmp/a.octr" -o "$tmp/u.octr" --bleed-tolerance 1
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
