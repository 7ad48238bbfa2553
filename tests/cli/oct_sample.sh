#!/usr/bin/env bash
# oct-sample on the sphere-shell texture (oct-procedural; lib/include/octex/procedural.h
# gives its colours): nearest look-ups at cell centres give the cells' known colours as
# 8-bit code values; smooth and quartic are finite on the surface and nan away from it;
# --linear and the stored values differ as the sRGB curve says; the same bytes for any
# --threads; --binary agrees with text; comments, blank lines, CRLF and tabs are skipped;
# a texture through a pipe; and bad input: malformed lines (exit 1, naming the file and
# line, no output), an unknown filter (2), a missing texture (3), a corrupt texture (1),
# a corrupt .octr tile (1, naming the tile). .octr files (oct-pack) give the .oct's values.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
sample() { "$bin/oct-sample" "$@"; }

"$bin/oct-procedural" --depth 6 -o "$tmp/s6.oct"
"$bin/oct-info" --json "$tmp/s6.oct" >"$tmp/info.json"

# Points: cell centres of leaves (the cells holding random points of the unit sphere),
# random points on the sphere, points near it, and points far from it.
python3 - "$tmp" <<'PY'
import json, math, random, struct, sys
tmp = sys.argv[1]
info = json.load(open(f"{tmp}/info.json"))
origin, edge, depth = info["root"]["origin"], info["root"]["edge"], info["max_depth"]
e = edge / 2 ** depth
rng = random.Random(4)
def on_sphere():
    z = rng.uniform(-1, 1); t = rng.uniform(0, 2 * math.pi); r = math.sqrt(1 - z * z)
    return [r * math.cos(t), r * math.sin(t), z]
def srgb(v):  # linear to sRGB, as channels.cpp
    return v * 12.92 if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
def shell_colour(p):  # sphereShellColor() of procedural.h
    r = math.sqrt(sum(x * x for x in p))
    lat = math.asin(max(-1.0, min(1.0, p[1] / r)))
    lon = math.atan2(p[2], p[0])
    bright = 0.35 + 0.65 * (lat / math.pi + 0.5)
    dark = (math.floor(lon / (math.pi / 8)) + math.floor(lat / (math.pi / 8))) & 1
    s = bright * (0.55 if dark else 1.0)
    return [s * (0.5 + 0.5 * math.cos(lon - a * 2 * math.pi / 3)) for a in range(3)]
centres, codes = [], []
for _ in range(300):
    p = on_sphere()
    c = [origin[a] + (math.floor((p[a] - origin[a]) / e) + 0.5) * e for a in range(3)]
    centres.append(c)
    codes.append([round(min(1.0, max(0.0, srgb(v))) * 255) for v in shell_colour(c)])
def write(name, pts):
    open(f"{tmp}/{name}", "w").write("".join("%.17g %.17g %.17g\n" % tuple(p) for p in pts))
write("centres.txt", centres)
json.dump(codes, open(f"{tmp}/codes.json", "w"))
write("surface.txt", [on_sphere() for _ in range(2000)])
near = []
for _ in range(60000):
    p = on_sphere(); s = rng.uniform(0.9, 1.1); near.append([x * s for x in p])
write("near.txt", near)
with open(f"{tmp}/near.bin", "wb") as f:
    for p in near: f.write(struct.pack("<3d", *p))
write("far.txt", [[0, 0, 0], [0.5, 0, 0], [0, -0.4, 0.3], [5, 5, 5], [-3, 0, 0]])
PY

# Nearest at cell centres: the cells' own colours, as 8-bit code values / 255.
sample "$tmp/s6.oct" --filter nearest --points "$tmp/centres.txt" >"$tmp/nearest.txt"
python3 - "$tmp/nearest.txt" "$tmp/codes.json" <<'PY' || fail "nearest at cell centres"
import json, sys
got = [[float(v) for v in l.split()] for l in open(sys.argv[1])]
want = json.load(open(sys.argv[2]))
assert len(got) == len(want) == 300, (len(got), len(want))
exact = 0
for g, w in zip(got, want):
    assert len(g) == 3, g
    for v in g:  # every value is a code value of an 8-bit channel
        assert abs(v * 255 - round(v * 255)) < 1e-3, g
    # Python's double sRGB curve may round a code value the other way than C++'s float one.
    assert all(abs(v * 255 - c) < 1.001 for v, c in zip(g, w)), (g, w)
    exact += all(round(v * 255) == c for v, c in zip(g, w))
assert exact >= 0.95 * len(got), f"only {exact} of {len(got)} exact"
PY

