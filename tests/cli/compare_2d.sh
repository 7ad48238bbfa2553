#!/usr/bin/env bash
# oct-info --compare-2d: an octree texture's bytes beside the 2D maps of a glTF
# model (on disk and raw), the ratios, the --max-ratio gate (exit 4, report still
# printed), and the errors: no map of that role (1), model missing (3), usage (2).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
info() { "$bin/oct-info" "$@"; }
value() { sed -n "s/^$1: //p" "$2"; }  # a key's value in a text report

"$bin/octex-sample-asset" -o "$tmp/sample.gltf" --size 256 >/dev/null
"$bin/oct-procedural" --depth 6 -o "$tmp/t.oct"
png=$tmp/sample_baseColor.png
[ -f "$png" ] || fail "the sample asset has no $png"
png_bytes=$(stat -c %s "$png")
oct_bytes=$(stat -c %s "$tmp/t.oct")

# The text report: 2D raw = 256 x 256 x 3, on disk = the PNG's size, ratios octree / 2D.
info "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" >"$tmp/out" 2>"$tmp/err" || fail "compare: $(cat "$tmp/err")"
[ ! -s "$tmp/err" ] || fail "compare printed on stderr: $(cat "$tmp/err")"
[ "$(value compare_2d.map "$tmp/out")" = baseColor ] || fail "default map is not the texture's role"
[ "$(value compare_2d.maps_2d.count "$tmp/out")" = 1 ] || fail "wanted one image"
[ "$(value compare_2d.maps_2d.raw "$tmp/out")" = $((256 * 256 * 3)) ] || fail "2D raw bytes: $(value compare_2d.maps_2d.raw "$tmp/out")"
[ "$(value compare_2d.maps_2d.on_disk "$tmp/out")" = "$png_bytes" ] || fail "2D on-disk bytes != PNG size $png_bytes"
grep -q "^compare_2d.images.0: name sample_baseColor.png image 0 width 256 height 256 channels 3 bits_per_channel 8 on_disk $png_bytes raw 196608$" "$tmp/out" \
  || fail "per-image line: $(grep images "$tmp/out")"
[ "$(value compare_2d.octree.on_disk "$tmp/out")" = "$oct_bytes" ] || fail "octree on-disk bytes != .oct size"
leaves=$(value leaves "$tmp/out")
[ "$(value compare_2d.octree.raw "$tmp/out")" = $((leaves * 3)) ] || fail "octree raw bytes != leaves x 3"
python3 - "$(value compare_2d.ratio.on_disk "$tmp/out")" "$(value compare_2d.ratio.raw "$tmp/out")" \
  "$oct_bytes" "$png_bytes" "$((leaves * 3))" <<'PY' || fail "ratios"
import sys
disk, raw, ob, pb, orw = map(float, sys.argv[1:])
assert abs(disk - ob / pb) < 1e-9 * disk, (disk, ob / pb)
assert abs(raw - orw / (256 * 256 * 3)) < 1e-9 * raw, raw
PY

# --json: the same numbers.
info --json "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" | python3 -c '
import json, sys
png, oct_bytes, leaves = map(int, sys.argv[1:])
c = json.load(sys.stdin)["compare_2d"]
assert c["map"] == "baseColor", c
assert c["maps_2d"] == {"count": 1, "on_disk": png, "raw": 256 * 256 * 3}, c
img = c["images"][0]
assert (img["width"], img["height"], img["channels"], img["bits_per_channel"]) == (256, 256, 3, 8), img
assert img["on_disk"] == png and img["raw"] == 196608, img
assert c["octree"] == {"on_disk": oct_bytes, "raw": leaves * 3}, c
assert abs(c["ratio"]["on_disk"] - oct_bytes / png) < 1e-12, c
assert abs(c["ratio"]["raw"] - leaves * 3 / 196608) < 1e-12, c
' "$png_bytes" "$oct_bytes" "$leaves" || fail "--json report"

