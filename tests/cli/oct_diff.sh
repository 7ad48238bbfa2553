#!/usr/bin/env bash
# oct-diff on images and on textures. Images: random 8-bit and 16-bit PNGs (written by
# a small Python PNG encoder) whose statistics Python computes directly over the pixels
# either image covers; equal images give rmse 0 and psnr inf; a size mismatch, a
# corrupt or missing file, bad flags and a texture without --mesh give their exit
# codes. Textures: the sample asset through uv2oct at depths 6 and 8, compared over
# its surface: a .oct and its .octr agree exactly, the two depths differ, the numbers
# are the same for any --threads, a different channel layout is refused. --max-rmse
# exits 4 after printing the report, and 0 when the gate passes.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
diff_() { "$bin/oct-diff" "$@"; }
expect_exit() {  # expect_exit CODE ARGS...: the exit code, and an error naming the tool on stderr
    local want=$1; shift
    local rc=0
    "$bin/oct-diff" "$@" >"$tmp/out" 2>"$tmp/err" || rc=$?
    [ "$rc" = "$want" ] || fail "oct-diff $*: exit $rc, wanted $want ($(cat "$tmp/err"))"
    [ "$want" = 0 ] || [ "$want" = 4 ] || grep -q '^oct-diff: error: ' "$tmp/err" || fail "oct-diff $*: no error message"
}

