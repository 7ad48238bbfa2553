#!/usr/bin/env bash
# Every map of a material, and normal maps, end to end (issue 13; DESIGN.md
# §7.1, §7.2), on the generated models of tests/cli/normal_models.py (a plane
# with a baseColor map and a tangent-space normal map of spherical-cap bumps;
# the plane with a mirrored UV island and generated tangents; the plane under
# a mirroring node):
#  - --map all writes one texture per map the material has (baseColor,
#    normal), each passing oct-info --check, with the same leaves; only the
#    normal one carries the "normal" member; one --map all of the two takes
#    the cells of the finest; --map all -o - is refused (exit 2) and writes
#    nothing; --map normal -o - pipes into oct-info;
#  - oct-sample of each model's normal texture gives the analytic rest-space
#    normals within 1 degree, away from the caps' rims (where the map itself
#    jumps): bumps, not dents, on the mirrored half and under the mirror;
#  - oct-info --compare-2d of the set counts both maps; a set with no files: exit 3;
#  - WaterBottle (when ../shared/assets has it): --map all writes its five roles.
# Usage: map_set.sh BIN_DIR
set -euo pipefail
bin=${1:?usage: map_set.sh BIN_DIR}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v python3 >/dev/null || { echo "SKIP: no python3"; exit 0; }

for kind in plane mirrored negative-scale; do
    python3 "$here/normal_models.py" "$kind" "$tmp/$kind.gltf" >/dev/null
done

# --map all: the plane's two maps, one rasterization, two textures.
"$bin/uv2oct" "$tmp/plane.gltf" --map all --parts none -o "$tmp/set.{role}.oct" --json >"$tmp/set.json" 2>/dev/null
python3 - "$tmp/set.json" "$tmp" <<'PY' || fail "uv2oct --json of the set: $(cat "$tmp/set.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["roles"] == ["baseColor", "normal"], r["roles"]
assert [t["map"] for t in r["textures"]] == r["roles"]
assert [t["output"] for t in r["textures"]] == [sys.argv[2] + "/set.%s.oct" % m for m in r["roles"]]
assert len({t["leaves"] for t in r["textures"]}) == 1 and r["leaves"] == r["textures"][0]["leaves"]
assert r["budget"]["capped"] and not r["budget"]["merge"]["tried"], r["budget"]  # a set is not merged to its budget
PY
for role in baseColor normal; do
    [ -s "$tmp/set.$role.oct" ] || fail "--map all wrote no $role texture"
    "$bin/oct-info" --check "$tmp/set.$role.oct" >"$tmp/info.$role" || fail "$role texture fails --check"
done
[ ! -e "$tmp/set.emissive.oct" ] || fail "--map all wrote a role the material has no map of"
leaves() { sed -n 's/^leaves: //p' "$1"; }
[ "$(leaves "$tmp/info.baseColor")" = "$(leaves "$tmp/info.normal")" ] || fail "the set's textures differ in leaves"
normal_member() {  # the "normal" metadata member of a texture, as JSON ("null" without one)
    "$bin/oct-info" --json "$1" | python3 -c 'import json, sys; print(json.dumps(json.load(sys.stdin)["metadata"].get("normal"), sort_keys=True))'
}
[ "$(normal_member "$tmp/set.normal.oct")" = '{"encoding": "biased", "space": "texture", "version": 1}' ] \
    || fail "the normal texture's \"normal\" member: $(normal_member "$tmp/set.normal.oct")"
[ "$(normal_member "$tmp/set.baseColor.oct")" = null ] || fail "the baseColor texture is marked normal"

# The refusals: several maps to one stream; nothing written.
rc=0
"$bin/uv2oct" "$tmp/plane.gltf" --map all -o - >"$tmp/out.bin" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] || fail "--map all -o -: exit $rc, wanted 2"
[ ! -s "$tmp/out.bin" ] || fail "--map all -o - wrote to stdout"
grep -q '{role}' "$tmp/err" || fail "the refusal does not name {role}: $(cat "$tmp/err")"
"$bin/uv2oct" "$tmp/plane.gltf" --map normal --parts none -o - -q | "$bin/oct-info" - >"$tmp/piped" \
    || fail "--map normal -o - does not pipe"
# The normal map (256²) is finer than the baseColor map (64²): the set takes
# its cells, unless the size budget (both textures against both maps) caps it.
"$bin/uv2oct" "$tmp/plane.gltf" --map baseColor,normal --max-ratio-2d 0 --parts none -o "$tmp/fine.{role}.oct" -q
"$bin/oct-info" "$tmp/fine.baseColor.oct" >"$tmp/info.fine"
# (uncapped alone too: the normal map's extra levels, DESIGN.md §7.2, fit no budget of 2)
"$bin/uv2oct" "$tmp/plane.gltf" --map normal --max-ratio-2d 0 --parts none -o - -q | "$bin/oct-info" - \
    >"$tmp/piped.fine" || fail "--map normal --max-ratio-2d 0 -o - does not pipe"
