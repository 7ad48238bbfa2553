#!/usr/bin/env bash
# oct-paint-merge (issue 14, DESIGN.md §6, §12): paint projected from a camera.
#  1. Where paint lands (the sample asset, 512x512 iso view from oct-render --camera-out):
#     a red square painted on the view and merged; rendered again from that camera the
#     square (cropped 5 px inside its edges) equals the paint (>= 35 dB), everything else
#     (the square blanked with a 4 px margin) equals the render before (>= 50 dB), and
#     from the opposite side nothing changed (>= 50 dB: no paint through the model).
#     The same with paint finer than the texture (a --depth 7 texture, --max-depth 9).
#  2. CesiumMan posed at --frame 1.0: a 12 px square fully on the body (the render's
#     alpha), on the part that moved most from the rest pose, rendered back at that frame
#     equals the paint (>= 35 dB), the rest unchanged (>= 50 dB); at the rest pose the red
#     pixels are on the body part painted: their UVs (a copy of the model whose map codes
#     its UVs as colours, converted with uv2oct) lie in the UV box of the square at frame
#     1.0. Skipped without the asset.
#  3. Bad input: a paint of another size, without alpha, a camera that sees none of the
#     model (exit 1), a .octr (exit 2), --paint without --mesh (exit 2), a --layer of
#     another root cube or (WaterBottle) layout, a normal texture (exit 1): one line
#     naming the file, no output left, inputs untouched; the camera that sees nothing is
#     refused within 10 s (a merge takes ~2 s). Grey+alpha and 16-bit paints are
#     accepted (grey paints grey; 16-bit paints as 8-bit); paint only over the background
#     warns and leaves the texture's look-ups and cells as they were.
#     Sections 3-5 paint the depth-7 texture at its own depth (quicker).
#  4. The same bytes for -j 1 and -j 2 and through stdin/stdout; oct-info --check passes.
#  5. --mode erase removes leaves under the paint (and only there); --opacity 0 and a
#     --layer of the texture onto itself in mode replace change no look-up.
# Every check runs; the failures are listed and the script fails at the end.
# Usage: oct_paint_merge.sh BIN_DIR
set -euo pipefail
bin=${1:?usage: oct_paint_merge.sh BIN_DIR}
assets=$(cd "$(dirname "$0")/../.." && pwd)/../shared/assets
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
die() { echo "FAIL: $*" >&2; exit 1; }
merge() { "$bin/oct-paint-merge" "$@"; }
render() { "$bin/oct-render" "$@"; }
command -v oiiotool >/dev/null || die "oiiotool is missing (make deps installs openimageio-tools)"

# psnr A B: oct-diff's PSNR of two images ("inf" when equal); at_least DB A B.
psnr() { "$bin/oct-diff" "$1" "$2" | sed -n 's/^psnr: //p'; }
at_least() {
  local p
  p=$(psnr "$2" "$3") || return 1
  [ "$p" = inf ] || awk -v p="$p" -v m="$1" 'BEGIN { exit !(p + 0 >= m + 0) }' ||
    { echo "  $(basename "$2") vs $(basename "$3"): $p dB, wanted >= $1" >&2; return 1; }
}
below() { ! at_least "$1" "$2" "$3" 2>/dev/null; }
cut() { oiiotool "$1" --cut "$2" -o "$3"; }                              # cut IN WxH+X+Y OUT
blank() { oiiotool "$1" --box:color=0,0,0,1:fill=1 "$2" -o "$3"; }     # blank IN X1,Y1,X2,Y2 OUT
square() {                                                             # square W H X Y K OUT
  oiiotool --create "$1x$2" 4 --box:color=1,0,0,1:fill=1 "$3,$4,$(($3 + $5 - 1)),$(($4 + $5 - 1))" -d uint8 -o "$6"
}
# opposite CAM OUT: the camera with its position mirrored about its target.
opposite() {
  python3 - "$1" "$2" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["position"] = [2 * t - p for p, t in zip(c["position"], c["target"])]
json.dump(c, open(sys.argv[2], "w"))
PY
}
# same_cells A.oct B.oct: the same nodes, leaves and held values (oct-info --json).
same_cells() {
  "$bin/oct-info" --json "$1" >"$tmp/ia.json" && "$bin/oct-info" --json "$2" >"$tmp/ib.json" &&
    python3 - "$tmp/ia.json" "$tmp/ib.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for k in ("nodes", "leaves", "held_values", "levels", "root", "layout"):
    assert a[k] == b[k], (k, a[k], b[k])
PY
}
# same_lookups A.oct B.oct MODEL: oct-diff --mesh finds no difference.
same_lookups() {
  local p
  p=$("$bin/oct-diff" "$1" "$2" --mesh "$3" --points 20000 | sed -n 's/^psnr: //p')
  [ "$p" = inf ] || { echo "  look-ups of $(basename "$1") and $(basename "$2"): $p dB" >&2; return 1; }
}

