#!/usr/bin/env bash
# The glTF and image readers against hostile models (issue 9 items 1, 3, 4, 11,
# 12, 13, 15), every model generated here from the sample asset: deep JSON
# nesting, device and FIFO paths, huge accessor counts, the tinygltf "." search
# path, unimplemented required extensions, versions, negative and mistyped
# fields, attribute formats, NaN joint weights, truncated JPEG and PNG maps,
# all-degenerate geometry, paths outside the model's folder (and
# --allow-outside-paths), and maps embedded in a .glb or a data URI (uv2oct and
# oct-render --uv give the same result as with the map as a file).
# Each refusal: exit 1, exactly one line on stderr naming the model and the
# field or file at fault, no output left; `timeout` turns a hang into a failure.
set -euo pipefail
bin=$(cd "$1" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 64 >/dev/null
[ -f "$tmp/s.bin" ] && [ -f "$tmp/s_baseColor.png" ] || fail "the sample asset is not s.gltf + s.bin + s_baseColor.png"
"$bin/uv2oct" "$tmp/s.gltf" -o "$tmp/ref.oct" --depth 6 2>/dev/null || fail "the sample asset does not convert"

# Tools run under an address-space cap, so an allocation sized from a lying count
# fails; sanitizer builds reserve more than that up front, so they run uncapped.
cap=1500000
(ulimit -v "$cap"; "$bin/uv2oct" --version) >/dev/null 2>&1 || cap=unlimited

# expect CODE WHAT PATTERN TOOL ARGS...: exit CODE, one stderr line matching PATTERN, no output left.
expect() {
    local code=$1 what=$2 pattern=$3 tool=$4
    shift 4
    rm -f "$tmp/out.oct" "$tmp/out.png"
    local rc=0
    (ulimit -v "$cap"; timeout 60 "$bin/$tool" "$@" >"$tmp/stdout" 2>"$tmp/stderr") || rc=$?
    [ "$rc" = "$code" ] || fail "$what ($tool): exit $rc, wanted $code: $(cat "$tmp/stderr")"
    [ "$(wc -l <"$tmp/stderr")" = 1 ] || fail "$what ($tool): wanted one line on stderr, got: $(cat "$tmp/stderr")"
    grep -Eq -- "$pattern" "$tmp/stderr" || fail "$what ($tool): '$pattern' not in: $(cat "$tmp/stderr")"
    [ ! -e "$tmp/out.oct" ] && [ ! -e "$tmp/out.png" ] || fail "$what ($tool): output left behind"
}
# bad WHAT MODEL PATTERN [TOOLS...]: refused by uv2oct (and each tool named: render info diff).
bad() {
    local what=$1 model=$2 pattern=$3
    shift 3
    expect 1 "$what" "$pattern" uv2oct "$model" -o "$tmp/out.oct" --depth 6
    local t
    for t in "$@"; do
        case $t in
        render) expect 1 "$what" "$pattern" oct-render "$model" --uv -o "$tmp/out.png" --size 16x16 --spp 1 ;;
        info) expect 1 "$what" "$pattern" oct-info "$tmp/ref.oct" --compare-2d "$model" ;;
        diff) expect 1 "$what" "$pattern" oct-diff "$tmp/ref.oct" "$tmp/ref.oct" --mesh "$model" --points 100 ;;
        esac
    done
}
# variant NAME PYTHON: $tmp/NAME/s.gltf, the sample asset with the python
# statements applied to its JSON `d` (the .bin and the map copied beside it).
variant() {
    rm -rf "${tmp:?}/$1"
    mkdir "$tmp/$1"
    cp "$tmp/s.bin" "$tmp/s_baseColor.png" "$tmp/$1/"
    python3 - "$tmp/s.gltf" "$tmp/$1/s.gltf" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(d, open(sys.argv[2], "w"))
PY
}
# glb GLTF OUT [VERSION [MEMBER]]: the model as a .glb, its buffer and map
# inside; MEMBER (JSON text, "name": value) is added to the JSON chunk.
glb() {
    python3 - "$1" "$2" "${3:-2}" "${4:-}" <<'PY'
import json, os, struct, sys
d = json.load(open(sys.argv[1]))
base = os.path.dirname(sys.argv[1])
pad = lambda b, c: b + c * ((4 - len(b) % 4) % 4)
body = pad(open(os.path.join(base, d["buffers"][0]["uri"]), "rb").read(), b"\0")
png = open(os.path.join(base, d["images"][0]["uri"]), "rb").read()
d["bufferViews"].append({"buffer": 0, "byteOffset": len(body), "byteLength": len(png)})
body = pad(body + png, b"\0")
d["images"][0] = {"bufferView": len(d["bufferViews"]) - 1, "mimeType": "image/png"}
d["buffers"] = [{"byteLength": len(body)}]
js = json.dumps(d)
if sys.argv[4]:
    js = js[:-1] + ", " + sys.argv[4] + "}"
js = pad(js.encode(), b" ")
out = b"glTF" + struct.pack("<II", int(sys.argv[3]), 28 + len(js) + len(body))
out += struct.pack("<I", len(js)) + b"JSON" + js + struct.pack("<I", len(body)) + b"BIN\0" + body
open(sys.argv[2], "wb").write(out)
PY
}
all="render info diff"