# On the surface every filter has colour, in [0,1]; far from it, none has.
for f in nearest smooth quartic; do
  sample "$tmp/s6.oct" --filter $f --points "$tmp/surface.txt" >"$tmp/surface.$f"
  sample "$tmp/s6.oct" --filter $f --points "$tmp/far.txt" >"$tmp/far.$f"
  python3 - "$tmp/surface.$f" "$tmp/far.$f" <<'PY' || fail "$f: values on and away from the surface"
import math, sys
on = [l.split() for l in open(sys.argv[1])]
assert len(on) == 2000 and all(len(v) == 3 for v in on)
assert all(0.0 <= float(x) <= 1.0 for v in on for x in v), "a surface value is not finite in [0,1]"
off = [l.rstrip("\n") for l in open(sys.argv[2])]
assert off == ["nan nan nan"] * 5, off
PY
done
# smooth is the default, and differs from nearest.
sample "$tmp/s6.oct" --points "$tmp/surface.txt" | cmp -s - "$tmp/surface.smooth" || fail "smooth is not the default"
cmp -s "$tmp/surface.smooth" "$tmp/surface.nearest" && fail "smooth and nearest agree everywhere"

# --linear: the stored values are the sRGB encoding of the linear ones.
sample "$tmp/s6.oct" --linear --points "$tmp/surface.txt" >"$tmp/surface.linear"
python3 - "$tmp/surface.smooth" "$tmp/surface.linear" <<'PY' || fail "--linear vs stored"
import sys
def srgb(v): return v * 12.92 if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055
s = [[float(x) for x in l.split()] for l in open(sys.argv[1])]
l = [[float(x) for x in l.split()] for l in open(sys.argv[2])]
assert len(s) == len(l) == 2000
worst = max(abs(a - srgb(b)) for sa, la in zip(s, l) for a, b in zip(sa, la))
assert worst < 2e-5, worst
assert max(abs(a - b) for sa, la in zip(s, l) for a, b in zip(sa, la)) > 0.05, "--linear changed nothing"
PY

# The same bytes for any --threads (points near the surface, some without colour).
for f in nearest smooth; do
  sample "$tmp/s6.oct" --filter $f --threads 1 --points "$tmp/near.txt" >"$tmp/t1.$f"
  sample "$tmp/s6.oct" --filter $f --threads 2 --points "$tmp/near.txt" >"$tmp/t2.$f"
  sample "$tmp/s6.oct" --filter $f --points "$tmp/near.txt" >"$tmp/t0.$f"
  [ "$(wc -l <"$tmp/t1.$f")" = 60000 ] || fail "$f: not one line per point"
  cmp -s "$tmp/t1.$f" "$tmp/t2.$f" || fail "$f: --threads 1 and 2 differ"
  cmp -s "$tmp/t1.$f" "$tmp/t0.$f" || fail "$f: --threads 1 and the default differ"
  grep -q '^nan nan nan$' "$tmp/t1.$f" || fail "$f: no point near the surface lacks colour"
done
head -8000 "$tmp/near.txt" >"$tmp/near8k.txt"
sample "$tmp/s6.oct" --filter quartic --threads 1 --points "$tmp/near8k.txt" >"$tmp/q1"
sample "$tmp/s6.oct" --filter quartic --threads 2 --points "$tmp/near8k.txt" >"$tmp/q2"
cmp -s "$tmp/q1" "$tmp/q2" || fail "quartic: --threads 1 and 2 differ"

