#!/usr/bin/env bash
# Parts in texture space (DESIGN.md §1, issue 12): on generated models of two
# textured squares (meshes "Face" and "Visor", materials "FaceMat" and
# "VisorMat", both mapping the sample asset's PNG):
#  - a visor 0.4 of a cell above the face: the conflict report names it with
#    --parts none and reports nothing with --parts material;
#  - a texture made --parts mesh, rendered with the model whose meshes were
#    renamed: exit 1 naming the missing part, no image written;
#  - the same model re-triangulated (every square cut into 8 triangles, the
#    vertices in another order) renders with the original's texture as the
#    original does (>= 35 dB): parts are matched by name, not triangle order;
#  - parts already far apart: --parts material renders as --parts none (>= 50 dB).
# (The squares of a model are a face, a visor and a back: see model.py.)
# Usage: parts.sh BIN_DIR
set -euo pipefail
bin=${1:?usage: parts.sh BIN_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/octex-sample-asset" -o "$tmp/sample.gltf" --size 256 -q
# model.py OUT.gltf FACE_Z GAP_Z FAR_X SPLIT MESH_SUFFIX: unit squares in x, y:
# the face at FACE_Z, the visor GAP_Z above it (shifted FAR_X along x), and a
# back (FaceMat too) at z = 1, so that the root cube, centred on the model,
# has a cell boundary at z = 0 rather than between the face and the visor.
# Each square SPLIT: 1, two triangles; 2, eight (a centre vertex, the ring of
# corners and mid-edges the other way round).
cat >"$tmp/model.py" <<'PY'
import base64, json, struct, sys
out, face, gap, far = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
split, suffix = int(sys.argv[5]), sys.argv[6]
def square(z, dx, mirror):  # mirror: the map mirrored in u (the visor shows other colours than the face)
    corners = [(0, 0), (1, 0), (1, 1), (0, 1)]
    mapped = lambda x, y: (1 - x if mirror else x, 1 - y)
    if split == 1:
        pos = [(x + dx, y, z) for x, y in corners]
        uv = [mapped(x, y) for x, y in corners]
        return pos, uv, [0, 1, 2, 0, 2, 3]
    ring = [(0, 0), (0.5, 0), (1, 0), (1, 0.5), (1, 1), (0.5, 1), (0, 1), (0, 0.5)][::-1]
    pts = [(0.5, 0.5)] + ring
    pos = [(x + dx, y, z) for x, y in pts]
    uv = [mapped(x, y) for x, y in pts]
    idx = []
    for i in range(8):  # counter-clockwise seen from +z: the ring runs clockwise, so swap
        idx += [0, 1 + (i + 1) % 8, 1 + i]
    return pos, uv, idx
blob, views, accessors, meshes = b"", [], [], []
def add(data, fmt, count, kind, comp, target, minmax=None):
    global blob
    while len(blob) % 4: blob += b"\0"
    views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
    blob += data
    a = {"bufferView": len(views) - 1, "componentType": comp, "count": count, "type": kind}
    if minmax: a["min"], a["max"] = minmax
    accessors.append(a)
    return len(accessors) - 1
for name, z, dx, m in [("Face", face, 0.0, 0), ("Visor", face + gap, far, 1), ("Back", 1.0, 0.0, 0)]:
    pos, uv, idx = square(z, dx, name == "Visor")
    p = add(b"".join(struct.pack("<3f", *v) for v in pos), "", len(pos), "VEC3", 5126, 34962,
            ([min(v[i] for v in pos) for i in range(3)], [max(v[i] for v in pos) for i in range(3)]))
    t = add(b"".join(struct.pack("<2f", *v) for v in uv), "", len(uv), "VEC2", 5126, 34962)
    i = add(b"".join(struct.pack("<H", v) for v in idx), "", len(idx), "SCALAR", 5123, 34963)
    meshes.append({"name": name + suffix, "primitives": [{"attributes": {"POSITION": p, "TEXCOORD_0": t},
                                                          "indices": i, "material": m}]})
doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1, 2]}],
       "nodes": [{"mesh": 0}, {"mesh": 1}, {"mesh": 2}], "meshes": meshes,
       "materials": [{"name": n, "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}
                     for n in ("FaceMat", "VisorMat")],
       "textures": [{"source": 0}], "images": [{"uri": "sample_baseColor.png"}],
       "buffers": [{"byteLength": len(blob),
                    "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
       "bufferViews": views, "accessors": accessors}
json.dump(doc, open(out, "w"))
PY
# The face 0.3 and the visor 0.7 of a cell of depth 6 above z = 0, in the same
# layer of cells (the cube around the unit cube: edge 1 / (1 - 2/64)).
cell=$(python3 -c "print(1 / (1 - 2 / 64) / 64)")
face=$(python3 -c "print(0.3 * $cell)")
gap=$(python3 -c "print(0.4 * $cell)")
python3 "$tmp/model.py" "$tmp/close.gltf" "$face" "$gap" 0 1 ""
python3 "$tmp/model.py" "$tmp/renamed.gltf" "$face" "$gap" 0 1 "-renamed"
python3 "$tmp/model.py" "$tmp/retriangulated.gltf" "$face" "$gap" 0 2 ""
python3 "$tmp/model.py" "$tmp/apart.gltf" "$face" 0 3 1 ""

# The conflict report, in words and in --json.
for parts in none material; do
  "$bin/uv2oct" "$tmp/close.gltf" --depth 6 --parts $parts -o "$tmp/$parts.oct" 2>"$tmp/$parts.err" ||
    fail "uv2oct --parts $parts: $(cat "$tmp/$parts.err")"
  "$bin/uv2oct" "$tmp/close.gltf" --depth 6 --parts $parts -o "$tmp/$parts.oct" --json >"$tmp/$parts.json" 2>/dev/null ||
    fail "uv2oct --parts $parts --json"
done
grep -q "conflict: the model: .* (try --parts material)" "$tmp/none.err" || fail "no conflict reported: $(cat "$tmp/none.err")"
if grep -q "conflict" "$tmp/material.err"; then fail "conflicts reported with the parts apart: $(cat "$tmp/material.err")"; fi
python3 - "$tmp/none.json" "$tmp/material.json" <<'PY'
import json, sys
none, material = (json.load(open(f)) for f in sys.argv[1:])
assert len(none["parts"]) == 1 and none["parts"][0]["conflict_share"] > 0.4, none["parts"]
assert [p["name"] for p in material["parts"]] == ["FaceMat", "VisorMat"], material["parts"]
assert all(p["conflict_share"] == 0 for p in material["parts"]), material["parts"]
assert any(p["translation"] != [0, 0, 0] for p in material["parts"]), material["parts"]
print("conflict share: --parts none", round(none["parts"][0]["conflict_share"], 3), "; --parts material 0")
PY

# A texture by mesh, rendered with renamed meshes: refused naming the part.
"$bin/uv2oct" "$tmp/close.gltf" --depth 6 --parts mesh -o "$tmp/mesh.oct" -q || fail "uv2oct --parts mesh"
set +e
"$bin/oct-render" "$tmp/renamed.gltf" --texture "$tmp/mesh.oct" -o "$tmp/renamed.png" --size 64x64 --spp 1 \
  2>"$tmp/err"
code=$?
set -e
[ "$code" = 1 ] || fail "renamed meshes: exit $code, wanted 1"
[ "$(wc -l <"$tmp/err")" = 1 ] || fail "renamed meshes: not one line: $(cat "$tmp/err")"
grep -q "'Face-renamed' is not one of the texture's parts" "$tmp/err" || fail "renamed meshes: $(cat "$tmp/err")"
[ ! -e "$tmp/renamed.png" ] || fail "renamed meshes: an image was written"

# Re-triangulated: the same surface, other triangles, the same texture space.
render() {  # render MODEL TEXTURE OUT
  "$bin/oct-render" "$1" --texture "$2" -o "$3" --view iso --size 256x256 --spp 4 --filter point -q
}
render "$tmp/close.gltf" "$tmp/material.oct" "$tmp/original.png"
render "$tmp/retriangulated.gltf" "$tmp/material.oct" "$tmp/retriangulated.png"
psnr=$("$bin/oct-diff" "$tmp/original.png" "$tmp/retriangulated.png" | sed -n 's/^psnr: //p')
python3 -c "import sys; p = float(sys.argv[1]); sys.exit(0 if p >= 35 else 1)" "$psnr" ||
  fail "re-triangulated model: $psnr dB against the original's render"
echo "re-triangulated model: $psnr dB"

# Parts already apart keep their place: the textures and renders agree.
"$bin/uv2oct" "$tmp/apart.gltf" --depth 6 --parts material -o "$tmp/apart_material.oct" -q
"$bin/uv2oct" "$tmp/apart.gltf" --depth 6 --parts none -o "$tmp/apart_none.oct" -q
render "$tmp/apart.gltf" "$tmp/apart_material.oct" "$tmp/apart_material.png"
render "$tmp/apart.gltf" "$tmp/apart_none.oct" "$tmp/apart_none.png"
psnr=$("$bin/oct-diff" "$tmp/apart_material.png" "$tmp/apart_none.png" | sed -n 's/^psnr: //p')
python3 -c "import sys; p = float(sys.argv[1]); sys.exit(0 if p >= 50 else 1)" "$psnr" ||
  fail "parts already apart: $psnr dB between --parts material and --parts none"
echo "parts already apart: $psnr dB"
echo "parts: all checks passed"
