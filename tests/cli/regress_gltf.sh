#!/usr/bin/env bash
# Regression inputs of the glTF readers (issue 9): every tests/data/regress/gltf/*.gltf
# is a small self-contained model (data-URI buffers) named after what it once
# broke (a crash, a hang, gigabytes allocated). Each goes through every tool
# that reads a glTF: uv2oct, oct-render --uv, oct-info --compare-2d and
# oct-diff --mesh, with and without --allow-outside-paths; each must refuse it
# (exit 1, one line on stderr naming the model) within a minute (`timeout`: a
# hang fails) and 1.5 GB of address space (an allocation before checking fails).
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/oct-procedural" --depth 3 -o "$tmp/t.oct" 2>/dev/null || fail "oct-procedural"
models=(tests/data/regress/gltf/*.gltf)
[ -e "${models[0]}" ] || fail "no regression inputs in tests/data/regress/gltf"

# Tools run under an address-space cap, so an allocation sized from a lying count
# fails; sanitizer builds reserve more than that up front, so they run uncapped.
cap=1500000
(ulimit -v "$cap"; "$bin/uv2oct" --version) >/dev/null 2>&1 || cap=unlimited

for model in "${models[@]}"; do
    name=$(basename "$model")
    for flag in "" --allow-outside-paths; do
        for tool in uv2oct oct-render oct-info oct-diff; do
            case $tool in
            uv2oct) args=("$model" -o "$tmp/out.oct" --depth 4) ;;
            oct-render) args=("$model" --uv -o "$tmp/out.png" --size 16x16 --spp 1) ;;
            oct-info) args=("$tmp/t.oct" --compare-2d "$model") ;;
            oct-diff) args=("$tmp/t.oct" "$tmp/t.oct" --mesh "$model" --points 100) ;;
            esac
            [ -z "$flag" ] || args+=("$flag")
            rc=0
            (ulimit -v "$cap"; timeout 60 "$bin/$tool" "${args[@]}" >/dev/null 2>"$tmp/err") || rc=$?
            what="$name: $tool${flag:+ $flag}"
            [ "$rc" = 1 ] || fail "$what: exit $rc, wanted 1 (124: a hang; 134/139: a crash): $(head -c 400 "$tmp/err")"
            [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$what: wanted one line on stderr: $(head -c 400 "$tmp/err")"
            grep -q "$name" "$tmp/err" || fail "$what: the message does not name the model: $(cat "$tmp/err")"
            [ ! -e "$tmp/out.oct" ] && [ ! -e "$tmp/out.png" ] || fail "$what: output left behind"
        done
    done
done
echo "regress_gltf: ${#models[@]} inputs refused by every glTF reader"
