#!/usr/bin/env bash
# The main job on the generated sample asset (make demo runs it; it grows with each tool):
#  1. write the sample asset: a UV-mapped rounded box with a checker-and-gradient map, as glTF;
#  2. convert its map into an octree texture with uv2oct (through a pipe, checked end to end),
#     and size it against the 2D map;
#  3. write a procedural octree texture (a coloured sphere shell) and print its oct-info report.
# Usage: pipeline_examples/demo.sh BIN_DIR [OUT_DIR]   (OUT_DIR defaults to build/demo)
set -euo pipefail
bin=${1:?usage: demo.sh BIN_DIR [OUT_DIR]}
out=${2:-build/demo}
depth=${DEMO_DEPTH:-9}
mkdir -p "$out"

"$bin/octex-sample-asset" -o "$out/sample.gltf"
echo "sample asset: $out/sample.gltf (+ sample.bin, sample_baseColor.png)"

"$bin/uv2oct" "$out/sample.gltf" -o - | "$bin/oct-info" --check - >/dev/null
"$bin/uv2oct" "$out/sample.gltf" -o "$out/sample.oct"
echo "converted: $out/sample.oct"
"$bin/oct-info" "$out/sample.oct" --compare-2d "$out/sample.gltf" | grep -E '^(max_depth|leaves|compare_2d\.(maps_2d|octree|ratio)\.)'
echo

# Any tool reads '-' as stdin and writes '-o -' to stdout; the file is checked end to end.
"$bin/oct-procedural" --shape sphere --depth "$depth" -o - | "$bin/oct-info" --check - >/dev/null
"$bin/oct-procedural" --shape sphere --depth "$depth" -o "$out/sphere.oct"
echo "octree texture: $out/sphere.oct"
echo
"$bin/oct-info" "$out/sphere.oct"