# 1. Where paint lands, on the generated sample asset.
"$bin/octex-sample-asset" -q -o "$tmp/s.gltf"
"$bin/uv2oct" -q "$tmp/s.gltf" -o "$tmp/t.oct"
render "$tmp/s.gltf" --texture "$tmp/t.oct" --view iso --size 512x512 --spp 4 --camera-out "$tmp/cam.json" \
  -o "$tmp/b.png" -q
square 512 512 200 200 100 "$tmp/paint.png"                # pixels 200..299
merge -q "$tmp/t.oct" --mesh "$tmp/s.gltf" --camera "$tmp/cam.json" --paint "$tmp/paint.png" -o "$tmp/t2.oct" -j 2 ||
  die "oct-paint-merge of a red square"
opposite "$tmp/cam.json" "$tmp/opp.json"
cut "$tmp/paint.png" 90x90+205+205 "$tmp/p_in.png"
# lands TEX PAINTED LABEL: the checks of 1 for TEX painted into PAINTED ($tmp/b.png: TEX's view).
lands() {
  local tex=$1 painted=$2 label=$3
  render "$tmp/s.gltf" --texture "$painted" --camera "$tmp/cam.json" --spp 4 -o "$tmp/a.png" -q
  cut "$tmp/a.png" 90x90+205+205 "$tmp/a_in.png"
  cut "$tmp/b.png" 90x90+205+205 "$tmp/b_in.png"
  below 35 "$tmp/b_in.png" "$tmp/p_in.png" || die "$label: the view is red under the square before painting"
  at_least 35 "$tmp/a_in.png" "$tmp/p_in.png" || fail "$label: the render inside the square is not the paint"
  blank "$tmp/a.png" 196,196,303,303 "$tmp/a_out.png"
  blank "$tmp/b.png" 196,196,303,303 "$tmp/b_out.png"
  at_least 50 "$tmp/a_out.png" "$tmp/b_out.png" || fail "$label: the render outside the square changed"
  render "$tmp/s.gltf" --texture "$tex" --camera "$tmp/opp.json" --spp 4 -o "$tmp/ob.png" -q
  render "$tmp/s.gltf" --texture "$painted" --camera "$tmp/opp.json" --spp 4 -o "$tmp/oa.png" -q
  [ "$("$bin/oct-diff" "$tmp/ob.png" "$tmp/oa.png" | sed -n 's/^compared: //p')" -gt 10000 ] ||
    die "$label: the opposite camera does not see the model"
  at_least 50 "$tmp/oa.png" "$tmp/ob.png" || fail "$label: paint shows from the opposite side (through the model)"
}
lands "$tmp/t.oct" "$tmp/t2.oct" "sample asset"

# Paint finer than the texture: a one-depth depth-7 texture painted down to depth 9
# (the texture is refined under the paint, its old values held).
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 7 -o "$tmp/t7.oct"
merge -q "$tmp/t7.oct" --mesh "$tmp/s.gltf" --camera "$tmp/cam.json" --paint "$tmp/paint.png" --max-depth 9 \
  -o "$tmp/t7p.oct" 2>/dev/null || fail "oct-paint-merge --max-depth 9 on a depth-7 texture"
render "$tmp/s.gltf" --texture "$tmp/t7.oct" --camera "$tmp/cam.json" --spp 4 -o "$tmp/b.png" -q
cp "$tmp/b.png" "$tmp/view7.png"
[ -s "$tmp/t7p.oct" ] && lands "$tmp/t7.oct" "$tmp/t7p.oct" "paint finer than the texture (--depth 7, --max-depth 9)"
# Sections 3-5 paint the depth-7 texture (at its own depth: quicker than the depth-10 one).
merge -q "$tmp/t7.oct" --mesh "$tmp/s.gltf" --camera "$tmp/cam.json" --paint "$tmp/paint.png" -o "$tmp/t7q.oct" -j 2 ||
  die "oct-paint-merge of a red square on the depth-7 texture"

