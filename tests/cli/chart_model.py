#!/usr/bin/env python3
# chart_model.py OUT.gltf: a unit quad showing a 128 x 128 chart (flat colours, bars two texels
# wide, a few blocks): hard edges between flat regions, as the test charts have.
import base64, json, os, struct, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from normal_models import write_png  # noqa: E402  (the tests' one PNG writer)

out = sys.argv[1]
size = 128

def texel(i, j):
    if 40 <= i < 88 and 40 <= j < 88:
        return (200, 30, 30) if (i // 16 + j // 16) % 2 else (20, 60, 190)
    if i % 32 in (3, 4) or j % 32 in (9, 10):
        return (15, 15, 15)
    return (240, 235, 220)

stem = os.path.splitext(out)[0]
write_png(stem + ".png", size, size, texel)

positions = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
uvs = [(0, 1), (1, 1), (1, 0), (0, 0)]
indices = [0, 1, 2, 0, 2, 3]
data = b"".join(struct.pack("<3f", *p) for p in positions) + b"".join(struct.pack("<2f", *t) for t in uvs) + \
       struct.pack("<6H", *indices)
gltf = {
    "asset": {"version": "2.0"},
    "scenes": [{"nodes": [0]}], "scene": 0, "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
    "textures": [{"source": 0}],
    "images": [{"uri": os.path.basename(stem) + ".png"}],
    "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                    {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
        {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
}
with open(out, "w") as f:
    json.dump(gltf, f)
