#!/usr/bin/env bash
# oct2atlas (DESIGN.md §8, §12) on the sample asset's texture (uv2oct's defaults):
#  - the glTF it writes (.gltf with its .bin and PNG, and .glb) renders with its own
#    UVs (oct-render --uv) like the model with the octree texture (PSNR >= 35 dB,
#    the same camera); its JSON report adds up; the same bytes for --threads 1 and 2;
#    the Khronos glTF-Validator finds no error (where make deps installed it);
#  - another mesh of the object (every triangle split in three at its centroid) bakes
#    like the original; a part moved off the texture's surface is warned about with
#    its share of the surface;
#  - bad input: --size 0, --padding past the map, an output that is not .gltf/.glb
#    (exit 2); parts the texture lacks, a model without triangles, a file that is not
#    a texture (exit 1, one line); a missing texture (exit 3); nothing written.
# Usage: oct2atlas.sh BIN_DIR
set -euo pipefail
bin=${1:?usage: oct2atlas.sh BIN_DIR}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/octex-sample-asset" -q -o "$tmp/s.gltf" --size 64
"$bin/uv2oct" -q "$tmp/s.gltf" -o "$tmp/s.oct"
"$bin/oct-pack" -q "$tmp/s.oct" -o "$tmp/s.octr"

# psnr A.png B.png: oct-diff's PSNR in dB.
psnr() { "$bin/oct-diff" "$1" "$2" | sed -n 's/^psnr: //p'; }
# at_least VALUE MIN: VALUE ('inf' or a number) >= MIN.
at_least() { python3 -c "import sys; v=sys.argv[1]; sys.exit(0 if v=='inf' or float(v)>=float(sys.argv[2]) else 1)" "$1" "$2"; }
render=(--view iso --size 512x512 --spp 4 --shading unlit)
"$bin/oct-render" -q "$tmp/s.gltf" --texture "$tmp/s.octr" "${render[@]}" -o "$tmp/octree.png"

mkdir -p "$tmp/out"
"$bin/oct2atlas" -q "$tmp/s.octr" --mesh "$tmp/s.gltf" -o "$tmp/out/a.gltf" --json >"$tmp/a.json" ||
  fail "oct2atlas: $(cat "$tmp/a.json")"
for f in a.gltf a.bin a_atlas0.png; do [ -s "$tmp/out/$f" ] || fail "no $f: $(ls "$tmp/out")"; done
python3 - "$tmp/a.json" <<'PY' || fail "report: $(cat "$tmp/a.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["map"] == "baseColor", r["map"]
assert r["charts"] >= 1 and r["maps"] >= 1 and r["size"] > 2 * r["padding"], r
assert r["charts"] == r["charts_planar"] + r["charts_lscm"], r
assert 0.3 < r["utilization"] <= 1.0, r["utilization"]
assert 1.0 <= r["stretch"]["mean"] <= r["stretch"]["max"] <= 1.5 + 1e-9, r["stretch"]
assert abs(r["utilization"] * r["maps"] * r["size"] ** 2 - r["footprint_texels"]) < 1.5, r
assert r["uncoloured_share"] == 0.0, r["uncoloured_share"]
assert r["texel_density"]["min"] <= r["texel_density"]["p5"] <= r["texel_density"]["p95"] <= r["texel_density"]["max"]
PY
"$bin/oct-render" -q "$tmp/out/a.gltf" --uv "${render[@]}" -o "$tmp/atlas.png"
p=$(psnr "$tmp/octree.png" "$tmp/atlas.png")
echo "sample asset: atlas render vs octree render: $p dB"
at_least "$p" 35 || fail "atlas render is $p dB from the octree render"

# .glb, the .oct input, and the threads: the same maps and geometry.
"$bin/oct2atlas" -q "$tmp/s.oct" --mesh "$tmp/s.gltf" -o "$tmp/out/b.glb" --threads 1 || fail "oct2atlas .glb"
[ "$(head -c 4 "$tmp/out/b.glb")" = glTF ] || fail "b.glb is not a GLB"
"$bin/oct-render" -q "$tmp/out/b.glb" --uv "${render[@]}" -o "$tmp/glb.png"
[ "$(psnr "$tmp/atlas.png" "$tmp/glb.png")" = inf ] || fail ".glb renders otherwise than .gltf"
mkdir -p "$tmp/t1" "$tmp/t2"
"$bin/oct2atlas" -q "$tmp/s.octr" --mesh "$tmp/s.gltf" -o "$tmp/t1/a.gltf" --threads 1
"$bin/oct2atlas" -q "$tmp/s.octr" --mesh "$tmp/s.gltf" -o "$tmp/t2/a.gltf" --threads 2
for f in a.gltf a.bin a_atlas0.png; do cmp -s "$tmp/t1/$f" "$tmp/t2/$f" || fail "$f differs between --threads 1 and 2"; done