# 2. CesiumMan posed at --frame 1.0.
cm=$assets/CesiumMan/CesiumMan.gltf
if [ -f "$cm" ]; then
  "$bin/uv2oct" -q "$cm" --depth 9 -o "$tmp/cm.oct"
  render "$cm" --texture "$tmp/cm.oct" --frame 1.0 --view iso --size 256x256 --spp 4 --camera-out "$tmp/cmcam.json" \
    -o "$tmp/cm_before.png" -q
  oiiotool "$tmp/cm_before.png" --ch A -o "$tmp/cm_alpha.pgm"
  # The body part: a copy of the model whose map is its UVs (R = u, G = v, 8-bit),
  # rendered at frame 1.0 and at rest from the camera.
  mkdir "$tmp/uvman"
  ln -s "$assets/CesiumMan/CesiumMan_data.bin" "$tmp/uvman/"
  oiiotool --pattern fill:topleft=0,0,0:topright=1,0,0:bottomleft=0,1,0:bottomright=1,1,0 256x256 3 -d uint8 \
    -o "$tmp/uvman/uv.png"
  python3 - "$cm" "$tmp/uvman/m.gltf" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["images"] = [{"uri": "uv.png"}]
json.dump(doc, open(sys.argv[2], "w"))
PY
  "$bin/uv2oct" -q "$tmp/uvman/m.gltf" --depth 9 -o "$tmp/uv.oct"
  render "$cm" --texture "$tmp/uv.oct" --filter point --frame 1.0 --camera "$tmp/cmcam.json" --spp 4 -o "$tmp/uv_f1.png" -q
  render "$cm" --texture "$tmp/uv.oct" --filter point --camera "$tmp/cmcam.json" --spp 4 -o "$tmp/uv_rest.png" -q
  for f in uv_f1 uv_rest; do oiiotool "$tmp/$f.png" --ch R,G,B -o "$tmp/$f.ppm"; done
  # A 12 px square the model covers fully at frame 1.0, on one UV island, on the body part
  # that moved most between rest and frame 1.0 (so paint stored where it was seen fails).
  k=12
  read -r x y < <(python3 - "$tmp" $k <<'PY'
import sys
tmp, k = sys.argv[1], int(sys.argv[2])
def load(name):
    _, dims, _, px = open(f"{tmp}/{name}", "rb").read().split(b"\n", 3)
    return int(dims.split()[0]), int(dims.split()[1]), px
w, h, alpha = load("cm_alpha.pgm")
f1, rest = load("uv_f1.ppm")[2], load("uv_rest.ppm")[2]
uv = lambda px, x, y: (px[3 * (y * w + x)], px[3 * (y * w + x) + 1])
best = None
for y0 in range(0, h - k, 2):
    for x0 in range(0, w - k, 2):
        if any(alpha[y * w + x] != 255 for y in range(y0, y0 + k) for x in range(x0, x0 + k)):
            continue
        uvs = [uv(f1, x, y) for y in range(y0 + 2, y0 + k - 2) for x in range(x0 + 2, x0 + k - 2)]
        lo = [min(u[i] for u in uvs) - 3 for i in range(2)]
        hi = [max(u[i] for u in uvs) + 3 for i in range(2)]
        if (hi[0] - lo[0]) * (hi[1] - lo[1]) > 256 * 256 // 32:
            continue  # across a seam of the UV layout
        moved = sum(1 for y in range(y0, y0 + k) for x in range(x0, x0 + k)
                    if not all(lo[i] <= uv(rest, x, y)[i] <= hi[i] for i in range(2)))
        if best is None or moved > best[0]:
            best = (moved, x0, y0)
assert best and best[0] >= k * k // 2, best
print(best[1], best[2])
PY
  ) || die "CesiumMan: no square on a moving body part"
  square 256 256 "$x" "$y" $k "$tmp/cm_paint.png"
  merge -q "$tmp/cm.oct" --mesh "$cm" --camera "$tmp/cmcam.json" --paint "$tmp/cm_paint.png" --frame 1.0 \
    -o "$tmp/cm2.oct" || die "oct-paint-merge on CesiumMan --frame 1.0"
  render "$cm" --texture "$tmp/cm2.oct" --frame 1.0 --camera "$tmp/cmcam.json" --spp 4 -o "$tmp/cm_after.png" -q
  cut "$tmp/cm_after.png" "$((k - 4))x$((k - 4))+$((x + 2))+$((y + 2))" "$tmp/cm_a_in.png"
  cut "$tmp/cm_paint.png" "$((k - 4))x$((k - 4))+$((x + 2))+$((y + 2))" "$tmp/cm_p_in.png"
  at_least 35 "$tmp/cm_a_in.png" "$tmp/cm_p_in.png" || fail "CesiumMan --frame 1.0: the render inside the square is not the paint"
  box="$((x - 3)),$((y - 3)),$((x + k + 2)),$((y + k + 2))"
  blank "$tmp/cm_after.png" "$box" "$tmp/cm_a_out.png"
  blank "$tmp/cm_before.png" "$box" "$tmp/cm_b_out.png"
  at_least 50 "$tmp/cm_a_out.png" "$tmp/cm_b_out.png" || fail "CesiumMan --frame 1.0: the render outside the square changed"
  render "$cm" --texture "$tmp/cm.oct" --camera "$tmp/cmcam.json" --spp 4 -o "$tmp/rest_before.png" -q
  render "$cm" --texture "$tmp/cm2.oct" --camera "$tmp/cmcam.json" --spp 4 -o "$tmp/rest_after.png" -q
  for f in rest_before rest_after; do oiiotool "$tmp/$f.png" --ch R,G,B -o "$tmp/$f.ppm"; done
  python3 - "$tmp" "$x" "$y" $k <<'PY' || fail "CesiumMan: at the rest pose the paint is not on the body part painted"
