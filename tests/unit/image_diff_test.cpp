// diffImages / DiffAccumulator (lib), writeRenderImage / readImageForDiff (formats).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "octex/channels.h"
#include "octex/image_diff.h"
#include "octex/image_io.h"
#include "octex/surface_sampling.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

RgbaImage randomImage(int w, int h, uint64_t seed, float alpha = 1.0f) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    RgbaImage image{w, h, std::vector<float>(size_t(w) * size_t(h) * 4)};
    for (size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = (i % 4 == 3) ? alpha : u(rng);
    return image;
}

TEST(ImageDiff, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
    for (uint64_t seed = 1; seed <= 5; ++seed) {
        const RgbaImage a = randomImage(7 + int(seed), 5, seed);
        auto d = diffImages(a, a);
        ASSERT_TRUE(d.isOk()) << d.status().message();
        EXPECT_EQ(d->rmse, 0.0);
        EXPECT_EQ(d->maxError, 0.0);
        EXPECT_TRUE(std::isinf(d->psnr) && d->psnr > 0);
        EXPECT_EQ(d->compared, uint64_t(a.width * a.height));
        EXPECT_EQ(d->excluded, 0u);
        EXPECT_EQ(d->overThreshold, 0u);
    }
}

TEST(ImageDiff, OffsetsGiveTheComputedRmseAndPsnr) {
    // Per-pixel offsets drawn at random: the statistics computed directly.
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<float> off(-0.1f, 0.1f);
    const RgbaImage a = randomImage(16, 9, 7);
    RgbaImage b = a;
    double sum = 0.0, largest = 0.0;
    uint64_t over = 0;
    const double threshold = 0.05;
    for (size_t p = 0; p < b.rgba.size(); p += 4) {
        double pixelMax = 0.0;
        for (size_t c = 0; c < 3; ++c) {
            b.rgba[p + c] = a.rgba[p + c] + off(rng);
            const double e = std::fabs(double(b.rgba[p + c]) - double(a.rgba[p + c]));
            sum += e * e;
            pixelMax = std::max(pixelMax, e);
        }
        largest = std::max(largest, pixelMax);
        over += pixelMax > threshold;
    }
    const double rmse = std::sqrt(sum / (3.0 * 16 * 9));
    auto d = diffImages(a, b, threshold);
    ASSERT_TRUE(d.isOk());
    EXPECT_NEAR(d->rmse, rmse, 1e-12);
    EXPECT_NEAR(d->psnr, 20.0 * std::log10(1.0 / rmse), 1e-9);
    EXPECT_EQ(d->maxError, largest);
    EXPECT_EQ(d->overThreshold, over);
    EXPECT_GT(over, 0u);
    EXPECT_LT(over, 16u * 9u);
    EXPECT_DOUBLE_EQ(d->overThresholdShare, double(over) / (16 * 9));
    // Symmetric.
    auto r = diffImages(b, a, threshold);
    ASSERT_TRUE(r.isOk());
    EXPECT_EQ(r->rmse, d->rmse);
    EXPECT_EQ(r->overThreshold, d->overThreshold);
}

TEST(ImageDiff, ConstantOffsetGivesThatRmse) {
    RgbaImage a = randomImage(4, 4, 3);
    for (size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) a.rgba[i] = 0.25f;
    RgbaImage b = a;
    for (size_t i = 0; i < b.rgba.size(); ++i)
        if (i % 4 != 3) b.rgba[i] = 0.5f;
    auto d = diffImages(a, b);
    ASSERT_TRUE(d.isOk());
    EXPECT_DOUBLE_EQ(d->rmse, 0.25);
    EXPECT_NEAR(d->psnr, 20.0 * std::log10(4.0), 1e-12);
    EXPECT_EQ(d->overThreshold, 16u);
}

TEST(ImageDiff, PixelsNeitherImageCoversAreIgnored) {
    RgbaImage a = randomImage(8, 8, 11, 0.0f);
    RgbaImage b = randomImage(8, 8, 12, 0.0f);  // different colours everywhere, all uncovered
    auto none = diffImages(a, b);
    ASSERT_TRUE(none.isOk());
    EXPECT_EQ(none->compared, 0u);
    EXPECT_EQ(none->excluded, 64u);
    EXPECT_EQ(none->rmse, 0.0);
    // Cover pixel 5 in a only and pixel 9 in b only: exactly those two are compared.
    a.rgba[5 * 4 + 3] = 0.5f;
    b.rgba[9 * 4 + 3] = 1.0f;
    double sum = 0.0;
    for (size_t p : {size_t(5), size_t(9)})
        for (size_t c = 0; c < 3; ++c) sum += std::pow(double(a.rgba[p * 4 + c]) - double(b.rgba[p * 4 + c]), 2);
    auto two = diffImages(a, b);
    ASSERT_TRUE(two.isOk());
    EXPECT_EQ(two->compared, 2u);
    EXPECT_EQ(two->excluded, 62u);
    EXPECT_EQ(two->total, 64u);
    EXPECT_NEAR(two->rmse, std::sqrt(sum / 6.0), 1e-12);
}

