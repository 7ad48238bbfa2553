#!/usr/bin/env bash
# For each glTF model given: convert its baseColor map with uv2oct (the defaults), bake the
# texture into an atlas with oct2atlas (the defaults), render the atlas model with its own
# UVs (--uv) and the original with the octree texture from the same camera, and print the
# PSNR between the two renders (oct-diff) with the atlas's figures: how faithfully the
# atlas carries the octree texture into a plain glTF. With the glTF-Validator installed
# (GLTF_VALIDATOR: its npm package's folder; make deps puts it in build/test-tools), each
# output's error count too.
# Usage: pipeline_examples/atlas_compare.sh BIN_DIR OUT_DIR MODEL.gltf...
# Environment: SIZE (default 1024), SPP (default 16), VIEW (default iso),
# OCT2ATLAS_ARGS (more oct2atlas options, split on spaces: e.g. '--padding 4').
set -euo pipefail
bin=${1:?usage: atlas_compare.sh BIN_DIR OUT_DIR MODEL.gltf...}
out=${2:?usage: atlas_compare.sh BIN_DIR OUT_DIR MODEL.gltf...}
shift 2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
size=${SIZE:-1024}
spp=${SPP:-16}
view=${VIEW:-iso}
validator=${GLTF_VALIDATOR:-$here/../build/test-tools/node_modules/gltf-validator}
read -r -a atlas_args <<<"${OCT2ATLAS_ARGS:-}"
mkdir -p "$out"
printf '%-24s %7s %5s %6s %6s %7s %7s %8s %8s\n' model charts maps size used% stretch seconds psnr_dB errors
for model in "$@"; do
  name=$(basename "$model" .gltf)
  if ! "$bin/uv2oct" "$model" -q -o "$out/$name.oct" 2>"$out/$name.err"; then
    printf '%-24s %s\n' "$name" "skipped: $(head -1 "$out/$name.err")"
    continue
  fi
  if ! "$bin/oct2atlas" "$out/$name.oct" --mesh "$model" -o "$out/$name.atlas.gltf" --json "${atlas_args[@]}" \
    >"$out/$name.atlas.json" 2>"$out/$name.err"; then
    printf '%-24s %s\n' "$name" "oct2atlas failed: $(head -1 "$out/$name.err")"
    continue
  fi
  render=(--view "$view" --size "${size}x${size}" --spp "$spp" --shading unlit)
  "$bin/oct-render" -q "$model" --texture "$out/$name.oct" -o "$out/$name.octree.png" "${render[@]}"
  "$bin/oct-render" -q "$out/$name.atlas.gltf" --uv -o "$out/$name.atlas.png" "${render[@]}"
  psnr=$("$bin/oct-diff" "$out/$name.octree.png" "$out/$name.atlas.png" | sed -n 's/^psnr: //p')
  errors=-
  if [ -f "$validator/package.json" ] && command -v node >/dev/null 2>&1; then
    errors=$(node "$here/../tests/tools/gltf_validate.mjs" "$out/$name.atlas.gltf" --validator "$validator" |
      sed -n 's/^errors: \([0-9]*\).*/\1/p')
  fi
  python3 - "$out/$name.atlas.json" "$name" "$psnr" "$errors" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("%-24s %7d %5d %6d %6.1f %7.3f %7.2f %8s %8s" % (sys.argv[2], r["charts"], r["maps"], r["size"],
      100 * r["utilization"], r["stretch"]["max"], r["seconds"], sys.argv[3], sys.argv[4]))
PY
done