# 1. Nesting deep enough to overflow tinygltf's recursion; a string full of
# brackets is not nesting.
# (Spliced in as text: Python's own json module cannot nest that deep.)
nested=$(python3 -c 'print("\"extras\": " + "[" * 20000 + "]" * 20000)')
variant deep ''
python3 - "$tmp/deep/s.gltf" "$nested" <<'PY'
import sys
text = open(sys.argv[1]).read().rstrip()
open(sys.argv[1], "w").write(text[:-1] + ", " + sys.argv[2] + "}")
PY
bad "20,000 nested arrays" "$tmp/deep/s.gltf" "s\.gltf: the JSON nests .* deeper than 256" $all
glb "$tmp/s.gltf" "$tmp/deep.glb" 2 "$nested"
bad "20,000 nested arrays in a .glb" "$tmp/deep.glb" "deep\.glb: the JSON nests .* deeper than 256" render
variant brackets 'd["extras"] = {"text": "[{\"" * 5000}'
"$bin/uv2oct" "$tmp/brackets/s.gltf" -o "$tmp/brackets/o.oct" --depth 6 2>/dev/null || fail "brackets inside a string refused"

# 3. Buffer and map paths that are devices or FIFOs (inside the folder, by a link).
variant devmap ''
ln -sf /dev/zero "$tmp/devmap/s_baseColor.png"
bad "map linked to /dev/zero" "$tmp/devmap/s.gltf" "s\.gltf: .*s_baseColor\.png: is not a regular file" $all
variant devbin ''
ln -sf /dev/zero "$tmp/devbin/s.bin"
bad "buffer linked to /dev/zero" "$tmp/devbin/s.gltf" "s\.gltf: .*s\.bin: is not a regular file" $all
variant fifomap ''
rm "$tmp/fifomap/s_baseColor.png" && mkfifo "$tmp/fifomap/s_baseColor.png"
bad "map that is a FIFO" "$tmp/fifomap/s.gltf" "s_baseColor\.png: is not a regular file" render
variant devabs 'd["images"][0]["uri"] = "/dev/zero"'
expect 1 "map URI /dev/zero, outside paths allowed" "s\.gltf: /dev/zero: is not a regular file" \
    uv2oct "$tmp/devabs/s.gltf" -o "$tmp/out.oct" --allow-outside-paths
expect 1 "model that is a device" "is not a regular file" uv2oct /dev/zero -o "$tmp/out.oct"

# 4. Counts checked against their bytes before allocating (1.5 GB of address
# space here: 2e8 VEC3 doubles would need 4.8 GB).
variant count 'd["accessors"][0]["count"] = 200000000'
bad "count 2e8 in a buffer view" "$tmp/count/s.gltf" "accessor 0: 200000000 elements point outside buffer 0" $all
variant countnoview 'd["accessors"][0]["count"] = 200000000; del d["accessors"][0]["bufferView"]'
bad "count 2e8 without a buffer view" "$tmp/countnoview/s.gltf" \
    "accessor 0: 200000000 elements without a buffer view exceed the [0-9]+ bytes of the file's buffers" $all
