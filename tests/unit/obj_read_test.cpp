// loadScene on Wavefront OBJ (scene_read.h): the generated cage written by
// writeObjCage reads back as the same polygons, UVs and material, fanned or
// subdivided; the tags reach the cage; bad files fail in one line.
#include "octex/scene_read.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "octex/image_io.h"
#include "octex/obj_write.h"
#include "octex/sample_cage.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

struct WrittenCage {
    ScratchDir dir{"obj"};
    SampleCage sample;
    std::string obj;
};

void writeCage(WrittenCage& w, SubdivisionScheme scheme) {
    Result<SampleCage> sample = makeSampleCage(scheme, 64);
    ASSERT_TRUE(sample.isOk()) << sample.status().message();
    w.sample = *sample;
    w.obj = w.dir.path + "/cage.obj";
    ASSERT_TRUE(writeImage(w.sample.baseColor, w.dir.path + "/cage_baseColor.png").isOk());
    const Status written = writeObjCage(w.sample.cage, w.obj, "cage_baseColor.png");
    ASSERT_TRUE(written.isOk()) << written.message();
}

TEST(ObjRead, PolygonsComeBackFannedWithTheirUvsAndMap) {
    WrittenCage w;
    writeCage(w, SubdivisionScheme::CatmullClark);
    Result<GltfScene> scene = loadScene(w.obj, GltfLoadOptions{});
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    EXPECT_EQ(scene->format, "obj");
    ASSERT_EQ(scene->primitives.size(), 1u);
    const GltfPrimitive& p = scene->primitives[0];
    size_t fans = 0;
    for (uint32_t n : w.sample.cage.faceSizes) fans += n - 2;
    EXPECT_EQ(p.mesh.triangles.size(), fans);
    EXPECT_EQ(scene->subdividedPrimitives, 0u);
    // Every corner keeps its position and UV (v flipped twice: written up, read down).
    ASSERT_EQ(p.uvSets.size(), 1u);
    size_t k = 0;
    for (uint32_t n : w.sample.cage.faceSizes)
        for (uint32_t c = 0; c < n; ++c, ++k) {
            const auto& q = w.sample.cage.positions[w.sample.cage.faceVertices[k]];
            const auto& uv = w.sample.cage.uvSets[0].values[w.sample.cage.uvSets[0].corners[k]];
            bool found = false;
            for (size_t v = 0; v < p.mesh.positions.size() && !found; ++v)
                found = std::abs(p.mesh.positions[v][0] - q[0]) < 1e-6 &&
                        std::abs(p.mesh.positions[v][1] - q[1]) < 1e-6 &&
                        std::abs(p.mesh.positions[v][2] - q[2]) < 1e-6 && std::abs(p.uvSets[0][v][0] - uv[0]) < 1e-6 &&
                        std::abs(p.uvSets[0][v][1] - uv[1]) < 1e-6;
            EXPECT_TRUE(found) << "corner " << k;
        }
    ASSERT_EQ(scene->materials.size(), 1u);
    ASSERT_TRUE(scene->materials[0].baseColor);
    EXPECT_EQ(scene->materials[0].baseColor->imagePath, w.dir.path + "/cage_baseColor.png");
    EXPECT_EQ(p.material, 0);
    EXPECT_EQ(scene->files.size(), 3u);  // the OBJ, its MTL, its map
}

TEST(ObjRead, SubdividedCageHasItsHullAsRestPositions) {
    WrittenCage w;
    writeCage(w, SubdivisionScheme::CatmullClark);
    GltfLoadOptions options;
    options.subdivision.scheme = SubdivisionScheme::CatmullClark;
    options.subdivision.level = 2;
    Result<GltfScene> scene = loadScene(w.obj, options);
    ASSERT_TRUE(scene.isOk()) << scene.status().message();
    EXPECT_EQ(scene->subdividedPrimitives, 1u);
    const GltfPrimitive& p = scene->primitives[0];
    // Directly refined, the same cage gives the same triangles: the tags reached it.
    Result<RefinedSurface> direct = refineCage(w.sample.cage, {SubdivisionScheme::CatmullClark, 2, false});
    ASSERT_TRUE(direct.isOk());
    ASSERT_EQ(p.mesh.triangles.size(), direct->triangles.size());
    ASSERT_EQ(p.posedPositions.size(), direct->surfacePositions.size());
    for (size_t v = 0; v < p.posedPositions.size(); ++v)
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(p.posedPositions[v][a], direct->surfacePositions[v][a], 1e-5);
            EXPECT_NEAR(p.mesh.positions[v][a], direct->hullPositions[v][a], 1e-5);
        }
    PolygonCage untagged = w.sample.cage;
    untagged.creases.clear();
    untagged.corners.clear();
    Result<RefinedSurface> smooth = refineCage(untagged, {SubdivisionScheme::CatmullClark, 2, false});
    ASSERT_TRUE(smooth.isOk());
    double moved = 0.0;
    for (size_t v = 0; v < smooth->surfacePositions.size(); ++v)
        for (int a = 0; a < 3; ++a)
            moved = std::max(moved, double(std::abs(smooth->surfacePositions[v][a] - p.posedPositions[v][a])));
    EXPECT_GT(moved, 1e-2) << "the creases change the surface";
}

std::string loadError(const std::string& dir, const std::string& text) {
    const std::string path = dir + "/bad.obj";
    std::ofstream(path) << text;
    Result<GltfScene> scene = loadScene(path, GltfLoadOptions{});
    EXPECT_FALSE(scene.isOk());
    if (scene.isOk()) return "";
    const std::string m = scene.status().message();
    EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
}

TEST(ObjRead, BadFilesFailInOneLineNamingTheThing) {
    ScratchDir dir("objbad");
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nf 1 2\n").find("line 3: a face of 2 corners"), std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").find("past the 3 v"), std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n").find("vt 2 is past"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 2 4 3\n")
                  .find("has no vt, unlike the faces before it"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
                  .find("line 1: v 'nan' is not a finite number"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "mtllib ../outside.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").find("outside"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").find("missing.mtl"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\n").find("no triangles"), std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n")
                  .find("line 4: face corner '99999999999999999999'"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2/3/4 2 3\n").find("face corner '1/2/3/4'"),
              std::string::npos);
    EXPECT_NE(loadError(dir.path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n").find("a vertex before the first v"),
              std::string::npos);
    // Bytes of every value, lines of every length: refused, never a crash.
    std::string noise;
    uint32_t state = 12345;
    for (int i = 0; i < 200000; ++i) {
        state = state * 1664525u + 1013904223u;
        const char c = char(state >> 24);
        noise += (state >> 8) % 7 == 0 ? std::string(i % 3 == 0 ? "\nf " : "\nv ") : std::string(1, c);
    }
    EXPECT_FALSE(loadError(dir.path, noise).empty());
}

}  // namespace
}  // namespace octex