# The gate: under budget exits 0; over budget exits 4, one gate line, report still printed.
info "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --max-ratio 1000 >/dev/null || fail "--max-ratio 1000 failed"
rc=0; info "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --max-ratio 0.0001 >"$tmp/out" 2>"$tmp/err" || rc=$?
[ "$rc" = 4 ] || fail "--max-ratio 0.0001: exit $rc, wanted 4"
grep -q '^compare_2d.ratio.on_disk: ' "$tmp/out" || fail "gate: no report printed"
[ "$(wc -l <"$tmp/err")" = 1 ] || fail "gate: wanted one stderr line: $(cat "$tmp/err")"
grep -q '^oct-info: gate failed: octree texture is .* its 2D maps on disk, over --max-ratio 0.0001$' "$tmp/err" \
  || fail "gate message: $(cat "$tmp/err")"
rc=0; info --json "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --max-ratio 0.0001 >"$tmp/out" 2>/dev/null || rc=$?
[ "$rc" = 4 ] || fail "--json --max-ratio 0.0001: exit $rc"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))["compare_2d"]["ratio"]' "$tmp/out" || fail "gate: bad JSON"

# An embedded image (data URI) is probed from memory, with its encoded size.
python3 - "$tmp/sample.gltf" "$png" "$tmp/embedded.gltf" <<'PY'
import base64, json, sys
g = json.load(open(sys.argv[1]))
g["images"][0] = {"uri": "data:image/png;base64," + base64.b64encode(open(sys.argv[2], "rb").read()).decode()}
json.dump(g, open(sys.argv[3], "w"))
PY
info --json "$tmp/t.oct" --compare-2d "$tmp/embedded.gltf" | python3 -c '
import json, sys
c = json.load(sys.stdin)["compare_2d"]
assert c["maps_2d"] == {"count": 1, "on_disk": int(sys.argv[1]), "raw": 196608}, c
assert "embedded" in c["images"][0]["name"], c
' "$png_bytes" || fail "embedded image"

# Errors: exit code and one stderr line naming the tool (and the model).
expect() {
  local want=$1 rc=0; shift
  info "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
  [ "$rc" = "$want" ] || fail "oct-info $*: exit $rc, wanted $want: $(cat "$tmp/err")"
  grep -q "^oct-info: error: " "$tmp/err" || fail "oct-info $*: no error line: $(cat "$tmp/err")"
}
expect 1 "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --map emissive
[ "$(wc -l <"$tmp/err")" = 1 ] || fail "--map emissive: wanted one stderr line: $(cat "$tmp/err")"
grep -q "sample.gltf: .*'emissive'" "$tmp/err" || fail "--map emissive: model and role not named: $(cat "$tmp/err")"
[ ! -s "$tmp/out" ] || fail "--map emissive printed a report"
expect 3 "$tmp/t.oct" --compare-2d "$tmp/missing.gltf"
grep -q "missing.gltf" "$tmp/err" || fail "missing model not named"
mv "$png" "$tmp/gone.png"
expect 1 "$tmp/t.oct" --compare-2d "$tmp/sample.gltf"
grep -q "sample_baseColor.png" "$tmp/err" || fail "missing image not named: $(cat "$tmp/err")"
mv "$tmp/gone.png" "$png"
expect 2 "$tmp/t.oct" --max-ratio 2
expect 2 "$tmp/t.oct" --map baseColor
expect 2 "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --map bump
expect 1 "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --map normal  # the asset has no normal map
expect 2 "$tmp/t.oct" --compare-2d "$tmp/sample.gltf" --max-ratio -1

# A real model, when the shared assets are there.
box=
for candidate in ../shared/assets/BoxTextured/glTF/BoxTextured.gltf ../shared/assets/BoxTextured/BoxTextured.gltf; do
  [ -f "$candidate" ] && { box=$candidate; break; }
done
if [ -n "$box" ]; then
  logo=$(dirname "$box")/CesiumLogoFlat.png
  info --json "$tmp/t.oct" --compare-2d "$box" | python3 -c '
import json, os, sys
c = json.load(sys.stdin)["compare_2d"]
img = c["images"][0]
assert c["maps_2d"]["count"] == 1 and img["name"] == "CesiumLogoFlat.png", c
assert img["on_disk"] == os.path.getsize(sys.argv[1]), img
assert img["raw"] == img["width"] * img["height"] * img["channels"] * img["bits_per_channel"] // 8, img
assert abs(c["ratio"]["on_disk"] - c["octree"]["on_disk"] / c["maps_2d"]["on_disk"]) < 1e-12, c
' "$logo" || fail "BoxTextured"
else
  echo "skip: no BoxTextured model in ../shared/assets"
fi
echo "compare_2d: ok"