# tinygltf's "." search path: a buffer missing beside the model is not read from the current folder.
variant nobin '' && rm "$tmp/nobin/s.bin"
(cd "$tmp" && expect 1 "buffer found only in the current folder" "nobin/s\.gltf: .*s\.bin" \
    uv2oct nobin/s.gltf -o "$tmp/out.oct")

# 11. Accepted before, refused now: one line naming the model and the field.
variant draco 'd["extensionsRequired"] = ["KHR_draco_mesh_compression"]; d["extensionsUsed"] = d["extensionsRequired"]'
bad "Draco required" "$tmp/draco/s.gltf" "s\.gltf: extensionsRequired\[0\]: \"KHR_draco_mesh_compression\" is not implemented" $all
variant meshopt 'd["extensionsRequired"] = ["KHR_texture_transform", "EXT_meshopt_compression"]'
bad "meshopt required" "$tmp/meshopt/s.gltf" "extensionsRequired\[1\]: \"EXT_meshopt_compression\""
variant unknownext 'd["extensionsRequired"] = ["ACME_unknown"]'
bad "unknown extension required" "$tmp/unknownext/s.gltf" "extensionsRequired\[0\]: \"ACME_unknown\""
variant transform 'd["extensionsRequired"] = ["KHR_texture_transform"]; d["extensionsUsed"] = ["KHR_texture_transform"]'
"$bin/uv2oct" "$tmp/transform/s.gltf" -o "$tmp/transform/o.oct" --depth 6 2>/dev/null || fail "KHR_texture_transform required: refused"
variant v3 'd["asset"]["version"] = "3.0"'
bad "asset.version 3.0" "$tmp/v3/s.gltf" "asset\.version: \"3\.0\" is not a glTF 2\.x version" $all
variant minv 'd["asset"]["minVersion"] = "2.1"'
bad "asset.minVersion 2.1" "$tmp/minv/s.gltf" "asset\.minVersion: \"2\.1\""
variant v21 'd["asset"]["version"] = "2.1"'
"$bin/uv2oct" "$tmp/v21/s.gltf" -o "$tmp/v21/o.oct" --depth 6 2>/dev/null || fail "asset.version 2.1 refused"
glb "$tmp/s.gltf" "$tmp/v3.glb" 3
bad "GLB container version 3" "$tmp/v3.glb" "v3\.glb: GLB: container version 3 is not 2" render
variant negoffset 'd["accessors"][1]["byteOffset"] = -4'
bad "negative byteOffset" "$tmp/negoffset/s.gltf" "accessors\[1\]\.byteOffset: -4 is not a byte offset" $all
variant negviewoffset 'd["bufferViews"][0]["byteOffset"] = -12'
bad "negative buffer view byteOffset" "$tmp/negviewoffset/s.gltf" "bufferViews\[0\]\.byteOffset: -12"
variant negstride 'd["bufferViews"][0]["byteStride"] = -12'
bad "negative byteStride" "$tmp/negstride/s.gltf" "bufferViews\[0\]\.byteStride: -12 is not a byte stride"
variant negmaterial 'd["meshes"][0]["primitives"][0]["material"] = -2'
bad "negative material" "$tmp/negmaterial/s.gltf" "meshes\[0\]\.primitives\[0\]\.material: -2 is not an index" $all
variant negindices 'd["meshes"][0]["primitives"][0]["indices"] = -1'
bad "negative indices" "$tmp/negindices/s.gltf" "primitives\[0\]\.indices: -1 is not an index"
variant negattr 'd["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = -1'
bad "negative POSITION" "$tmp/negattr/s.gltf" "attributes\.POSITION: -1 is not an index"
variant negsource 'd["textures"][0]["source"] = -1'
bad "negative texture source" "$tmp/negsource/s.gltf" "textures\[0\]\.source: -1"
variant wrap 'd["samplers"][0]["wrapS"] = 12345'
bad "unknown wrapS" "$tmp/wrap/s.gltf" "samplers\[0\]\.wrapS: 12345 is not a glTF 2\.0 value" $all
variant filter 'd["samplers"][0]["minFilter"] = 1'
bad "unknown minFilter" "$tmp/filter/s.gltf" "samplers\[0\]\.minFilter: 1 is not"
variant matrix15 'd["nodes"][0]["matrix"] = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0]'
bad "15-element matrix" "$tmp/matrix15/s.gltf" "nodes\[0\]\.matrix: .* is not an array of 16 numbers" $all
variant translation 'd["nodes"][0]["translation"] = [1, 2]'
bad "2-element translation" "$tmp/translation/s.gltf" "nodes\[0\]\.translation: .* is not an array of 3 numbers"
variant rotation 'd["nodes"][0]["rotation"] = [0, 0, 1]'
bad "3-element rotation" "$tmp/rotation/s.gltf" "nodes\[0\]\.rotation: .* is not an array of 4 numbers"
variant scale 'd["nodes"][0]["scale"] = [1, 1, 1, 1]'
bad "4-element scale" "$tmp/scale/s.gltf" "nodes\[0\]\.scale: .* is not an array of 3 numbers"
variant matrixstr 'd["nodes"][0]["matrix"] = "identity"'
bad "a string for a matrix" "$tmp/matrixstr/s.gltf" "nodes\[0\]\.matrix: \"identity\" is not an array of 16 numbers"
variant trsstr 'd["nodes"][0]["translation"] = ["1", "2", "3"]'
bad "strings in a translation" "$tmp/trsstr/s.gltf" "nodes\[0\]\.translation: "
variant factorstr 'd["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = "red"'
bad "a string for baseColorFactor" "$tmp/factorstr/s.gltf" "materials\[0\]\.pbrMetallicRoughness\.baseColorFactor: \"red\""
variant metalstr 'd["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = "0"'
bad "a string for metallicFactor" "$tmp/metalstr/s.gltf" "pbrMetallicRoughness\.metallicFactor: \"0\" is not a number"
variant posushort 'd["accessors"][0]["componentType"] = 5123'
bad "POSITION as UNSIGNED_SHORT" "$tmp/posushort/s.gltf" \
    "POSITION: accessor 0 is UNSIGNED_SHORT, not FLOAT \(integer types need KHR_mesh_quantization" $all
