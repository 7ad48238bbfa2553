#!/usr/bin/env bash
# oct-mip: every interior node gets its mip value and the normal flags are ORed up
# (DESIGN.md §4). Through pipes into oct-pack; oct-info's mip_values == nodes after it;
# oct-pack of the mipped and of the un-mipped texture give the same .octr, byte for byte
# (tiles, metadata, index), and unpack to oct-mip's output; a pack -> unpack round trip
# of the mipped texture gives the same bytes; oct-mip of its output gives the same bytes;
# no point look-up changes and the metadata is carried unchanged (no history entry); the
# same bytes for --threads 1 and 2 and file or stdout; --bleed-tolerance recorded in the
# metadata and used by oct-pack; the --json report; bad input (a
# truncated .oct, a .octr, a directory, a missing file, stdin at a terminal) and outputs
# that are inputs: the documented exit code, one line, no output left.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
mip() { "$bin/oct-mip" "$@"; }
info_json() { "$bin/oct-info" --json "$1"; }

"$bin/octex-sample-asset" -q -o "$tmp/s.gltf" --size 64
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 6 -o "$tmp/s.oct"
"$bin/oct-procedural" -q --depth 5 -o "$tmp/p.oct"

# The pipe of the issue: uv2oct | oct-mip | oct-pack, and the same without oct-mip.
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 6 -o - | mip - -o - | "$bin/oct-pack" - -o "$tmp/t.octr" ||
  fail "uv2oct | oct-mip | oct-pack"
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 6 -o - | "$bin/oct-pack" - -o "$tmp/u.octr" || fail "uv2oct | oct-pack"
cmp -s "$tmp/t.octr" "$tmp/u.octr" || fail "oct-pack of the mipped and the un-mipped texture differ"
"$bin/oct-info" --check "$tmp/t.octr" >/dev/null || fail "oct-info --check of the piped .octr"

for tex in s p; do
  mip "$tmp/$tex.oct" -o "$tmp/$tex.mip.oct" --json >"$tmp/$tex.mip.json" || fail "oct-mip $tex.oct"
  # Every node has its mip value; the cells, counts and metadata are the input's.
  info_json "$tmp/$tex.oct" >"$tmp/a.json"
  info_json "$tmp/$tex.mip.oct" >"$tmp/b.json"
  python3 - "$tmp/a.json" "$tmp/b.json" <<'PY' || fail "$tex: oct-info after oct-mip"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["mip_values"] == 0 and b["mip_values"] == b["nodes"] > 0, (a["mip_values"], b["mip_values"], b["nodes"])
for k in ("nodes", "leaves", "held_values", "levels", "metadata", "layout", "root", "max_depth"):
    assert a[k] == b[k], k
PY
  "$bin/oct-info" "$tmp/$tex.mip.oct" >"$tmp/info.txt"
  n=$(sed -n 's/^nodes: //p' "$tmp/info.txt")
  grep -qx "mip_values: $n" "$tmp/info.txt" || fail "$tex: oct-info: mip_values is not nodes ($n): $(cat "$tmp/info.txt")"

  # oct-pack of the mipped and of the un-mipped texture: the same bytes (tiles included),
  # at the automatic and at a given tile depth, raw and compressed.
  for opts in "" "--tile-depth 2" "--compress" "--tile-depth 3 --compress"; do
    "$bin/oct-pack" "$tmp/$tex.oct" -o "$tmp/a.octr" $opts
    "$bin/oct-pack" "$tmp/$tex.mip.oct" -o "$tmp/b.octr" $opts
    cmp -s "$tmp/a.octr" "$tmp/b.octr" || fail "$tex: oct-pack $opts of the mipped and un-mipped texture differ"
  done
  # Unpacked, both are oct-mip's output: oct-pack and oct-mip compute the same values.
  "$bin/oct-pack" "$tmp/$tex.oct" -o "$tmp/a.octr"
  "$bin/oct-pack" --unpack "$tmp/a.octr" -o "$tmp/a.oct"
  cmp -s "$tmp/a.oct" "$tmp/$tex.mip.oct" || fail "$tex: unpack of oct-pack's output differs from oct-mip's"
  # pack -> unpack of the mipped texture gives its bytes back.
  "$bin/oct-pack" "$tmp/$tex.mip.oct" -o "$tmp/b.octr"
  "$bin/oct-pack" --unpack "$tmp/b.octr" -o "$tmp/b.oct"
  cmp -s "$tmp/b.oct" "$tmp/$tex.mip.oct" || fail "$tex: pack -> unpack of the mipped texture changed the bytes"

  # oct-mip of its own output: the same bytes, raw and compressed.
  mip "$tmp/$tex.mip.oct" -o "$tmp/again.oct"
  cmp -s "$tmp/again.oct" "$tmp/$tex.mip.oct" || fail "$tex: oct-mip of its output changed the bytes"
  mip "$tmp/$tex.oct" -o "$tmp/z1.oct" --compress
  grep -qx 'encoding: zstd' <<<"$("$bin/oct-info" "$tmp/z1.oct")" || fail "$tex: --compress is not zstd"
  mip "$tmp/z1.oct" -o "$tmp/z2.oct" --compress
  cmp -s "$tmp/z1.oct" "$tmp/z2.oct" || fail "$tex: oct-mip --compress of its output changed the bytes"
  mip "$tmp/z1.oct" -o "$tmp/raw.oct"
  cmp -s "$tmp/raw.oct" "$tmp/$tex.mip.oct" || fail "$tex: a compressed input gives another raw output"

  # The same bytes for --threads 1 and 2, to a file and to stdout, from a file and from stdin.
  mip "$tmp/$tex.oct" -o "$tmp/j1.oct" -j1 --compress
  mip - -o - -j2 --compress <"$tmp/$tex.oct" >"$tmp/j2.oct"
  cmp -s "$tmp/j1.oct" "$tmp/j2.oct" || fail "$tex: --threads 1 and 2 (or file and pipe) differ"
  cmp -s "$tmp/j1.oct" "$tmp/z1.oct" || fail "$tex: -j1 differs from the default"
