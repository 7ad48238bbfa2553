#!/usr/bin/env bash
# The main job on the generated sample asset (make demo runs it; it grows with each tool):
#  1. write the sample asset: a UV-mapped rounded box with a checker-and-gradient map, as glTF;
#  2. convert its map into an octree texture with uv2oct (through a pipe, checked end to end),
#     and size it against the 2D map;
#  3. give every node its mip value with oct-mip (the normal flags ORed up the tree), pack it
#     into the tiled render file (.octr) and look it up at a few surface points;
#  4. render it with the octree texture and with its own 2D map (--uv), and compare the two;
#  5. write a procedural octree texture (a coloured sphere shell) and print its oct-info report.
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

# Mip values (every node's average of the surface below it) and normal flags ORed up the tree;
# point look-ups do not change, and oct-pack would compute the same values itself.
"$bin/oct-mip" "$out/sample.oct" -o "$out/sample.mip.oct"
echo "mip values: $out/sample.mip.oct"
"$bin/oct-info" "$out/sample.mip.oct" | grep -E '^(nodes|mip_values):'

# The render file: breadth-first tiles loaded on demand; every tile verified by --check.
"$bin/uv2oct" "$out/sample.gltf" -o - | "$bin/oct-mip" - -o - | "$bin/oct-pack" - -o "$out/sample.octr"
echo "packed: $out/sample.octr (uv2oct | oct-mip | oct-pack)"
"$bin/oct-info" --check "$out/sample.octr" | grep -E '^(format|tile_depth|tiles\.count|bytes_per_leaf\.on_disk):'
# Look-ups at the centre of each face of the box (texture space is the model's rest pose).
printf '%s\n' '# x y z: the box is 2 x 1.4 x 1.6' '1 0 0' '-1 0 0' '0 0.7 0' '0 -0.7 0' '0 0 0.8' '0 0 -0.8' >"$out/points.txt"
echo "oct-sample (smooth) at the centre of each face, sRGB:"
"$bin/oct-sample" "$out/sample.octr" --points "$out/points.txt"
echo

# Seen: the octree texture beside the 2D map it came from, from the same camera
# (--filter point: --uv looks its map up at points too, so the two compare look-ups).
size=${DEMO_RENDER_SIZE:-512}
"$bin/oct-render" "$out/sample.gltf" --texture "$out/sample.octr" -o "$out/render_octree.png" \
  --view iso --size "${size}x${size}" --spp 16 --filter point
"$bin/oct-render" "$out/sample.gltf" --uv -o "$out/render_uv.png" --view iso --size "${size}x${size}" --spp 16
echo "renders: $out/render_octree.png (octree texture) and $out/render_uv.png (2D map, --uv)"
"$bin/oct-diff" "$out/render_octree.png" "$out/render_uv.png" | grep -E '^(rmse|psnr):'
echo

# Any tool reads '-' as stdin and writes '-o -' to stdout; the file is checked end to end.
"$bin/oct-procedural" --shape sphere --depth "$depth" -o - | "$bin/oct-info" --check - >/dev/null
"$bin/oct-procedural" --shape sphere --depth "$depth" -o "$out/sphere.oct"
echo "octree texture: $out/sphere.oct"
echo
"$bin/oct-info" "$out/sphere.oct"
