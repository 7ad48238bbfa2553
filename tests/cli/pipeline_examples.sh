#!/usr/bin/env bash
# Runs every pipeline example into a temporary folder and checks what it leaves.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
DEMO_DEPTH=6 DEMO_RENDER_SIZE=128 bash pipeline_examples/demo.sh "$bin" "$tmp" >"$tmp/report"
for f in sample.gltf sample.bin sample_baseColor.png sample.oct sample.mip.oct sample.octr render_octree.png render_uv.png sphere.oct; do
  [ -s "$tmp/$f" ] || { echo "FAIL: demo left no $f" >&2; exit 1; }
done
# Six look-ups at the box's face centres, each three finite values in [0,1].
[ "$(grep -cE '^0?\.?[0-9.e-]+ [0-9.e-]+ [0-9.e-]+$' "$tmp/report")" -eq 6 ] ||
  { echo "FAIL: demo printed no six oct-sample values" >&2; cat "$tmp/report" >&2; exit 1; }
grep -q '^psnr: ' "$tmp/report" || { echo "FAIL: demo printed no PSNR of its renders" >&2; exit 1; }
grep -q '^format: octr$' "$tmp/report" || { echo "FAIL: demo printed no .octr report" >&2; exit 1; }
grep -q '^max_depth: 6$' "$tmp/report" || { echo "FAIL: demo printed no oct-info report" >&2; exit 1; }
# render_compare.sh on the sample asset: one table row with a PSNR over 30 dB.
SIZE=64 SPP=1 bash pipeline_examples/render_compare.sh "$bin" "$tmp/compare" "$tmp/sample.gltf" >"$tmp/table"
awk 'NR == 2 && $4 + 0 > 30 { ok = 1 } END { exit !ok }' "$tmp/table" ||
  { echo "FAIL: render_compare.sh gave no row over 30 dB" >&2; cat "$tmp/table" >&2; exit 1; }

# convert-asset.sh: uv2oct | oct-mip | oct-pack, a checked .octr with mip values; a failing
# pipe exits non-zero and leaves an existing output as it was.
bash pipeline_examples/convert-asset.sh "$bin" "$tmp/sample.gltf" "$tmp/asset.octr" --depth 6
"$bin/oct-info" --check "$tmp/asset.octr" >"$tmp/asset.info"
grep -q '^format: octr$' "$tmp/asset.info" && awk '/^mip_values: / && $2 > 0 { ok = 1 } END { exit !ok }' "$tmp/asset.info" ||
  { echo "FAIL: convert-asset.sh made no checked .octr with mip values" >&2; cat "$tmp/asset.info" >&2; exit 1; }
cp "$tmp/asset.octr" "$tmp/asset.before"
if bash pipeline_examples/convert-asset.sh "$bin" "$tmp/missing.gltf" "$tmp/asset.octr" 2>"$tmp/asset.err"; then
  echo "FAIL: convert-asset.sh succeeded on a missing model" >&2; exit 1
fi
cmp -s "$tmp/asset.octr" "$tmp/asset.before" || { echo "FAIL: a failed convert-asset.sh changed its output" >&2; exit 1; }

# paint-decal.sh: the decal (a disc an eighth of the image in radius) changes the render where
# it is and nowhere else: the pixels that changed are the disc's area, within a third.
SIZE=256 bash pipeline_examples/paint-decal.sh "$bin" "$tmp/sample.gltf" "$tmp/paint" >"$tmp/paint.report"
for f in texture.oct camera.json decal.png painted.octr before.png after.png; do
  [ -s "$tmp/paint/$f" ] || { echo "FAIL: paint-decal.sh left no $f" >&2; exit 1; }
done
"$bin/oct-info" --check "$tmp/paint/painted.octr" >/dev/null
"$bin/oct-diff" "$tmp/paint/before.png" "$tmp/paint/after.png" --json >"$tmp/paint.json"
python3 - "$tmp/paint.json" <<'PY' || { echo "FAIL: paint-decal.sh's decal did not land as painted" >&2; cat "$tmp/paint.json" >&2; exit 1; }
import json, math, sys
d = json.load(open(sys.argv[1]))
disc = math.pi * (256 / 8) ** 2
sys.exit(0 if 0.67 * disc < d["over_threshold"] < 1.33 * disc else 1)
PY

# ci-size-check.sh over a folder of two models: a table row each, exit 0 within the ratio,
# exit 4 over it, exit 1 for a model that cannot be converted.
mkdir -p "$tmp/folder/a" "$tmp/folder/b"
"$bin/octex-sample-asset" -o "$tmp/folder/a/one.gltf"
"$bin/octex-sample-asset" -o "$tmp/folder/b/two.gltf"
UV2OCT_ARGS='--depth 6' bash pipeline_examples/ci-size-check.sh "$bin" "$tmp/folder" 1000 >"$tmp/size.ok" ||
  { echo "FAIL: ci-size-check.sh failed within the ratio" >&2; cat "$tmp/size.ok" >&2; exit 1; }
[ "$(grep -cE '^(one|two) +[0-9]+ +[0-9]+ +[0-9.]+ ok$' "$tmp/size.ok")" -eq 2 ] ||
  { echo "FAIL: ci-size-check.sh printed no two ok rows" >&2; cat "$tmp/size.ok" >&2; exit 1; }
set +e
UV2OCT_ARGS='--depth 6' bash pipeline_examples/ci-size-check.sh "$bin" "$tmp/folder" 0.01 >"$tmp/size.over"
over=$?
echo '{' >"$tmp/folder/b/broken.gltf"
UV2OCT_ARGS='--depth 6' bash pipeline_examples/ci-size-check.sh "$bin" "$tmp/folder" 1000 >"$tmp/size.broken"
broken=$?
set -e
[ $over -eq 4 ] && grep -q '2 models: 2 over' "$tmp/size.over" ||
  { echo "FAIL: ci-size-check.sh over the ratio exited $over, not 4" >&2; cat "$tmp/size.over" >&2; exit 1; }
[ $broken -eq 1 ] && grep -qE '^broken +failed: ' "$tmp/size.broken" ||
  { echo "FAIL: ci-size-check.sh with a broken model exited $broken, not 1" >&2; cat "$tmp/size.broken" >&2; exit 1; }
rm "$tmp/folder/b/broken.gltf"

# The Makefile: every model converted under make -j; nothing redone when nothing changed; a
# changed map redoes its model only.
mk=(make -s -f pipeline_examples/Makefile ASSETS="$tmp/folder" OUT="$tmp/made" BIN="$bin" UV2OCT_ARGS='--depth 6')
"${mk[@]}" -j2
for f in a/one.oct a/one.octr b/two.oct b/two.octr; do
  [ -s "$tmp/made/$f" ] || { echo "FAIL: the Makefile made no $f" >&2; exit 1; }
done
"$bin/oct-info" --check "$tmp/made/b/two.octr" >/dev/null
[ -z "$("${mk[@]}" -j2 -n)" ] || { echo "FAIL: the Makefile redoes work when nothing changed" >&2; exit 1; }
touch "$tmp/folder/b/two_baseColor.png"
redo=$("${mk[@]}" -j2 -n)
grep -q 'two.gltf' <<<"$redo" && ! grep -q 'one.gltf' <<<"$redo" ||
  { echo "FAIL: a changed map of two.gltf did not redo it alone: $redo" >&2; exit 1; }

echo "pipeline_examples: ok"