done

# An adaptive texture (nodes beside merged leaves, held values): its flags are ORed up
# already, and oct-pack gives the same .octr with or without oct-mip.
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 6 --adaptive -o "$tmp/ad.oct"
mip "$tmp/ad.oct" -o "$tmp/ad.mip.oct" --json >"$tmp/ad.json"
python3 -c 'import json,sys; r = json.load(open(sys.argv[1])); assert r["normal_flags_changed"] == 0 and r["mip_values"] == r["nodes"], r' \
  "$tmp/ad.json" || fail "adaptive: $(cat "$tmp/ad.json")"
"$bin/oct-pack" "$tmp/ad.oct" -o "$tmp/a.octr"
"$bin/oct-pack" "$tmp/ad.mip.oct" -o "$tmp/b.octr"
cmp -s "$tmp/a.octr" "$tmp/b.octr" || fail "adaptive: oct-pack of the mipped and un-mipped texture differ"

# --bleed-tolerance T records T in the metadata ("bleed_tolerance", formats/oct/SPEC.md §4.4)
# and nothing else: no history entry, the same tree; a later oct-pack marks validity with it.
# --json reports the nodes not valid for minification with the tolerance in force (the
# sphere's root alone at the default, none at inf).
mip "$tmp/p.oct" -o "$tmp/pt.oct" --bleed-tolerance 0.25 --json >"$tmp/pt.json"
mip "$tmp/p.oct" -o "$tmp/pi.oct" --bleed-tolerance inf --json >"$tmp/pi.json"
mip "$tmp/pi.oct" -o "$tmp/pi2.oct" --json >"$tmp/pi2.json"
info_json "$tmp/p.mip.oct" >"$tmp/a.json"
info_json "$tmp/pt.oct" >"$tmp/b.json"
info_json "$tmp/pi.oct" >"$tmp/c.json"
python3 - "$tmp/p.mip.json" "$tmp/pt.json" "$tmp/pi.json" "$tmp/pi2.json" "$tmp/a.json" "$tmp/b.json" "$tmp/c.json" <<'PY' ||
import json, sys
default, quarter, inf, inf2, a, b, c = (json.load(open(p)) for p in sys.argv[1:])
assert default["bleed_tolerance"] == 1 / 255 and default["invalid_nodes"] == 1, default
assert quarter["bleed_tolerance"] == 0.25 and inf["bleed_tolerance"] == "inf" and inf["invalid_nodes"] == 0, (quarter, inf)
assert inf2["bleed_tolerance"] == "inf" and inf2["invalid_nodes"] == 0, inf2  # read back from the metadata
assert "bleed_tolerance" not in a["metadata"], a["metadata"]
assert b["metadata"]["bleed_tolerance"] == 0.25 and c["metadata"]["bleed_tolerance"] == "inf", (b, c)
for k in ("nodes", "leaves", "mip_values", "levels"):
    assert a[k] == b[k] == c[k], k
for m in (b, c):
    mm = dict(m["metadata"]); del mm["bleed_tolerance"]
    assert mm == a["metadata"], "more than bleed_tolerance changed (a history entry?)"
assert a["minification"]["invalid_per_depth"] == [1, 0, 0, 0, 0, 0], a["minification"]
assert c["minification"] == {"invalid_nodes": 0, "invalid_per_depth": [0] * 6, "bleed_tolerance": "inf"}, c
PY
  fail "--bleed-tolerance: $(cat "$tmp/pt.json" "$tmp/c.json")"
