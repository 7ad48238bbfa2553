#!/usr/bin/env bash
# Aliasing of distant views (issue 11 item 4): the mean absolute frame-to-frame
# change of a far turntable, with oct-render --filter mip and --filter point.
#
#   scripts/aliasing.sh BIN_DIR MODEL.gltf [WORK_DIR]
#
# The model is converted (uv2oct, baseColor at the depth matching its texels)
# and packed (oct-pack: a .octr carries its mip values). The camera is
# oct-render's --view front framing at 128x128, moved FAR (default 4) times as
# far from the model's centre, so the model is a few dozen pixels across; a
# 16-frame --turntable is rendered at 1 spp with each filter. The figure is the
# mean, over the 15 pairs of consecutive frames, of |frame k+1 - frame k| over
# every pixel's R, G and B (the PNGs as OpenImageIO reads them, premultiplied
# by coverage, in [0,1]): the model's own motion counts in both, the flicker of
# undersampled texture only where it aliases. Prints one line per filter:
#   MODEL filter=point mean_change=0.0123
# Needs python3 (the camera JSON) and oiiotool (the image statistics).
set -euo pipefail
bin=$(cd "${1:?usage: aliasing.sh BIN_DIR MODEL.gltf [WORK_DIR]}" && pwd)
model=${2:?usage: aliasing.sh BIN_DIR MODEL.gltf [WORK_DIR]}
far=${FAR:-4}
frames=16
if [ -n "${3:-}" ]; then
  work=$3
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
name=$(basename "$model" .gltf)

"$bin/uv2oct" -q "$model" -o "$work/tex.oct"
"$bin/oct-pack" -q "$work/tex.oct" -o "$work/tex.octr"
"$bin/oct-render" -q "$model" --texture "$work/tex.octr" --view front --size 128x128 --spp 1 \
  -o "$work/near.png" --camera-out "$work/near.json"
python3 - "$work/near.json" "$work/far.json" "$far" <<'EOF'
import json, sys
camera = json.load(open(sys.argv[1]))
k = float(sys.argv[3])
camera["position"] = [t + k * (p - t) for p, t in zip(camera["position"], camera["target"])]
json.dump(camera, open(sys.argv[2], "w"))
EOF

for filter in point mip; do
  mkdir -p "$work/$filter"
  "$bin/oct-render" -q "$model" --texture "$work/tex.octr" --camera "$work/far.json" --spp 1 \
    --turntable "$frames" --filter "$filter" -o "$work/$filter/frame.png"
  total=0
  for ((k = 0; k + 1 < frames; ++k)); do
    a=$(printf '%s/%s/frame.%04d.png' "$work" "$filter" "$k")
    b=$(printf '%s/%s/frame.%04d.png' "$work" "$filter" "$((k + 1))")
    avg=$(oiiotool "$a" --ch R,G,B "$b" --ch R,G,B --absdiff --printstats 2>&1 |
      awk '/Stats Avg:/ {print ($3 + $4 + $5) / 3; exit}')
    [ -n "$avg" ] || { echo "aliasing.sh: no statistics from oiiotool for $a $b" >&2; exit 1; }
    total=$(awk -v t="$total" -v a="$avg" 'BEGIN {printf "%.9f", t + a}')
  done
  awk -v n="$name" -v f="$filter" -v t="$total" -v p="$((frames - 1))" \
    'BEGIN {printf "%s filter=%s mean_change=%.6f\n", n, f, t / p}'
done