# --binary: float64 points in, float32 values out, the same values as text; -o FILE.
sample "$tmp/s6.oct" --binary --points "$tmp/near.bin" >"$tmp/near.vals"
sample "$tmp/s6.oct" --binary --points - -o "$tmp/near2.vals" <"$tmp/near.bin"
cmp -s "$tmp/near.vals" "$tmp/near2.vals" || fail "--binary: -o FILE differs from stdout"
python3 - "$tmp/near.vals" "$tmp/t1.smooth" <<'PY' || fail "--binary disagrees with text"
import struct, sys
raw = open(sys.argv[1], "rb").read()
assert len(raw) == 60000 * 3 * 4, len(raw)
vals = struct.unpack("<%df" % (len(raw) // 4), raw)
lines = [" ".join("%.6g" % v for v in vals[i:i + 3]) for i in range(0, len(vals), 3)]
text = open(sys.argv[2]).read().splitlines()
bad = [(i, a, b) for i, (a, b) in enumerate(zip(lines, text)) if a != b]
assert not bad and len(lines) == len(text), bad[:3]
PY

# Comments, blank lines, CRLF, tabs, a leading '+' and a last line without a newline.
printf '# header\n\n  0.6 0.8 0 # trailing\r\n\t-0.6\t0.8\t0\n+0.6 -0.8 0' >"$tmp/messy.txt"
printf '0.6 0.8 0\n-0.6 0.8 0\n0.6 -0.8 0\n' >"$tmp/clean.txt"
sample "$tmp/s6.oct" --points "$tmp/messy.txt" >"$tmp/messy.out" || fail "messy points"
sample "$tmp/s6.oct" --points "$tmp/clean.txt" | cmp -s - "$tmp/messy.out" || fail "messy points differ"
: | sample "$tmp/s6.oct" >"$tmp/none.out" || fail "no points"
[ ! -s "$tmp/none.out" ] || fail "no points printed something"

# A texture through a pipe, points from a file.
"$bin/oct-procedural" --depth 6 -o - | sample - --points "$tmp/surface.txt" | cmp -s - "$tmp/surface.smooth" ||
  fail "texture on stdin"

# The render file (.octr) gives the same values as the .oct, at any tile depth, compressed
# or not, from stdin too, and through a tile cache smaller than the texture (--cache-mb 1
# against the depth-8 shell's 1.5 MB of decoded tiles).
for td in 2 4; do
  "$bin/oct-pack" "$tmp/s6.oct" --tile-depth $td -o "$tmp/s6.$td.octr"
  for f in nearest smooth; do
    sample "$tmp/s6.$td.octr" --filter $f --points "$tmp/near.txt" | cmp -s - "$tmp/t1.$f" ||
      fail ".octr at tile depth $td: $f differs from .oct"
  done
done
"$bin/oct-pack" "$tmp/s6.oct" --compress -o "$tmp/s6.z.octr"
sample "$tmp/s6.z.octr" --points "$tmp/near.txt" | cmp -s - "$tmp/t1.smooth" || fail "compressed .octr differs"
sample - --points "$tmp/near.txt" <"$tmp/s6.2.octr" | cmp -s - "$tmp/t1.smooth" || fail ".octr on stdin differs"
"$bin/oct-procedural" --depth 8 -o "$tmp/s8.oct"
"$bin/oct-pack" "$tmp/s8.oct" --tile-depth 3 -o "$tmp/s8.octr"
sample "$tmp/s8.oct" --points "$tmp/near.txt" >"$tmp/s8.oct.out"
sample "$tmp/s8.octr" --cache-mb 1 --points "$tmp/near.txt" | cmp -s - "$tmp/s8.oct.out" ||
  fail ".octr with --cache-mb 1 differs from .oct"

# Bad input: one line on stderr naming the thing, the exit code, no values written.
expect() {  # expect WANT PATTERN ARGS...: runs oct-sample ARGS
  local want=$1 pattern=$2 rc=0
  shift 2
  sample "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
  [ "$rc" = "$want" ] || fail "oct-sample $*: exit $rc, wanted $want: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/err")" = 1 ] ||
    fail "oct-sample $*: wanted one line on stderr: $(cat "$tmp/err")"
  grep -q '^oct-sample: error: ' "$tmp/err" || fail "oct-sample $*: no tool name: $(cat "$tmp/err")"
  grep -Eq "$pattern" "$tmp/err" || fail "oct-sample $*: message lacks /$pattern/: $(cat "$tmp/err")"
  [ ! -s "$tmp/out" ] || fail "oct-sample $*: wrote values"
}
n=0
for line in '0.6 0.8' '0.6 0.8 0 1' 'a b c' '0.6 0.8 0x' '0.6,0.8,0' '1e999 0 0' '0.6 0.8 --0'; do
  n=$((n + 1))
  printf '# points\n0.6 0.8 0\n\n%s\n0 0 1\n' "$line" >"$tmp/bad$n.txt"
  expect 1 "bad$n.txt: line 4: " "$tmp/s6.oct" --points "$tmp/bad$n.txt"
  rm -f "$tmp/bad.vals"
  expect 1 "line 4" "$tmp/s6.oct" --points "$tmp/bad$n.txt" -o "$tmp/bad.vals"
  [ ! -e "$tmp/bad.vals" ] || fail "bad line $n: -o FILE left a file"
  [ -z "$(ls -A "$tmp" | grep '\.tmp\.')" ] || fail "bad line $n: a temporary file was left"
done
# A partial binary point at the end, after whole chunks too: found before any value goes out.
for bytes in 100 $((24 * 65536 + 5)) $((24 * 65537 - 1)); do
  python3 -c "import sys; sys.stdout.buffer.write((open(sys.argv[1], 'rb').read() * 2)[:int(sys.argv[2])])" \
    "$tmp/near.bin" $bytes >"$tmp/cut.bin"
  expect 1 'cut.bin: truncated: ' "$tmp/s6.oct" --binary --points "$tmp/cut.bin"
done
head -c 5000 /dev/zero | tr '\0' ' ' >"$tmp/long.txt"
expect 1 'long.txt: line 1: longer than' "$tmp/s6.oct" --points "$tmp/long.txt"
expect 1 '<stdin>: line 2' "$tmp/s6.oct" < <(printf '0 0 1\nnan? 0 0\n')
expect 2 'filter' "$tmp/s6.oct" --filter bicubic --points "$tmp/clean.txt"
expect 2 'stdin' - </dev/null
expect 3 'missing.oct' "$tmp/missing.oct" --points "$tmp/clean.txt"
expect 3 'nowhere.txt' "$tmp/s6.oct" --points "$tmp/nowhere.txt"
cp "$tmp/s6.oct" "$tmp/flip.oct"
printf '\x55' | dd of="$tmp/flip.oct" bs=1 seek=500 conv=notrunc status=none
expect 1 'flip.oct' "$tmp/flip.oct" --points "$tmp/clean.txt"
head -c 3000 "$tmp/s6.oct" >"$tmp/cut.oct"
expect 1 'cut.oct' "$tmp/cut.oct" --points "$tmp/clean.txt"
# A corrupt tile is found when a look-up first loads it: an error naming the tile.
cp "$tmp/s6.2.octr" "$tmp/tile.octr"
size=$(stat -c %s "$tmp/tile.octr")
printf '\x55' | dd of="$tmp/tile.octr" bs=1 seek=$((size * 3 / 4)) conv=notrunc status=none
expect 1 'tile.octr: tile [0-9]+' "$tmp/tile.octr" --points "$tmp/near.txt"
# --width: minification over a footprint. Width 0 is the point look-up, a .oct gets
# its mip values in memory (the same values as its .octr's), any width is the same
# for any --threads, a point on the sphere's surface keeps a colour, and a bad width
# is a usage error. --json reports the filter and the width.
printf '%s\n' '0.5 0.5 0.98' '0.02 0.5 0.5' '0.5 0.11 0.7' >"$tmp/wide.txt"
sample "$tmp/s6.oct" --points "$tmp/wide.txt" -o "$tmp/w0.txt"
sample "$tmp/s6.oct" --points "$tmp/wide.txt" --width 0 -o "$tmp/w00.txt"
cmp -s "$tmp/w0.txt" "$tmp/w00.txt" || fail "--width 0 differs from a point look-up"
"$bin/oct-pack" -q "$tmp/s6.oct" -o "$tmp/s6w.octr"
for w in 0.01 0.1 1; do
  sample "$tmp/s6.oct" --points "$tmp/wide.txt" --width "$w" -j1 -o "$tmp/w_oct.txt"
  sample "$tmp/s6w.octr" --points "$tmp/wide.txt" --width "$w" -j2 -o "$tmp/w_octr.txt"
  cmp -s "$tmp/w_oct.txt" "$tmp/w_octr.txt" || fail "--width $w: .oct (mip in memory, -j1) and .octr (-j2) differ"
done
cmp -s "$tmp/w0.txt" "$tmp/w_oct.txt" && fail "--width 1 gives the point look-ups"
sample "$tmp/s6.oct" --points "$tmp/wide.txt" --width 0.25 --json -o "$tmp/w.txt" >"$tmp/w.json"
grep -q '"width": 0.25' "$tmp/w.json" || fail "--json lacks the width: $(cat "$tmp/w.json")"
grep -q '"filter": "smooth"' "$tmp/w.json" || fail "--json lacks the filter"
grep -q '"mip_values_computed": [1-9]' "$tmp/w.json" || fail "--json: no mip values computed for a .oct"
expect 2 'width' "$tmp/s6.oct" --points "$tmp/wide.txt" --width -1
expect 2 'width' "$tmp/s6.oct" --points "$tmp/wide.txt" --width nan
expect 2 'width' "$tmp/s6.oct" --points "$tmp/wide.txt" --width inf
printf '0.5 0.5 0.98 0.1\n' >"$tmp/four.txt"
expect 1 'line 1' "$tmp/s6.oct" --points "$tmp/four.txt" --width 0.1
echo "oct_sample: ok"
