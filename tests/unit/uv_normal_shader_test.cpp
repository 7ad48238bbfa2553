// makeUvNormalShader (uv_shader.h): a primitive's tangent-space normal map
// turned into texture-space shading normals in the frame of the hit: the
// interpolated vertex normal (or the geometric one), the interpolated tangent,
// the majority handedness, normalScale; no normal without a map or tangents.
#include <gtest/gtest.h>

#include <cmath>

#include "octex/image_io.h"
#include "octex/normal_map.h"
#include "octex/uv_shader.h"

namespace octex {
namespace {

// The map's one colour: a tangent-space normal tilted 30 degrees towards +Y
// of the bitangent (as bytes: 2·RGB − 1 = (0, 0.5, 0.866)).
constexpr uint8_t kTexel[3] = {128, 191, 238};

// The square [-1, 1]² of the plane z = 0 (two triangles, counter-clockwise
// from +z), its UVs, vertex normals +z, tangents +x with handedness `w` per
// vertex, and a material whose normal map is kTexel everywhere (embedded).
GltfScene scene(const std::array<float, 4>& w, double normalScale = 1.0) {
    GltfScene s;
    s.path = "square.gltf";
    GltfPrimitive p;
    p.mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    p.mesh.normals.assign(4, {0.0f, 0.0f, 1.0f});
    p.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    p.uvSets = {{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
    for (int v = 0; v < 4; ++v) p.tangents.push_back({1.0f, 0.0f, 0.0f, w[size_t(v)]});
    p.material = 0;
    s.primitives.push_back(p);
    Image map(4, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) map.texel(x, y)[c] = kTexel[c];
    GltfTextureRef ref;
    ref.texture = ref.image = 0;
    ref.encodedBytes = encodeImage(map, "normal.png").value();
    ref.mimeType = "image/png";
    GltfMaterial m;
    m.normal = ref;
    m.normalScale = normalScale;
    s.materials.push_back(m);
    return s;
}

std::optional<std::array<double, 3>> normalAt(const GltfScene& s, uint32_t triangle) {
    const std::unique_ptr<NormalShader> shader = makeUvNormalShader(s).value();
    SurfaceHit hit;
    hit.triangle = triangle;
    hit.u = hit.v = 1.0f / 3.0f;
    std::array<double, 3> n{};
    const bool found = shader->newContext()->normal(hit, n).value();
    if (!found) return std::nullopt;
    return n;
}

void expectNear(const std::array<double, 3>& a, const std::array<double, 3>& b, double tolerance) {
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], tolerance) << k;
}

const float kTexelRgb[3] = {128.0f / 255.0f, 191.0f / 255.0f, 238.0f / 255.0f};

TEST(UvNormalShader, TheMapInTheFrameOfTheHit) {
    const std::optional<std::array<double, 3>> n = normalAt(scene({1, 1, 1, 1}), 0);
    ASSERT_TRUE(n);
    expectNear(*n, tangentToTextureNormal(kTexelRgb, 1.0, {0, 0, 1}, {1, 0, 0, 1}), 1e-6);
    // The bitangent is +y: the normal tilts 30 degrees towards it.
    expectNear(*n, {0.0, 0.5, std::sqrt(0.75)}, 0.01);
}

TEST(UvNormalShader, TheHandednessOfTheMajorityOfTheCorners) {
    const GltfScene s = scene({-1, -1, 1, 1});  // triangle 0: -1 -1 +1; triangle 1 (0, 2, 3): -1 +1 +1
    const std::optional<std::array<double, 3>> first = normalAt(s, 0), second = normalAt(s, 1);
    ASSERT_TRUE(first && second);
    expectNear(*first, {0.0, -0.5, std::sqrt(0.75)}, 0.01);
    expectNear(*second, {0.0, 0.5, std::sqrt(0.75)}, 0.01);
}

TEST(UvNormalShader, NormalScaleAndTheGeometricNormal) {
    // Scale 0 leaves the vertex normal.
    const std::optional<std::array<double, 3>> flat = normalAt(scene({1, 1, 1, 1}, 0.0), 0);
    ASSERT_TRUE(flat);
    expectNear(*flat, {0.0, 0.0, 1.0}, 1e-6);
    // No vertex normals: the rest triangle's own (counter-clockwise: +z), here made -z by flipping it.
    GltfScene s = scene({1, 1, 1, 1});
    s.primitives[0].mesh.normals.clear();
    s.primitives[0].mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    const std::optional<std::array<double, 3>> n = normalAt(s, 0);
    ASSERT_TRUE(n);
    expectNear(*n, tangentToTextureNormal(kTexelRgb, 1.0, {0, 0, -1}, {1, 0, 0, 1}), 1e-6);
    EXPECT_LT((*n)[2], -0.8);
}

TEST(UvNormalShader, NoNormalWithoutAMapOrTangents) {
    GltfScene noTangents = scene({1, 1, 1, 1});
    noTangents.primitives[0].tangents.clear();
    EXPECT_FALSE(normalAt(noTangents, 0));
    GltfScene noMap = scene({1, 1, 1, 1});
    noMap.materials[0].normal.reset();
    EXPECT_FALSE(normalAt(noMap, 0));
    GltfScene noMaterial = scene({1, 1, 1, 1});
    noMaterial.primitives[0].material = -1;
    EXPECT_FALSE(normalAt(noMaterial, 0));
}

}  // namespace
}  // namespace octex
