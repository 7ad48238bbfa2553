#!/usr/bin/env bash
# For each glTF model given: convert its baseColor map with uv2oct --match-texels, pack it,
# render the model with the octree texture and with its own map (--uv) from the same camera,
# and print the PSNR between the two renders (oct-diff): how faithful the conversion is.
# Usage: pipeline_examples/render_compare.sh BIN_DIR OUT_DIR MODEL.gltf...
# Environment: SIZE (default 1024), SPP (default 16), VIEW (default iso), FRAME (pose, seconds),
# UV2OCT_ARGS (more uv2oct options, split on spaces: e.g. '--fit --parts none').
set -euo pipefail
bin=${1:?usage: render_compare.sh BIN_DIR OUT_DIR MODEL.gltf...}
out=${2:?usage: render_compare.sh BIN_DIR OUT_DIR MODEL.gltf...}
shift 2
size=${SIZE:-1024}
spp=${SPP:-16}
view=${VIEW:-iso}
pose=()
read -r -a uv2oct_args <<<"${UV2OCT_ARGS:-}"
[ -n "${FRAME:-}" ] && pose=(--frame "$FRAME")
mkdir -p "$out"
printf '%-24s %6s %10s %8s\n' model depth leaves psnr_dB
for model in "$@"; do
  name=$(basename "$model" .gltf)
  # A model uv2oct cannot convert (no baseColor map, ...) gets its reason as its row.
  if ! "$bin/uv2oct" "$model" --match-texels "${uv2oct_args[@]}" -q -o "$out/$name.oct" 2>"$out/$name.err"; then
    printf '%-24s %s\n' "$name" "skipped: $(head -1 "$out/$name.err")"
    continue
  fi
  "$bin/oct-pack" "$out/$name.oct" -o "$out/$name.octr"
  # --filter point: --uv looks its maps up at points too, so the PSNR compares look-ups.
  "$bin/oct-render" "$model" --texture "$out/$name.octr" -o "$out/$name.octree.png" \
    --view "$view" --size "${size}x${size}" --spp "$spp" --shading unlit --filter point "${pose[@]}"
  "$bin/oct-render" "$model" --uv -o "$out/$name.uv.png" \
    --view "$view" --size "${size}x${size}" --spp "$spp" --shading unlit "${pose[@]}"
  psnr=$("$bin/oct-diff" "$out/$name.octree.png" "$out/$name.uv.png" | sed -n 's/^psnr: //p')
  depth=$("$bin/oct-info" "$out/$name.octr" | sed -n 's/^max_depth: //p')
  leaves=$("$bin/oct-info" "$out/$name.octr" | sed -n 's/^leaves: //p')
  printf '%-24s %6s %10s %8s\n' "$name" "$depth" "$leaves" "$psnr"
done
