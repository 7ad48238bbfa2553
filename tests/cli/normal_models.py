#!/usr/bin/env python3
"""Generated glTF models with a tangent-space normal map of a known analytic
pattern, for the normal-map tests (issue 13). Pure python3 (zlib, struct).

Usage: normal_models.py KIND OUT.gltf

Writes OUT.gltf (buffers embedded as base64), beside it STEM_normal.png (the
normal map, 256 x 256 RGB, data), STEM_baseColor.png (a smooth colour, sRGB) and
STEM.json (the sidecar: the pattern's parameters and the expected normals).

The normal map: a GRID x GRID grid of spherical-cap bumps in UV space, one
centred in each cell, of radius CAP (UV units), cut from a sphere of radius
SPHERE = CAP / sin(45 deg) (the rim's normals lean 45 deg). At a UV (u, v)
whose cell centre is (cu, cv), with du = u - cu, dv = v - cv, d² = du² + dv²:
the tangent-space normal is (du, -dv, sqrt(SPHERE² - d²)) / SPHERE when
d < CAP, else (0, 0, 1) (X along +u, Y image-up, which is -v in glTF). Each
texel holds that normal at its centre, biased: round((n + 1) / 2 * 255).

KIND:
  plane          a flat 2 x 2 quad in z = 0 facing +z (x, y in [-1, 1]), UV
                 u = (x + 1) / 2, v = (1 - y) / 2 (u along +x, v along -y),
                 NORMAL +z, TANGENT (1, 0, 0, 1).
  mirrored       the same plane, its right half (x > 0) a mirrored UV island,
                 u = (1 - x) / 2 (u along -x); the seam's vertices are split.
                 No TANGENT attribute: the loader generates tangents.
  negative-scale the plane under a node with scale (-1, 1, 1), TANGENT written.
  skinned        a strip x in [0, 2], y in [-0.5, 0.5] (z = 0, facing +z),
                 u = x / 2, v = (1 - y) / 2, NORMAL, TANGENT; two joints (node 1
                 at the origin, its child node 2 at (1, 0, 0)); the vertices at
                 x < 1 follow joint 0 and the others joint 1 (weights 1; the
                 column x = 1 lies on joint 1's axis), with inverseBindMatrices;
                 one animation turns joint 1 about +y from 0 deg at 0 s to
                 45 deg at 1 s (LINEAR).

All four are laid out so that, in texture space (as loaded: the node's
transform applied), every bump lies at the same places and the normal a
correct pipeline finds at a point (x, y, 0) of the rest surface is
  (x - cx, y - cy, sqrt(R² - d²)) / R   within cap_radius_xy of a centre
  (0, 0, 1)                              elsewhere
with (cx, cy) from the sidecar's "bumps_xy", d the distance to it, R its
"sphere_radius_xy" (the UV layout is isotropic: 2 model units per UV unit).
A pipeline that gets a tangent's sign or a handedness wrong finds dents.
"""
import base64
import json
import math
import os
import struct
import sys
import zlib

SIZE = 256
GRID = 4
CAP = 0.1
SPHERE = CAP / math.sin(math.radians(45))
UNITS_PER_UV = 2.0  # model units per UV unit, in x and y, for every kind
POSE_DEGREES = 45.0


def tangent_normal(u, v):
    """The map's tangent-space normal at UV (u, v)."""
    cu = (math.floor(u * GRID) + 0.5) / GRID
    cv = (math.floor(v * GRID) + 0.5) / GRID
    du, dv = u - cu, v - cv
    d2 = du * du + dv * dv
    if d2 >= CAP * CAP:
        return (0.0, 0.0, 1.0)
    return (du / SPHERE, -dv / SPHERE, math.sqrt(SPHERE * SPHERE - d2) / SPHERE)


def write_png(path, width, height, pixel):
    """An 8-bit RGB PNG; pixel(i, j) gives the (r, g, b) of column i, row j (row 0 on top)."""
    rows = []
    for j in range(height):
        row = bytearray(b"\0")
        for i in range(width):
            row.extend(pixel(i, j))
        rows.append(bytes(row))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) +
                chunk(b"IEND", b""))


def normal_texel(i, j):
    n = tangent_normal((i + 0.5) / SIZE, (j + 0.5) / SIZE)
    return bytes(max(0, min(255, int(round((c + 1) / 2 * 255)))) for c in n)