import sys
tmp, x0, y0, k = sys.argv[1], *map(int, sys.argv[2:])
def ppm(name):
    _, dims, _, px = open(f"{tmp}/{name}.ppm", "rb").read().split(b"\n", 3)
    w, h = map(int, dims.split())
    return w, h, lambda x, y: tuple(px[3 * (y * w + x):3 * (y * w + x) + 3])
w, h, f1 = ppm("uv_f1")
rest, before, after = (ppm(n)[2] for n in ("uv_rest", "rest_before", "rest_after"))
uvs = [f1(x, y)[:2] for y in range(y0 + 2, y0 + k - 2) for x in range(x0 + 2, x0 + k - 2)]
lo = [min(u[i] for u in uvs) - 3 for i in range(2)]
hi = [max(u[i] for u in uvs) + 3 for i in range(2)]
red = lambda c: c[0] > 200 and c[1] < 60 and c[2] < 60
pts = [(x, y) for y in range(h) for x in range(w) if red(after(x, y))]
assert len(pts) >= k * k // 4, f"{len(pts)} red pixels at rest"
assert not any(red(before(x, y)) for x, y in pts), "red at rest before painting"
off = [(x, y, rest(x, y)) for x, y in pts if not all(lo[i] <= rest(x, y)[i] <= hi[i] for i in range(2))]
assert len(off) <= len(pts) // 10, f"{len(off)} of {len(pts)} red pixels outside UV box {lo}..{hi}: {off[:5]}"
PY
else
  echo "oct_paint_merge: skipping CesiumMan (no $cm)"
fi

