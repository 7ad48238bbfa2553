#!/usr/bin/env bash
# A CI gate on texture size: every glTF model in a folder (MODEL.gltf or .glb, at any depth)
# converted with uv2oct's defaults and stored compressed (--compress), then sized against the
# 2D maps it replaces, as files on disk (oct-info --compare-2d). Prints one table row per model
# and a summary line.
# Usage: pipeline_examples/ci-size-check.sh BIN_DIR FOLDER [MAX_RATIO]
#   MAX_RATIO: the most a model's .oct may be, as a multiple of its maps on disk (default 2.0).
# Environment: UV2OCT_ARGS (more uv2oct options, split on spaces), KEEP_DIR (keep the .oct files
# there instead of in a temporary folder).
# Exit: 0 every model within MAX_RATIO; 4 some model over it; 1 some model could not be
# converted or sized (its row says why); 2 usage.
set -uo pipefail
usage() { echo "usage: ci-size-check.sh BIN_DIR FOLDER [MAX_RATIO]" >&2; exit 2; }
bin=${1:-}
folder=${2:-}
max=${3:-2.0}
[ -n "$bin" ] && [ -d "$folder" ] || usage
read -r -a uv2oct_args <<<"${UV2OCT_ARGS:-}"
if [ -n "${KEEP_DIR:-}" ]; then
  work=$KEEP_DIR
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
printf '%-32s %12s %12s %8s %s\n' model octree_bytes maps_bytes ratio verdict
models=0 over=0 failed=0
while IFS= read -r -d '' model; do
  models=$((models + 1))
  name=$(basename "${model%.*}")
  oct="$work/$models-$name.oct"
  if ! "$bin/uv2oct" "$model" --compress -q "${uv2oct_args[@]}" -o "$oct" 2>"$work/err"; then
    printf '%-32s %s\n' "$name" "failed: $(head -1 "$work/err")"
    failed=$((failed + 1))
    continue
  fi
  "$bin/oct-info" "$oct" --compare-2d "$model" --max-ratio "$max" --json >"$work/info.json" 2>"$work/err"
  status=$?
  if [ $status -ne 0 ] && [ $status -ne 4 ]; then
    printf '%-32s %s\n' "$name" "failed: $(head -1 "$work/err")"
    failed=$((failed + 1))
    continue
  fi
  row=$(python3 -c 'import json, sys
c = json.load(open(sys.argv[1]))["compare_2d"]
print(c["octree"]["on_disk"], c["maps_2d"]["on_disk"], "%.3f" % c["ratio"]["on_disk"])' "$work/info.json")
  read -r octree maps ratio <<<"$row"
  verdict=ok
  if [ $status -eq 4 ]; then
    verdict="over $max"
    over=$((over + 1))
  fi
  printf '%-32s %12s %12s %8s %s\n' "$name" "$octree" "$maps" "$ratio" "$verdict"
done < <(find "$folder" -type f \( -name '*.gltf' -o -name '*.glb' \) -print0 | sort -z)
echo "$models models: $over over ${max}x their maps on disk, $failed failed"
[ $failed -eq 0 ] || exit 1
[ $over -eq 0 ] || exit 4
exit 0