def colour_texel(i, j):
    """A smooth colour (hard colour edges would measure the octree's softness, not its normals)."""
    return bytes((int(round(150 + 60 * math.sin(2 * math.pi * i / 64))),
                  int(round(150 + 60 * math.cos(2 * math.pi * j / 64))), 170))


class Buffer:
    def __init__(self):
        self.blob = b""
        self.views = []
        self.accessors = []

    def add(self, fmt, rows, kind, component, target=None, normalized=False, minmax=False):
        while len(self.blob) % 4:
            self.blob += b"\0"
        data = b"".join(struct.pack("<" + fmt, *r) for r in rows)
        view = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)}
        if target:
            view["target"] = target
        self.views.append(view)
        self.blob += data
        acc = {"bufferView": len(self.views) - 1, "componentType": component, "count": len(rows), "type": kind}
        if normalized:
            acc["normalized"] = True
        if minmax:
            acc["min"] = [min(r[k] for r in rows) for k in range(len(rows[0]))]
            acc["max"] = [max(r[k] for r in rows) for k in range(len(rows[0]))]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def quad(x0, x1, y0, y1, uv):
    """A rectangle in z = 0 facing +z: positions, UVs (uv(x, y)) and two counter-clockwise triangles."""
    pos = [(x0, y0, 0.0), (x1, y0, 0.0), (x1, y1, 0.0), (x0, y1, 0.0)]
    return pos, [uv(p[0], p[1]) for p in pos], [0, 1, 2, 0, 2, 3]


def grid_strip(columns, rows):
    """The skinned strip: (columns + 1) x (rows + 1) vertices over x in [0, 2], y in [-0.5, 0.5]."""
    pos, idx = [], []
    for j in range(rows + 1):
        for i in range(columns + 1):
            pos.append((2.0 * i / columns, -0.5 + 1.0 * j / rows, 0.0))
    for j in range(rows):
        for i in range(columns):
            a = j * (columns + 1) + i
            idx += [a, a + 1, a + columns + 2, a, a + columns + 2, a + columns + 1]
    return pos, idx


def plane_uv(x, y):
    return ((x + 1) / 2, (1 - y) / 2)


def build(kind, stem):
    buf = Buffer()
    nodes, extra = [{"mesh": 0}], {}
    tangents = True
    if kind in ("plane", "negative-scale"):
        pos, uv, idx = quad(-1.0, 1.0, -1.0, 1.0, plane_uv)
        if kind == "negative-scale":
            nodes[0]["scale"] = [-1, 1, 1]
    elif kind == "mirrored":
        pos, uv, idx = quad(-1.0, 0.0, -1.0, 1.0, plane_uv)
        rpos, ruv, ridx = quad(0.0, 1.0, -1.0, 1.0, lambda x, y: ((1 - x) / 2, (1 - y) / 2))
        idx += [i + len(pos) for i in ridx]
        pos += rpos
        uv += ruv
        tangents = False
    elif kind == "skinned":
        pos, idx = grid_strip(8, 4)
        uv = [(p[0] / 2, (1 - p[1]) / 2) for p in pos]
    else:
        raise SystemExit("normal_models.py: unknown KIND '%s' (plane, mirrored, negative-scale, skinned)" % kind)

    attributes = {
        "POSITION": buf.add("3f", pos, "VEC3", 5126, 34962, minmax=True),
        "NORMAL": buf.add("3f", [(0.0, 0.0, 1.0)] * len(pos), "VEC3", 5126, 34962),
        "TEXCOORD_0": buf.add("2f", uv, "VEC2", 5126, 34962),
    }
    if tangents:
        attributes["TANGENT"] = buf.add("4f", [(1.0, 0.0, 0.0, 1.0)] * len(pos), "VEC4", 5126, 34962)
    if kind == "skinned":
        attributes["JOINTS_0"] = buf.add("4B", [(0 if p[0] < 1 else 1, 0, 0, 0) for p in pos], "VEC4", 5121, 34962)
        attributes["WEIGHTS_0"] = buf.add("4f", [(1.0, 0.0, 0.0, 0.0)] * len(pos), "VEC4", 5126, 34962)
        ibm = [(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1), (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1)]
        half = math.radians(POSE_DEGREES) / 2
        times = buf.add("f", [(0.0,), (1.0,)], "SCALAR", 5126, minmax=True)
        turns = buf.add("4f", [(0.0, 0.0, 0.0, 1.0), (0.0, math.sin(half), 0.0, math.cos(half))], "VEC4", 5126)
        nodes[0]["skin"] = 0
        nodes += [{"name": "joint0", "children": [2]}, {"name": "joint1", "translation": [1, 0, 0]}]
        extra["skins"] = [{"joints": [1, 2], "skeleton": 1, "inverseBindMatrices": buf.add("16f", ibm, "MAT4", 5126)}]
        extra["animations"] = [{"name": "bend", "samplers": [{"input": times, "output": turns,
                                                              "interpolation": "LINEAR"}],
                                "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}]
    indices = buf.add("H", [(i,) for i in idx], "SCALAR", 5123, 34963)

    doc = {
        "asset": {"version": "2.0", "generator": "octex tests/cli/normal_models.py"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1] if kind == "skinned" else [0]}],
        "nodes": nodes,
        "meshes": [{"name": kind, "primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": kind, "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                                              "metallicFactor": 0.0},
                       "normalTexture": {"index": 1}}],
        "textures": [{"source": 0}, {"source": 1}],
        "images": [{"uri": stem + "_baseColor.png"}, {"uri": stem + "_normal.png"}],
        "buffers": [{"byteLength": len(buf.blob),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(buf.blob).decode()}],
        "bufferViews": buf.views,
        "accessors": buf.accessors,
    }
    doc.update(extra)
    return doc


