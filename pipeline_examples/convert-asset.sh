#!/usr/bin/env bash
# One asset to its render texture, through pipes: uv2oct (the defaults: parts, local depths,
# the size budget) | oct-mip (mip values, normal flags ORed up) | oct-pack (the tiled .octr).
# Every .oct stream ends in a checksum, so a byte lost on the way fails the next tool, and the
# output is written whole or not at all (a failed pipe leaves no OUT.octr, and an older one
# stays as it was).
# Usage: pipeline_examples/convert-asset.sh BIN_DIR MODEL.gltf OUT.octr [uv2oct options...]
# Exit: 0 done; the first failing tool's status otherwise (pipefail).
set -euo pipefail
bin=${1:?usage: convert-asset.sh BIN_DIR MODEL.gltf OUT.octr [uv2oct options...]}
model=${2:?usage: convert-asset.sh BIN_DIR MODEL.gltf OUT.octr [uv2oct options...]}
out=${3:?usage: convert-asset.sh BIN_DIR MODEL.gltf OUT.octr [uv2oct options...]}
shift 3
"$bin/uv2oct" "$model" -q "$@" -o - | "$bin/oct-mip" - -q -o - | "$bin/oct-pack" - -q -o "$out"