TEST(ImageDiff, ThresholdCountsPixelsByTheirLargestChannelError) {
    RgbaImage a{3, 1, std::vector<float>(12, 0.0f)};
    for (size_t p = 0; p < 3; ++p) a.rgba[p * 4 + 3] = 1.0f;
    RgbaImage b = a;
    b.rgba[0 * 4 + 2] = 0.125f;      // pixel 0: blue off by 1/8
    b.rgba[1 * 4 + 0] = 0.0078125f;  // pixel 1: red off by 1/128
    // pixel 2 equal; a pixel counts when its error strictly exceeds the threshold
    for (const auto& [threshold, expected] :
         {std::pair{0.0, 2u}, {0.005, 2u}, {0.0078125, 1u}, {0.05, 1u}, {0.125, 0u}, {0.2, 0u}}) {
        auto d = diffImages(a, b, threshold);
        ASSERT_TRUE(d.isOk());
        EXPECT_EQ(d->overThreshold, expected) << threshold;
        EXPECT_EQ(d->threshold, threshold);
    }
    EXPECT_EQ(diffImages(a, b)->maxError, 0.125);
}

TEST(ImageDiff, NanCountsAsInfiniteError) {
    RgbaImage a = randomImage(2, 2, 5);
    RgbaImage b = a;
    b.rgba[1] = std::numeric_limits<float>::quiet_NaN();
    auto d = diffImages(a, b);
    ASSERT_TRUE(d.isOk());
    EXPECT_TRUE(std::isinf(d->rmse));
    EXPECT_EQ(d->psnr, -std::numeric_limits<double>::infinity());
    EXPECT_EQ(d->overThreshold, 1u);
}

