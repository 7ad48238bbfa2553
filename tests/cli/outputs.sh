#!/usr/bin/env bash
# Outputs of the real tools (issue 9, items 5-7, 9, 13-15): a failed write is
# exit 3 with no file; an output that is one of the run's inputs (by any name,
# through links) is refused with exit 2 and the input untouched; devices,
# FIFOs and symbolic links as outputs; a run's outputs as a set; long names;
# float options that are not finite; errors naming the output once.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 64 >/dev/null
png=$(ls "$tmp"/*.png | head -1)
buf=$(ls "$tmp"/*.bin | head -1)
"$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/t.oct" 2>/dev/null
"$bin/oct-pack" "$tmp/t.oct" -o "$tmp/t.octr" 2>/dev/null
printf '0 0 0\n0.1 0.2 0.3\n' >"$tmp/points.txt"
cp -r "$tmp" "$tmp.orig"
trap 'rm -rf "$tmp" "$tmp.orig"' EXIT

# expect CODE PATTERN CMD...: exit CODE, exactly one stderr line matching PATTERN.
expect() {
    local want=$1 pattern=$2 rc=0
    shift 2
    "$@" >"$tmp/out" 2>"$tmp/err" </dev/null || rc=$?
    [ "$rc" = "$want" ] || fail "$*: exit $rc, wanted $want: $(cat "$tmp/err")"
    [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$*: wanted one line on stderr: $(cat "$tmp/err")"
    grep -Eq -- "$pattern" "$tmp/err" || fail "$*: stderr lacks /$pattern/: $(cat "$tmp/err")"
}
# unchanged FILE...: each file is byte for byte what it was before the tests.
unchanged() {
    for f in "$@"; do
        cmp -s "$f" "$tmp.orig/${f#"$tmp"/}" || fail "$f was changed"
    done
}
no_temporaries() {
    local left
    left=$(find "$tmp" -name '.*.tmp.*' | head -5)
    [ -z "$left" ] || fail "temporary files left behind: $left"
}

# ---- 6. An output that is one of the run's inputs: exit 2, the input untouched.
ln -s "$buf" "$tmp/buffer-link.bin"
ln "$png" "$tmp/map-hardlink.png"
expect 2 "is the same file as the input|is also an input" "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$buf"
expect 2 "is the same file as the input|is also an input" "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$png"
expect 2 "is also an input" "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/s.gltf"
expect 2 "is the same file" "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/buffer-link.bin"
expect 2 "is the same file" "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/map-hardlink.png"
[ -L "$tmp/buffer-link.bin" ] || fail "the link to the buffer is no longer a link"
expect 2 "is the same file as the input|is also an input" "$bin/oct-render" "$tmp/s.gltf" --uv --size 16x16 --spp 1 -o "$png"
ln "$tmp/t.octr" "$tmp/texture-hardlink.png"
expect 2 "is the same file as the input" "$bin/oct-render" "$tmp/s.gltf" --texture "$tmp/t.octr" --size 16x16 --spp 1 -o "$tmp/texture-hardlink.png"
expect 2 "not a .png or .exr name" "$bin/oct-render" "$tmp/s.gltf" --texture "$tmp/t.octr" --size 16x16 --spp 1 -o "$tmp/t.octr"
expect 2 "is also an input" "$bin/oct-sample" "$tmp/t.octr" --points "$tmp/points.txt" -o "$tmp/t.octr"
expect 2 "is also an input" "$bin/oct-sample" "$tmp/t.octr" --points "$tmp/points.txt" -o "$tmp/points.txt"
expect 2 "is also an input" "$bin/oct-pack" "$tmp/t.oct" -o "$tmp/t.oct"
expect 2 "is also an input" "$bin/oct-pack" --unpack "$tmp/t.octr" -o "$tmp/t.octr"
"$bin/oct-render" "$tmp/s.gltf" --uv --size 16x16 --spp 1 -o "$tmp/cam.png" --camera-out "$tmp/cam.json" 2>/dev/null
cp "$tmp/cam.json" "$tmp.orig/cam.json"
expect 2 "is also an input" "$bin/oct-render" "$tmp/s.gltf" --uv --camera "$tmp/cam.json" --spp 1 -o "$tmp/x.png" --camera-out "$tmp/cam.json"
[ ! -e "$tmp/x.png" ] || fail "a refused --camera-out left its image"
# stdin that is a file is an input too.
rc=0; "$bin/oct-pack" - -o "$tmp/t.oct" <"$tmp/t.oct" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] || fail "oct-pack - -o FILE < FILE: exit $rc: $(cat "$tmp/err")"
unchanged "$tmp/s.gltf" "$buf" "$png" "$tmp/t.oct" "$tmp/t.octr" "$tmp/points.txt" "$tmp/cam.json"
no_temporaries

# ---- 7. Special targets: a device written in place, a FIFO's reader gets the bytes, links followed.
if mknod "$tmp/null" c 1 3 2>/dev/null; then
    "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/null" 2>"$tmp/err" || fail "uv2oct -o a null device: $(cat "$tmp/err")"
    "$bin/oct-pack" "$tmp/t.oct" -o "$tmp/null" 2>"$tmp/err" || fail "oct-pack -o a null device: $(cat "$tmp/err")"
    "$bin/oct-procedural" --depth 4 -o "$tmp/null" 2>"$tmp/err" || fail "oct-procedural -o a null device: $(cat "$tmp/err")"
    "$bin/oct-sample" "$tmp/t.octr" --points "$tmp/points.txt" -o "$tmp/null" 2>"$tmp/err" || fail "oct-sample -o a null device"
    [ -c "$tmp/null" ] || fail "the null device was replaced by a regular file"
    rm "$tmp/null"
else
    echo "outputs: mknod not permitted here: device targets not tested"
fi
if mknod "$tmp/full" c 1 7 2>/dev/null; then
    # 5. A failed write (ENOSPC): exit 3, the output named once.
    expect 3 "full: write failed" "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/full"
    [ "$(grep -o "$tmp/full" "$tmp/err" | wc -l)" = 1 ] || fail "uv2oct names its output more than once: $(cat "$tmp/err")"
    expect 3 "full: write failed" "$bin/oct-pack" "$tmp/t.oct" -o "$tmp/full"
    [ "$(grep -o "$tmp/full" "$tmp/err" | wc -l)" = 1 ] || fail "oct-pack names its output more than once: $(cat "$tmp/err")"
    expect 3 "full: write failed" "$bin/oct-pack" --unpack "$tmp/t.octr" -o "$tmp/full"
    # 9. A run's outputs as a set: a failed --camera-out leaves no image, a failed image no camera.
    ln -s "$tmp/full" "$tmp/full.png"
    expect 3 "write failed" "$bin/oct-render" "$tmp/s.gltf" --uv --size 16x16 --spp 1 -o "$tmp/set.png" --camera-out "$tmp/full"
    [ ! -e "$tmp/set.png" ] || fail "a failed --camera-out left its image"
    expect 3 "write failed" "$bin/oct-render" "$tmp/s.gltf" --uv --size 16x16 --spp 1 -o "$tmp/full.png" --camera-out "$tmp/set.json"
    [ ! -e "$tmp/set.json" ] || fail "a failed image left its --camera-out"
    rm "$tmp/full" "$tmp/full.png"
fi
# 9. --camera-out into a missing folder: exit 3 before any image is written.
expect 3 "no/such/cam.json" "$bin/oct-render" "$tmp/s.gltf" --uv --size 16x16 --spp 1 -o "$tmp/set.png" --camera-out "$tmp/no/such/cam.json"
[ ! -e "$tmp/set.png" ] || fail "a --camera-out into a missing folder left the image"
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from-fifo.oct" &
reader=$!
"$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/fifo" 2>"$tmp/err" || fail "uv2oct -o a FIFO: $(cat "$tmp/err")"
wait "$reader"
cmp -s "$tmp/from-fifo.oct" "$tmp/t.oct" || fail "the FIFO's reader did not get the texture"
[ -p "$tmp/fifo" ] || fail "the FIFO was replaced"
# /dev/stdout: the kernel's link to a pipe is written in place; to a file, that file is replaced.
"$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o /dev/stdout 2>"$tmp/err" | cat >"$tmp/via-pipe.oct" || fail "-o /dev/stdout to a pipe: $(cat "$tmp/err")"
cmp -s "$tmp/via-pipe.oct" "$tmp/t.oct" || fail "-o /dev/stdout to a pipe: wrong bytes"
"$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o /dev/stdout >"$tmp/via-file.oct" 2>"$tmp/err" || fail "-o /dev/stdout to a file: $(cat "$tmp/err")"
cmp -s "$tmp/via-file.oct" "$tmp/t.oct" || fail "-o /dev/stdout to a file: wrong bytes"
[ -L /dev/stdout ] || [ -c /dev/stdout ] || fail "/dev/stdout was replaced"
mkdir "$tmp/real"
ln -s real/target.oct "$tmp/link.oct"
"$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/link.oct" 2>"$tmp/err" || fail "uv2oct -o a dangling link: $(cat "$tmp/err")"
[ -L "$tmp/link.oct" ] || fail "the symbolic link was replaced by a file"
cmp -s "$tmp/real/target.oct" "$tmp/t.oct" || fail "the link's target does not hold the texture"
"$bin/oct-procedural" --depth 3 -o "$tmp/link.oct" 2>/dev/null || fail "oct-procedural -o an existing link"
[ -L "$tmp/link.oct" ] && "$bin/oct-info" --check "$tmp/real/target.oct" >/dev/null || fail "writing through an existing link"
no_temporaries

# ---- 5. A write the system refuses midway (a file size limit): exit 3, no file, for every kind of output.
limited() { (trap '' XFSZ; ulimit -f 8; "$@"); }  # 8 blocks of 512 bytes
expect 3 "write failed" limited "$bin/oct-render" "$tmp/s.gltf" --uv --size 256x256 --spp 1 -o "$tmp/big.png"
[ ! -e "$tmp/big.png" ] || fail "a failed PNG write left a file"
expect 3 "write failed" limited "$bin/oct-render" "$tmp/s.gltf" --uv --size 256x256 --spp 1 --turntable 3 -o "$tmp/turn.png"
[ -z "$(ls "$tmp"/turn.* 2>/dev/null)" ] || fail "a failed turntable left frames: $(ls "$tmp"/turn.*)"
expect 3 "write failed" limited "$bin/oct-render" "$tmp/s.gltf" --uv --size 256x256 --spp 1 -o "$tmp/big.exr"
[ ! -e "$tmp/big.exr" ] || fail "a failed EXR write left a file"
expect 3 "write failed" limited "$bin/uv2oct" "$tmp/s.gltf" --depth 7 -o "$tmp/big.oct"
[ ! -e "$tmp/big.oct" ] || fail "a failed .oct write left a file"
no_temporaries

# ---- 13. A legal 244-byte name: the temporary beside it stays within 255 bytes.
long=$(printf 'n%.0s' $(seq 240)).oct
"$bin/uv2oct" "$tmp/s.gltf" --depth 5 -o "$tmp/$long" 2>"$tmp/err" || fail "a 244-byte output name: $(cat "$tmp/err")"
cmp -s "$tmp/$long" "$tmp/t.oct" || fail "the 244-byte output is wrong"
rm "$tmp/$long"

# ---- 14. Float options: not a finite number is a usage error (a NaN gate would never fail).
for v in nan inf -inf 1e999 '' 0x; do
    expect 2 "must be a finite number" "$bin/oct-diff" "$tmp/cam.png" "$tmp/cam.png" --max-rmse "$v"
    expect 2 "must be a finite number" "$bin/oct-diff" "$tmp/cam.png" "$tmp/cam.png" --threshold "$v"
    expect 2 "must be a finite number" "$bin/oct-info" "$tmp/t.oct" --compare-2d "$tmp/s.gltf" --max-ratio "$v"
    expect 2 "must be a finite number" "$bin/uv2oct" "$tmp/s.gltf" --adaptive --tolerance "$v" -o "$tmp/x.oct"
    expect 2 "must be a finite number" "$bin/oct-render" "$tmp/s.gltf" --uv --frame "$v" -o "$tmp/x.png"
done

# ---- 15. An empty output path is a usage error; the hint to --help is on the error's line.
expect 2 "empty" "$bin/uv2oct" "$tmp/s.gltf" -o ''
expect 2 "empty" "$bin/oct-pack" "$tmp/t.oct" -o ''
expect 2 "empty" "$bin/oct-render" "$tmp/s.gltf" --uv -o ''
expect 2 "\(see 'uv2oct --help'\)$" "$bin/uv2oct" --no-such-flag
no_temporaries

# Eight runs writing one output at once (depths 3..10, so each file differs): each exits 0,
# and what is left is one of them whole (its bytes), with no temporary beside it.
mkdir "$tmp/race"
for d in 3 4 5 6 7 8 9 10; do "$bin/uv2oct" "$tmp/s.gltf" --depth "$d" -q -o "$tmp/race/ref$d.oct"; done
pids=()
for d in 3 4 5 6 7 8 9 10; do
    "$bin/uv2oct" "$tmp/s.gltf" --depth "$d" -q -o "$tmp/race/one.oct" &
    pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || fail "a concurrent run writing one output failed"; done
"$bin/oct-info" --check "$tmp/race/one.oct" >/dev/null || fail "concurrent runs left an invalid output"
same=0
for d in 3 4 5 6 7 8 9 10; do cmp -s "$tmp/race/one.oct" "$tmp/race/ref$d.oct" && same=1; done
[ $same = 1 ] || fail "concurrent runs left an output that is none of theirs"
[ -z "$(ls -A "$tmp/race" | grep -v -E '^(one|ref[0-9]+)\.oct$' || true)" ] ||
    fail "concurrent runs left temporaries: $(ls -A "$tmp/race")"

# A full disk (a 64 KiB tmpfs, where this user may mount one): exit 3 naming the output, no
# partial file, and a file already there untouched.
full=$tmp/full
mkdir "$full"
if mount -t tmpfs -o size=64k tmpfs "$full" 2>/dev/null; then
    trap 'umount "$full" 2>/dev/null || true; rm -rf "$tmp" "$tmp.orig"' EXIT
    printf 'kept\n' >"$full/kept.txt"
    "$bin/uv2oct" "$tmp/s.gltf" --depth 5 -q -o "$full/small.oct"  # fits
    expect 3 "full/big\.oct: write failed: No space left on device" "$bin/uv2oct" "$tmp/s.gltf" --depth 8 -o "$full/big.oct"
    [ "$(ls -A "$full")" = "$(printf 'kept.txt\nsmall.oct')" ] || fail "a full disk left: $(ls -A "$full")"
    [ "$(cat "$full/kept.txt")" = kept ] && "$bin/oct-info" --check "$full/small.oct" >/dev/null ||
        fail "a full disk damaged the files already there"
    expect 3 "small\.oct: write failed: No space left on device" "$bin/uv2oct" "$tmp/s.gltf" --depth 8 -o "$full/small.oct"
    "$bin/oct-info" --check "$full/small.oct" >/dev/null || fail "a full disk damaged the output it was to replace"
    umount "$full"
else
    echo "outputs: full-disk check skipped: cannot mount a tmpfs here"
fi
echo "outputs: ok"
