#!/usr/bin/env bash
# Subdivision surfaces and OBJ input (DESIGN.md §9) on the generated cages
# (octex-sample-asset --cage):
#  - the Catmull-Clark cage (quads, pentagons, a triangle, creases) and the Loop cage
#    convert with uv2oct --subdiv at level 2 and render >= 35 dB against their --uv
#    renders; the texture made at level 2 renders at levels 1 and 4 and at the limit;
#    its history records the subdivision; the OBJ without --subdiv converts as polygons;
#  - a glTF mesh is subdivided by --subdiv or by its extras ({"octex": {"subdivision":
#    "loop"}}), and the extras' scheme is recorded;
#  - where the geometry coincides at every level (a cube cage whose every edge and corner
#    is infinitely sharp: its surface is its hull), one texture renders at levels 1, 2
#    and 4 within 40 dB of its render at the limit;
#  - oct-cull of the level-2 texture with the cage at levels 1 and 2 removes no leaf (the
#    hull is one surface at every level) and oct-diff --mesh of the two is inf dB;
#  - paint projected onto the level-4 render (oct-paint-merge --subdiv-level 4) lands on the
#    level-1 render at the same places: at level 4 the square (3 pixels in from its edges,
#    where cells are part painted) is >= 99 % red, and the red of the two renders overlaps
#    by >= 75 % (intersection over union: the levels' silhouettes differ);
#  - normal maps on a subdivided model (WaterBottle at level 1, where ../shared/assets has
#    it): its baseColor and normal textures, lit, render >= 35 dB against its --uv render;
#  - an OBJ export of a glTF model (tests/tools/gltf_to_obj.py: the sample asset, and
#    Avocado where ../shared/assets has it) converts to the same texture as the glTF
#    at depth 8 (oct-diff --mesh at 20000 surface points >= 50 dB);
#  - bad input: a face of 300 corners, a non-manifold cage, a crease on a missing edge,
#    an index past the v list, vt on some corners only, bad extras (exit 1, one line);
#    a bad --subdiv or --subdiv-level (exit 2);
#  - oct2atlas bakes the subdivided cage and a subdivided glTF into an atlas glTF of the
#    refined surface that renders >= 35 dB against the octree render (and passes the
#    glTF-Validator where make deps installed it).
# Usage: subdivision.sh BIN_DIR
set -euo pipefail
bin=${1:?usage: subdivision.sh BIN_DIR}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
psnr() { "$bin/oct-diff" "$1" "$2" | sed -n 's/^psnr: //p'; }
at_least() { python3 -c "import sys; v=sys.argv[1]; sys.exit(0 if v=='inf' or float(v)>=float(sys.argv[2]) else 1)" "$1" "$2"; }
render=(--view iso --size 384x384 --spp 4 --shading unlit)

"$bin/octex-sample-asset" -q --cage catmull-clark -o "$tmp/cc.obj"
"$bin/octex-sample-asset" -q --cage loop -o "$tmp/loop.obj"
for f in cc.obj cc.mtl cc_baseColor.png loop.obj; do [ -s "$tmp/$f" ] || fail "no $f"; done

for scheme in catmull-clark loop; do
  name=$([ "$scheme" = loop ] && echo loop || echo cc)
  sub=(--subdiv "$scheme" --subdiv-level 2)
  "$bin/uv2oct" -q "$tmp/$name.obj" "${sub[@]}" -o "$tmp/$name.oct" || fail "uv2oct $name"
  "$bin/oct-render" -q "$tmp/$name.obj" "${sub[@]}" --texture "$tmp/$name.oct" "${render[@]}" -o "$tmp/$name.tex.png"
  "$bin/oct-render" -q "$tmp/$name.obj" "${sub[@]}" --uv "${render[@]}" -o "$tmp/$name.uv.png"
  p=$(psnr "$tmp/$name.tex.png" "$tmp/$name.uv.png")
  echo "$scheme cage, level 2: octree render vs --uv render: $p dB"
  at_least "$p" 35 || fail "$scheme: the octree render is $p dB from the --uv render"
done

# One texture, every level: it renders at levels 1 and 4 and at the limit.
for extra in "--subdiv-level 1" "--subdiv-level 4" "--subdiv-level 4 --limit"; do
  read -r -a more <<<"$extra"
  "$bin/oct-render" -q "$tmp/cc.obj" --subdiv catmull-clark "${more[@]}" --texture "$tmp/cc.oct" "${render[@]}" \
    -o "$tmp/level.png" || fail "render at $extra"
