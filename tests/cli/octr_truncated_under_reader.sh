#!/usr/bin/env bash
# Issue 9, item 10: `cp` over a .octr being read killed the reader with SIGBUS (the
# file was mapped). oct-sample reads points from a FIFO while the texture it has open
# is truncated (as `cp` does first), then rewritten by `cp` with another texture: the
# tiles it loads after that are an error naming the file and the tile (exit 3 past
# the file's new end; exit 1 where the bytes changed), never a signal.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/oct-procedural" --depth 7 -o "$tmp/s.oct"
"$bin/oct-pack" "$tmp/s.oct" --tile-depth 3 -o "$tmp/s.octr"
"$bin/oct-procedural" --depth 4 -o "$tmp/small.oct"
"$bin/oct-pack" "$tmp/small.oct" -o "$tmp/small.octr"
# Two batches of points on the unit sphere, each over a chunk (65536 points): the first
# on the +z half, the second on the -z half (tiles the first did not load).
python3 - "$tmp" <<'PY'
import math, random, sys
tmp = sys.argv[1]
rng = random.Random(7)
def batch(name, sign):
    with open(f"{tmp}/{name}", "w") as f:
        for _ in range(70000):
            z = sign * rng.uniform(0.05, 1); t = rng.uniform(0, 2 * math.pi); r = math.sqrt(1 - z * z)
            f.write(f"{r * math.cos(t):.6f} {r * math.sin(t):.6f} {z:.6f}\n")
batch("north", 1)
batch("south", -1)
PY

# sample_while CHANGE: oct-sample opens the texture, then the FIFO of points (it
# opens the texture first: once the FIFO is open, the texture is); the first batch
# goes through, CHANGE runs, then the second batch.
sample_while() {
    cp "$tmp/s.octr" "$tmp/t.octr"
    rm -f "$tmp/points"
    mkfifo "$tmp/points"
    "$bin/oct-sample" "$tmp/t.octr" --points "$tmp/points" -o "$tmp/values" 2>"$tmp/err" &
    local pid=$!
    exec 3>"$tmp/points"
    cat "$tmp/north" >&3
    sleep 0.5
    "$@"
    cat "$tmp/south" >&3 2>/dev/null || true  # the reader may have stopped already
    exec 3>&-
    rc=0
    wait "$pid" || rc=$?
}

sample_while truncate -s 0 "$tmp/t.octr"
[ "$rc" -eq 3 ] || { cat "$tmp/err" >&2; fail "truncated under the reader: exit $rc, not 3"; }
[ "$(wc -l <"$tmp/err")" -eq 1 ] || { cat "$tmp/err" >&2; fail "truncated: not one line on stderr"; }
grep -q "^oct-sample: error: $tmp/t.octr: tile [0-9]*: cannot read .*truncated or replaced while open" "$tmp/err" \
    || { cat "$tmp/err" >&2; fail "truncated: the message does not name the file and the tile"; }
[ ! -e "$tmp/values" ] || fail "truncated: the output was left"

sample_while cp "$tmp/small.octr" "$tmp/t.octr"
[ "$rc" -eq 1 ] || [ "$rc" -eq 3 ] || { cat "$tmp/err" >&2; fail "cp over the reader: exit $rc, not 1 or 3"; }
[ "$(wc -l <"$tmp/err")" -eq 1 ] || { cat "$tmp/err" >&2; fail "cp over: not one line on stderr"; }
grep -q "^oct-sample: error: $tmp/t.octr: tile [0-9]*: " "$tmp/err" \
    || { cat "$tmp/err" >&2; fail "cp over: the message does not name the file and the tile"; }

# Untouched, the same run succeeds.
sample_while true
[ "$rc" -eq 0 ] || { cat "$tmp/err" >&2; fail "untouched: exit $rc"; }
[ "$(wc -l <"$tmp/values")" -eq 140000 ] || fail "untouched: not one value per point"
echo "octr_truncated_under_reader: ok"
