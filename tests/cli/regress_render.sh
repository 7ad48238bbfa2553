#!/usr/bin/env bash
# Issue 9, item 2: oct-render aborted (Embree's `ray.valid()` assertion) on a model with
# one vertex at 1e20 and on camera files with `position` 1e20/1e300 or `ortho_height`
# 1e300. The committed inputs of tests/data/regress/render_* and fixtures made here from
# the sample asset (a model posed far away or huge, cameras at and past the ends of the
# ranges of formats/camera/SPEC.md) must each give exit 1 with one stderr line and no
# image, and the cameras at the ends of the ranges must render (exit 0).
set -euo pipefail
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
regress="$here/../data/regress"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 64
"$bin/oct-procedural" --depth 3 -o "$tmp/p.oct"

# refused NAME ARGS...: exit 1, exactly one line on stderr, no image.
refused() {
    local name=$1 rc=0
    shift
    "$bin/oct-render" "$@" -o "$tmp/out.png" --size 16x16 --spp 1 2>"$tmp/err" || rc=$?
    [ "$rc" -eq 1 ] || { cat "$tmp/err" >&2; fail "$name: exit $rc, not 1"; }
    [ "$(wc -l <"$tmp/err")" -eq 1 ] || { cat "$tmp/err" >&2; fail "$name: not one line on stderr"; }
    grep -q '^oct-render: error: ' "$tmp/err" || { cat "$tmp/err" >&2; fail "$name: not an error line"; }
    [ ! -e "$tmp/out.png" ] || fail "$name: an image was left"
}
rendered() {
    local name=$1 rc=0
    shift
    "$bin/oct-render" "$@" -o "$tmp/ok.png" --size 16x16 --spp 1 2>"$tmp/err" || rc=$?
    [ "$rc" -eq 0 ] || { cat "$tmp/err" >&2; fail "$name: exit $rc, not 0"; }
    [ -s "$tmp/ok.png" ] || fail "$name: no image"
    rm -f "$tmp/ok.png"
}

# The committed inputs.
refused "vertex at 1e20" "$regress/render_vertex_1e20.gltf" --texture "$tmp/p.oct"
grep -q "render_vertex_1e20.gltf: mesh 0: vertex 2" "$tmp/err" || fail "vertex at 1e20: the message names no file and vertex"
for name in position_1e20 position_1e300 ortho_height_1e300; do
    refused "camera $name" "$tmp/s.gltf" --uv --camera "$regress/render_camera_$name.json"
    grep -q "render_camera_$name.json: ${name%_*}" "$tmp/err" || fail "camera $name: the message names no file and key"
done

# Models posed beyond what float rays trace: translated to 1e20, scaled to 1e30 (finite
# bounds whose extent overflows float arithmetic), and just inside the range (1e11).
python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
g = json.load(open(f"{tmp}/s.gltf"))
def posed(name, **node):
    m = json.loads(json.dumps(g))
    m["nodes"][0].update(node)
    json.dump(m, open(f"{tmp}/{name}.gltf", "w"))
posed("translated_1e20", translation=[1e20, 0, 0])
posed("scaled_1e30", scale=[1e30, 1e30, 1e30])
posed("scaled_1e11", scale=[1e11, 1e11, 1e11])
PY
for name in translated_1e20 scaled_1e30; do
    refused "model $name" "$tmp/$name.gltf" --uv
done
rendered "model scaled to 1e11" "$tmp/scaled_1e11.gltf" --uv

# Cameras: json edits of a valid one.
camera() {  # camera NAME JSON-MEMBERS: a camera looking at the unit model from +z, edited
    python3 - "$tmp/$1.json" "$2" <<'PY'
import json, sys
c = {"position": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "yfov_deg": 30, "width": 16, "height": 16}
c.update(json.loads(sys.argv[2]))
json.dump(c, open(sys.argv[1], "w"))
PY
}
camera far_1e30 '{"position": [0, 0, 1e30]}'
camera far_1e11 '{"position": [0, 0, 1e11]}'            # in range, but floats there are 8192 apart
camera ortho_2e12 '{"ortho_height": 2e12}'
camera ortho_1e12 '{"ortho_height": 1e12}'              # in range, but floats at its edges are 59605 apart
camera ortho_wide '{"ortho_height": 1e9, "width": 32768}'  # the image plane reaches 1.6e13
camera up_parallel '{"up": [0, 0, -3]}'
camera yfov_0 '{"yfov_deg": 0}'
camera yfov_180 '{"yfov_deg": 180}'
camera yfov_denormal '{"yfov_deg": 1e-310}'
camera ortho_denormal '{"ortho_height": 5e-324}'
for name in far_1e30 far_1e11 ortho_2e12 ortho_1e12 ortho_wide up_parallel yfov_0 yfov_180 yfov_denormal ortho_denormal; do
    refused "camera $name" "$tmp/s.gltf" --uv --camera "$tmp/$name.json"
done
grep -q "ortho_height" "$tmp/err" || fail "ortho_height 5e-324: the message does not name the key"

# The ends of the ranges render.
camera far_1e5 '{"position": [0, 0, 1e5], "yfov_deg": 0.01}'
camera ortho_tiny '{"ortho_height": 1e-300}'
camera yfov_tiny '{"yfov_deg": 1e-300}'
camera yfov_wide '{"yfov_deg": 179.99999999}'
camera up_nearly_parallel '{"up": [0, 1e-5, -1]}'
for name in far_1e5 ortho_tiny yfov_tiny yfov_wide up_nearly_parallel; do
    rendered "camera $name" "$tmp/s.gltf" --uv --camera "$tmp/$name.json"
done
echo "regress_render: ok"