# The Khronos validator, where make deps installed it (scripts/install-test-tools.sh).
validator=${OCTEX_GLTF_VALIDATOR:-}
if [ -n "$validator" ] && [ -f "$validator/package.json" ] && command -v node >/dev/null 2>&1; then
  for f in "$tmp/out/a.gltf" "$tmp/out/b.glb"; do
    node "$here/../tools/gltf_validate.mjs" "$f" --validator "$validator" --verbose >"$tmp/validate.txt" 2>&1 ||
      fail "glTF-Validator on $(basename "$f"): $(cat "$tmp/validate.txt")"
    echo "glTF-Validator $(basename "$f"): $(tail -1 "$tmp/validate.txt")"
  done
else
  echo "SKIP glTF-Validator: not installed (OCTEX_GLTF_VALIDATOR='$validator'; make deps installs it where npm is)"
fi

# Another mesh of the object: each triangle split at its centroid; and one part moved away.
cat >"$tmp/remesh.py" <<'PY'
import json, struct, sys
src, out, mode = sys.argv[1:]
doc = json.load(open(src))
base = src.rsplit("/", 1)[0]
buf = bytearray(open(base + "/" + doc["buffers"][0]["uri"], "rb").read())
def read(acc, fmt, n):
    a = doc["accessors"][acc]; v = doc["bufferViews"][a["bufferView"]]
    off = v.get("byteOffset", 0) + a.get("byteOffset", 0); size = struct.calcsize(fmt)
    stride = v.get("byteStride", size)
    return [struct.unpack_from(fmt, buf, off + i * stride) for i in range(a["count"])]
def append(data, fmt, count, ctype, atype, target):
    while len(buf) % 4: buf.append(0)
    off = len(buf)
    for d in data: buf.extend(struct.pack(fmt, *d))
    doc["bufferViews"].append({"buffer": 0, "byteOffset": off, "byteLength": len(buf) - off, "target": target})
    acc = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": ctype, "count": count, "type": atype}
    if atype == "VEC3" and target == 34962:
        acc["min"] = [min(d[i] for d in data) for i in range(3)]
        acc["max"] = [max(d[i] for d in data) for i in range(3)]
    doc["accessors"].append(acc)
    return len(doc["accessors"]) - 1
for m, mesh in enumerate(doc["meshes"]):
    for prim in mesh["primitives"]:
        at = prim["attributes"]
        pos = read(at["POSITION"], "<3f", 0)
        if mode == "move":
            if m == 0:
                prim["attributes"]["POSITION"] = append([(x + 5.0, y, z) for x, y, z in pos], "<3f", len(pos), 5126, "VEC3", 34962)
            continue
        idx = [i[0] for i in read(prim["indices"], "<I", 0)]
        tex = read(at["TEXCOORD_0"], "<2f", 0)
        nor = read(at["NORMAL"], "<3f", 0) if "NORMAL" in at else None
        newpos, newtex, newnor, tris = list(pos), list(tex), list(nor) if nor else None, []
        for t in range(0, len(idx), 3):
            a, b, c = idx[t:t + 3]
            newpos.append(tuple(sum(p[k] for p in (pos[a], pos[b], pos[c])) / 3 for k in range(3)))
            newtex.append(tuple(sum(p[k] for p in (tex[a], tex[b], tex[c])) / 3 for k in range(2)))
            if nor: newnor.append(nor[a])
            m_ = len(newpos) - 1
            tris += [a, b, m_, b, c, m_, c, a, m_]
        at["POSITION"] = append(newpos, "<3f", len(newpos), 5126, "VEC3", 34962)
        at["TEXCOORD_0"] = append(newtex, "<2f", len(newtex), 5126, "VEC2", 34962)
        if nor: at["NORMAL"] = append(newnor, "<3f", len(newnor), 5126, "VEC3", 34962)
        prim["indices"] = append([(i,) for i in tris], "<I", len(tris), 5125, "SCALAR", 34963)
