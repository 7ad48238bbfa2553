#!/usr/bin/env bash
# Normal textures (issue 13 items 3 and 4) in oct-render, oct-sample and oct-diff.
# Fixtures: constant-normal textures written here as .oct files (a depth-1 tree
# of eight u16 leaves over the sample asset's root cube, with and without the
# "normal" metadata member; XXH3 from libxxhash through ctypes). oct-sample
# prints their unit normals ('nan' outside the cube, "values": "normal");
# oct-diff compares two by angle (30 degrees between (0,0,1) and a tilt of 30
# degrees, 0 against itself) and refuses a normal texture against another kind;
# oct-render refuses a texture without the member as ROLE normal (exit 1, one
# line, no image), warns that normals are unused with --shading unlit (the image
# unchanged), lights with them (--json), and --texture-set finds the same files.
# With uv2oct --map normal and ../shared/assets, an end-to-end check renders
# WaterBottle lit with its normal texture and with --uv (--filter point), at least 35 dB apart.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE TOOL ARGS...: the exit code, and one error line naming the tool
    local want=$1 tool=$2; shift 2
    local rc=0
    "$bin/$tool" "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
    [ "$rc" = "$want" ] || fail "$tool $*: exit $rc, wanted $want ($(cat "$tmp/err"))"
    [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$tool $*: not one line on stderr: $(cat "$tmp/err")"
    grep -q "^$tool: error: " "$tmp/err" || fail "$tool $*: no error message"
}

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 64
"$bin/uv2oct" -q "$tmp/s.gltf" -o "$tmp/s.oct" --depth 6
"$bin/oct-info" --json "$tmp/s.oct" >"$tmp/info.json"

python3 - "$tmp" <<'PY'
import ctypes, ctypes.util, json, math, struct, sys
tmp = sys.argv[1]
xxh = ctypes.CDLL(ctypes.util.find_library("xxhash") or "libxxhash.so.0")
xxh.XXH3_64bits.restype = ctypes.c_uint64
xxh.XXH3_64bits.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
root = json.load(open(f"{tmp}/info.json"))["root"]

def write(path, normal, marked):
    """A depth-1 .oct of eight leaves holding the biased unit `normal` (u16, data)."""
    value = b"".join(struct.pack("<H", round((c + 1) / 2 * 65535)) for c in normal)
    layout = {"alpha": False, "channels": 3, "colour_space": "data", "role": "other", "sample_type": "u16"}
    meta = {"layout": layout}
    if marked:
        meta["normal"] = {"encoding": "biased", "space": "texture", "version": 1}
    text = json.dumps(meta, sort_keys=True, separators=(",", ":")).encode()
    header = b"\x89OCT\r\n\x1a\n" + struct.pack("<HHI", 1, 0, 96) + bytes([3, 1, 2, 0, 0, 1, 0, 0])
    header += struct.pack("<4d", *root["origin"], root["edge"]) + struct.pack("<4Q", 1, 8, 0, 0)
    header += struct.pack("<II", len(text), 0)
    body = bytes([0xFF, 0xFF, 0]) + value * 8
    data = header + text + body + b"\x89END\r\n\x1a\n"
    open(path, "wb").write(data + struct.pack("<Q", xxh.XXH3_64bits(data, len(data))))

t = math.radians(30)
write(f"{tmp}/up.oct", (0, 0, 1), True)
write(f"{tmp}/tilt.oct", (math.sin(t), 0, math.cos(t)), True)
write(f"{tmp}/plain.oct", (0, 0, 1), False)  # the same values, not marked a normal texture
c = [o + root["edge"] / 2 for o in root["origin"]]
with open(f"{tmp}/points.txt", "w") as f:
    f.write(f"{c[0]} {c[1]} {c[2]}\n{c[0] + root['edge'] / 8} {c[1]} {c[2]}\n")
    f.write(f"{root['origin'][0] - root['edge']} {c[1]} {c[2]}\n")  # outside the cube
PY

