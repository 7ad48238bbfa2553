#!/usr/bin/env bash
# The paper's painting workflow (section 4) on one model, every step a tool:
#  1. convert the model's map (uv2oct) and render it from the iso view, saving the camera;
#  2. make a decal over that render: a disc of colour with a soft edge, alpha where the paint is
#     (written here by a few lines of Python's standard library, as a paint program would);
#  3. project it onto the surface the camera sees (oct-paint-merge), cull the cells no surface
#     meets (oct-cull), give the nodes their mip values (oct-mip) and pack (oct-pack), through pipes;
#  4. render again from the saved camera, and print the PSNR of the renders before and after.
# Usage: pipeline_examples/paint-decal.sh BIN_DIR MODEL.gltf OUT_DIR
# Environment: SIZE (the render's edge in pixels, default 512), DECAL_RGB (default "230 40 30").
# Leaves in OUT_DIR: texture.oct, before.png, camera.json, decal.png, painted.octr, after.png.
set -euo pipefail
bin=${1:?usage: paint-decal.sh BIN_DIR MODEL.gltf OUT_DIR}
model=${2:?usage: paint-decal.sh BIN_DIR MODEL.gltf OUT_DIR}
out=${3:?usage: paint-decal.sh BIN_DIR MODEL.gltf OUT_DIR}
size=${SIZE:-512}
rgb=${DECAL_RGB:-230 40 30}
mkdir -p "$out"

"$bin/uv2oct" "$model" -q -o "$out/texture.oct"
"$bin/oct-render" "$model" --texture "$out/texture.oct" --view iso --size "${size}x${size}" --spp 4 \
  --camera-out "$out/camera.json" -o "$out/before.png" -q

# The decal: straight-alpha RGBA, the camera's size, a disc a quarter of the image across.
python3 - "$out/decal.png" "$size" $rgb <<'PY'
import math, struct, sys, zlib
path, size, rgb = sys.argv[1], int(sys.argv[2]), [int(c) for c in sys.argv[3:6]]
c, r = (size - 1) / 2.0, size / 8.0
rows = bytearray()
for y in range(size):
    rows.append(0)  # PNG filter: none
    for x in range(size):
        edge = r - math.hypot(x - c, y - c)  # pixels inside the disc's rim
        alpha = max(0.0, min(1.0, edge / 3.0 + 0.5))
        rows += bytes(rgb) + bytes([round(255 * alpha)])
def chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data))
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', size, size, 8, 6, 0, 0, 0))
png += chunk(b'IDAT', zlib.compress(bytes(rows), 6)) + chunk(b'IEND', b'')
open(path, 'wb').write(png)
PY

"$bin/oct-paint-merge" "$out/texture.oct" --mesh "$model" --camera "$out/camera.json" --paint "$out/decal.png" \
  -q -o - | "$bin/oct-cull" - --mesh "$model" -q -o - | "$bin/oct-mip" - -q -o - |
  "$bin/oct-pack" - -q -o "$out/painted.octr"
"$bin/oct-render" "$model" --texture "$out/painted.octr" --camera "$out/camera.json" --spp 4 \
  -o "$out/after.png" -q
echo "painted: $out/painted.octr; renders before and after: $out/before.png $out/after.png"
"$bin/oct-diff" "$out/before.png" "$out/after.png" | grep -E '^psnr:'
