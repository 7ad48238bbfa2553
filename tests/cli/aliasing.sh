#!/usr/bin/env bash
# Minification against aliasing (issue 11 item 4): a far 16-frame turntable of the
# sample asset at 128x128, 1 spp, flickers less with oct-render --filter mip than
# with --filter point (scripts/aliasing.sh measures the mean absolute change between
# consecutive frames). Skipped without python3 or oiiotool, which the script needs.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
for tool in python3 oiiotool; do
  command -v "$tool" >/dev/null || { echo "skip: no $tool"; exit 0; }
done

"$bin/octex-sample-asset" -q -o "$tmp/sample.gltf"
bash scripts/aliasing.sh "$bin" "$tmp/sample.gltf" "$tmp/work" >"$tmp/figures.txt"
cat "$tmp/figures.txt"
point=$(awk '/filter=point/ {sub("mean_change=", "", $3); print $3}' "$tmp/figures.txt")
mip=$(awk '/filter=mip/ {sub("mean_change=", "", $3); print $3}' "$tmp/figures.txt")
[ -n "$point" ] && [ -n "$mip" ] || fail "no figures from scripts/aliasing.sh"
awk -v m="$mip" -v p="$point" 'BEGIN {exit !(m < p)}' ||
  fail "mip flickers no less than point: mean change $mip vs $point"
# Both filters render the same coverage: only the texture look-up differs.
for k in 0000 0007; do
  a=$(oiiotool "$tmp/work/point/frame.$k.png" --ch A --printstats 2>&1 | awk '/Stats Avg:/ {print $3}')
  b=$(oiiotool "$tmp/work/mip/frame.$k.png" --ch A --printstats 2>&1 | awk '/Stats Avg:/ {print $3}')
  [ "$a" = "$b" ] || fail "frame $k: coverage $a (point) vs $b (mip)"
done
echo "aliasing: mip $mip < point $point"