def bumps_xy(kind):
    """The bump centres in texture space (x, y); the same for every flat kind by construction."""
    centres = [(k + 0.5) / GRID for k in range(GRID)]
    if kind == "skinned":
        return [[UNITS_PER_UV * u, 1 - UNITS_PER_UV * v] for v in centres for u in centres
                if abs(1 - UNITS_PER_UV * v) < 0.5]
    return [[UNITS_PER_UV * u - 1, 1 - UNITS_PER_UV * v] for v in centres for u in centres]


def sidecar(kind, stem):
    side = {
        "kind": kind,
        "model": stem + ".gltf",
        "normal_map": stem + "_normal.png",
        "base_color_map": stem + "_baseColor.png",
        "map_size": SIZE,
        "uv_pattern": {"grid": GRID, "cap_radius": CAP, "sphere_radius": SPHERE,
                       "formula": "cell centre (cu, cv), du = u - cu, dv = v - cv, d = |(du, dv)|: "
                                  "(du, -dv, sqrt(sphere_radius^2 - d^2)) / sphere_radius if d < cap_radius, "
                                  "else (0, 0, 1); X along +u, Y image-up (-v)"},
        "tangents": "generated" if kind == "mirrored" else "file",
        "bumps_xy": bumps_xy(kind),
        "cap_radius_xy": UNITS_PER_UV * CAP,
        "sphere_radius_xy": UNITS_PER_UV * SPHERE,
        "expected_normal": "at a rest texture-space point (x, y, 0) within cap_radius_xy of a centre (cx, cy) of "
                           "bumps_xy, d its distance: (x - cx, y - cy, sqrt(sphere_radius_xy^2 - d^2)) / "
                           "sphere_radius_xy; elsewhere (0, 0, 1)",
        "extent_xy": [[0.0, -0.5], [2.0, 0.5]] if kind == "skinned" else [[-1.0, -1.0], [1.0, 1.0]],
    }
    if kind == "skinned":
        side["pose"] = {"seconds": 1.0, "joint_node": 2, "origin": [1.0, 0.0, 0.0], "axis": [0.0, 1.0, 0.0],
                        "degrees": POSE_DEGREES,
                        "moves": "the vertices at x >= 1 turn rigidly about the axis through the origin; "
                                 "their normals turn with them"}
    return side


def main():
    if len(sys.argv) != 3:
        raise SystemExit("usage: normal_models.py KIND OUT.gltf (KIND: plane, mirrored, negative-scale, skinned)")
    kind, out = sys.argv[1], sys.argv[2]
    folder = os.path.dirname(os.path.abspath(out))
    stem = os.path.splitext(os.path.basename(out))[0]
    doc = build(kind, stem)
    with open(out, "w") as f:
        json.dump(doc, f)
    write_png(os.path.join(folder, stem + "_normal.png"), SIZE, SIZE, normal_texel)
    write_png(os.path.join(folder, stem + "_baseColor.png"), 64, 64, colour_texel)
    with open(os.path.join(folder, stem + ".json"), "w") as f:
        json.dump(sidecar(kind, stem), f, indent=1)


if __name__ == "__main__":
    main()