variant posquant 'd["accessors"][0]["componentType"] = 5123; d["extensionsUsed"] = d["extensionsRequired"] = ["KHR_mesh_quantization"]'
"$bin/uv2oct" "$tmp/posquant/s.gltf" -o "$tmp/posquant/o.oct" --depth 4 2>"$tmp/err" ||
    fail "POSITION as UNSIGNED_SHORT with KHR_mesh_quantization: $(cat "$tmp/err")"
variant uvuint 'd["accessors"][2]["componentType"] = 5125'
bad "TEXCOORD_0 as UNSIGNED_INT" "$tmp/uvuint/s.gltf" "TEXCOORD_0: accessor 2 is UNSIGNED_INT, not FLOAT" render
variant uvbyte 'd["accessors"][2]["componentType"] = 5121'
bad "TEXCOORD_0 as UNSIGNED_BYTE, not normalized" "$tmp/uvbyte/s.gltf" "TEXCOORD_0: accessor 2 is UNSIGNED_BYTE, not"
# NaN joint weights: a skin over one joint node, JOINTS_0 zeros, WEIGHTS_0 NaN, in a data URI.
variant nanweights '
import base64, struct
n = d["accessors"][0]["count"]
data = bytes(4 * n) + struct.pack("<f", float("nan")) * (4 * n)
d["buffers"].append({"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()})
d["bufferViews"] += [{"buffer": 1, "byteLength": 4 * n}, {"buffer": 1, "byteOffset": 4 * n, "byteLength": 16 * n}]
d["accessors"] += [{"bufferView": 4, "componentType": 5121, "count": n, "type": "VEC4"},
                   {"bufferView": 5, "componentType": 5126, "count": n, "type": "VEC4"}]
d["meshes"][0]["primitives"][0]["attributes"].update({"JOINTS_0": 4, "WEIGHTS_0": 5})
d["nodes"][0]["skin"] = 0
d["nodes"].append({"name": "joint"})
d["skins"] = [{"joints": [1]}]'
bad "NaN joint weights" "$tmp/nanweights/s.gltf" "WEIGHTS_0 of vertex 0 is not finite" $all
# A JPEG map cut in half: libjpeg decodes it grey-filled without an error.
variant jpeg 'd["images"][0]["uri"] = "s.jpg"'
oiiotool "$tmp/s_baseColor.png" -o "$tmp/jpeg/s.jpg" || fail "oiiotool cannot write a JPEG"
"$bin/uv2oct" "$tmp/jpeg/s.gltf" -o "$tmp/jpeg/o.oct" --depth 6 2>"$tmp/err" || fail "JPEG map: $(cat "$tmp/err")"
size=$(stat -c %s "$tmp/jpeg/s.jpg")
head -c $((size / 2)) "$tmp/jpeg/s.jpg" >"$tmp/jpeg/half" && mv "$tmp/jpeg/half" "$tmp/jpeg/s.jpg"
bad "JPEG map cut in half" "$tmp/jpeg/s.gltf" "s\.jpg: truncated JPEG: the data ends before its end-of-image marker" render
# Every triangle degenerate (the positions on one line): nothing to texture.
variant degenerate ''
python3 - "$tmp/degenerate/s.bin" "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["accessors"][0]["count"])' "$tmp/s.gltf")" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
for i in range(int(sys.argv[2])):
    struct.pack_into("<fff", b, 12 * i, float(i), 0.0, 0.0)
open(sys.argv[1], "wb").write(b)
PY
bad "every triangle degenerate" "$tmp/degenerate/s.gltf" "s\.gltf: no surface to texture"

# 15. One line, exit 1, for a bad map in uv2oct and oct-render --uv alike (libpng prints nothing).
variant pngcut ''
head -c 2500 "$tmp/s_baseColor.png" >"$tmp/pngcut/s_baseColor.png"
bad "PNG map cut short" "$tmp/pngcut/s.gltf" "s_baseColor\.png: truncated or damaged PNG" render
variant pngcrc ''
python3 - "$tmp/pngcut/../s_baseColor.png" "$tmp/pngcrc/s_baseColor.png" <<'PY'
import sys
b = bytearray(open(sys.argv[1], "rb").read())
b[len(b) // 2] ^= 0x55  # inside the image data: that chunk's CRC no longer matches
open(sys.argv[2], "wb").write(b)
PY
bad "PNG map with a damaged chunk" "$tmp/pngcrc/s.gltf" "s_baseColor\.png: truncated or damaged PNG: chunk .* fails its CRC" render
variant junkmap ''
printf 'this is not an image\n' >"$tmp/junkmap/s_baseColor.png"
bad "map that is not an image" "$tmp/junkmap/s.gltf" "s_baseColor\.png: cannot decode the image" render

# 12. Paths outside the model's folder: refused, naming the URI and the flag; the flag reads them.
mkdir "$tmp/in" && cp "$tmp/s.bin" "$tmp/s_baseColor.png" "$tmp/in/"
outside() {  # outside NAME PYTHON: refused by default by all four tools, read with --allow-outside-paths
    local name=$1
    variant "in/$name" "$2"
    local model=$tmp/in/$name/s.gltf
    bad "$name" "$model" "s\.gltf: (buffers|images)\[0\]\.uri: .* outside the model's folder \(--allow-outside-paths allows it\)" $all
    "$bin/uv2oct" "$model" -o "$tmp/in/$name/o.oct" --depth 6 --allow-outside-paths 2>"$tmp/err" ||
        fail "$name with --allow-outside-paths: uv2oct: $(cat "$tmp/err")"
    "$bin/oct-render" "$model" --uv -o "$tmp/in/$name/o.png" --size 16x16 --spp 1 --allow-outside-paths 2>"$tmp/err" ||
        fail "$name with --allow-outside-paths: oct-render: $(cat "$tmp/err")"
    "$bin/oct-info" "$tmp/ref.oct" --compare-2d "$model" --allow-outside-paths >/dev/null 2>"$tmp/err" ||
        fail "$name with --allow-outside-paths: oct-info: $(cat "$tmp/err")"
    "$bin/oct-diff" "$tmp/ref.oct" "$tmp/ref.oct" --mesh "$model" --points 100 --allow-outside-paths >/dev/null 2>"$tmp/err" ||
        fail "$name with --allow-outside-paths: oct-diff: $(cat "$tmp/err")"
}
outside upimage 'd["images"][0]["uri"] = "../s_baseColor.png"'
outside upbuffer 'd["buffers"][0]["uri"] = "../s.bin"'
outside encoded 'd["images"][0]["uri"] = "%2e%2e/s_baseColor.png"; d["buffers"][0]["uri"] = "%2E%2E/s.bin"'
outside absolute "d['images'][0]['uri'] = '$tmp/s_baseColor.png'"
variant insub 'd["images"][0]["uri"] = "sub/../s_baseColor.png"'
mkdir "$tmp/insub/sub"
"$bin/uv2oct" "$tmp/insub/s.gltf" -o "$tmp/insub/o.oct" --depth 6 2>"$tmp/err" || fail "sub/../ (inside the folder) refused: $(cat "$tmp/err")"
expect 2 "--allow-outside-paths without --compare-2d" "compare-2d" oct-info "$tmp/ref.oct" --allow-outside-paths

# 13. Maps embedded in a .glb or a data URI: the same texture and the same --uv render as the map as a file.
glb "$tmp/s.gltf" "$tmp/s.glb"
variant datauri '
import base64, os
base = os.path.dirname(sys.argv[2])
png = open(os.path.join(base, "s_baseColor.png"), "rb").read()
d["images"][0] = {"uri": "data:image/png;base64," + base64.b64encode(png).decode()}
data = open(os.path.join(base, "s.bin"), "rb").read()
d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()'
rm "$tmp/datauri/s.bin" "$tmp/datauri/s_baseColor.png"
"$bin/oct-render" "$tmp/s.gltf" --uv -o "$tmp/file.png" --size 64x64 --spp 2 2>"$tmp/err" || fail "--uv of the files: $(cat "$tmp/err")"
for model in "$tmp/s.glb" "$tmp/datauri/s.gltf"; do
    name=$(basename "$(dirname "$model")")_$(basename "$model")
    "$bin/uv2oct" "$model" -o "$tmp/$name.oct" --depth 6 2>"$tmp/err" || fail "$name: uv2oct of an embedded map: $(cat "$tmp/err")"
    "$bin/oct-diff" "$tmp/ref.oct" "$tmp/$name.oct" --mesh "$tmp/s.gltf" --points 20000 --json >"$tmp/diff.json" 2>"$tmp/err" ||
        fail "$name: oct-diff: $(cat "$tmp/err")"
    python3 -c 'import json,sys; r = json.load(open(sys.argv[1])); assert r["max_error"] == 0, r' "$tmp/diff.json" ||
        fail "$name: the texture of the embedded map differs from the file's"
    "$bin/oct-render" "$model" --uv -o "$tmp/$name.png" --size 64x64 --spp 2 2>"$tmp/err" ||
        fail "$name: oct-render --uv of an embedded map: $(cat "$tmp/err")"
    cmp -s "$tmp/file.png" "$tmp/$name.png" || fail "$name: the --uv render of the embedded map differs from the file's"
    "$bin/oct-info" "$tmp/ref.oct" --compare-2d "$model" >/dev/null 2>"$tmp/err" || fail "$name: oct-info --compare-2d: $(cat "$tmp/err")"
done
# An embedded map that cannot be decoded: one line, exit 1, for both tools.
variant embeddedjunk '
import base64
d["images"][0] = {"uri": "data:image/png;base64," + base64.b64encode(b"\x89PNG\r\n\x1a\n" + bytes(40)).decode()}'
bad "embedded map cut short" "$tmp/embeddedjunk/s.gltf" "s\.gltf: .*image 0 \(embedded\).*: truncated or damaged PNG" render

echo "gltf_hostile: ok"