# ---- oct-sample: unit normals -------------------------------------------------------
"$bin/oct-sample" -q "$tmp/tilt.oct" --points "$tmp/points.txt" -o "$tmp/tilt.txt"
"$bin/oct-sample" -q "$tmp/plain.oct" --points "$tmp/points.txt" -o "$tmp/plain.txt"
python3 - "$tmp" <<'PY' || fail "oct-sample: not the unit normals"
import math, sys
tmp = sys.argv[1]
rows = [l.split() for l in open(f"{tmp}/tilt.txt")]
assert len(rows) == 3 and all(len(r) == 3 for r in rows), rows
for r in rows[:2]:
    n = [float(v) for v in r]
    assert abs(n[0] - 0.5) < 1e-4 and abs(n[1]) < 1e-4 and abs(n[2] - math.sqrt(0.75)) < 1e-4, r
assert rows[2] == ["nan"] * 3, rows[2]
# The unmarked texture prints its stored values (biased): (0.5, 0.5, 1).
plain = [float(v) for v in open(f"{tmp}/plain.txt").readline().split()]
assert all(abs(a - b) < 1e-4 for a, b in zip(plain, (0.5, 0.5, 1.0))), plain
PY
"$bin/oct-sample" -q --json "$tmp/up.oct" --points "$tmp/points.txt" -o "$tmp/up.txt" >"$tmp/sample.json"
grep -q '"values": *"normal"' "$tmp/sample.json" || fail "oct-sample --json: no \"values\": \"normal\""
"$bin/oct-sample" -q --json "$tmp/plain.oct" --points "$tmp/points.txt" -o "$tmp/p.txt" >"$tmp/sample.json"
grep -q '"values": *"stored"' "$tmp/sample.json" || fail "oct-sample --json: no \"values\": \"stored\""

# ---- oct-diff: angles ---------------------------------------------------------------
"$bin/oct-diff" -q --json "$tmp/up.oct" "$tmp/tilt.oct" --mesh "$tmp/s.gltf" --points 5000 >"$tmp/diff.json"
"$bin/oct-diff" -q --json "$tmp/up.oct" "$tmp/up.oct" --mesh "$tmp/s.gltf" --points 5000 >"$tmp/same.json"
"$bin/oct-diff" -q "$tmp/up.oct" "$tmp/tilt.oct" --mesh "$tmp/s.gltf" --points 5000 >"$tmp/diff.txt"
python3 - "$tmp" <<'PY' || fail "oct-diff: not the angle between the normals"
import json, sys
tmp = sys.argv[1]
d = json.load(open(f"{tmp}/diff.json"))
assert d["kind"] == "normal textures" and d["compared"] == 5000, d
assert abs(d["mean_angle_degrees"] - 30) < 0.01 and abs(d["max_angle_degrees"] - 30) < 0.01, d
assert "rmse" not in d, d
s = json.load(open(f"{tmp}/same.json"))
assert s["mean_angle_degrees"] == 0 and s["max_angle_degrees"] == 0, s
PY
grep -q '^mean_angle_degrees: ' "$tmp/diff.txt" || fail "oct-diff printed no mean_angle_degrees"
expect_exit 1 oct-diff "$tmp/up.oct" "$tmp/s.oct" --mesh "$tmp/s.gltf" --points 100
grep -q "up.oct" "$tmp/err" && grep -q "s.oct" "$tmp/err" || fail "oct-diff: the refusal names not both: $(cat "$tmp/err")"
expect_exit 1 oct-diff "$tmp/plain.oct" "$tmp/tilt.oct" --mesh "$tmp/s.gltf" --points 100
expect_exit 2 oct-diff "$tmp/up.oct" "$tmp/tilt.oct" --mesh "$tmp/s.gltf" --points 100 --max-rmse 0.1

# ---- oct-render -----------------------------------------------------------------------
render() { "$bin/oct-render" "$tmp/s.gltf" --size 48x48 --spp 2 "$@"; }
expect_exit 1 oct-render "$tmp/s.gltf" --texture "$tmp/s.oct" --texture "normal=$tmp/plain.oct" -o "$tmp/bad.png" \
  --shading lambert
grep -q "plain.oct: not a normal texture" "$tmp/err" || fail "oct-render: the refusal does not name the file"
[ ! -e "$tmp/bad.png" ] || fail "oct-render wrote an image for a refused normal texture"
expect_exit 2 oct-render "$tmp/s.gltf" --texture "$tmp/s.oct" --texture "baseColor=$tmp/s.oct" -o "$tmp/bad.png"
expect_exit 2 oct-render "$tmp/s.gltf" --texture "bump=$tmp/up.oct" -o "$tmp/bad.png"
expect_exit 2 oct-render "$tmp/s.gltf" --texture-set "$tmp/set.oct" -o "$tmp/bad.png"