done
"$bin/oct-info" "$tmp/cc.oct" --json >"$tmp/info.json"
python3 - "$tmp/info.json" <<'PY' || fail "history: $(cat "$tmp/info.json")"
import json, sys
info = json.load(open(sys.argv[1]))
meta = info["metadata"] if isinstance(info["metadata"], dict) else json.loads(info["metadata"])
s = meta["history"][-1]["settings"]["subdivision"]
assert s == {"scheme": "catmull-clark", "level": 2, "limit": False, "primitives": 1}, s
PY
"$bin/uv2oct" -q "$tmp/cc.obj" -o "$tmp/polygons.oct" || fail "uv2oct of the OBJ as polygons"

# Where the geometry coincides: a cube cage, every edge and corner infinitely sharp.
python3 - "$tmp/cube.obj" <<'PY'
import sys
faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
lines = ["mtllib cc.mtl", "usemtl cage"] + ["v %d %d %d" % (x, y, z) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
edges = sorted({(min(f[k], f[(k + 1) % 4]), max(f[k], f[(k + 1) % 4])) for f in faces for k in range(4)})
for n, f in enumerate(faces):
    lines += ["vt %.6f %.6f" % ((n % 3 + 0.1 + 0.8 * a) / 3, 1 - (n // 3 + 0.1 + 0.8 * b) / 2)
              for a, b in ((0, 0), (1, 0), (1, 1), (0, 1))]
lines += ["f " + " ".join("%d/%d" % (f[k] + 1, 4 * n + k + 1) for k in range(4)) for n, f in enumerate(faces)]
lines += ["t crease 2/1/0 %d %d 10" % e for e in edges] + ["t corner 1/1/0 %d 10" % v for v in range(8)]
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
"$bin/uv2oct" -q "$tmp/cube.obj" --subdiv catmull-clark --subdiv-level 2 -o "$tmp/cube.oct" || fail "uv2oct cube"
"$bin/oct-render" -q "$tmp/cube.obj" --subdiv catmull-clark --subdiv-level 4 --limit --texture "$tmp/cube.oct" \
  "${render[@]}" -o "$tmp/cube.limit.png"
for level in 1 2 4; do
  "$bin/oct-render" -q "$tmp/cube.obj" --subdiv catmull-clark --subdiv-level "$level" --texture "$tmp/cube.oct" \
    "${render[@]}" -o "$tmp/cube.$level.png"
  p=$(psnr "$tmp/cube.$level.png" "$tmp/cube.limit.png")
  echo "creased cube: level $level vs the limit: $p dB"
  at_least "$p" 40 || fail "creased cube: level $level renders $p dB from the limit"
done

# oct-cull and oct-diff --mesh through the cage: the hull is the same surface at every level.
for level in 1 2; do
  "$bin/oct-cull" -q "$tmp/cc.oct" --mesh "$tmp/cc.obj" --subdiv catmull-clark --subdiv-level "$level" \
    -o "$tmp/culled.oct" --json >"$tmp/cull.json" || fail "oct-cull at level $level"
  python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit(0 if r['removed']['leaves'] == 0 else 1)" \
    "$tmp/cull.json" || fail "oct-cull at level $level removed leaves: $(cat "$tmp/cull.json")"
done
p=$("$bin/oct-diff" "$tmp/cc.oct" "$tmp/culled.oct" --mesh "$tmp/cc.obj" --subdiv catmull-clark | sed -n 's/^psnr: //p')
[ "$p" = inf ] || fail "oct-diff --mesh --subdiv of a texture and its cull: $p dB"

# Paint at level 4, seen at level 1.
cc=(--subdiv catmull-clark)
"$bin/oct-render" -q "$tmp/cc.obj" "${cc[@]}" --subdiv-level 4 --texture "$tmp/cc.oct" --view iso --size 384x384 \
  --camera-out "$tmp/cam.json" -o "$tmp/view4.png"
python3 - "$tmp/paint.png" <<'PY'
import struct, sys, zlib
w = h = 384
rows = b"".join(b"\0" + b"".join(b"\xff\0\0\xff" if 150 <= x < 225 and 150 <= y < 225 else b"\0\0\0\0"
                                  for x in range(w)) for y in range(h))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
                              chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
PY
"$bin/oct-paint-merge" -q "$tmp/cc.oct" --mesh "$tmp/cc.obj" "${cc[@]}" --subdiv-level 4 --camera "$tmp/cam.json" \
  --paint "$tmp/paint.png" -o "$tmp/painted.oct" || fail "paint at level 4"
for level in 1 4; do
  "$bin/oct-render" -q "$tmp/cc.obj" "${cc[@]}" --subdiv-level "$level" --texture "$tmp/painted.oct" \
    --camera "$tmp/cam.json" --shading unlit -o "$tmp/painted$level.png"
  oiiotool "$tmp/painted$level.png" --ch R,G,B -d uint8 -o "$tmp/painted$level.ppm"
done
python3 - "$tmp/painted4.ppm" "$tmp/painted1.ppm" <<'PY' || fail "paint across levels"
import sys
def red(path):
    data = open(path, "rb").read().split(maxsplit=4)
    w, pixels = int(data[1]), data[4]
    return {(i % w, i // w) for i in range(len(pixels) // 3)
            if pixels[3 * i] > 200 and pixels[3 * i + 1] < 40 and pixels[3 * i + 2] < 40}
four, one = red(sys.argv[1]), red(sys.argv[2])
square = {(x, y) for x in range(153, 222) for y in range(153, 222)}  # 3 pixels in from its edges
covered = len(four & square) / len(square)
iou = len(four & one) / max(1, len(four | one))
print("paint at level 4: %.3f of the square (inside) red at level 4; red at levels 4 and 1 overlap %.3f" % (covered, iou))
assert covered >= 0.99 and iou >= 0.75, (covered, iou)
PY

# glTF: --subdiv, and the mesh's extras.
"$bin/octex-sample-asset" -q -o "$tmp/s.gltf" --size 64 --tessellation 2
"$bin/uv2oct" -q "$tmp/s.gltf" --subdiv catmull-clark --subdiv-level 1 -o "$tmp/s.oct" || fail "uv2oct glTF --subdiv"
python3 - "$tmp/s.gltf" "$tmp/extras.gltf" "$tmp/badextras.gltf" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["meshes"][0]["extras"] = {"octex": {"subdivision": "loop"}}
json.dump(doc, open(sys.argv[2], "w"))
doc["meshes"][0]["extras"] = {"octex": {"subdivision": "butterfly"}}
json.dump(doc, open(sys.argv[3], "w"))
PY
"$bin/uv2oct" -q "$tmp/extras.gltf" --subdiv-level 1 -o "$tmp/extras.oct" || fail "uv2oct by extras"
"$bin/oct-info" "$tmp/extras.oct" --json >"$tmp/extras.json"
grep -q "by the meshes' extras" "$tmp/extras.json" || fail "the extras' subdivision is not recorded"

# oct2atlas over subdivided models: the OBJ cage at level 2 and the glTF sample asset at level 1.
validator=${OCTEX_GLTF_VALIDATOR:-}
mkdir -p "$tmp/atlas"
for case in "cc.obj cc.oct 2" "s.gltf s.oct 1"; do
  read -r model texture level <<<"$case"
  sub=(--subdiv catmull-clark --subdiv-level "$level")
  "$bin/oct2atlas" -q "$tmp/$texture" --mesh "$tmp/$model" "${sub[@]}" -o "$tmp/atlas/$model.gltf" ||
    fail "oct2atlas $model"
  "$bin/oct-render" -q "$tmp/atlas/$model.gltf" --uv "${render[@]}" -o "$tmp/atlas/uv.png"
  "$bin/oct-render" -q "$tmp/$model" "${sub[@]}" --texture "$tmp/$texture" "${render[@]}" -o "$tmp/atlas/octree.png"
  p=$(psnr "$tmp/atlas/uv.png" "$tmp/atlas/octree.png")
  echo "$model at level $level: atlas render vs octree render: $p dB"
  at_least "$p" 35 || fail "$model: the atlas render is $p dB from the octree render"
  if [ -n "$validator" ] && [ -f "$validator/package.json" ] && command -v node >/dev/null 2>&1; then
    node "$here/../tools/gltf_validate.mjs" "$tmp/atlas/$model.gltf" --validator "$validator" >"$tmp/v.txt" 2>&1 ||
      fail "glTF-Validator on the $model atlas: $(cat "$tmp/v.txt")"
  fi
done

# A normal map on a subdivided model.
bottle=$here/../../../shared/assets/WaterBottle/WaterBottle.gltf
if [ -f "$bottle" ]; then
  sub=(--subdiv catmull-clark --subdiv-level 1)
  lit=(--view iso --size 384x384 --spp 16 --shading lambert)
  "$bin/uv2oct" -q "$bottle" "${sub[@]}" --map baseColor,normal -o "$tmp/bottle.{role}.oct" || fail "uv2oct bottle"
  "$bin/oct-render" -q "$bottle" "${sub[@]}" --texture-set "$tmp/bottle.{role}.oct" "${lit[@]}" -o "$tmp/bottle.png"
  "$bin/oct-render" -q "$bottle" "${sub[@]}" --uv "${lit[@]}" -o "$tmp/bottle.uv.png"
  p=$(psnr "$tmp/bottle.png" "$tmp/bottle.uv.png")
  echo "WaterBottle at level 1, baseColor and normal textures, lit: $p dB against --uv"
  at_least "$p" 35 || fail "WaterBottle subdivided with its normal map: $p dB from the --uv render"
else
  echo "SKIP: WaterBottle (no ../shared/assets)"
fi

mkdir -p "$tmp/export"
for model in "$tmp/s.gltf" "$here/../../../shared/assets/Avocado/Avocado.gltf"; do
  if [ ! -f "$model" ]; then
    echo "SKIP: $model (no ../shared/assets)"
    continue
  fi
  name=$(basename "$model" .gltf)
  python3 "$here/../tools/gltf_to_obj.py" "$model" "$tmp/export/$name.obj" || fail "export $name"
  "$bin/uv2oct" -q "$model" --depth 8 -o "$tmp/export/$name.gltf.oct" || fail "uv2oct $name.gltf"
  "$bin/uv2oct" -q "$tmp/export/$name.obj" --depth 8 -o "$tmp/export/$name.obj.oct" || fail "uv2oct $name.obj"
  p=$("$bin/oct-diff" "$tmp/export/$name.gltf.oct" "$tmp/export/$name.obj.oct" --mesh "$model" --points 20000 |
    sed -n 's/^psnr: //p')
  echo "$name: texture from the OBJ export vs from the glTF: $p dB"
  at_least "$p" 50 || fail "$name: the OBJ export's texture is $p dB from the glTF's"
done

expect() {  # expect CODE PATTERN TOOL ARGS...
  local code=$1 pattern=$2 tool=$3
  shift 3
  local got=0
  "$bin/$tool" "$@" 2>"$tmp/err.txt" >/dev/null || got=$?
  [ "$got" = "$code" ] || fail "$tool $*: exit $got, wanted $code: $(cat "$tmp/err.txt")"
  [ "$(wc -l <"$tmp/err.txt")" -eq 1 ] || fail "$tool $*: not one line: $(cat "$tmp/err.txt")"
  grep -q -- "$pattern" "$tmp/err.txt" || fail "$tool $*: no '$pattern' in: $(cat "$tmp/err.txt")"
}
mkdir -p "$tmp/bad"
cp "$tmp/cc_baseColor.png" "$tmp/bad/"
obj() { printf '%s\n' "$@" >"$tmp/bad/x.obj"; }
python3 -c "
import math
print('\n'.join('v %f %f 0' % (math.cos(i * 0.02), math.sin(i * 0.02)) for i in range(300)))
print('f ' + ' '.join(str(i + 1) for i in range(300)))" >"$tmp/bad/wide.obj"
expect 1 'a face of 300 corners' uv2oct "$tmp/bad/wide.obj" -o "$tmp/bad/x.oct"
obj 'v 0 0 0' 'v 1 0 0' 'v 0 1 0' 'v 0 0 1' 'v 0 -1 0' 'f 1 2 3' 'f 2 1 4' 'f 1 2 5'
expect 1 'non-manifold' uv2oct "$tmp/bad/x.obj" --subdiv loop -o "$tmp/bad/x.oct"
obj 'v 0 0 0' 'v 1 0 0' 'v 1 1 0' 'v 0 1 0' 'f 1 2 3 4' 't crease 2/1/0 0 2 5'
expect 1 'crease on edge 0-2' uv2oct "$tmp/bad/x.obj" --subdiv catmull-clark -o "$tmp/bad/x.oct"
obj 'v 0 0 0' 'v 1 0 0' 'v 1 1 0' 'f 1 2 7'
expect 1 'past the 3 v' uv2oct "$tmp/bad/x.obj" -o "$tmp/bad/x.oct"
obj 'v 0 0 0' 'v 1 0 0' 'v 1 1 0' 'vt 0 0' 'vt 1 0' 'f 1/1 2/2 3'
expect 1 'vt on 2 of its 3 corners' uv2oct "$tmp/bad/x.obj" -o "$tmp/bad/x.oct"
expect 1 'extras.octex.subdivision' uv2oct "$tmp/badextras.gltf" -o "$tmp/bad/x.oct"
expect 2 'subdiv' uv2oct "$tmp/cc.obj" --subdiv butterfly -o "$tmp/bad/x.oct"
expect 2 'subdiv-level' uv2oct "$tmp/cc.obj" --subdiv loop --subdiv-level 9 -o "$tmp/bad/x.oct"
rm -f "$tmp/bad/x.obj" "$tmp/bad/wide.obj" "$tmp/bad/cc_baseColor.png"
[ -z "$(ls -A "$tmp/bad")" ] || fail "bad input left files: $(ls -A "$tmp/bad")"
echo "subdivision: ok"