TEST(ImageDiff, RejectsMismatchedOrMalformedImages) {
    const RgbaImage a = randomImage(4, 3, 1);
    EXPECT_EQ(diffImages(a, randomImage(3, 4, 1)).status().code(), Errc::InvalidArgument);
    RgbaImage shortImage = a;
    shortImage.rgba.pop_back();
    EXPECT_EQ(diffImages(a, shortImage).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(diffImages(RgbaImage{}, RgbaImage{}).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(diffImages(a, a, -1.0).status().code(), Errc::InvalidArgument);
    EXPECT_EQ(diffImages(a, a, std::nan("")).status().code(), Errc::InvalidArgument);
}

TEST(ImageDiff, AccumulatorMatchesDiffImages) {
    const RgbaImage a = randomImage(10, 10, 21);
    const RgbaImage b = randomImage(10, 10, 22);
    DiffAccumulator acc(0.3);
    for (size_t p = 0; p < 100; ++p) acc.add(&a.rgba[p * 4], &b.rgba[p * 4]);
    acc.exclude();
    const ImageDiff fromAcc = acc.result();
    auto d = diffImages(a, b, 0.3);
    ASSERT_TRUE(d.isOk());
    EXPECT_EQ(fromAcc.rmse, d->rmse);
    EXPECT_EQ(fromAcc.overThreshold, d->overThreshold);
    EXPECT_EQ(fromAcc.compared, 100u);
    EXPECT_EQ(fromAcc.excluded, 1u);
    EXPECT_EQ(fromAcc.total, 101u);
}

// ---- writeRenderImage / readImageForDiff -----------------------------------

std::vector<float> premultipliedRender(int w, int h, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> rgba(size_t(w) * size_t(h) * 4);
    for (size_t p = 0; p < rgba.size(); p += 4) {
        const float alpha = (p / 4) % 5 == 0 ? 0.0f : u(rng);
        for (size_t c = 0; c < 3; ++c) rgba[p + c] = u(rng) * alpha;
        rgba[p + 3] = alpha;
    }
    return rgba;
}

TEST(RenderImage, PngIsStraightSrgbEightBit) {
    ScratchDir dir;
    const int w = 13, h = 7;
    const std::vector<float> rgba = premultipliedRender(w, h, 3);
    const std::string path = dir.file("r.png");
    ASSERT_TRUE(writeRenderImage(path, w, h, rgba).isOk());
    auto read = readImageForDiff(path);
    ASSERT_TRUE(read.isOk()) << read.status().message();
    EXPECT_EQ(read->channels, 4);
    ASSERT_EQ(read->image.width, w);
    ASSERT_EQ(read->image.height, h);
    for (size_t p = 0; p < rgba.size(); p += 4) {
        const float alpha = rgba[p + 3];
        EXPECT_NEAR(read->image.rgba[p + 3], alpha, 0.5f / 255.0f + 1e-6f);
        for (size_t c = 0; c < 3; ++c) {
            const float expected = alpha > 0.0f ? linearToSrgb(std::min(rgba[p + c] / alpha, 1.0f)) : 0.0f;
            EXPECT_NEAR(read->image.rgba[p + c], expected, 0.5f / 255.0f + 1e-5f) << p << " " << c;
            // Encoded codes: an exact multiple of 1/255.
            const float code = read->image.rgba[p + c] * 255.0f;
            EXPECT_NEAR(code, std::round(code), 1e-3f);
        }
    }
    EXPECT_EQ(dir.entries(), std::set<std::string>{"r.png"});  // no temporary left behind
}

TEST(RenderImage, ExrIsPremultipliedLinearHalf) {
    ScratchDir dir;
    const int w = 9, h = 4;
    const std::vector<float> rgba = premultipliedRender(w, h, 4);
    const std::string path = dir.file("r.EXR");
    ASSERT_TRUE(writeRenderImage(path, w, h, rgba).isOk());
    auto read = readImageForDiff(path);
    ASSERT_TRUE(read.isOk()) << read.status().message();
    ASSERT_EQ(read->image.rgba.size(), rgba.size());
    for (size_t i = 0; i < rgba.size(); ++i)
        EXPECT_NEAR(read->image.rgba[i], rgba[i], std::max(rgba[i], 1e-3f) * 1e-3f) << i;  // half precision
}

std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RenderImage, SameImageSameBytes) {
    ScratchDir dir;
    const std::vector<float> rgba = premultipliedRender(31, 17, 8);
    for (const std::string ext : {"png", "exr"}) {
        ASSERT_TRUE(writeRenderImage(dir.file("1." + ext), 31, 17, rgba).isOk());
        ASSERT_TRUE(writeRenderImage(dir.file("2." + ext), 31, 17, rgba).isOk());
        const std::string first = fileBytes(dir.file("1." + ext));
        EXPECT_FALSE(first.empty());
        EXPECT_EQ(first, fileBytes(dir.file("2." + ext))) << ext;
    }
}

TEST(RenderImage, RejectsBadArgumentsAndLeavesNothing) {
    ScratchDir dir;
    const std::vector<float> rgba(4 * 4, 0.5f);
    const Status tif = writeRenderImage(dir.file("r.tif"), 2, 2, rgba);
    EXPECT_EQ(tif.code(), Errc::InvalidArgument);
    EXPECT_NE(tif.message().find("r.tif"), std::string::npos);
    EXPECT_EQ(writeRenderImage(dir.file("noext"), 2, 2, rgba).code(), Errc::InvalidArgument);
    EXPECT_EQ(writeRenderImage(dir.file("r.png"), 3, 2, rgba).code(), Errc::InvalidArgument);
    EXPECT_EQ(writeRenderImage(dir.file("r.png"), 0, 0, {}).code(), Errc::InvalidArgument);
    EXPECT_EQ(writeRenderImage(dir.file("missing/r.png"), 2, 2, rgba).code(), Errc::Io);
    EXPECT_TRUE(dir.entries().empty());
}

TEST(DiffRead, GreyAndOpaqueImagesFillRgbAndAlpha) {
    ScratchDir dir;
    Image grey(3, 2, 1);
    for (size_t i = 0; i < grey.pixels.size(); ++i) grey.pixels[i] = uint8_t(40 * i + 1);
    ASSERT_TRUE(writeImage(grey, dir.file("g.png")).isOk());
    auto read = readImageForDiff(dir.file("g.png"));
    ASSERT_TRUE(read.isOk()) << read.status().message();
    EXPECT_EQ(read->channels, 1);
    for (size_t p = 0; p < 6; ++p) {
        for (size_t c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(read->image.rgba[p * 4 + c], float(grey.pixels[p]) / 255.0f);
        EXPECT_EQ(read->image.rgba[p * 4 + 3], 1.0f);
    }
    EXPECT_EQ(readImageForDiff(dir.file("none.png")).status().code(), Errc::Io);
}

// ---- surface sampling --------------------------------------------------------

// Two triangles of areas 0.5 and 1.5 in z = 0, one degenerate triangle between them.
TriangleMesh twoTriangles() {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 0, 0}, {2, 1, 0}, {7, 7, 7}};
    m.triangles = {{0, 1, 2}, {6, 6, 6}, {3, 4, 5}};
    return m;
}