render --texture "$tmp/s.oct" -o "$tmp/unlit.png" -q
# One file per --texture: the model may follow it.
"$bin/oct-render" -q --texture "$tmp/s.oct" "$tmp/s.gltf" --size 48x48 --spp 2 -o "$tmp/after.png" ||
  fail "oct-render --texture T MODEL"
cmp -s "$tmp/after.png" "$tmp/unlit.png" || fail "oct-render --texture T MODEL: another image"
render --texture "$tmp/s.oct" --texture "normal=$tmp/up.oct" -o "$tmp/unlit_n.png" 2>"$tmp/err"
grep -q "unused with --shading unlit" "$tmp/err" || fail "oct-render: no warning that normals are unused"
cmp -s "$tmp/unlit.png" "$tmp/unlit_n.png" || fail "an unlit render changed with a normal texture"

render --texture "$tmp/s.oct" --shading lambert -o "$tmp/lambert.png" -q --json >"$tmp/plain.json"
render --texture "$tmp/s.oct" --texture "normal=$tmp/tilt.oct" --shading lambert -o "$tmp/lambert_n.png" -q \
  --json >"$tmp/normal.json"
! cmp -s "$tmp/lambert.png" "$tmp/lambert_n.png" || fail "the normal texture changed nothing"
python3 - "$tmp" <<'PY' || fail "oct-render --json: not the normal source"
import json, sys
tmp = sys.argv[1]
p, n = json.load(open(f"{tmp}/plain.json")), json.load(open(f"{tmp}/normal.json"))
assert p["normal_source"] == "geometric" and "normal_texture" not in p, p
assert p["frames"][0]["shading_normals"] == 0, p
assert n["normal_source"] == "texture" and n["normal_texture"].endswith("tilt.oct"), n
assert n["frames"][0]["shading_normals"] == n["frames"][0]["hits"] > 0, n
PY

# --texture-set: the same files by their roles; a missing normal file: no normals.
cp "$tmp/s.oct" "$tmp/set.baseColor.oct"
cp "$tmp/tilt.oct" "$tmp/set.normal.oct"
render --texture-set "$tmp/set.{role}.oct" --shading lambert -o "$tmp/set.png" -q
cmp -s "$tmp/set.png" "$tmp/lambert_n.png" || fail "--texture-set differs from --texture ROLE=FILE"
rm "$tmp/set.normal.oct"
render --texture-set "$tmp/set.{role}.oct" --shading lambert -o "$tmp/set_plain.png" -q
cmp -s "$tmp/set_plain.png" "$tmp/lambert.png" || fail "--texture-set without a normal file differs"

# A normal texture as the colour: shown as its biased RGB, with a warning.
render --texture "$tmp/up.oct" -o "$tmp/biased.png" 2>"$tmp/err"
grep -q "biased RGB" "$tmp/err" || fail "oct-render: no warning for a normal texture as the colour"

# ---- end to end: uv2oct's normal texture against the model's own normal map --------
# --filter point: --uv looks its maps up at points too (no MIP mapping). 35 dB: RMSE 0.0178.
# ---- generated models: mirrored UVs, a mirroring node, a skinned pose ---------------
# Each converted with --map all and rendered lit with its normal texture against
# --uv with its own normal map (the skinned strip posed at --frame 1.0, the
# acceptance's posed model: no shared model is skinned and normal mapped).
# The plane and its mirrored-island twin have the same texture-space normals:
# lit with their normals alone (white), the two renders agree, so the mirrored
# half shows bumps, not dents.
models=$(cd "$(dirname "$0")" && pwd)/normal_models.py
for kind in plane mirrored negative-scale skinned; do
  python3 "$models" "$kind" "$tmp/$kind.gltf" >/dev/null
  frame=()
  [ "$kind" = skinned ] && frame=(--frame 1.0)
  "$bin/uv2oct" -q "$tmp/$kind.gltf" --map all -o "$tmp/$kind.{role}.oct"
  "$bin/oct-render" -q "$tmp/$kind.gltf" "${frame[@]}" --texture-set "$tmp/$kind.{role}.oct" --shading lambert \
    --view iso --size 256x256 --spp 4 --filter point -o "$tmp/${kind}_oct.png"
  "$bin/oct-render" -q "$tmp/$kind.gltf" "${frame[@]}" --uv --shading lambert --view iso --size 256x256 --spp 4 \
    -o "$tmp/${kind}_uv.png"
  "$bin/oct-diff" "$tmp/${kind}_oct.png" "$tmp/${kind}_uv.png" --max-rmse 0.0178 >"$tmp/$kind.txt" ||
    { cat "$tmp/$kind.txt" >&2; fail "$kind lit with normals: octree render vs --uv under 35 dB"; }
  echo "$kind: $(grep '^psnr: ' "$tmp/$kind.txt")"