# ---- images --------------------------------------------------------------------
python3 - "$tmp" <<'PY'
import json, math, random, struct, sys, zlib
tmp = sys.argv[1]
def png(path, w, h, channels, bits, pixels):  # pixels: rows of per-pixel tuples of codes
    colour = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    raw = b""
    for row in pixels:
        raw += b"\0" + b"".join(struct.pack(">" + ("B" if bits == 8 else "H") * channels, *p) for p in row)
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bits, colour, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
rng = random.Random(5)
expected = {}
for name, bits, channels in (("u8", 8, 4), ("u16", 16, 4), ("rgb", 8, 3)):
    w, h, top = 23, 11, (1 << bits) - 1
    a, b = [], []
    for y in range(h):
        ra, rb = [], []
        for x in range(w):
            pa = [rng.randrange(top + 1) for _ in range(3)]
            pb = [min(top, max(0, v + rng.choice((0, 0, 1, -1, 7, -40)) * (top // 255))) for v in pa]
            alpha_a = alpha_b = top
            if channels == 4:  # some pixels covered by one image only, some by neither
                alpha_a = rng.choice((0, top // 2, top))
                alpha_b = rng.choice((0, top))
            ra.append(tuple(pa + ([alpha_a] if channels == 4 else [])))
            rb.append(tuple(pb + ([alpha_b] if channels == 4 else [])))
        a.append(ra); b.append(rb)
    png(f"{tmp}/{name}_a.png", w, h, channels, bits, a)
    png(f"{tmp}/{name}_b.png", w, h, channels, bits, b)
    threshold = 3.5 / 255
    sq, mx, over, n, excl = 0.0, 0.0, 0, 0, 0
    for y in range(h):
        for x in range(w):
            pa, pb = a[y][x], b[y][x]
            if channels == 4 and pa[3] == 0 and pb[3] == 0:
                excl += 1
                continue
            e = [abs(pa[c] - pb[c]) / top for c in range(3)]
            sq += sum(v * v for v in e); mx = max(mx, max(e)); over += max(e) > threshold; n += 1
    rmse = math.sqrt(sq / (3 * n))
    expected[name] = {"compared": n, "excluded": excl, "rmse": rmse, "psnr": 20 * math.log10(1 / rmse),
                      "max_error": mx, "over_threshold": over}
json.dump(expected, open(f"{tmp}/expected.json", "w"))
png(f"{tmp}/small.png", 5, 3, 3, 8, [[(1, 2, 3)] * 5] * 3)
PY

for name in u8 u16 rgb; do
    diff_ --json --threshold "$(python3 -c 'print(3.5/255)')" "$tmp/${name}_a.png" "$tmp/${name}_b.png" >"$tmp/$name.json"
    python3 - "$tmp" "$name" <<'PY' || fail "$name: statistics differ from the direct computation"
import json, sys
tmp, name = sys.argv[1], sys.argv[2]
got, want = json.load(open(f"{tmp}/{name}.json")), json.load(open(f"{tmp}/expected.json"))[name]
assert got["kind"] == "images" and got["pixels"] == 23 * 11, got
for k in ("compared", "excluded", "over_threshold"):
    assert got[k] == want[k], (k, got[k], want[k])
for k in ("rmse", "psnr", "max_error"):
    assert abs(got[k] - want[k]) <= 1e-6 * max(1.0, abs(want[k])), (k, got[k], want[k])
assert got["excluded"] > 0 if name != "rgb" else got["excluded"] == 0
PY
done

# Equal images: rmse 0, psnr inf, in text and JSON.
diff_ "$tmp/u8_a.png" "$tmp/u8_a.png" >"$tmp/same.txt"
grep -qx 'rmse: 0.0' "$tmp/same.txt" || fail "equal images: $(cat "$tmp/same.txt")"
grep -qx 'psnr: inf' "$tmp/same.txt" || fail "equal images: psnr not inf"
grep -qx 'over_threshold: 0' "$tmp/same.txt" || fail "equal images: pixels over the threshold"

# Gate: the report is printed, then exit 4; a generous gate passes.
rmse=$(python3 -c "import json; print(json.load(open('$tmp/u8.json'))['rmse'])")
expect_exit 4 "$tmp/u8_a.png" "$tmp/u8_b.png" --max-rmse "$(python3 -c "print($rmse * 0.99)")"
grep -q '^rmse: ' "$tmp/out" || fail "gate: no report on stdout"
grep -qx 'gate: failed' "$tmp/out" || fail "gate: not reported failed"
grep -q '^oct-diff: gate failed: ' "$tmp/err" || fail "gate: no message"
expect_exit 0 "$tmp/u8_a.png" "$tmp/u8_b.png" --max-rmse "$(python3 -c "print($rmse * 1.01)")"
grep -qx 'gate: passed' "$tmp/out" || fail "gate: not reported passed"

# Bad input.
expect_exit 1 "$tmp/u8_a.png" "$tmp/small.png"            # sizes differ
grep -q 'small.png' "$tmp/err" || fail "size mismatch: the file is not named"
head -c 40 "$tmp/u8_a.png" >"$tmp/cut.png"
expect_exit 1 "$tmp/u8_a.png" "$tmp/cut.png"              # truncated
echo "not an image" >"$tmp/text.png"
expect_exit 1 "$tmp/text.png" "$tmp/u8_a.png"
expect_exit 3 "$tmp/u8_a.png" "$tmp/missing.png"
grep -q 'missing.png' "$tmp/err" || fail "missing file: not named"
expect_exit 2 "$tmp/u8_a.png"
expect_exit 2 "$tmp/u8_a.png" "$tmp/u8_b.png" --threshold 2
expect_exit 2 "$tmp/u8_a.png" "$tmp/u8_b.png" --max-rmse -1
expect_exit 2 "$tmp/u8_a.png" "$tmp/u8_b.png" --bogus
expect_exit 2 "$tmp/u8_a.png" "$tmp/x.oct"                 # textures need --mesh
expect_exit 2 - "$tmp/u8_a.png" </dev/null                   # images are not read from stdin

# ---- textures ------------------------------------------------------------------
"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 256 >/dev/null
"$bin/uv2oct" "$tmp/s.gltf" --depth 6 -o "$tmp/s6.oct"
"$bin/uv2oct" "$tmp/s.gltf" --depth 8 -o "$tmp/s8.oct"
"$bin/oct-pack" "$tmp/s8.oct" -o "$tmp/s8.octr"

diff_ --json --points 200000 "$tmp/s8.oct" "$tmp/s8.octr" --mesh "$tmp/s.gltf" >"$tmp/t_same.json"
diff_ --json --points 200000 "$tmp/s6.oct" "$tmp/s8.octr" --mesh "$tmp/s.gltf" --threads 1 >"$tmp/t1.json"
diff_ --json --points 200000 "$tmp/s6.oct" "$tmp/s8.octr" --mesh "$tmp/s.gltf" --threads 2 >"$tmp/t2.json"
cmp -s "$tmp/t1.json" "$tmp/t2.json" || fail "textures: --threads changes the report"
diff_ --json --points 200000 --seed 2 "$tmp/s6.oct" "$tmp/s8.octr" --mesh "$tmp/s.gltf" >"$tmp/t_seed.json"
python3 - "$tmp" <<'PY' || fail "texture statistics"
import json, sys
tmp = sys.argv[1]
same, t, seed2 = (json.load(open(f"{tmp}/{n}.json")) for n in ("t_same", "t1", "t_seed"))
assert same["kind"] == "textures" and same["points"] == 200000, same
assert same["rmse"] == 0 and same["psnr"] == "inf" and same["compared"] == 200000, same
assert t["compared"] + t["excluded"] == 200000 and t["compared"] > 190000, t
assert 0.002 < t["rmse"] < 0.2 and 14 < t["psnr"] < 54 and t["max_error"] >= t["rmse"], t
assert 0 < t["over_threshold"] <= t["compared"], t
assert seed2["rmse"] != t["rmse"] and abs(seed2["rmse"] - t["rmse"]) < 0.1 * t["rmse"], (seed2, t)
PY
t_rmse=$(python3 -c "import json; print(json.load(open('$tmp/t1.json'))['rmse'])")
expect_exit 4 --points 200000 "$tmp/s6.oct" "$tmp/s8.oct" --mesh "$tmp/s.gltf" --max-rmse "$(python3 -c "print($t_rmse / 2)")"
grep -qx 'gate: failed' "$tmp/out" || fail "texture gate: not reported"

# A texture through stdin.
diff_ --points 1000 - "$tmp/s8.oct" --mesh "$tmp/s.gltf" <"$tmp/s8.octr" >"$tmp/pipe.txt"
grep -qx 'rmse: 0.0' "$tmp/pipe.txt" || fail "texture from stdin: $(cat "$tmp/pipe.txt")"

# A different channel layout (the same map as metallicRoughness data) is refused.
python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
g = json.load(open(f"{tmp}/s.gltf"))
for m in g["materials"]:
    pbr = m.setdefault("pbrMetallicRoughness", {})
    pbr["metallicRoughnessTexture"] = dict(pbr["baseColorTexture"])
json.dump(g, open(f"{tmp}/mr.gltf", "w"))
PY
"$bin/uv2oct" "$tmp/mr.gltf" --depth 6 --map metallicRoughness -o "$tmp/mr6.oct"
expect_exit 1 --points 1000 "$tmp/s6.oct" "$tmp/mr6.oct" --mesh "$tmp/s.gltf"
grep -q 'layout' "$tmp/err" || fail "layout mismatch: $(cat "$tmp/err")"

# A texture that covers part of the surface: a warning naming it, the rest compared;
# a model that neither texture covers: an error.
"$bin/oct-procedural" --depth 6 -o "$tmp/p6.oct"
expect_exit 0 --points 10000 --json "$tmp/p6.oct" "$tmp/s6.oct" --mesh "$tmp/s.gltf"
grep -q "^oct-diff: warning: .*p6.oct: no colour at [0-9]* of 10000 surface points" "$tmp/err" ||
    fail "partial cover: no warning ($(cat "$tmp/err"))"
python3 -c "import json,sys; r=json.load(open('$tmp/out')); assert r['no_colour_a'] > 0 and r['no_colour_b'] == 0 \
    and r['compared'] == 10000 - r['no_colour_a'], r" || fail "partial cover: counts"
python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
g = json.load(open(f"{tmp}/s.gltf"))
for n in g["nodes"]:
    n["translation"] = [1000.0, 0.0, 0.0]
json.dump(g, open(f"{tmp}/far.gltf", "w"))
PY
expect_exit 1 --points 1000 "$tmp/s6.oct" "$tmp/s8.oct" --mesh "$tmp/far.gltf"
grep -q 'no surface point has colour' "$tmp/err" || fail "uncovered model: $(cat "$tmp/err")"

# Bad texture input.
expect_exit 3 --points 1000 "$tmp/s6.oct" "$tmp/none.oct" --mesh "$tmp/s.gltf"
expect_exit 3 --points 1000 "$tmp/s6.oct" "$tmp/s8.oct" --mesh "$tmp/none.gltf"
head -c 5000 "$tmp/s8.oct" >"$tmp/cut.oct"
expect_exit 1 --points 1000 "$tmp/s6.oct" "$tmp/cut.oct" --mesh "$tmp/s.gltf"
expect_exit 2 --points 0 "$tmp/s6.oct" "$tmp/s8.oct" --mesh "$tmp/s.gltf"
expect_exit 2 - - --mesh "$tmp/s.gltf" </dev/null

echo "oct_diff: ok"