cmp -s "$tmp/pi.oct" "$tmp/pi2.oct" || fail "oct-mip of a texture with bleed_tolerance changed the bytes"
"$bin/oct-pack" "$tmp/pi.oct" -o "$tmp/pi.octr"
grep -qx 'minification.invalid_per_depth: 0 0 0 0 0 0' <<<"$("$bin/oct-info" "$tmp/pi.octr")" ||
  fail "oct-pack did not take the metadata's bleed_tolerance: $("$bin/oct-info" "$tmp/pi.octr" | grep minif)"

# No point look-up changes.
printf '%s\n' '1 0 0' '-1 0 0' '0 0.7 0' '0 -0.7 0' '0 0 0.8' '0 0 -0.8' '0.3 0.2 0.1' >"$tmp/points.txt"
for f in nearest smooth quartic; do
  "$bin/oct-sample" "$tmp/s.oct" --points "$tmp/points.txt" --filter $f -o "$tmp/before.txt"
  "$bin/oct-sample" "$tmp/s.mip.oct" --points "$tmp/points.txt" --filter $f -o "$tmp/after.txt"
  cmp -s "$tmp/before.txt" "$tmp/after.txt" || fail "oct-mip changed a $f look-up"
done

# --json: on stdout when the output is a file, on stderr when it is stdout.
mip "$tmp/s.oct" -o "$tmp/j.oct" --json >"$tmp/j.json" || fail "--json"
python3 - "$tmp/j.json" "$(stat -c %s "$tmp/j.oct")" "$tmp/s.oct" <<'PY' || fail "--json report: $(cat "$tmp/j.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["input"] == sys.argv[3] and r["format"] == "oct" and r["bytes"] == int(sys.argv[2]), r
assert r["mip_values"] == r["nodes"] == r["mip_values_computed"] > 0 and r["leaves"] > 0, r
assert r["mip_values_kept"] == 0 and r["normal_flags_changed"] == 0 and r["seconds"] >= 0, r
PY
mip "$tmp/s.mip.oct" -o - --json 2>"$tmp/j2.json" >/dev/null
python3 - "$tmp/j2.json" <<'PY' || fail "--json with -o -: $(cat "$tmp/j2.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["output"] == "<stdout>" and r["mip_values_computed"] == 0 and r["mip_values_kept"] == r["nodes"], r
PY
# Without --json (and without -v) nothing is printed.
mip "$tmp/s.oct" -o "$tmp/q.oct" >"$tmp/out" 2>"$tmp/err"
[ ! -s "$tmp/out" ] && [ ! -s "$tmp/err" ] || fail "oct-mip printed without --json: $(cat "$tmp/out" "$tmp/err")"
mip -v "$tmp/s.oct" -o "$tmp/q.oct" 2>"$tmp/err"
grep -q '^oct-mip: wrote .*mip values computed' "$tmp/err" || fail "-v: $(cat "$tmp/err")"

# --help says what exists, and nothing of the planned options; --version lists .oct only.
mip --help >"$tmp/help" || fail "--help"
grep -q -- '--compress' "$tmp/help" && grep -q -- '--max-memory-mb' "$tmp/help" && grep -q -- '--json' "$tmp/help" ||
  fail "--help misses an option: $(cat "$tmp/help")"
grep -q -- '--bleed-tolerance' "$tmp/help" || fail "--help misses --bleed-tolerance"
grep -q -- '--recompute\|--width' "$tmp/help" && fail "--help names an option that does not exist"
release=$("$bin/uv2oct" --version | sed -n 's/^uv2oct \([^ ]*\) .*/\1/p')
mip --version | grep -qx "oct-mip $release (liboctex $release) formats: oct 1.0" || fail "--version: $(mip --version)"

# Usage errors: exit 2, one line, no output file.
usage() {
  local rc=0
  mip "$@" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" = 2 ] || fail "oct-mip $*: exit $rc, wanted 2: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "oct-mip $*: wanted one line, got: $(cat "$tmp/err")"
  grep -q '^oct-mip: error: ' "$tmp/err" || fail "oct-mip $*: no error line"
  [ ! -e "$tmp/u.oct" ] || fail "oct-mip $*: left an output file"
}
usage "$tmp/s.oct"
usage "$tmp/s.oct" -o "$tmp/u.oct" --bogus
for t in nan -1 -inf 1e999 INF '' abc; do
  usage "$tmp/s.oct" -o "$tmp/u.oct" --bleed-tolerance "$t"
  grep -q "bleed-tolerance: must be a finite number >= 0 or 'inf', not '$t'" "$tmp/err" ||
    fail "--bleed-tolerance '$t': $(cat "$tmp/err")"