name = out.rsplit("/", 1)[1].rsplit(".", 1)[0]
open(out.rsplit("/", 1)[0] + "/" + name + ".bin", "wb").write(buf)
doc["buffers"][0] = {"uri": name + ".bin", "byteLength": len(buf)}
json.dump(doc, open(out, "w"))
PY
python3 "$tmp/remesh.py" "$tmp/s.gltf" "$tmp/split.gltf" split
python3 "$tmp/remesh.py" "$tmp/s.gltf" "$tmp/moved.gltf" move
"$bin/oct2atlas" -q "$tmp/s.octr" --mesh "$tmp/split.gltf" -o "$tmp/out/split.gltf" 2>"$tmp/split.err" ||
  fail "split mesh: $(cat "$tmp/split.err")"
[ ! -s "$tmp/split.err" ] || fail "split mesh warned: $(cat "$tmp/split.err")"
"$bin/oct-render" -q "$tmp/out/split.gltf" --uv "${render[@]}" -o "$tmp/split.png"
p=$(psnr "$tmp/octree.png" "$tmp/split.png")
echo "split mesh: atlas render vs the original's octree render: $p dB"
at_least "$p" 35 || fail "the split mesh's atlas render is $p dB from the original's octree render"
"$bin/oct2atlas" "$tmp/s.octr" --mesh "$tmp/moved.gltf" -o "$tmp/out/moved.gltf" --json >"$tmp/moved.json" \
  2>"$tmp/moved.err" || fail "moved part: $(cat "$tmp/moved.err")"
grep -q '% of the surface finds no colour' "$tmp/moved.err" || fail "no warning for the moved part: $(cat "$tmp/moved.err")"
python3 - "$tmp/moved.json" <<'PY' || fail "moved part's share: $(cat "$tmp/moved.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert 0.02 < r["uncoloured_share"] < 0.98, r["uncoloured_share"]
PY

# Bad input: the exit code, one line, nothing written.
expect() {  # expect CODE PATTERN ARGS...
  local code=$1 pattern=$2
  shift 2
  local got=0
  "$bin/oct2atlas" "$@" 2>"$tmp/err.txt" >/dev/null || got=$?
  [ "$got" = "$code" ] || fail "oct2atlas $*: exit $got, wanted $code: $(cat "$tmp/err.txt")"
  [ "$(wc -l <"$tmp/err.txt")" -eq 1 ] || fail "oct2atlas $*: not one line: $(cat "$tmp/err.txt")"
  grep -q -- "$pattern" "$tmp/err.txt" || fail "oct2atlas $*: no '$pattern' in: $(cat "$tmp/err.txt")"
}
mkdir -p "$tmp/bad"
expect 2 'size' "$tmp/s.octr" --mesh "$tmp/s.gltf" -o "$tmp/bad/x.gltf" --size 0
expect 2 'padding' "$tmp/s.octr" --mesh "$tmp/s.gltf" -o "$tmp/bad/x.gltf" --size 64 --padding 40
expect 2 '.gltf or .glb' "$tmp/s.octr" --mesh "$tmp/s.gltf" -o "$tmp/bad/x.png"
sed 's/"name" *: *"\([^"]*\)"/"name": "Renamed\1"/g' "$tmp/s.gltf" >"$tmp/renamed.gltf"
expect 1 'part' "$tmp/s.octr" --mesh "$tmp/renamed.gltf" -o "$tmp/bad/x.gltf"
python3 - "$tmp/s.gltf" "$tmp/points.gltf" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
for mesh in doc["meshes"]:
    for prim in mesh["primitives"]:
        prim["mode"] = 0
json.dump(doc, open(sys.argv[2], "w"))
PY
expect 1 'no triangles' "$tmp/s.octr" --mesh "$tmp/points.gltf" -o "$tmp/bad/x.gltf"
expect 1 's_baseColor.png' "$tmp/s_baseColor.png" --mesh "$tmp/s.gltf" -o "$tmp/bad/x.gltf"
expect 3 'missing.octr' "$tmp/missing.octr" --mesh "$tmp/s.gltf" -o "$tmp/bad/x.gltf"
[ -z "$(ls -A "$tmp/bad")" ] || fail "bad input left files: $(ls -A "$tmp/bad")"
echo "oct2atlas: ok"
