#!/usr/bin/env python3
"""Writes a glTF model as a Wavefront OBJ + MTL (the test set-up of issue 16's
"an OBJ export of a shared glTF model"): every indexed or plain TRIANGLES
primitive of the default scene, positions through its node's world matrix
(TRS or matrix), TEXCOORD_0 as vt (v flipped: OBJ's v points up), one OBJ
material per glTF material with its baseColor image as map_Kd (the image
copied beside the OBJ). Float accessors only (what the shared models use);
anything else is refused with a message.

Usage: gltf_to_obj.py MODEL.gltf OUT.obj
"""
import json
import os
import shutil
import struct
import sys


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def local_matrix(node):
    if "matrix" in node:
        m = node["matrix"]  # column-major
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    sx, sy, sz = node.get("scale", [1.0, 1.0, 1.0])
    tx, ty, tz = node.get("translation", [0.0, 0.0, 0.0])
    r = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    return [
        [r[0][0] * sx, r[0][1] * sy, r[0][2] * sz, tx],
        [r[1][0] * sx, r[1][1] * sy, r[1][2] * sz, ty],
        [r[2][0] * sx, r[2][1] * sy, r[2][2] * sz, tz],
        [0.0, 0.0, 0.0, 1.0],
    ]


def main():
    model, out = sys.argv[1], sys.argv[2]
    folder = os.path.dirname(os.path.abspath(model))
    doc = json.load(open(model))
    buffers = [open(os.path.join(folder, b["uri"]), "rb").read() for b in doc["buffers"]]

    def read(index, components):
        acc = doc["accessors"][index]
        if acc["componentType"] not in (5126, 5125, 5123, 5121) or "sparse" in acc:
            sys.exit("gltf_to_obj: accessor %d: unsupported component type or sparse" % index)
        view = doc["bufferViews"][acc["bufferView"]]
        data = buffers[view["buffer"]]
        fmt, size = {5126: ("f", 4), 5125: ("I", 4), 5123: ("H", 2), 5121: ("B", 1)}[acc["componentType"]]
        stride = view.get("byteStride", size * components)
        start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        return [struct.unpack_from("<" + fmt * components, data, start + i * stride) for i in range(acc["count"])]

    scene = doc["scenes"][doc.get("scene", 0)] if "scenes" in doc else {"nodes": list(range(len(doc["nodes"])))}
    stem = os.path.splitext(os.path.basename(out))[0]
    out_dir = os.path.dirname(os.path.abspath(out))
    obj = ["mtllib %s.mtl" % stem]
    mtl = []
    for m, material in enumerate(doc.get("materials", [])):
        mtl.append("newmtl %s" % material.get("name", "material%d" % m))
        pbr = material.get("pbrMetallicRoughness", {})
        factor = pbr.get("baseColorFactor", [1.0, 1.0, 1.0, 1.0])
        if "baseColorTexture" in pbr:
            image = doc["images"][doc["textures"][pbr["baseColorTexture"]["index"]]["source"]]
            source = os.path.join(folder, image["uri"])
            target = os.path.join(out_dir, os.path.basename(image["uri"]))
            if os.path.abspath(source) != os.path.abspath(target):
                shutil.copy(source, target)
            mtl.append("Kd 1 1 1\nmap_Kd %s" % os.path.basename(image["uri"]))
        else:
            mtl.append("Kd %r %r %r" % tuple(factor[:3]))
        mtl.append("d %r" % factor[3])
    v_count = vt_count = 0
    stack = [(n, [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]) for n in scene["nodes"]]
    while stack:
        n, parent = stack.pop(0)
        node = doc["nodes"][n]
        world = mat_mul(parent, local_matrix(node))
        stack.extend((c, world) for c in node.get("children", []))
        if "mesh" not in node:
            continue
        for p, prim in enumerate(doc["meshes"][node["mesh"]]["primitives"]):
            if prim.get("mode", 4) != 4:
                continue
            positions = read(prim["attributes"]["POSITION"], 3)
            uvs = read(prim["attributes"]["TEXCOORD_0"], 2) if "TEXCOORD_0" in prim["attributes"] else None
            indices = [i[0] for i in read(prim["indices"], 1)] if "indices" in prim else list(range(len(positions)))
            obj.append("o mesh%d_%d" % (node["mesh"], p))
            if "material" in prim:
                obj.append("usemtl %s" % doc["materials"][prim["material"]].get("name", "material%d" % prim["material"]))
            for x, y, z in positions:
                q = [sum(world[r][c] * v for c, v in enumerate((x, y, z, 1.0))) for r in range(3)]
                obj.append("v %.9g %.9g %.9g" % tuple(q))
            if uvs:
                for u, v in uvs:
                    obj.append("vt %.9g %.9g" % (u, 1.0 - v))
            flip = sum(world[0][i] * (world[1][(i + 1) % 3] * world[2][(i + 2) % 3] - world[1][(i + 2) % 3] *
                                      world[2][(i + 1) % 3]) for i in range(3)) < 0
            for t in range(0, len(indices) - 2, 3):
                tri = indices[t:t + 3]
                if flip:
                    tri = [tri[0], tri[2], tri[1]]
                if uvs:
                    obj.append("f " + " ".join("%d/%d" % (v_count + i + 1, vt_count + i + 1) for i in tri))
                else:
                    obj.append("f " + " ".join("%d" % (v_count + i + 1) for i in tri))
            v_count += len(positions)
            vt_count += len(uvs) if uvs else 0
    open(out, "w").write("\n".join(obj) + "\n")
    open(os.path.join(out_dir, stem + ".mtl"), "w").write("\n".join(mtl) + "\n")


if __name__ == "__main__":
    main()