done
usage "$tmp/s.oct" -o "$tmp/u.oct" --max-memory-mb 0
usage "$tmp/s.oct" -o ''
# The output is the input: refused before any work, the input untouched.
cp "$tmp/s.oct" "$tmp/keep.oct"
ln -s keep.oct "$tmp/link.oct"
for args in "$tmp/keep.oct -o $tmp/keep.oct" "$tmp/keep.oct -o $tmp/link.oct" "- -o $tmp/keep.oct"; do
  rc=0
  # shellcheck disable=SC2086
  mip $args <"$tmp/keep.oct" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" = 2 ] || fail "oct-mip $args: exit $rc, wanted 2: $(cat "$tmp/err")"
  grep -q '^oct-mip: error: ' "$tmp/err" || fail "oct-mip $args: no error line"
  cmp -s "$tmp/keep.oct" "$tmp/s.oct" || fail "oct-mip $args: changed its input"
done

# Invalid inputs: the exit code, one line naming the file, no output left, an existing output untouched.
invalid() {
  local want=$1; shift
  local rc=0
  echo keep >"$tmp/out.x"
  mip "$@" -o "$tmp/out.x" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" = "$want" ] || fail "oct-mip $*: exit $rc, wanted $want: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "oct-mip $*: wanted one line, got: $(cat "$tmp/err")"
  grep -q '^oct-mip: error: ' "$tmp/err" || fail "oct-mip $*: no error line: $(cat "$tmp/err")"
  [ "$(cat "$tmp/out.x")" = keep ] || fail "oct-mip $*: touched its output"
  [ "$(ls -A "$tmp" | grep -c '^\.out\.x\.tmp')" = 0 ] || fail "oct-mip $*: left a temporary file"
}
size=$(stat -c %s "$tmp/s.oct")
head -c $((size - 1)) "$tmp/s.oct" >"$tmp/cut.oct"
invalid 1 "$tmp/cut.oct"
grep -q 'cut.oct: truncated' "$tmp/err" || fail "truncation: $(cat "$tmp/err")"
invalid 1 - <"$tmp/cut.oct"
grep -q '<stdin>: truncated' "$tmp/err" || fail "truncation on stdin: $(cat "$tmp/err")"
head -c 200 "$tmp/s.oct" >"$tmp/short.oct"
invalid 1 "$tmp/short.oct"
grep -q 'short.oct' "$tmp/err" || fail "a short file not named: $(cat "$tmp/err")"
cp "$tmp/s.oct" "$tmp/flip.oct"
printf '\x55' | dd of="$tmp/flip.oct" bs=1 seek=$((size - 30)) conv=notrunc status=none
invalid 1 "$tmp/flip.oct"
grep -q 'flip.oct' "$tmp/err" || fail "a corrupt file not named: $(cat "$tmp/err")"
invalid 1 "$tmp/t.octr"
grep -q 't.octr: .*render file' "$tmp/err" || fail "a .octr not named as such: $(cat "$tmp/err")"
mkdir "$tmp/dir.oct"
invalid 3 "$tmp/dir.oct"
grep -q 'dir.oct' "$tmp/err" || fail "a directory not named: $(cat "$tmp/err")"
invalid 3 "$tmp/missing.oct"
grep -q 'missing.oct' "$tmp/err" || fail "a missing file not named: $(cat "$tmp/err")"
"$bin/oct-procedural" -q --depth 8 -o "$tmp/big.oct"
invalid 1 "$tmp/big.oct" --max-memory-mb 1

# A texture from '-' at a terminal is refused, not waited for (needs a pseudo-terminal;
# `timeout` turns a tool that waits into a failure).
if script -qec true /dev/null >/dev/null 2>&1; then
  rc=0
  timeout 60 script -qec "$(printf '%q ' "$bin/oct-mip" - -o "$tmp/term.oct"); echo \"rc=\$?\"" /dev/null \
    >"$tmp/term" 2>&1 </dev/null || rc=$?
  [ "$rc" -eq 124 ] && fail "oct-mip -: waited on the terminal"
  grep -q "refusing to read binary data from a terminal" "$tmp/term" || fail "oct-mip - at a terminal: $(cat "$tmp/term")"
  grep -q "rc=2" "$tmp/term" || fail "oct-mip - at a terminal: not exit 2: $(cat "$tmp/term")"
  [ ! -e "$tmp/term.oct" ] || fail "oct-mip - at a terminal: left an output"
  # And binary data is not written to a terminal.
  timeout 60 script -qec "$(printf '%q ' "$bin/oct-mip" "$tmp/s.oct" -o -); echo \"rc=\$?\"" /dev/null \
    >"$tmp/term" 2>&1 </dev/null || true
  grep -q "refusing to write binary data to a terminal" "$tmp/term" && grep -q "rc=2" "$tmp/term" ||
    fail "oct-mip -o - at a terminal: $(cat "$tmp/term")"
fi
echo "oct_mip: ok"
