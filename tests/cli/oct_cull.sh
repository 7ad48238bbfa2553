#!/usr/bin/env bash
# oct-cull (DESIGN.md §6, §12): on the sample asset's texture (uv2oct --parts material),
#  - culled with the model it was made from: nothing removed, the same leaves and
#    look-ups, a history entry "oct-cull" appended;
#  - culled with the model missing half its triangles (written with python3): leaves
#    removed as --json reports them (per depth adding up), oct-info --check passes,
#    the same bytes for --threads 1 and 2 and through stdin/stdout, a second cull
#    with that model removes nothing; a mipped input gives every node of the output
#    a mip value, and packs to the .octr of the culled un-mipped texture;
#  - bad input: a texture that is not .oct (exit 1, one line), a .octr (exit 2, unpack
#    it first), a missing model (exit 3), a model whose material was renamed (exit 1,
#    naming the part); nothing written on failure.
# Usage: oct_cull.sh BIN_DIR
set -euo pipefail
bin=${1:?usage: oct_cull.sh BIN_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cull() { "$bin/oct-cull" "$@"; }

"$bin/octex-sample-asset" -q -o "$tmp/s.gltf" --size 64
"$bin/uv2oct" -q "$tmp/s.gltf" --depth 6 --parts material -o "$tmp/s.oct"

# gltf.py IN.gltf OUT.gltf MODE: "half" keeps the first half of every primitive's
# triangles; "rename" renames every material (the buffers and maps stay shared).
cat >"$tmp/gltf.py" <<'PY'
import json, sys
src, out, mode = sys.argv[1:]
doc = json.load(open(src))
if mode == "half":
    for mesh in doc["meshes"]:
        for prim in mesh["primitives"]:
            acc = doc["accessors"][prim["indices"]]
            acc["count"] = acc["count"] // 6 * 3
            acc.pop("min", None), acc.pop("max", None)
else:
    for i, m in enumerate(doc["materials"]):
        m["name"] = "Renamed%d" % i
json.dump(doc, open(out, "w"))
PY
python3 "$tmp/gltf.py" "$tmp/s.gltf" "$tmp/half.gltf" half
python3 "$tmp/gltf.py" "$tmp/s.gltf" "$tmp/renamed.gltf" rename
# Points in the root cube (the sample asset spans [-1, 1] x [-0.7, 0.7] x [-0.8, 0.8]).
# Points all over the root cube (the model spans [-1, 1] x [-0.7, 0.7] x [-0.8, 0.8]).
python3 - "$tmp/points.txt" <<'PY'
import sys, random
random.seed(1)
with open(sys.argv[1], "w") as f:
    for _ in range(20000):
        f.write("%.6f %.6f %.6f\n" % tuple(random.uniform(-1.03, 1.03) for _ in range(3)))
PY

# The model the texture was made from: nothing removed.
cull "$tmp/s.oct" --mesh "$tmp/s.gltf" -o "$tmp/same.oct" --json >"$tmp/same.json" || fail "oct-cull, same model"
"$bin/oct-info" --json "$tmp/s.oct" >"$tmp/a.json"
"$bin/oct-info" --json "$tmp/same.oct" >"$tmp/b.json"
python3 - "$tmp/same.json" "$tmp/a.json" "$tmp/b.json" <<'PY' || fail "same model: $(cat "$tmp/same.json")"
import json, sys
r, a, b = (json.load(open(p)) for p in sys.argv[1:])
assert r["removed"] == {"leaves": 0, "nodes": 0, "bytes": 0}, r["removed"]
assert r["leaves_before"] == r["leaves_after"] == a["leaves"] > 0, r
for k in ("nodes", "leaves", "held_values", "mip_values", "levels", "layout", "root", "max_depth"):
    assert a[k] == b[k], k
ha, hb = a["metadata"]["history"], b["metadata"]["history"]
assert hb[:-1] == ha and hb[-1]["tool"] == "oct-cull", hb
assert hb[-1]["settings"]["mesh"]["asset"] == "s.gltf", hb[-1]
assert b["metadata"]["parts"] == a["metadata"]["parts"]
PY
"$bin/oct-sample" "$tmp/s.oct" --points "$tmp/points.txt" >"$tmp/a.txt"
"$bin/oct-sample" "$tmp/same.oct" --points "$tmp/points.txt" >"$tmp/b.txt"
cmp -s "$tmp/a.txt" "$tmp/b.txt" || fail "same model: look-ups differ"
grep -qv nan "$tmp/a.txt" || fail "the points miss the texture"

# Half the model: leaves removed, the same bytes for any thread count and through a pipe.
cull "$tmp/s.oct" --mesh "$tmp/half.gltf" -o "$tmp/h1.oct" --threads 1 --json >"$tmp/h1.json" ||
  fail "oct-cull, half the model"
cull "$tmp/s.oct" --mesh "$tmp/half.gltf" -o "$tmp/h2.oct" --threads 2 -q
cmp -s "$tmp/h1.oct" "$tmp/h2.oct" || fail "--threads 1 and 2 differ"
cull - --mesh "$tmp/half.gltf" -o - <"$tmp/s.oct" >"$tmp/pipe.oct" 2>/dev/null || fail "oct-cull - -o -"
cmp -s "$tmp/h1.oct" "$tmp/pipe.oct" || fail "stdin/stdout differs from files"
"$bin/oct-info" --check "$tmp/h1.oct" >/dev/null || fail "oct-info --check of the culled texture"
"$bin/oct-info" --json "$tmp/h1.oct" >"$tmp/c.json"
python3 - "$tmp/h1.json" "$tmp/a.json" "$tmp/c.json" <<'PY' || fail "half the model: $(cat "$tmp/h1.json")"
import json, sys
r, a, c = (json.load(open(p)) for p in sys.argv[1:])
removed = r["removed"]
assert 0 < removed["leaves"] < r["leaves_before"], removed
assert r["leaves_before"] == a["leaves"] and r["leaves_after"] == c["leaves"], r
assert r["leaves_before"] - r["leaves_after"] == removed["leaves"]
assert r["nodes_before"] - r["nodes_after"] == removed["nodes"] == a["nodes"] - c["nodes"] > 0
for key in ("leaves", "nodes", "bytes"):
    assert sum(d[key] for d in r["removed_per_depth"]) == removed[key], key
assert r["removed_per_depth"][6]["leaves"] == removed["leaves"]  # all leaves at --depth 6
assert r["bytes"] < r["bytes_before"]
PY
cull "$tmp/h1.oct" --mesh "$tmp/half.gltf" -o "$tmp/again.oct" --json >"$tmp/again.json"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['removed']['leaves'] == 0, r" \
  "$tmp/again.json" || fail "a second cull with the same model removed leaves"
# Nearest look-ups: a point keeps its cell's value or loses it (some do).
"$bin/oct-sample" "$tmp/s.oct" --filter nearest --points "$tmp/points.txt" >"$tmp/an.txt"
"$bin/oct-sample" "$tmp/h1.oct" --filter nearest --points "$tmp/points.txt" >"$tmp/cn.txt"
python3 - "$tmp/an.txt" "$tmp/cn.txt" <<'PY' || fail "culled look-ups"
import sys
a, c = (open(p).read().splitlines() for p in sys.argv[1:])
assert len(a) == len(c) > 0
assert all(y == x for x, y in zip(a, c) if "nan" not in y), "a kept cell's value changed"
assert sum(1 for x, y in zip(a, c) if "nan" not in x and "nan" in y) > 0, "no look-up lost its colour"
PY

# A mipped input: mip values everywhere after culling, and the .octr of the un-mipped cull.
"$bin/oct-mip" -q "$tmp/s.oct" -o "$tmp/m.oct"
cull -q "$tmp/m.oct" --mesh "$tmp/half.gltf" -o "$tmp/mh.oct"
"$bin/oct-info" --json "$tmp/mh.oct" >"$tmp/d.json"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['mip_values'] == d['nodes'] > 0, d['mip_values']" \
  "$tmp/d.json" || fail "the culled mipped texture lacks mip values"
"$bin/oct-pack" "$tmp/mh.oct" -o "$tmp/mh.octr"
"$bin/oct-pack" "$tmp/h1.oct" -o "$tmp/h1.octr"
cmp -s "$tmp/mh.octr" "$tmp/h1.octr" || fail "the culled mipped and un-mipped textures pack differently"

# Bad input: the exit code, one line, nothing written.
expect() {
  local want=$1 pattern=$2
  shift 2
  rm -f "$tmp/out.oct"
  local rc=0
  cull "$@" -o "$tmp/out.oct" 2>"$tmp/err" >/dev/null || rc=$?
  [ "$rc" = "$want" ] || fail "oct-cull $*: exit $rc, wanted $want: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "oct-cull $*: not one line: $(cat "$tmp/err")"
  grep -q -- "$pattern" "$tmp/err" || fail "oct-cull $*: no '$pattern' in: $(cat "$tmp/err")"
  [ ! -e "$tmp/out.oct" ] || fail "oct-cull $*: an output was left"
}
echo "not a texture" >"$tmp/text.oct"
expect 1 "text.oct" "$tmp/text.oct" --mesh "$tmp/s.gltf"
"$bin/oct-pack" "$tmp/s.oct" -o "$tmp/s.octr"
expect 2 "unpack" "$tmp/s.octr" --mesh "$tmp/s.gltf"
expect 3 "missing.gltf" "$tmp/s.oct" --mesh "$tmp/missing.gltf"
expect 1 "part" "$tmp/s.oct" --mesh "$tmp/renamed.gltf"
expect 2 "mesh" "$tmp/s.oct"
echo "oct_cull: ok"
