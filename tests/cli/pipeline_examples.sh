#!/usr/bin/env bash
# Runs every pipeline example into a temporary folder and checks what it leaves.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
DEMO_DEPTH=6 bash pipeline_examples/demo.sh "$bin" "$tmp" >"$tmp/report"
for f in sample.gltf sample.bin sample_baseColor.png sphere.oct; do
  [ -s "$tmp/$f" ] || { echo "FAIL: demo left no $f" >&2; exit 1; }
done
grep -q '^max_depth: 6$' "$tmp/report" || { echo "FAIL: demo printed no oct-info report" >&2; exit 1; }
echo "pipeline_examples: ok"
