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
echo "pipeline_examples: ok"
