// makeUvShader (uv_shader.h): a baseColor map is read bilinearly in linear
// light, the texels decoded from sRGB before they are blended, as uv2oct's
// bake reads it (TextureMap::sampleBilinear), through the sampler's wrap modes.
#include <gtest/gtest.h>

#include <cmath>

#include "octex/channels.h"
#include "octex/image_io.h"
#include "octex/texture_map.h"
#include "octex/uv_shader.h"

namespace octex {
namespace {

constexpr int kWidth = 5, kHeight = 3;

// A map of kWidth × kHeight texels of strongly different colours (black,
// white and saturated ones next to each other: where blending encoded values
// and blending linear light differ most).
Image map() {
    Image m(kWidth, kHeight, 3);
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
            for (int c = 0; c < 3; ++c) m.texel(x, y)[c] = uint8_t((x * 97 + y * 61 + c * 151) % 2 ? 255 : 0);
    return m;
}

TextureMap decoded(const Image& image) {
    TextureMap t;
    t.width = image.width, t.height = image.height;
    t.texels.resize(size_t(t.width) * size_t(t.height) * 4);
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
            float* out = &t.texels[(size_t(y) * size_t(t.width) + size_t(x)) * 4];
            for (int c = 0; c < 3; ++c) out[c] = srgbToLinear(float(image.texel(x, y)[c]) / 255.0f);
            out[3] = 1.0f;
        }
    return t;
}

// One triangle whose UVs run past [0, 1] (so the wrap modes are used), its
// baseColor map embedded as a PNG, sampled with `wrap` both ways.
GltfScene scene(int wrap) {
    GltfScene s;
    s.path = "triangle.gltf";
    GltfPrimitive p;
    p.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    p.mesh.triangles = {{0, 1, 2}};
    p.uvSets = {{{-0.7f, -0.4f}, {1.9f, 0.1f}, {0.2f, 2.3f}}};
    p.material = 0;
    s.primitives.push_back(p);
    GltfTextureRef ref;
    ref.texture = ref.image = 0;
    ref.encodedBytes = encodeImage(map(), "map.png").value();
    ref.mimeType = "image/png";
    ref.wrapS = ref.wrapT = wrap;
    GltfMaterial m;
    m.baseColor = ref;
    s.materials.push_back(m);
    return s;
}

void expectLinearLightBilinear(int gltfWrap, WrapMode wrap) {
    const GltfScene s = scene(gltfWrap);
    Result<std::unique_ptr<SurfaceShader>> shader = makeUvShader(s);
    ASSERT_TRUE(shader.isOk()) << shader.status().message();
    const std::unique_ptr<ShadingContext> context = shader.value()->newContext();
    const TextureMap want = decoded(map());
    const auto& uv = s.primitives[0].uvSets[0];
    double worst = 0.0, worstEncoded = 0.0;
    for (int i = 1; i < 40; ++i)
        for (int j = 1; i + j < 40; ++j) {
            SurfaceHit hit;
            hit.u = float(i) / 40.0f;
            hit.v = float(j) / 40.0f;
            const double w0 = 1.0 - double(hit.u) - double(hit.v);
            const double u = w0 * uv[0][0] + double(hit.u) * uv[1][0] + double(hit.v) * uv[2][0];
            const double v = w0 * uv[0][1] + double(hit.u) * uv[1][1] + double(hit.v) * uv[2][1];
            float got[3], expected[4];
            Result<bool> shaded = context->shade(hit, got);
            ASSERT_TRUE(shaded.isOk() && shaded.value());
            want.sampleBilinear(u, v, wrap, wrap, expected);
            for (int c = 0; c < 3; ++c) {
                worst = std::max(worst, std::abs(double(got[c]) - double(expected[c])));
                worstEncoded =
                    std::max(worstEncoded, std::abs(double(linearToSrgb(got[c])) - double(linearToSrgb(expected[c]))));
            }
        }
    // Float rounding only (the UV passes through float on its way to OpenImageIO). Blending the
    // encoded values instead is off by up to a quarter of the range halfway between black and white.
    EXPECT_LT(worst, 1e-4);
    EXPECT_LT(worstEncoded, 1e-3);
}

TEST(UvShader, ReadsTheMapBilinearlyInLinearLightLikeTheBake) {
    expectLinearLightBilinear(kGltfWrapRepeat, WrapMode::Repeat);
    expectLinearLightBilinear(kGltfWrapClampToEdge, WrapMode::ClampToEdge);
    expectLinearLightBilinear(kGltfWrapMirroredRepeat, WrapMode::MirroredRepeat);
}

}  // namespace
}  // namespace octex