# 3. Bad input: the exit code, one line naming the file, nothing written, inputs untouched.
expect() {
  local want=$1 pattern=$2
  shift 2
  rm -f "$tmp/out.oct"
  local rc=0
  timeout "${limit:-20}" "$bin/oct-paint-merge" "$@" -o "$tmp/out.oct" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" != 124 ] || { fail "oct-paint-merge $*: still running after ${limit:-20} s"; return; }
  [ "$rc" = "$want" ] || { fail "oct-paint-merge $*: exit $rc, wanted $want: $(cat "$tmp/err")"; return; }
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "oct-paint-merge $*: not one line: $(cat "$tmp/err")"
  grep -q -- "$pattern" "$tmp/err" || fail "oct-paint-merge $*: no '$pattern' in: $(cat "$tmp/err")"
  [ ! -e "$tmp/out.oct" ] || fail "oct-paint-merge $*: an output was left"
}
cat >"$tmp/away.json" <<'EOF'
{"position": [3.6, 3.6, 3.6], "target": [7.2, 7.2, 7.2], "up": [0, 1, 0], "yfov_deg": 30, "width": 512, "height": 512}
EOF
square 256 256 50 50 50 "$tmp/small.png"
oiiotool --create 512x512 3 --box:color=1,0,0:fill=1 200,200,299,299 -d uint8 -o "$tmp/rgb.png"
oiiotool --create 512x512 2 --box:color=0.5,1:fill=1 200,200,299,299 -d uint8 -o "$tmp/grey.png"
oiiotool --create 512x512 4 --box:color=1,0,0,1:fill=1 200,200,299,299 -d uint16 -o "$tmp/p16.png"
square 512 512 0 0 24 "$tmp/bg.png"
oiiotool "$tmp/view7.png" --cut 24x24+0+0 --ch A --printstats | grep -q 'Stats Max: 0.000000' ||
  die "the view is not background in its top-left corner"
