#!/usr/bin/env bash
# The shell of texture-in, texture-out tools (cli/common: texture_input.h,
# texture_output.h, history.h, Command::setFormats), seen through the tools that use it:
#  - a texture from '-' (oct-sample, oct-diff, oct-render --texture -): read from a
#    pipe, and refused at a terminal (exit 2) instead of waiting on it;
#  - the "history" entry a texture-out tool appends: tool, release, settings;
#  - --compress and --max-memory-mb, declared alike by every tool that has them;
#  - --version listing the format versions from one place;
#  - octex-sample-asset refusing '-o -' (formats/ knows no '-').
set -euo pipefail
bin=$(cd "$1" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/octex-sample-asset" -q -o "$tmp/s.gltf" --size 64
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 5 -o "$tmp/s.oct"
"$bin/oct-pack" -q "$tmp/s.oct" -o "$tmp/s.octr"
printf '0 0 0\n0.5 0.2 0.1\n' >"$tmp/points.txt"

# A texture from a pipe: the same as from its file.
for tex in s.oct s.octr; do
    "$bin/oct-sample" "$tmp/$tex" --points "$tmp/points.txt" -o "$tmp/file.txt"
    "$bin/oct-sample" - --points "$tmp/points.txt" -o "$tmp/pipe.txt" <"$tmp/$tex"
    cmp -s "$tmp/file.txt" "$tmp/pipe.txt" || fail "oct-sample: $tex from stdin differs from the file"
done
"$bin/oct-render" -q "$tmp/s.gltf" --texture "$tmp/s.octr" -o "$tmp/file.png" --size 24x16 --spp 1
cat "$tmp/s.octr" | "$bin/oct-render" -q "$tmp/s.gltf" --texture - -o "$tmp/pipe.png" --size 24x16 --spp 1 ||
    fail "oct-render --texture - from a pipe"
cmp -s "$tmp/file.png" "$tmp/pipe.png" || fail "oct-render: a texture from stdin renders differently"
"$bin/oct-render" -q "$tmp/s.gltf" --texture - -o "$tmp/bad.png" --size 8x8 --spp 1 \
    <"$tmp/points.txt" 2>"$tmp/err" && fail "oct-render: a text file on stdin accepted"
grep -q "^oct-render: error: <stdin>: neither an .oct nor an .octr file" "$tmp/err" ||
    fail "oct-render: stdin that is no texture: $(cat "$tmp/err")"
[ -e "$tmp/bad.png" ] && fail "oct-render: output left after a bad texture"

# A texture from '-' at a terminal is refused, not waited for (needs a pseudo-terminal;
# `timeout` turns a tool that waits into a failure).
if script -qec true /dev/null >/dev/null 2>&1; then
    at_terminal() {  # NAME COMMAND...: the command, at a terminal, must refuse and exit 2
        local name=$1 rc=0
        shift
        timeout 60 script -qec "$(printf '%q ' "$@"); echo \"rc=\$?\"" /dev/null >"$tmp/term" 2>&1 </dev/null || rc=$?
        [ "$rc" -eq 124 ] && fail "$name: waited on the terminal"
        grep -q "refusing to read binary data from a terminal" "$tmp/term" || fail "$name at a terminal: $(cat "$tmp/term")"
        grep -q "rc=2" "$tmp/term" || fail "$name at a terminal: not exit 2: $(cat "$tmp/term")"
    }
    at_terminal "oct-render --texture -" "$bin/oct-render" "$tmp/s.gltf" --texture - -o "$tmp/t.png" --size 8x8 --spp 1
    at_terminal "oct-sample -" "$bin/oct-sample" - --points "$tmp/points.txt" -o "$tmp/t.txt"
    at_terminal "oct-diff - B" "$bin/oct-diff" - "$tmp/s.oct" --mesh "$tmp/s.gltf"
    at_terminal "oct-pack -" "$bin/oct-pack" - -o "$tmp/t.octr"
    at_terminal "oct-pack --unpack -" "$bin/oct-pack" --unpack - -o "$tmp/t.oct"
    [ -e "$tmp/t.png" ] || [ -e "$tmp/t.txt" ] || [ -e "$tmp/t.octr" ] || [ -e "$tmp/t.oct" ] &&
        fail "an output left by a run refused at a terminal"
fi

# History: one entry per tool that made the texture, with the release and its settings.
release=$("$bin/uv2oct" --version | sed -n 's/^uv2oct \([^ ]*\) .*/\1/p')
[ -n "$release" ] || fail "uv2oct --version: no release"
"$bin/oct-info" --json "$tmp/s.oct" >"$tmp/info.json"
python3 - "$tmp/info.json" "$release" <<'PY' || fail "uv2oct: history entry"
import json, sys
m = json.load(open(sys.argv[1]))["metadata"]
h = m["history"]
assert len(h) == 1 and h[0]["tool"] == "uv2oct" and h[0]["version"] == sys.argv[2], h
assert h[0]["settings"]["depth"] == 5 and h[0]["settings"]["depth_from"] == "--depth", h
assert m["source"]["asset"] == "s.gltf", m
PY
"$bin/oct-procedural" -q --depth 3 -o "$tmp/p.oct"
"$bin/oct-info" --json "$tmp/p.oct" >"$tmp/info.json"
python3 - "$tmp/info.json" "$release" <<'PY' || fail "oct-procedural: history entry"
import json, sys
h = json.load(open(sys.argv[1]))["metadata"]["history"]
assert h == [{"settings": {"depth": 3, "shape": "sphere"}, "tool": "oct-procedural", "version": sys.argv[2]}], h
PY
# A container conversion carries the history unchanged.
"$bin/oct-pack" -q --unpack "$tmp/s.octr" -o "$tmp/back.oct"
"$bin/oct-info" --json "$tmp/s.oct" >"$tmp/a.json"
"$bin/oct-info" --json "$tmp/back.oct" >"$tmp/b.json"
python3 - "$tmp/a.json" "$tmp/b.json" <<'PY' || fail "oct-pack: the metadata not carried unchanged"
import json, sys
assert json.load(open(sys.argv[1]))["metadata"] == json.load(open(sys.argv[2]))["metadata"]
PY

# --compress: the body as a zstd frame, the same texture.
"$bin/oct-procedural" -q --depth 3 --compress -o "$tmp/pz.oct"
grep -qx 'encoding: zstd' <<<"$("$bin/oct-info" "$tmp/pz.oct")" || fail "oct-procedural --compress: not zstd"
"$bin/oct-pack" -q --unpack --compress "$tmp/s.octr" -o "$tmp/backz.oct"
grep -qx 'encoding: zstd' <<<"$("$bin/oct-info" "$tmp/backz.oct")" || fail "oct-pack --unpack --compress: not zstd"
"$bin/oct-sample" "$tmp/backz.oct" --points "$tmp/points.txt" -o "$tmp/z.txt"
"$bin/oct-sample" "$tmp/s.oct" --points "$tmp/points.txt" -o "$tmp/raw.txt"
cmp -s "$tmp/z.txt" "$tmp/raw.txt" || fail "--compress changed the texture"
for tool in uv2oct oct-procedural oct-pack; do
    help=$("$bin/$tool" --help)  # not piped into grep -q: the tool would die of SIGPIPE when grep stops reading
    grep -q -- '--compress' <<<"$help" || fail "$tool: no --compress"
done

# --max-memory-mb: one declaration, one help line, one meaning.
help_line=
for tool in oct-pack oct-sample oct-render; do
    line=$("$bin/$tool" --help | grep -A1 -- '--max-memory-mb' | tr -s ' ' | tr '\n' ' ')
    [ -n "$line" ] || fail "$tool: no --max-memory-mb"
    [ -z "$help_line" ] || [ "$line" = "$help_line" ] || fail "$tool: --max-memory-mb differs: $line / $help_line"
    help_line=$line
done
"$bin/oct-procedural" -q --depth 8 -o "$tmp/big.oct"
"$bin/oct-pack" -q --max-memory-mb 1 "$tmp/big.oct" -o "$tmp/big.octr" 2>"$tmp/err" && fail "oct-pack: --max-memory-mb 1 not applied"
[ -e "$tmp/big.octr" ] && fail "oct-pack: output left past --max-memory-mb"
"$bin/oct-sample" --max-memory-mb 1 - --points "$tmp/points.txt" <"$tmp/big.oct" >/dev/null 2>"$tmp/err" &&
    fail "oct-sample: --max-memory-mb 1 not applied to stdin"
grep -q "^oct-sample: error: <stdin>: " "$tmp/err" || fail "oct-sample past --max-memory-mb: $(cat "$tmp/err")"

# --version lists the formats each tool reads or writes.
for tool in oct-sample oct-render oct-pack oct-info; do
    "$bin/$tool" --version | grep -qx "$tool $release (liboctex $release) formats: oct 1.0 octr 2.1" ||
        fail "$tool --version: $("$bin/$tool" --version)"
done
for tool in uv2oct oct-procedural; do
    "$bin/$tool" --version | grep -qx "$tool $release (liboctex $release) formats: oct 1.0" ||
        fail "$tool --version: $("$bin/$tool" --version)"
done

# '-' is the tools' convention, refused where an output cannot be a stream.
(cd "$tmp" && "$bin/octex-sample-asset" -o - 2>"$tmp/err") && fail "octex-sample-asset -o - accepted"
grep -q "^octex-sample-asset: error: a glTF output needs a file path" "$tmp/err" ||
    fail "octex-sample-asset -o -: $(cat "$tmp/err")"
ls "$tmp" | grep -q '^-' && fail "octex-sample-asset -o - wrote a file named -*"

echo "texture_shell: ok"
