#!/usr/bin/env bash
# make fuzz-smoke's run (tests/fuzz/README.md): every fuzz target in FUZZ_BIN for SECONDS
# seconds on a copy of its seed corpus (tests/fuzz/corpus/NAME is never grown), one after
# the other. Fails when any target stops on a crash, leak, timeout, out-of-memory or
# sanitizer report; the input is kept as ARTIFACTS/NAME-crash-… (or leak-, timeout-, oom-).
# Ends with the executions per target.
#   usage: smoke.sh FUZZ_BIN ARTIFACTS [SECONDS]
set -uo pipefail

bin=$1
artifacts=$2
seconds=${3:-60}
corpus_root=$(cd "$(dirname "$0")" && pwd)/corpus
mkdir -p "$artifacts"
work=$(mktemp -d "${TMPDIR:-/tmp}/octex-fuzz-smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT

targets=()
for dir in "$corpus_root"/*/; do targets+=("$(basename "$dir")"); done

failed=()
summary=()
start=$(date +%s)
for name in "${targets[@]}"; do
  exe=$bin/fuzz_$name
  if [ ! -x "$exe" ]; then
    echo "fuzz-smoke: error: $exe is missing (build the octex_fuzz_targets target)" >&2
    failed+=("$name (not built)")
    continue
  fi
  mkdir -p "$work/$name"
  cp "$corpus_root/$name"/* "$work/$name"/
  log=$artifacts/$name.log
  echo "fuzz-smoke: $name for ${seconds}s (log: $log)"
  "$exe" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$name-" "$work/$name" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ $rc -ne 0 ] || grep -q -E '^SUMMARY: (Address|Undefined|Leak)Sanitizer|runtime error:' "$log"; then
    failed+=("$name (exit $rc)")
    echo "fuzz-smoke: $name FAILED (exit $rc):" >&2
    grep -E 'ERROR: |SUMMARY: |runtime error:|Test unit written to' "$log" | head -20 >&2
  fi
  summary+=("$(printf '  %-14s %12s executions  exit %d' "$name" "${execs:-?}" "$rc")")
done

echo
echo "fuzz-smoke: $(($(date +%s) - start)) s wall time; executions per target:"
printf '%s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz-smoke: FAILED: ${failed[*]}" >&2
  echo "Each input is kept in $artifacts; make it a regression input: tests/fuzz/regressions/NAME/SHORT-NAME" >&2
  exit 1
fi
echo "fuzz-smoke: no target found a problem"
