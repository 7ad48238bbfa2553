#!/usr/bin/env bash
# Same bytes out of every tool as recorded: converts, packs, samples, renders and
# reports on the sample asset (and the procedural sphere) and compares each output's
# SHA-256 with tests/data/same_bytes/SHA256SUMS, recorded before the house refactor
# of issue 10. A refactor must not change a byte; a change that means to (a format
# version, a new history field, a fixed look-up) re-records the sums with
#   OCTEX_RECORD_SAME_BYTES=1 bash tests/cli/same_bytes.sh build/bin
# and says in its commit which outputs changed and why.
set -euo pipefail
bin=$(cd "${1:?usage: same_bytes.sh BIN_DIR}" && pwd)
sums=$(pwd)/tests/data/same_bytes/SHA256SUMS
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

# Each output is produced twice where threads could matter (-j1 and -j2): the
# bytes do not depend on --threads.
"$bin/octex-sample-asset" -q -o sample.gltf
"$bin/uv2oct" -q sample.gltf -o plain.oct
"$bin/uv2oct" -q -j1 sample.gltf -o plain_j1.oct
cmp plain.oct plain_j1.oct
"$bin/uv2oct" -q sample.gltf --depth 7 --compress -o depth7_zstd.oct
"$bin/uv2oct" -q -j2 sample.gltf --adaptive -o adaptive.oct
"$bin/uv2oct" -q -j1 sample.gltf --adaptive -o adaptive_j1.oct
cmp adaptive.oct adaptive_j1.oct
"$bin/uv2oct" -q sample.gltf --adaptive --tolerance 0.02 -o adaptive_t02.oct
"$bin/oct-pack" -q plain.oct -o plain.octr
"$bin/oct-pack" -q -j1 plain.oct -o plain_j1.octr
cmp plain.octr plain_j1.octr
"$bin/oct-pack" -q adaptive.oct --tile-depth 4 --compress -o adaptive_zstd.octr
"$bin/oct-pack" -q --unpack plain.octr -o unpacked.oct
"$bin/oct-procedural" -q --depth 7 -o sphere.oct
"$bin/oct-procedural" -q --depth 6 --compress -o sphere_zstd.oct

printf '%s\n' '1 0 0' '-1 0 0' '0 0.7 0' '0 -0.7 0' '0 0 0.8' '0 0 -0.8' \
  '0.93 0.41 0.52' '-0.5 0.69 -0.3' '0.2 -0.3 0.79' >points.txt
for filter in nearest smooth quartic; do
  "$bin/oct-sample" plain.octr --points points.txt --filter "$filter" -o "sample_$filter.txt"
  "$bin/oct-sample" adaptive.oct --points points.txt --filter "$filter" --linear -o "sample_adaptive_$filter.txt"
done

"$bin/oct-render" -q sample.gltf --texture plain.octr -o render_octree.png --view iso --size 96x80 --spp 4 \
  --filter point
"$bin/oct-render" -q -j1 sample.gltf --texture plain.octr -o render_octree_j1.png --view iso --size 96x80 --spp 4 \
  --filter point
cmp render_octree.png render_octree_j1.png
"$bin/oct-render" -q sample.gltf --texture adaptive.oct -o render_adaptive.png --view front --size 64x64 --spp 2 \
  --filter point
# The default filter, mip: from a .oct (mip values computed in memory) as from its .octr.
"$bin/oct-render" -q -j2 sample.gltf --texture plain.oct -o render_mip.png --view iso --size 48x40 --spp 1
"$bin/oct-render" -q -j1 sample.gltf --texture plain.octr -o render_mip_octr_j1.png --view iso --size 48x40 --spp 1
cmp render_mip.png render_mip_octr_j1.png
"$bin/oct-render" -q sample.gltf --uv -o render_uv.png --view iso --size 96x80 --spp 4
"$bin/oct-diff" render_octree.png render_uv.png >diff_renders.txt || true

"$bin/oct-info" --json plain.oct >info_plain.json
"$bin/oct-info" --json adaptive_zstd.octr >info_adaptive_octr.json
"$bin/oct-info" --json sphere.oct >info_sphere.json

outputs=(sample.gltf sample.bin sample_baseColor.png plain.oct depth7_zstd.oct adaptive.oct
  adaptive_t02.oct plain.octr adaptive_zstd.octr unpacked.oct sphere.oct sphere_zstd.oct
  sample_nearest.txt sample_smooth.txt sample_quartic.txt sample_adaptive_nearest.txt
  sample_adaptive_smooth.txt sample_adaptive_quartic.txt render_octree.png render_adaptive.png
  render_mip.png render_uv.png diff_renders.txt info_plain.json info_adaptive_octr.json info_sphere.json)

if [ "${OCTEX_RECORD_SAME_BYTES:-0}" = 1 ]; then
  sha256sum "${outputs[@]}" >"$sums"
  echo "recorded ${#outputs[@]} sums in $sums"
  exit 0
fi
# Every output listed in the sums exists and matches; every output made is listed.
[ "$(awk '{print $2}' "$sums" | sort)" = "$(printf '%s\n' "${outputs[@]}" | sort)" ] || {
  echo "FAIL: the outputs made and the outputs in $sums differ" >&2; exit 1; }
if ! sha256sum --quiet -c "$sums"; then
  echo "FAIL: outputs above differ from those recorded in $sums" >&2
  exit 1
fi
echo "same_bytes: ${#outputs[@]} outputs match"