done
for kind in plane mirrored; do
  "$bin/oct-render" -q "$tmp/$kind.gltf" --texture "normal=$tmp/$kind.normal.oct" --shading lambert --view iso \
    --size 256x256 --spp 4 --filter point -o "$tmp/${kind}_lit.png"
done
"$bin/oct-diff" "$tmp/plane_lit.png" "$tmp/mirrored_lit.png" --max-rmse 0.0178 >"$tmp/mirror.txt" ||
  { cat "$tmp/mirror.txt" >&2; fail "the mirrored UV island is lit unlike the plane"; }

# ---- --white: the lighting alone -----------------------------------------------------
# Unlit, every covered pixel is white; lit, the --uv render with --white differs from the
# one with the model's colour (so the colour really was dropped) and matches the octree's
# within 30 dB (RMSE 0.0316: white light is stricter than the 35 dB with the plane's dark
# colour above; measured 31.9 dB).
"$bin/oct-render" -q "$tmp/plane.gltf" --uv --white --view iso --size 64x64 --spp 1 -o "$tmp/white.png"
oiiotool "$tmp/white.png" --ch "R=1.0,G=1.0,B=1.0,A" -d uint8 -o "$tmp/white_ref.png"
"$bin/oct-diff" "$tmp/white.png" "$tmp/white_ref.png" --max-rmse 0 >/dev/null ||
  fail "--white --shading unlit is not white where the model is"
"$bin/oct-render" -q "$tmp/plane.gltf" --uv --white --shading lambert --view iso --size 256x256 --spp 4 \
  -o "$tmp/plane_uv_white.png"
"$bin/oct-render" -q "$tmp/plane.gltf" --texture "normal=$tmp/plane.normal.oct" --white --shading lambert --view iso \
  --size 256x256 --spp 4 --filter point -o "$tmp/plane_oct_white.png"
"$bin/oct-diff" "$tmp/plane_oct_white.png" "$tmp/plane_uv_white.png" --max-rmse 0.0316 >"$tmp/white.txt" ||
  { cat "$tmp/white.txt" >&2; fail "--white: the octree normals' lighting vs --uv under 30 dB"; }
if "$bin/oct-diff" "$tmp/plane_uv_white.png" "$tmp/plane_uv.png" --max-rmse 0.01 >/dev/null; then
  fail "--white --uv looks like the render with the model's colour"
fi

# ---- end to end: uv2oct's normal texture against the model's own normal map --------
# --filter point: --uv looks its maps up at points too (no MIP mapping). 35 dB: RMSE 0.0178.
model=../shared/assets/WaterBottle/WaterBottle.gltf
if [ ! -f "$model" ]; then
  echo "SKIP end to end: $model is absent"
else
  "$bin/uv2oct" -q "$model" --map baseColor,normal -o "$tmp/wb.{role}.oct"
  [ -f "$tmp/wb.normal.oct" ] || fail "uv2oct --map baseColor,normal wrote no normal texture"
  "$bin/oct-render" -q "$model" --texture-set "$tmp/wb.{role}.oct" --shading lambert --view iso --size 256x256 \
    --spp 4 --filter point -o "$tmp/wb_oct.png"
  "$bin/oct-render" -q "$model" --uv --shading lambert --view iso --size 256x256 --spp 4 -o "$tmp/wb_uv.png"
  "$bin/oct-diff" "$tmp/wb_oct.png" "$tmp/wb_uv.png" --max-rmse 0.0178 >"$tmp/wb.txt" ||
    { cat "$tmp/wb.txt" >&2; fail "WaterBottle lit with normals: octree render vs --uv under 35 dB"; }
  grep '^psnr: ' "$tmp/wb.txt"
fi
echo "oct_render_normals: ok"