TEST(SurfaceSampling, PointsLieOnTheirTrianglesAtTheirWeights) {
    const TriangleMesh m = twoTriangles();
    const auto samples = sampleSurfaces({&m}, 5000, 9);
    ASSERT_EQ(samples.size(), 5000u);
    for (const SurfacePoint& s : samples) {
        ASSERT_NE(s.triangle, 1u);  // zero area: never picked
        EXPECT_EQ(s.mesh, 0u);
        double sum = 0.0;
        std::array<double, 3> p{0, 0, 0};
        for (size_t v = 0; v < 3; ++v) {
            EXPECT_GE(s.weights[v], 0.0);
            sum += s.weights[v];
            for (size_t a = 0; a < 3; ++a) p[a] += s.weights[v] * m.positions[m.triangles[s.triangle][v]][a];
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
        for (size_t a = 0; a < 3; ++a) EXPECT_NEAR(s.position[a], p[a], 1e-12);
    }
}

TEST(SurfaceSampling, DensityIsUniformByArea) {
    const TriangleMesh m = twoTriangles();
    const size_t n = 200000;
    const auto samples = sampleSurfaces({&m}, n, 4);
    size_t inSecond = 0, nearVertex0 = 0, firstCount = 0;
    for (const SurfacePoint& s : samples) {
        if (s.triangle == 2) ++inSecond;
        if (s.triangle == 0) {
            ++firstCount;
            nearVertex0 += s.weights[0] > 0.5;  // the corner sub-triangle: a quarter of the area
        }
    }
    // Binomial standard deviations: sqrt(n p (1-p)); allow 5 of them.
    const double p2 = 0.75, sd2 = std::sqrt(double(n) * p2 * (1 - p2));
    EXPECT_NEAR(double(inSecond), p2 * double(n), 5 * sd2);
    const double sdc = std::sqrt(double(firstCount) * 0.25 * 0.75);
    EXPECT_NEAR(double(nearVertex0), 0.25 * double(firstCount), 5 * sdc);
}

TEST(SurfaceSampling, IsDeterministicAndChunkable) {
    const TriangleMesh a = twoTriangles();
    TriangleMesh b = twoTriangles();
    for (auto& p : b.positions) p[2] += 1.0f;
    const auto whole = sampleSurfaces({&a, &b}, 1000, 77);
    EXPECT_EQ(whole.size(), 1000u);
    SurfaceSampler sampler({&a, &b}, 77);
    EXPECT_DOUBLE_EQ(sampler.area(), 4.0);
    std::vector<SurfacePoint> chunk;
    size_t at = 0, fromB = 0;
    for (const size_t size : {size_t(1), size_t(0), size_t(333), size_t(666)}) {
        sampler.next(size, chunk);
        ASSERT_EQ(chunk.size(), size);
        for (const SurfacePoint& s : chunk) {
            EXPECT_EQ(s.position, whole[at].position);
            EXPECT_EQ(s.mesh, whole[at].mesh);
            fromB += s.mesh == 1;
            ++at;
        }
    }
    EXPECT_GT(fromB, 300u);
    EXPECT_LT(fromB, 700u);
    const auto other = sampleSurface(a, 10, 78);
    const auto same = sampleSurface(a, 10, 77);
    EXPECT_NE(other, same);
    for (size_t i = 0; i < 10; ++i) EXPECT_EQ(same[i], sampleSurfaces({&a}, 10, 77)[i].position);
}

TEST(SurfaceSampling, NoTrianglesGivesNoPoints) {
    TriangleMesh empty;
    EXPECT_TRUE(sampleSurface(empty, 10, 1).empty());
    TriangleMesh flat;
    flat.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};  // collinear
    flat.triangles = {{0, 1, 2}};
    SurfaceSampler sampler({&flat}, 1);
    EXPECT_TRUE(sampler.empty());
    EXPECT_EQ(sampler.area(), 0.0);
}

}  // namespace
}  // namespace octex
