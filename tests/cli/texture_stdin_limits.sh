#!/usr/bin/env bash
# Issue 9, item 4: `oct-sample - < /dev/zero` grew to 4.9 GiB in 5 s (stdin was read
# whole before its magic number was checked). Every tool that reads a texture from
# stdin or a pipe checks the magic first and refuses at once what is neither format,
# and reads a .octr or .oct from a stream under --max-memory-mb (exit 1, naming
# <stdin>). Memory is capped here (ulimit -v) so a regression fails instead of
# taking the machine.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/oct-procedural" --depth 9 -o "$tmp/s.oct"
"$bin/oct-pack" "$tmp/s.oct" -o "$tmp/s.octr"
echo "0 0 1" >"$tmp/points"
# A .octr header claiming 1 TiB of tiles (tiles_bytes at byte 112).
python3 - "$tmp" <<'PY'
import struct, sys
tmp = sys.argv[1]
head = bytearray(open(f"{tmp}/s.octr", "rb").read(128))
head[112:120] = struct.pack("<Q", 1 << 40)
open(f"{tmp}/lying.head", "wb").write(head)
PY

# Tools run under an address-space cap, so an allocation sized from a lying count
# fails; sanitizer builds reserve more than that up front, so they run uncapped.
cap=2000000
(ulimit -v "$cap"; "$bin/oct-sample" --version) >/dev/null 2>&1 || cap=unlimited

# refused NAME COMMAND...: exit 1 within 20 s under 2 GB of address space, one stderr
# line naming <stdin> (or the pipe).
refused() {
    local name=$1 rc=0
    shift
    (ulimit -v "$cap"; timeout 20 "$@") 2>"$tmp/err" || rc=$?
    [ "$rc" -eq 1 ] || { cat "$tmp/err" >&2; fail "$name: exit $rc, not 1"; }
    [ "$(wc -l <"$tmp/err")" -eq 1 ] || { cat "$tmp/err" >&2; fail "$name: not one line on stderr"; }
}

refused "oct-sample < /dev/zero" "$bin/oct-sample" - --points "$tmp/points" </dev/zero
grep -q "<stdin>: neither an .oct nor an .octr file" "$tmp/err" || fail "/dev/zero: not refused by its magic"
mkfifo "$tmp/fifo"
(cat /dev/zero >"$tmp/fifo" 2>/dev/null || true) &
refused "oct-sample FIFO of zeros" "$bin/oct-sample" "$tmp/fifo" --points "$tmp/points"
grep -q "fifo: neither an .oct nor an .octr file" "$tmp/err" || fail "a FIFO of zeros: not refused by its magic"
wait
refused "oct-info < /dev/zero" "$bin/oct-info" - </dev/zero
refused "oct-pack --unpack < /dev/zero" "$bin/oct-pack" --unpack - -o "$tmp/x.oct" </dev/zero
[ ! -e "$tmp/x.oct" ] || fail "oct-pack left an output"

# A header that says more than the limit, then zeros without end: refused from the header.
refused "a lying .octr header" bash -c "cat '$tmp/lying.head' /dev/zero 2>/dev/null | '$bin/oct-sample' - --points '$tmp/points'"
grep -q "<stdin>: the header says the file holds [0-9]* bytes, over the limit" "$tmp/err" || fail "a lying header: $(cat "$tmp/err")"
refused "oct-info, a lying header" bash -c "cat '$tmp/lying.head' /dev/zero 2>/dev/null | '$bin/oct-info' -"
refused "oct-pack --unpack, a lying header" bash -c "cat '$tmp/lying.head' /dev/zero 2>/dev/null | '$bin/oct-pack' --unpack - -o '$tmp/x.oct'"

# --max-memory-mb: the real files pass under the default, and not under 1 MiB.
octr_bytes=$(stat -c %s "$tmp/s.octr")
[ "$octr_bytes" -gt 1048576 ] || fail "the .octr fixture is too small to test a 1 MiB limit ($octr_bytes bytes)"
"$bin/oct-sample" - --points "$tmp/points" <"$tmp/s.octr" >/dev/null || fail ".octr on stdin under the default limit"
"$bin/oct-sample" - --points "$tmp/points" <"$tmp/s.oct" >/dev/null || fail ".oct on stdin under the default limit"
refused "oct-sample .octr over --max-memory-mb 1" "$bin/oct-sample" - --points "$tmp/points" --max-memory-mb 1 <"$tmp/s.octr"
grep -q "<stdin>: .*over the limit of 1048576 bytes" "$tmp/err" || fail ".octr over the limit: $(cat "$tmp/err")"
refused "oct-sample .oct over --max-memory-mb 1" "$bin/oct-sample" - --points "$tmp/points" --max-memory-mb 1 <"$tmp/s.oct"
grep -q "<stdin>: .*memory limit" "$tmp/err" || fail ".oct over the limit: $(cat "$tmp/err")"
refused "oct-info .octr over --max-memory-mb 1" "$bin/oct-info" - --max-memory-mb 1 <"$tmp/s.octr"
refused "oct-pack --unpack .octr over --max-memory-mb 1" "$bin/oct-pack" --unpack - -o "$tmp/x.oct" --max-memory-mb 1 <"$tmp/s.octr"
"$bin/octex-sample-asset" -o "$tmp/m.gltf" --size 64
refused "oct-render --texture - over --max-memory-mb 1" "$bin/oct-render" "$tmp/m.gltf" --texture - -o "$tmp/x.png" --size 8x8 --spp 1 --max-memory-mb 1 <"$tmp/s.octr"
[ ! -e "$tmp/x.png" ] || fail "oct-render left an image"
echo "texture_stdin_limits: ok"
