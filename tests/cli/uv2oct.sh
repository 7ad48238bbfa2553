#!/usr/bin/env bash
# uv2oct: the generated sample asset converts and checks, the output is the same
# bytes for any --threads (also to stdout), the --json report, bad input (one
# line on stderr naming the file, exit 1, no output left), exit codes 2 and 3,
# --adaptive, --fit, --values, merging to the size budget, and every model of ../shared/assets
# (when present) at --depth 8 and --match-texels.
set -euo pipefail
bin=$1
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
uv() { "$bin/uv2oct" "$@"; }

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 256 >/dev/null
png=$tmp/s_baseColor.png
[ -f "$png" ] || png=$(ls "$tmp"/*.png | head -1)
[ -f "$png" ] || fail "the sample asset wrote no PNG"
bin_file=$(ls "$tmp"/*.bin 2>/dev/null | head -1 || true)

# Converts, and the file checks.
uv "$tmp/s.gltf" -o "$tmp/a.oct" --depth 6 2>"$tmp/err" || fail "convert: $(cat "$tmp/err")"
"$bin/oct-info" "$tmp/a.oct" --check >/dev/null 2>"$tmp/err" || fail "oct-info --check: $(cat "$tmp/err")"

# Deterministic: the same bytes for any thread count, to a file and to stdout.
uv "$tmp/s.gltf" -o "$tmp/t1.oct" --depth 6 --threads 1 2>/dev/null || fail "--threads 1"
uv "$tmp/s.gltf" -o "$tmp/t2.oct" --depth 6 --threads 2 2>/dev/null || fail "--threads 2"
cmp -s "$tmp/t1.oct" "$tmp/t2.oct" || fail "--threads 1 and 2 differ"
cmp -s "$tmp/a.oct" "$tmp/t1.oct" || fail "default threads and --threads 1 differ"
uv "$tmp/s.gltf" -o - --depth 6 --threads 1 >"$tmp/s1.oct" 2>/dev/null || fail "-o - --threads 1"
uv "$tmp/s.gltf" -o - --depth 6 --threads 2 >"$tmp/s2.oct" 2>/dev/null || fail "-o - --threads 2"
cmp -s "$tmp/s1.oct" "$tmp/s2.oct" || fail "-o -: --threads 1 and 2 differ"
cmp -s "$tmp/s1.oct" "$tmp/t1.oct" || fail "-o - differs from the file"
uv "$tmp/s.gltf" -o "$tmp/c1.oct" --depth 6 --threads 1 --compress 2>/dev/null || fail "--compress"
uv "$tmp/s.gltf" -o "$tmp/c2.oct" --depth 6 --threads 2 --compress 2>/dev/null || fail "--compress 2"
cmp -s "$tmp/c1.oct" "$tmp/c2.oct" || fail "--compress: --threads 1 and 2 differ"
"$bin/oct-info" "$tmp/c1.oct" --check >/dev/null 2>"$tmp/err" || fail "compressed --check: $(cat "$tmp/err")"

# --json: triangles, levels, bytes.
uv "$tmp/s.gltf" -o "$tmp/j.oct" --depth 6 --json >"$tmp/j.json" 2>"$tmp/err" || fail "--json: $(cat "$tmp/err")"
python3 - "$tmp/j.json" "$(stat -c %s "$tmp/j.oct")" <<'PY' || fail "--json report: $(cat "$tmp/j.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["triangles"] > 0, r
assert r["depth"] == 6, r
assert r["bytes"] == int(sys.argv[2]), (r["bytes"], sys.argv[2])
levels = r["levels"]
assert isinstance(levels, list) and len(levels) == 7, levels
assert levels[6]["leaves"] == r["leaves"] > 0, (levels, r["leaves"])
assert sum(l["nodes"] for l in levels) == r["nodes"], r
PY

# Bad input: one line on stderr naming the file, exit 1, no output left behind.
bad() {  # bad WHAT MODEL NAME_PATTERN [flags...]
    local what=$1 model=$2 pattern=$3
    shift 3
    rm -f "$tmp/bad.oct"
    local rc=0
    uv "$model" -o "$tmp/bad.oct" --depth 6 "$@" >"$tmp/bad.out" 2>"$tmp/bad.err" || rc=$?
    [ "$rc" = 1 ] || fail "$what: exit $rc, wanted 1 ($(cat "$tmp/bad.err"))"
    [ "$(wc -l <"$tmp/bad.err")" = 1 ] || fail "$what: wanted one line on stderr: $(cat "$tmp/bad.err")"
    grep -Eq "$pattern" "$tmp/bad.err" || fail "$what: the message does not name the file: $(cat "$tmp/bad.err")"
    [ ! -e "$tmp/bad.oct" ] || fail "$what: output file left behind"
    [ -z "$(ls "$tmp" | grep -E '^bad\.oct.' || true)" ] || fail "$what: temporary file left: $(ls "$tmp")"
}
fresh() {  # a fresh copy of the sample asset in $tmp/$1/
    rm -rf "${tmp:?}/$1"
    mkdir "$tmp/$1"
    cp "$tmp"/s.gltf "$tmp/$1/"
    cp "$tmp"/*.png "$tmp/$1/"
    [ -z "$bin_file" ] || cp "$bin_file" "$tmp/$1/"
}
pngname=$(basename "$png")

fresh noimg && rm "$tmp/noimg/$pngname"
bad "missing image" "$tmp/noimg/s.gltf" "$pngname"
fresh junkimg && printf 'this is not a PNG\n' >"$tmp/junkimg/$pngname"
bad "unreadable image" "$tmp/junkimg/s.gltf" "$pngname"
mkdir "$tmp/notjson" && printf '{"asset": {"version": "2.0"' >"$tmp/notjson/n.gltf"
bad "not JSON" "$tmp/notjson/n.gltf" "n\.gltf"
if [ -n "$bin_file" ]; then
    binname=$(basename "$bin_file")
    fresh trunc && head -c 100 "$bin_file" >"$tmp/trunc/$binname"
    bad "truncated .bin" "$tmp/trunc/s.gltf" "s\.gltf|$binname"
    # NaN positions: the POSITION accessor's first float.
    fresh nan
    python3 - "$tmp/nan/s.gltf" "$tmp/nan/$binname" <<'PY'
import json, struct, sys
g = json.load(open(sys.argv[1]))
acc = g["accessors"][g["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
view = g["bufferViews"][acc["bufferView"]]
off = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
data = bytearray(open(sys.argv[2], "rb").read())
for i in range(3):
    data[off + 4 * i: off + 4 * i + 4] = struct.pack("<f", float("nan"))
open(sys.argv[2], "wb").write(data)
PY
    bad "NaN positions" "$tmp/nan/s.gltf" "s\.gltf"
else
    echo "note: the sample asset has no external .bin; truncated .bin and NaN cases skipped" >&2
fi
fresh outside
python3 - "$tmp/outside/s.gltf" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
acc = g["accessors"][g["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
acc["byteOffset"] = acc.get("byteOffset", 0) + (1 << 24)
json.dump(g, open(sys.argv[1], "w"))
PY
bad "accessor outside its buffer" "$tmp/outside/s.gltf" "s\.gltf"
fresh nouv
python3 - "$tmp/nouv/s.gltf" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
for m in g["meshes"]:
    for p in m["primitives"]:
        p["attributes"].pop("TEXCOORD_0", None)
json.dump(g, open(sys.argv[1], "w"))
PY
bad "no TEXCOORD_0" "$tmp/nouv/s.gltf" "s\.gltf"
bad "no emissive map" "$tmp/s.gltf" "s\.gltf" --map emissive
assets=../shared/assets
if [ -f "$assets/RiggedFigure/RiggedFigure.gltf" ]; then
    bad "no texture" "$assets/RiggedFigure/RiggedFigure.gltf" "RiggedFigure"
    grep -qi "texture" "$tmp/bad.err" || fail "RiggedFigure: not the no-texture error: $(cat "$tmp/bad.err")"
fi

# Exit codes: a model that cannot be opened 3, bad flag values 2.
code() {  # code WANTED args...
    local want=$1 rc=0
    shift
    rm -f "$tmp/x.oct"
    uv "$@" >/dev/null 2>"$tmp/x.err" || rc=$?
    [ "$rc" = "$want" ] || fail "uv2oct $*: exit $rc, wanted $want ($(cat "$tmp/x.err"))"
    [ ! -e "$tmp/x.oct" ] || fail "uv2oct $*: output file left behind"
}
code 3 "$tmp/does-not-exist.gltf" -o "$tmp/x.oct" --depth 6
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 21
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 0
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 5 --match-texels
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --map bump
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --map baseColor,baseColor
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --map baseColor,occlusion  # two maps, one file: needs {role}
code 1 "$tmp/s.gltf" -o "$tmp/x.oct" --map normal                # the asset has no normal map

# --adaptive: fewer leaves than the uniform bake, checks, the same bytes for any
# --threads, the tolerance in the metadata and the report; --tolerance needs
# --adaptive and a finite value >= 0 (exit 2, no output).
uv "$tmp/s.gltf" -o "$tmp/ad1.oct" --depth 7 --adaptive --threads 1 --json >"$tmp/ad.json" 2>"$tmp/err" ||
    fail "--adaptive: $(cat "$tmp/err")"
uv "$tmp/s.gltf" -o "$tmp/ad2.oct" --depth 7 --adaptive --threads 2 2>/dev/null || fail "--adaptive --threads 2"
cmp -s "$tmp/ad1.oct" "$tmp/ad2.oct" || fail "--adaptive: --threads 1 and 2 differ"
"$bin/oct-info" "$tmp/ad1.oct" --check --json >"$tmp/adinfo.json" 2>"$tmp/err" || fail "--adaptive --check: $(cat "$tmp/err")"
uv "$tmp/s.gltf" -o "$tmp/ad3.oct" --depth 7 --adaptive --tolerance 0.02 --json >"$tmp/ad3.json" 2>/dev/null ||
    fail "--adaptive --tolerance 0.02"
uv "$tmp/s.gltf" -o "$tmp/u7.oct" --depth 7 --json >"$tmp/u7.json" 2>/dev/null || fail "--depth 7"
python3 - "$tmp/ad.json" "$tmp/ad3.json" "$tmp/u7.json" "$tmp/adinfo.json" <<'PY' || fail "--adaptive report: $(cat "$tmp/ad.json")"
import json, sys
ad, ad3, u, info = (json.load(open(f)) for f in sys.argv[1:5])
a = ad["adaptive"]
assert a["leaves_before"] == u["leaves"] and a["leaves_after"] == ad["leaves"], (a, u["leaves"])
assert ad["leaves"] < u["leaves"] and ad3["leaves"] < ad["leaves"], (ad["leaves"], ad3["leaves"], u["leaves"])
assert abs(a["tolerance"] - 1 / 255) < 1e-12 and ad3["adaptive"]["tolerance"] == 0.02, a
assert a["max_lookup_change"] <= a["tolerance"] + 1e-6, a
assert sum(l["merged"] for l in a["levels"]) > 0, a
meta = info["metadata"] if isinstance(info["metadata"], dict) else json.loads(info["metadata"])
settings = meta["history"][-1]["settings"]
assert abs(settings["adaptive"]["tolerance"] - 1 / 255) < 1e-12, settings
print(f"adaptive --depth 7: leaves {u['leaves']} -> {ad['leaves']} (1/255), {ad3['leaves']} (0.02); "
      f"bytes {u['bytes']} -> {ad['bytes']}")
PY
grep -q adaptive <<<"$("$bin/oct-info" "$tmp/u7.oct")" && fail "a uniform bake records adaptive settings"
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --parts triangle
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --max-ratio-2d -1
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 6 --max-ratio-2d 1
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 6 --max-depth 5

# A depth far too deep for the surface is refused at once, before any cell is made
# (--max-memory-mb against the bake's estimated peak): exit 1, one line, no output.
deep() {  # deep WANTED_RC [flags...]
    local want=$1 rc=0
    shift
    rm -f "$tmp/deep.oct"
    timeout 60 "$bin/uv2oct" "$tmp/s.gltf" -q -o "$tmp/deep.oct" "$@" 2>"$tmp/deep.err" || rc=$?
    [ "$rc" = "$want" ] || fail "uv2oct $*: exit $rc, wanted $want ($(cat "$tmp/deep.err"))"
}
deep 1 --depth 14
[ "$(wc -l <"$tmp/deep.err")" = 1 ] && grep -q -- '--max-memory-mb 16384' "$tmp/deep.err" && [ ! -e "$tmp/deep.oct" ] ||
  fail "--depth 14: wanted one line naming --max-memory-mb and no output: $(cat "$tmp/deep.err")"
deep 1 --depth 9 --max-memory-mb 64
deep 0 --depth 6 --max-memory-mb 64
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --max-memory-mb 0

# The size budget: a tiny ratio caps the automatic depth, says so on one line,
# and reports it; the estimate it compared stays within the ratio.
"$bin/uv2oct" "$tmp/s.gltf" -o "$tmp/b.oct" --max-ratio-2d 0.05 --json >"$tmp/b.json" 2>"$tmp/b.err" ||
  fail "uv2oct --max-ratio-2d 0.05 failed: $(cat "$tmp/b.err")"
[ "$(grep -c 'caps the depth' "$tmp/b.err")" = 1 ] || fail "no one-line budget notice: $(cat "$tmp/b.err")"
python3 - "$tmp/b.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
b = r["budget"]
assert b["capped"] and b["chosen_depth"] < b["wanted_depth"] and r["depth"] == b["chosen_depth"], b
assert b["estimated_bytes"] <= 0.05 * b["map_bytes"] or b["chosen_depth"] == 1, b
assert b["wanted_bytes"] > 0.05 * b["map_bytes"], b
print(f"budget: depth {b['wanted_depth']} -> {b['chosen_depth']}, estimate {b['estimated_bytes']:.0f} B, "
      f"bake {r['bytes']} B, maps {b['map_bytes']:.0f} B")
PY
"$bin/uv2oct" "$tmp/s.gltf" -o "$tmp/b.oct" --max-depth 4 --json >"$tmp/b.json" 2>/dev/null || fail "--max-depth 4"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['depth'] == 4, r['depth']" "$tmp/b.json" ||
  fail "--max-depth 4 did not cap the depth"

# Parts: the sample asset has one material, so --parts material bakes the tree
# of --parts none (the metadata differs: it records the part).
"$bin/uv2oct" "$tmp/s.gltf" -o "$tmp/p1.oct" --depth 6 --parts material -q || fail "--parts material"
"$bin/uv2oct" "$tmp/s.gltf" -o "$tmp/p0.oct" --depth 6 --parts none -q || fail "--parts none"
grep -q '^parts.count: 1$' <<<"$("$bin/oct-info" "$tmp/p1.oct")" || fail "oct-info lists no part"
grep -q '^parts: none' <<<"$("$bin/oct-info" "$tmp/p0.oct")" || fail "oct-info lists parts of a --parts none texture"
"$bin/oct-diff" "$tmp/p1.oct" "$tmp/p0.oct" --mesh "$tmp/s.gltf" --points 20000 --max-rmse 0 -q ||
  fail "one part and no parts differ"
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 6 --adaptive --tolerance -0.001
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 6 --adaptive --tolerance nan
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --depth 6 --adaptive --tolerance inf

# --fit: the same leaves as --no-fit, other values, a lower error at the
# samples, the same bytes for any --threads, recorded in the history; and
# with --adaptive (fit first, then merge).
uv "$tmp/s.gltf" -o "$tmp/f1.oct" --depth 7 --fit --threads 1 --json >"$tmp/f.json" 2>"$tmp/err" ||
    fail "--fit: $(cat "$tmp/err")"
uv "$tmp/s.gltf" -o "$tmp/f2.oct" --depth 7 --fit --threads 2 2>/dev/null || fail "--fit --threads 2"
cmp -s "$tmp/f1.oct" "$tmp/f2.oct" || fail "--fit: --threads 1 and 2 differ"
uv "$tmp/s.gltf" -o "$tmp/nf.oct" --depth 7 --no-fit --json >"$tmp/nf.json" 2>/dev/null || fail "--no-fit"
cmp -s "$tmp/f1.oct" "$tmp/nf.oct" && fail "--fit and --no-fit give the same bytes"
"$bin/oct-info" "$tmp/f1.oct" --check --json >"$tmp/finfo.json" 2>"$tmp/err" || fail "--fit --check: $(cat "$tmp/err")"
uv "$tmp/s.gltf" -o "$tmp/fa.oct" --depth 7 --fit --adaptive --json >"$tmp/fa.json" 2>"$tmp/err" ||
    fail "--fit --adaptive: $(cat "$tmp/err")"
"$bin/oct-info" "$tmp/fa.oct" --check >/dev/null 2>"$tmp/err" || fail "--fit --adaptive --check: $(cat "$tmp/err")"
python3 - "$tmp/f.json" "$tmp/nf.json" "$tmp/finfo.json" "$tmp/fa.json" <<'PY' || fail "--fit report: $(cat "$tmp/f.json")"
import json, sys
f, nf, info, fa = (json.load(open(p)) for p in sys.argv[1:5])
assert f["leaves"] == nf["leaves"] and f["nodes"] == nf["nodes"], (f["leaves"], nf["leaves"])
r = f["fit"]
assert "fit" not in nf, nf
assert r["samples"] > f["leaves"] and r["iterations"] >= 1, r
assert r["error_after"] < r["error_before"], r
meta = info["metadata"] if isinstance(info["metadata"], dict) else json.loads(info["metadata"])
assert meta["history"][-1]["settings"]["values"] == "fitted", meta["history"][-1]
assert fa["adaptive"]["leaves_before"] == f["leaves"] and fa["leaves"] < f["leaves"], fa["adaptive"]
print(f"fit --depth 7: {f['leaves']} leaves, {r['samples']} samples, {r['iterations']} iterations, "
      f"error {r['error_before']:.3g} -> {r['error_after']:.3g}")
PY

# --fit with the default local depths: a mixed-depth tree with held values is
# fitted (no longer refused): the same cells as without, the same bytes for
# any --threads, a lower error at the samples.
uv "$tmp/s.gltf" -o "$tmp/l1.oct" --fit --threads 1 --json >"$tmp/l.json" 2>"$tmp/err" ||
    fail "--fit, local depths: $(cat "$tmp/err")"
uv "$tmp/s.gltf" -o "$tmp/l2.oct" --fit --threads 2 2>/dev/null || fail "--fit, local depths, --threads 2"
cmp -s "$tmp/l1.oct" "$tmp/l2.oct" || fail "--fit, local depths: --threads 1 and 2 differ"
uv "$tmp/s.gltf" -o "$tmp/ln.oct" --json >"$tmp/ln.json" 2>/dev/null || fail "local depths without --fit"
python3 - "$tmp/l.json" "$tmp/ln.json" <<'PY' || fail "--fit, local depths: report: $(cat "$tmp/l.json")"
import json, sys
f, nf = (json.load(open(p)) for p in sys.argv[1:3])
assert f["leaves"] == nf["leaves"] and f["nodes"] == nf["nodes"], (f["leaves"], nf["leaves"])
r = f["fit"]
assert r["error_after"] < r["error_before"], r
print(f"fit, local depths: {f['leaves']} leaves, {r['samples']} samples, {r['iterations']} iterations, "
      f"error {r['error_before']:.3g} -> {r['error_after']:.3g}")
PY

# --values: interpolate is the default (recorded, reported, the error at the
# centroids lower, the same cells as averages, other bytes, the same bytes for
# any --threads); --values average is --no-fit; --values and --fit exclude each other.
uv "$tmp/s.gltf" -o "$tmp/v1.oct" --threads 1 --json >"$tmp/v.json" 2>"$tmp/err" || fail "defaults: $(cat "$tmp/err")"
uv "$tmp/s.gltf" -o "$tmp/v2.oct" --values interpolate --threads 2 2>/dev/null || fail "--values interpolate"
cmp -s "$tmp/v1.oct" "$tmp/v2.oct" || fail "--values interpolate: not the default, or --threads 1 and 2 differ"
uv "$tmp/s.gltf" -o "$tmp/va.oct" --values average --json >"$tmp/va.json" 2>/dev/null || fail "--values average"
uv "$tmp/s.gltf" -o "$tmp/vn.oct" --no-fit 2>/dev/null || fail "--no-fit"
cmp -s "$tmp/va.oct" "$tmp/vn.oct" || fail "--no-fit is not --values average"
cmp -s "$tmp/v1.oct" "$tmp/va.oct" && fail "--values interpolate and average give the same bytes"
"$bin/oct-info" "$tmp/v1.oct" --check --json >"$tmp/vinfo.json" 2>"$tmp/err" || fail "interpolated --check: $(cat "$tmp/err")"
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --values fit --fit
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --values sharpest
code 2 "$tmp/s.gltf" -o "$tmp/x.oct" --fit --no-fit
python3 - "$tmp/v.json" "$tmp/va.json" "$tmp/vinfo.json" <<'PY' || fail "--values report: $(cat "$tmp/v.json")"
import json, sys
v, va, info = (json.load(open(p)) for p in sys.argv[1:4])
assert v["leaves"] == va["leaves"] and v["nodes"] == va["nodes"], (v["leaves"], va["leaves"])
r = v["interpolate"]
assert "interpolate" not in va, va
assert r["points"] + r["unsampled"] == v["leaves"] and r["points"] > 0.99 * v["leaves"], r
assert r["error_after"] < 0.8 * r["error_before"], r
meta = info["metadata"] if isinstance(info["metadata"], dict) else json.loads(info["metadata"])
assert meta["history"][-1]["settings"]["values"] == "interpolated", meta["history"][-1]
print(f"interpolate: {v['leaves']} leaves, error at the centroids {r['error_before']:.3g} -> {r['error_after']:.3g}")
PY

# Merging to the size budget: a chart (flat colours, hard edges; chart_model.py)
# whose budget caps the depths is baked finer within 4x the budget, merged where
# flat, and kept when it fits the budget: deeper, within the budget, closer to
# its map than the capped bake, the same bytes for any --threads, recorded; not
# kept (the capped bake's bytes) when the merge does not fit; off with
# --no-merge-to-budget.
python3 "$here/chart_model.py" "$tmp/chart.gltf"
uv "$tmp/chart.gltf" -o "$tmp/m1.oct" --max-ratio-2d 1 -j1 --json >"$tmp/m.json" 2>"$tmp/err" ||
    fail "merge to the budget: $(cat "$tmp/err")"
uv "$tmp/chart.gltf" -o "$tmp/m2.oct" --max-ratio-2d 1 -j2 2>/dev/null || fail "merge to the budget -j2"
cmp -s "$tmp/m1.oct" "$tmp/m2.oct" || fail "merge to the budget: -j1 and -j2 differ"
uv "$tmp/chart.gltf" -o "$tmp/mc.oct" --max-ratio-2d 1 --no-merge-to-budget --json >"$tmp/mc.json" 2>/dev/null ||
    fail "--no-merge-to-budget"
uv "$tmp/chart.gltf" -o "$tmp/mh.oct" --max-ratio-2d 0.5 --json >"$tmp/mh.json" 2>/dev/null || fail "ratio 0.5"
uv "$tmp/chart.gltf" -o "$tmp/mhc.oct" --max-ratio-2d 0.5 --no-merge-to-budget 2>/dev/null || fail "ratio 0.5, no merge"
cmp -s "$tmp/mh.oct" "$tmp/mhc.oct" || fail "a merge that does not fit the budget changed the texture"
"$bin/oct-info" "$tmp/m1.oct" --check --json >"$tmp/minfo.json" 2>"$tmp/err" || fail "merged --check: $(cat "$tmp/err")"
for t in m1 mc; do
    "$bin/oct-render" "$tmp/chart.gltf" --texture "$tmp/$t.oct" -o "$tmp/$t.png" --view front --size 128x128 --spp 4 \
        --shading unlit --filter point -q || fail "render $t"
done
"$bin/oct-render" "$tmp/chart.gltf" --uv -o "$tmp/muv.png" --view front --size 128x128 --spp 4 --shading unlit -q ||
    fail "render --uv"
merged_psnr=$("$bin/oct-diff" "$tmp/m1.png" "$tmp/muv.png" | sed -n 's/^psnr: //p')
capped_psnr=$("$bin/oct-diff" "$tmp/mc.png" "$tmp/muv.png" | sed -n 's/^psnr: //p')
python3 - "$tmp/m.json" "$tmp/mc.json" "$tmp/mh.json" "$tmp/minfo.json" "$merged_psnr" "$capped_psnr" <<'PY' ||
import json, sys
m, mc, mh, info = (json.load(open(p)) for p in sys.argv[1:5])
merged_psnr, capped_psnr = float(sys.argv[5]), float(sys.argv[6])
b, bc = m["budget"], mc["budget"]
assert bc["capped"] and not bc["merge"]["tried"], bc
assert b["merge"]["tried"] and b["merge"]["kept"], b
assert b["merge"]["bytes"] <= b["map_bytes"], b  # within --max-ratio-2d 1
assert m["depth"] > mc["depth"] and b["merge"]["capped_depth"] == mc["depth"], (m["depth"], mc["depth"])
assert m["adaptive"]["leaves_after"] < m["adaptive"]["leaves_before"], m["adaptive"]
assert mh["budget"]["merge"]["tried"] and not mh["budget"]["merge"]["kept"], mh["budget"]
meta = info["metadata"] if isinstance(info["metadata"], dict) else json.loads(info["metadata"])
settings = meta["history"][-1]["settings"]
assert settings["depth_from"] == "--max-ratio-2d, merged" and settings["adaptive"]["by"] == "the size budget", settings
assert merged_psnr > capped_psnr + 1.0, (merged_psnr, capped_psnr)
print(f"merge to the budget: depth {mc['depth']} -> {m['depth']}, {b['merge']['bytes']:.0f} of {b['map_bytes']:.0f} "
      f"bytes, PSNR {capped_psnr:.2f} -> {merged_psnr:.2f} dB")
PY
    fail "merge to the budget: report: $(cat "$tmp/m.json")"

# Every model of ../shared/assets: --depth 8 and --match-texels. Models that
# take too long for the suite (Release, 2 cores: SheenCloth ~100 s at depth 8
# and ~200 s at depth 12; Avocado, WaterBottle ~10 s, CesiumMan, NegativeScaleTest
# ~4 s at depth 10) are left
# out unless OCTEX_UV2OCT_ALL=1.
[ -d "$assets" ] || exit 0
slow() {  # slow NAME MODE
    [ "${OCTEX_UV2OCT_ALL:-0}" = 1 ] && return 1
    case "$1 $2" in
        "SheenCloth "*) return 0 ;;
        "Avocado --match-texels" | "WaterBottle --match-texels" | "CesiumMan --match-texels" | "NegativeScaleTest --match-texels") return 0 ;;
    esac
    return 1
}
for gltf in "$assets"/*/*.gltf "$assets"/*/*.glb; do
    [ -f "$gltf" ] || continue
    name=$(basename "${gltf%.*}")
    [ "$name" != RiggedFigure ] || continue
    for mode in "--depth 8" "--match-texels"; do
        if slow "$name" "$mode"; then echo "$name $mode: skipped (slow; OCTEX_UV2OCT_ALL=1 runs it)"; continue; fi
        # shellcheck disable=SC2086
        uv "$gltf" -o "$tmp/m.oct" $mode --json >"$tmp/m.json" 2>"$tmp/m.err" || fail "$name $mode: $(cat "$tmp/m.err")"
        if [ "$mode" = "--depth 8" ]; then  # (the larger match-texels files only through the report, for time)
            "$bin/oct-info" "$tmp/m.oct" --check >/dev/null 2>"$tmp/err" || fail "$name $mode: --check: $(cat "$tmp/err")"
        fi
        python3 - "$tmp/m.json" "$name" "$mode" <<'PY' || fail "$name $mode: report"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["leaves"] > 0 and r["triangles"] > 0, r
if sys.argv[3] == "--match-texels":
    # Local depths from the matched (median) depth up, unless the size budget
    # capped them (BoxTextured: 8 -> 7); the tree's depth is the deepest taken.
    b = r["budget"]
    assert b["wanted_depth"] >= r["matched_depth"], r
    assert r["depth"] == b["chosen_depth"] and r["base_depth"] == b["base_depth"] <= r["depth"], r
    levels = [l["leaves"] for l in r["levels"]]
    assert levels[r["depth"]] > 0, levels
    if b["merge"]["kept"]:
        # Merged to the budget: baked within 4x it, finer than the texels, merged where flat.
        assert b["merge"]["bytes"] <= 2.0 * b["map_bytes"], b
        assert b["estimated_bytes"] <= 8.0 * b["map_bytes"] and r["depth"] > b["merge"]["capped_depth"], b
    else:
        assert b["capped"] or r["base_depth"] == r["matched_depth"], r
        assert not b["capped"] or b["estimated_bytes"] <= 2.0 * b["map_bytes"], b
        assert sum(levels[:r["base_depth"]]) == 0, levels
print(f"{sys.argv[2]:24s} {sys.argv[3]:15s} depth {r['depth']:2d} leaves {r['leaves']:9d} "
      f"bytes {r['bytes']:10d} seconds {r['seconds']:.2f}")
PY
    done
done
echo "uv2oct: all checks passed"