[ "$(leaves "$tmp/info.fine")" = "$(leaves "$tmp/piped.fine")" ] || fail "an uncapped set does not take the finest map's cells"
[ "$(leaves "$tmp/info.normal")" -le "$(leaves "$tmp/piped")" ] || fail "the capped set is finer than its finest map"

# The set against its maps; a set with no file.
"$bin/oct-info" "$tmp/set.{role}.oct" --compare-2d "$tmp/plane.gltf" >"$tmp/compare" || fail "compare-2d of the set"
[ "$(sed -n 's/^compare_2d.maps_2d.count: //p' "$tmp/compare")" = 2 ] || fail "the set is not compared with both maps"
rc=0
"$bin/oct-info" "$tmp/none.{role}.oct" --compare-2d "$tmp/plane.gltf" >/dev/null 2>&1 || rc=$?
[ "$rc" = 3 ] || fail "a set without files: exit $rc, wanted 3"

# The analytic normals (normal_models.py's sidecar) at points inside the caps
# (within 0.6 of the cap radius) and well outside them.
cat >"$tmp/points.py" <<'PY'
import json, math, sys
side = json.load(open(sys.argv[1]))
cap, sphere = side["cap_radius_xy"], side["sphere_radius_xy"]
points, want = [], []
n = 48
for i in range(n):
    for j in range(n):
        x, y = -0.95 + 1.9 * (i + 0.5) / n, -0.95 + 1.9 * (j + 0.5) / n
        cx, cy = min(side["bumps_xy"], key=lambda c: math.hypot(x - c[0], y - c[1]))
        d = math.hypot(x - cx, y - cy)
        if d < 0.6 * cap:
            w = ((x - cx) / sphere, (y - cy) / sphere, math.sqrt(sphere * sphere - d * d) / sphere)
        elif d > 1.4 * cap:
            w = (0.0, 0.0, 1.0)
        else:
            continue
        points.append("%.9g %.9g 0" % (x, y))
        want.append(w)
open(sys.argv[2], "w").write("\n".join(points) + "\n")
json.dump(want, open(sys.argv[3], "w"))
PY
cat >"$tmp/angles.py" <<'PY'
import json, math, sys
want = json.load(open(sys.argv[1]))
got = [tuple(float(v) for v in line.split()) for line in open(sys.argv[2]) if line.strip()]
assert len(got) == len(want), (len(got), len(want))
worst, inside = 0.0, 0
for g, w in zip(got, want):
    assert len(g) == 3 and all(math.isfinite(c) for c in g), g
    c = max(-1.0, min(1.0, sum(a * b for a, b in zip(g, w))))
    worst = max(worst, math.degrees(math.acos(c)))
    inside += w[2] < 0.999
print("%d points (%d on bumps), worst %.3f deg" % (len(got), inside, worst))
sys.exit(0 if worst < 1.0 and inside > 100 else 1)
PY
for kind in plane mirrored negative-scale; do
    "$bin/uv2oct" "$tmp/$kind.gltf" --map normal --parts none -o "$tmp/$kind.normal.oct" -q
    python3 "$tmp/points.py" "$tmp/$kind.json" "$tmp/$kind.points" "$tmp/$kind.want"
    "$bin/oct-sample" "$tmp/$kind.normal.oct" <"$tmp/$kind.points" >"$tmp/$kind.got"
    python3 "$tmp/angles.py" "$tmp/$kind.want" "$tmp/$kind.got" >"$tmp/$kind.angles" \
        || fail "$kind: the normals are not the analytic ones: $(cat "$tmp/$kind.angles")"
    echo "$kind: $(cat "$tmp/$kind.angles")"
done

# A real model: every map of WaterBottle's material.
bottle=$here/../../../shared/assets/WaterBottle/WaterBottle.gltf
if [ -f "$bottle" ]; then
    "$bin/uv2oct" "$bottle" --map all --depth 7 -o "$tmp/wb.{role}.oct" -q
    for role in baseColor emissive metallicRoughness occlusion normal; do
        "$bin/oct-info" --check "$tmp/wb.$role.oct" >/dev/null || fail "WaterBottle $role fails --check"
    done
    "$bin/oct-info" "$tmp/wb.{role}.oct" --compare-2d "$bottle" >"$tmp/wbc"
    [ "$(sed -n 's/^compare_2d.maps_2d.count: //p' "$tmp/wbc")" = 4 ] || fail "WaterBottle: not its 4 images"
else
    echo "SKIP: WaterBottle (no ../shared/assets)"
fi
echo "map_set: ok"