"$bin/oct-procedural" --depth 5 -o "$tmp/proc.oct"
"$bin/oct-pack" "$tmp/t7.oct" -o "$tmp/t.octr"
inputs=("$tmp/t.oct" "$tmp/t7.oct" "$tmp/t.octr" "$tmp/s.gltf" "$tmp/cam.json" "$tmp/away.json" "$tmp/proc.oct" "$tmp"/*.png)
sha256sum "${inputs[@]}" >"$tmp/inputs.sha"
paint=(--mesh "$tmp/s.gltf" --camera "$tmp/cam.json")
expect 1 "small.png" "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/small.png"
expect 1 "rgb.png.*alpha" "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/rgb.png"
limit=10 expect 1 "away.json.*sees none" "$tmp/t.oct" --mesh "$tmp/s.gltf" --camera "$tmp/away.json" --paint "$tmp/paint.png"
expect 2 "t.octr.*unpack" "$tmp/t.octr" "${paint[@]}" --paint "$tmp/paint.png"
expect 2 "mesh" "$tmp/t7.oct" --camera "$tmp/cam.json" --paint "$tmp/paint.png"
expect 1 "proc.oct.*root cube" "$tmp/t7.oct" --layer "$tmp/proc.oct"
# Accepted: grey and alpha paints grey, 16-bit paints as 8-bit does.
merge -q "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/grey.png" -o "$tmp/grey.oct" 2>/dev/null || fail "a grey+alpha paint refused"
if [ -s "$tmp/grey.oct" ]; then
  render "$tmp/s.gltf" --texture "$tmp/grey.oct" --camera "$tmp/cam.json" --spp 4 -o "$tmp/grey_after.png" -q
  cut "$tmp/grey_after.png" 90x90+205+205 "$tmp/g_in.png"
  oiiotool --create 90x90 4 --box:color=0.5,0.5,0.5,1:fill=1 0,0,89,89 -d uint8 -o "$tmp/g_want.png"
  at_least 35 "$tmp/g_in.png" "$tmp/g_want.png" || fail "a grey paint does not paint grey"
fi
merge -q "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/p16.png" -o "$tmp/p16.oct" 2>/dev/null || fail "a 16-bit paint refused"
[ -s "$tmp/p16.oct" ] && { same_lookups "$tmp/p16.oct" "$tmp/t7q.oct" "$tmp/s.gltf" || fail "a 16-bit paint paints otherwise than 8-bit"; }
# Paint only over the background: a warning naming the paint, the texture as it was.
rc=0
merge "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/bg.png" -o "$tmp/bg.oct" 2>"$tmp/err" || rc=$?
[ "$rc" = 0 ] || fail "paint over the background: exit $rc: $(cat "$tmp/err")"
grep -q "warning: .*bg.png" "$tmp/err" || fail "paint over the background: no warning: $(cat "$tmp/err")"
if [ -s "$tmp/bg.oct" ]; then
  same_cells "$tmp/t7.oct" "$tmp/bg.oct" || fail "paint over the background changed the cells"
  same_lookups "$tmp/t7.oct" "$tmp/bg.oct" "$tmp/s.gltf" || fail "paint over the background changed look-ups"
fi
# WaterBottle: a normal texture cannot be painted; a layer of another layout is refused.
wb=$assets/WaterBottle/WaterBottle.gltf
if [ -f "$wb" ]; then
  "$bin/uv2oct" -q "$wb" --depth 5 --map baseColor,normal -o "$tmp/wb.{role}.oct"
  render "$wb" --uv --size 64x64 --spp 1 --camera-out "$tmp/wbcam.json" -o "$tmp/wbview.png" -q
  square 64 64 20 20 20 "$tmp/wbpaint.png"
  sha256sum "$tmp"/wb.* "$tmp/wbpaint.png" >>"$tmp/inputs.sha"
  expect 1 "wb.normal.oct.*normal" "$tmp/wb.normal.oct" --mesh "$wb" --camera "$tmp/wbcam.json" --paint "$tmp/wbpaint.png"
  expect 1 "wb.normal.oct.*layout" "$tmp/wb.baseColor.oct" --layer "$tmp/wb.normal.oct"
else
  echo "oct_paint_merge: skipping the normal texture and the layer of another layout (no $wb)"
fi
sha256sum --quiet -c "$tmp/inputs.sha" || fail "an input changed"

# 4. Determinism, the file's checks, pipes.
merge -q "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/paint.png" -o "$tmp/j1.oct" -j 1 2>/dev/null || fail "-j 1"
cmp -s "$tmp/j1.oct" "$tmp/t7q.oct" || fail "-j 1 and -j 2 differ"
"$bin/oct-info" --check "$tmp/t7q.oct" >/dev/null || fail "oct-info --check of the painted texture"
"$bin/oct-info" --check "$tmp/t2.oct" >/dev/null || fail "oct-info --check of the painted depth-10 texture"
cat "$tmp/t7.oct" | merge -q - "${paint[@]}" --paint "$tmp/paint.png" -o - >"$tmp/pipe.oct" 2>/dev/null || fail "- -o -"
cmp -s "$tmp/pipe.oct" "$tmp/t7q.oct" || fail "stdin/stdout differs from files"

# 5. Modes.
merge -q "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/paint.png" --mode erase -o "$tmp/erase.oct" 2>/dev/null || fail "--mode erase"
if [ -s "$tmp/erase.oct" ]; then
  "$bin/oct-info" --json "$tmp/t7.oct" >"$tmp/ia.json"
  "$bin/oct-info" --json "$tmp/erase.oct" >"$tmp/ib.json"
  python3 -c 'import json,sys; a,b=(json.load(open(p))["leaves"] for p in sys.argv[1:]); assert b < a - 1000, (a, b)' \
    "$tmp/ia.json" "$tmp/ib.json" || fail "--mode erase removed no leaves"
  "$bin/oct-info" --check "$tmp/erase.oct" >/dev/null || fail "oct-info --check after --mode erase"
  render "$tmp/s.gltf" --texture "$tmp/erase.oct" --camera "$tmp/cam.json" --spp 4 -o "$tmp/erase.png" -q
  blank "$tmp/erase.png" 196,196,303,303 "$tmp/e_out.png"
  blank "$tmp/view7.png" 196,196,303,303 "$tmp/v_out.png"
  at_least 50 "$tmp/e_out.png" "$tmp/v_out.png" || fail "--mode erase changed the render outside the paint"
fi
merge -q "$tmp/t7.oct" "${paint[@]}" --paint "$tmp/paint.png" --opacity 0 -o "$tmp/op0.oct" 2>/dev/null || fail "--opacity 0"
[ -s "$tmp/op0.oct" ] && { same_lookups "$tmp/t7.oct" "$tmp/op0.oct" "$tmp/s.gltf" || fail "--opacity 0 changed look-ups"; }
merge -q "$tmp/t7.oct" --layer "$tmp/t7.oct" --mode replace -o "$tmp/self.oct" 2>/dev/null || fail "--layer itself"
[ -s "$tmp/self.oct" ] && { same_lookups "$tmp/t7.oct" "$tmp/self.oct" "$tmp/s.gltf" || fail "--layer itself --mode replace changed look-ups"; }

[ "$failures" = 0 ] || die "$failures check(s) failed"
echo "oct_paint_merge: ok"
