#!/usr/bin/env bash
# oct-render: the sample asset rendered with its uv2oct texture matches the same
# view rendered with --uv (oct-diff PSNR), from .oct and .octr alike; PNG and EXR;
# the same bytes for any --threads; --camera-out / --camera round trip; turntables;
# and the bad inputs of issue 5: an unknown view (exit 2), a missing model (exit 3),
# a camera looking away (an empty image and a warning), a texture of another model
# (a warning), neither --texture nor --uv (exit 2).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
render() { "$bin/oct-render" "$@"; }

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 256
"$bin/uv2oct" "$tmp/s.gltf" -o "$tmp/s.oct"
"$bin/oct-pack" "$tmp/s.oct" -o "$tmp/s.octr"

render "$tmp/s.gltf" --texture "$tmp/s.oct" -o "$tmp/oct.png" --size 256x256 --spp 4 || fail "render .oct"
render "$tmp/s.gltf" --texture "$tmp/s.octr" -o "$tmp/octr.png" --size 256x256 --spp 4 || fail "render .octr"
cmp -s "$tmp/oct.png" "$tmp/octr.png" || fail ".oct and .octr renders differ"
render "$tmp/s.gltf" --uv -o "$tmp/uv.png" --size 256x256 --spp 4 || fail "render --uv"
# The octree texture reproduces the map: gate at 30 dB (RMSE 0.0316).
"$bin/oct-diff" "$tmp/oct.png" "$tmp/uv.png" --max-rmse 0.0316 >"$tmp/diff.txt" || { cat "$tmp/diff.txt" >&2; fail "octree render vs --uv render under 30 dB"; }
grep -q '^psnr: ' "$tmp/diff.txt" || fail "oct-diff printed no psnr"

# A map with alpha (straight, as PNG and glTF store it) renders its stored
# colours both ways: --uv does not premultiply them (a quad of one colour,
# RGB 200 100 50, alpha 64).
python3 - "$tmp" <<'PY'
import base64, json, struct, sys, zlib
tmp = sys.argv[1]
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
rows = b"".join(b"\0" + bytes([200, 100, 50, 64]) * 8 for _ in range(8))
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 8, 8, 8, 6, 0, 0, 0)) +
       chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
open(f"{tmp}/alpha.png", "wb").write(png)
pos = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
uv = [(0, 1), (1, 1), (1, 0), (0, 0)]
blob = b"".join(struct.pack("<3f", *v) for v in pos) + b"".join(struct.pack("<2f", *v) for v in uv) + \
    struct.pack("<6H", 0, 1, 2, 0, 2, 3)
doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
       "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
       "materials": [{"alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
       "textures": [{"source": 0}], "images": [{"uri": "alpha.png"}],
       "buffers": [{"byteLength": len(blob),
                    "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
       "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                       {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                       {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
       "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                      "min": [0, 0, 0], "max": [1, 1, 0]},
                     {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                     {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]}
json.dump(doc, open(f"{tmp}/alpha.gltf", "w"))
PY
"$bin/uv2oct" "$tmp/alpha.gltf" -o "$tmp/alpha.oct" --depth 5 -q || fail "uv2oct of the alpha quad"
render "$tmp/alpha.gltf" --texture "$tmp/alpha.oct" -o "$tmp/alpha_oct.png" --view front --size 32x32 --spp 1 \
  --shading unlit || fail "render the alpha quad's texture"
render "$tmp/alpha.gltf" --uv -o "$tmp/alpha_uv.png" --view front --size 32x32 --spp 1 --shading unlit ||
  fail "render the alpha quad --uv"
"$bin/oct-diff" "$tmp/alpha_oct.png" "$tmp/alpha_uv.png" --max-rmse 0.004 >"$tmp/diff.txt" ||
  { cat "$tmp/diff.txt" >&2; fail "a map with alpha: --uv and the texture show other colours"; }

# Determinism, EXR output, lambert shading, turntable and camera files.
render "$tmp/s.gltf" --texture "$tmp/s.octr" -o "$tmp/t1.png" --size 96x64 --spp 3 --threads 1 --shading lambert
render "$tmp/s.gltf" --texture "$tmp/s.octr" -o "$tmp/t2.png" --size 96x64 --spp 3 --threads 2 --shading lambert
cmp -s "$tmp/t1.png" "$tmp/t2.png" || fail "renders differ with --threads"
render "$tmp/s.gltf" --uv -o "$tmp/u.exr" --size 32x32 --spp 1 || fail "EXR output"
[ -s "$tmp/u.exr" ] || fail "no EXR written"
render "$tmp/s.gltf" --uv -o "$tmp/v.png" --view front --size 64x48 --spp 1 --camera-out "$tmp/cam.json" || fail "camera-out"
render "$tmp/s.gltf" --uv -o "$tmp/w.png" --camera "$tmp/cam.json" --spp 1 || fail "--camera"
cmp -s "$tmp/v.png" "$tmp/w.png" || fail "rendering from the saved camera differs"
render "$tmp/s.gltf" --uv -o "$tmp/turn.png" --turntable 3 --size 32x32 --spp 1 || fail "turntable"
for f in 0000 0001 0002; do [ -s "$tmp/turn.$f.png" ] || fail "turntable frame $f missing"; done
cmp -s "$tmp/turn.0000.png" "$tmp/turn.0001.png" && fail "turntable frames are identical"

# Bad input.
set +e
render "$tmp/s.gltf" --uv -o "$tmp/x.png" --view sideways 2>"$tmp/err"; [ $? -eq 2 ] || fail "unknown view: not exit 2"
grep -q "sideways" "$tmp/err" || fail "unknown view: the message does not name it"
render "$tmp/missing.gltf" --uv -o "$tmp/x.png" 2>"$tmp/err"; [ $? -eq 3 ] || fail "missing model: not exit 3"
render "$tmp/s.gltf" -o "$tmp/x.png" 2>"$tmp/err"; [ $? -eq 2 ] || fail "no --texture nor --uv: not exit 2"
[ -e "$tmp/x.png" ] && fail "a failed run left an image"
printf '{"position":[0,0,5],"target":[0,0,9],"up":[0,1,0],"yfov_deg":30,"width":16,"height":16}' >"$tmp/away.json"
render "$tmp/s.gltf" --uv -o "$tmp/away.png" --camera "$tmp/away.json" --spp 1 2>"$tmp/err"; [ $? -eq 0 ] || fail "camera looking away: not exit 0"
grep -q "sees none of the model" "$tmp/err" || fail "camera looking away: no warning"
printf '{"position":[0,0,0],"target":[0,0,-1],"up":[0,1,0],"yfov_deg":60,"width":16,"height":16}' >"$tmp/inside.json"
render "$tmp/s.gltf" --uv -o "$tmp/inside.png" --camera "$tmp/inside.json" --spp 1 2>"$tmp/err"; [ $? -eq 0 ] || fail "camera inside: not exit 0"
grep -q "inside the model" "$tmp/err" || fail "camera inside the model: no warning"
render "$tmp/s.gltf" --uv -o "$tmp/x.png" --gltf-camera 0 2>"$tmp/err"; [ $? -eq 1 ] || fail "a glTF camera the model lacks: not exit 1"
"$bin/oct-procedural" --depth 4 -o "$tmp/sphere.oct"
render "$tmp/s.gltf" --texture "$tmp/sphere.oct" -o "$tmp/y.png" --size 16x16 --spp 1 2>"$tmp/err"; [ $? -eq 0 ] || fail "foreign texture: not exit 0"
grep -q "outside the texture's root cube\|has no colour" "$tmp/err" || fail "foreign texture: no warning"
set -e

# A posed, skinned model keeps its texture: CesiumMan at --frame 1.0 (skipped without the assets).
cesium=../shared/assets/CesiumMan/CesiumMan.gltf
if [ -f "$cesium" ]; then
  "$bin/uv2oct" "$cesium" --match-texels -q -o "$tmp/cm.oct"
  # --filter point: --uv looks its maps up at points too (no derivatives), so the two compare look-ups.
  render "$cesium" --texture "$tmp/cm.oct" --frame 1.0 -o "$tmp/cm_oct.png" --size 256x256 --spp 4 --view iso \
    --filter point
  render "$cesium" --uv --frame 1.0 -o "$tmp/cm_uv.png" --size 256x256 --spp 4 --view iso
  render "$cesium" --uv -o "$tmp/cm_rest.png" --size 256x256 --spp 4 --view iso
  cmp -s "$tmp/cm_uv.png" "$tmp/cm_rest.png" && fail "--frame 1.0 renders the rest pose"
  # 35 dB: RMSE 0.0178.
  "$bin/oct-diff" "$tmp/cm_oct.png" "$tmp/cm_uv.png" --max-rmse 0.0178 >"$tmp/cm.txt" ||
    { cat "$tmp/cm.txt" >&2; fail "posed CesiumMan: octree render vs --uv under 35 dB"; }
  render "$cesium" --uv --frame 99 -o "$tmp/cm_late.png" --size 16x16 --spp 1 2>"$tmp/err" || fail "--frame 99"
  grep -q "clamped" "$tmp/err" || fail "a frame past the animation's end: no warning"
fi
# --filter: mip (the default) and point differ, mip gives the same bytes for any
# --threads and from the .oct (mip values computed in memory) as from the .octr; a
# bad filter name, or --filter with --uv, is a usage error; --json names the filter.
render "$tmp/s.gltf" --texture "$tmp/s.oct" -o "$tmp/f_mip.png" --size 64x64 --spp 1 --filter mip -j1 --json \
  >"$tmp/f.json" || fail "--filter mip"
grep -q '"filter": "mip"' "$tmp/f.json" || fail "--json lacks the filter: $(cat "$tmp/f.json")"
grep -q '"mip_values_computed": [1-9]' "$tmp/f.json" || fail "--json: no mip values computed for a .oct"
render "$tmp/s.gltf" --texture "$tmp/s.octr" -o "$tmp/f_mip2.png" --size 64x64 --spp 1 -j2 || fail "default filter"
cmp -s "$tmp/f_mip.png" "$tmp/f_mip2.png" || fail "mip: .oct -j1 and .octr -j2 (the default) differ"
render "$tmp/s.gltf" --texture "$tmp/s.oct" -o "$tmp/f_point.png" --size 64x64 --spp 1 --filter point ||
  fail "--filter point"
cmp -s "$tmp/f_mip.png" "$tmp/f_point.png" && fail "--filter mip and point give the same far image"
for bad in "--filter box" "--filter Mip"; do
  rc=0
  render "$tmp/s.gltf" --texture "$tmp/s.oct" -o "$tmp/f_bad.png" $bad 2>"$tmp/err" || rc=$?
  [ "$rc" = 2 ] || fail "$bad: exit $rc, wanted 2"
  grep -q 'filter' "$tmp/err" || fail "$bad: message lacks the flag: $(cat "$tmp/err")"
  [ -e "$tmp/f_bad.png" ] && fail "$bad left an image"
done
rc=0
render "$tmp/s.gltf" --uv --filter point -o "$tmp/f_bad.png" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] || fail "--uv --filter: exit $rc, wanted 2"
multi=../shared/assets/MultiUVTest/MultiUVTest.gltf
if [ -f "$multi" ]; then  # the model's own camera, by index and by name
  render "$multi" --uv --gltf-camera 0 -o "$tmp/g0.png" --size 32x32 --spp 1 || fail "--gltf-camera 0"
  render "$multi" --uv --gltf-camera Camera -o "$tmp/g1.png" --size 32x32 --spp 1 || fail "--gltf-camera Camera"
  cmp -s "$tmp/g0.png" "$tmp/g1.png" || fail "the glTF camera by index and by name differ"
fi
echo "oct_render: ok"
