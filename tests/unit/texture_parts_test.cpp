// Parts in texture space (texture_parts.h): names that match a part by what it
// is, the layout and the move into texture space, the metadata member, and
// the bake: a sheet half a cell above a face of another material shares its
// cells (the conflict report says so) unless the parts are moved apart.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "octex/gltf_bake.h"
#include "octex/image_io.h"
#include "octex/lookup.h"
#include "octex/parts.h"
#include "octex/texture_parts.h"

namespace octex {
namespace {

// A unit square at height z facing +Z, UVs over the whole map.
GltfPrimitive square(double z, int material, int mesh, int node) {
    GltfPrimitive p;
    p.mesh.positions = {{0, 0, float(z)}, {1, 0, float(z)}, {1, 1, float(z)}, {0, 1, float(z)}};
    p.mesh.normals.assign(4, {0, 0, 1});
    p.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    p.uvSets = {{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
    p.material = material;
    p.meshIndex = mesh;
    p.node = node;
    p.meshName = "mesh" + std::to_string(mesh);
    p.nodeName = "node" + std::to_string(node);
    return p;
}

// A material named `name` whose baseColor map is one solid colour.
GltfMaterial solid(const std::string& name, int image, std::array<uint8_t, 3> rgb) {
    Image img(4, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) img.texel(x, y)[c] = rgb[size_t(c)];
    GltfMaterial m;
    m.name = name;
    GltfTextureRef ref;
    ref.texture = ref.image = image;
    ref.encodedBytes = encodeImage(img, name + ".png").value();
    ref.mimeType = "image/png";
    m.baseColor = ref;
    return m;
}

// A face (red, at 0.3 of a cell of depth 6; a second square of it at z = 1)
// and a visor (blue) 0.4 of a cell above it. The root cube around the unit
// cube puts a cell boundary at z = 0 (RootCube::around: a margin of one cell),
// so the face and the visor lie in the same layer of cells.
GltfScene faceAndVisor() {
    GltfScene scene;
    scene.path = "visor.gltf";
    scene.materials = {solid("Face", 0, {255, 0, 0}), solid("Visor", 1, {0, 0, 255})};
    const double cell = RootCube::around({0, 0, 0}, {1, 1, 1}, 6).cellEdge(6);
    scene.primitives = {square(0.3 * cell, 0, 0, 0), square(0.7 * cell, 1, 1, 1), square(1.0, 0, 2, 2)};
    for (const auto& p : scene.primitives)
        for (const auto& v : p.mesh.positions) scene.bounds.extend({v[0], v[1], v[2]});
    scene.posedBounds = scene.bounds;
    return scene;
}

TEST(TextureParts, NamesMatchWhatAPartIsWithIndicesForUnnamedOrAmbiguousOnes) {
    GltfScene scene = faceAndVisor();
    scene.primitives[2].material = -1;
    EXPECT_EQ(partNames(scene, PartGrouping::Material),
              (std::vector<std::string>{"Face", "Visor", "default material"}));
    EXPECT_EQ(partNames(scene, PartGrouping::Mesh), (std::vector<std::string>{"mesh0", "mesh1", "mesh2"}));
    scene.materials[1].name = "Face";  // two materials of one name: by index
    scene.primitives[2].nodeName.clear();
    EXPECT_EQ(partNames(scene, PartGrouping::Material),
              (std::vector<std::string>{"material 0", "material 1", "default material"}));
    EXPECT_EQ(partNames(scene, PartGrouping::Node), (std::vector<std::string>{"node0", "node1", "node 2"}));
    EXPECT_EQ(partNames(scene, PartGrouping::None), (std::vector<std::string>(3)));
}

TEST(TextureParts, AppliedPartsAreTheGapApartAndThePosedSceneStaysPut) {
    GltfScene scene = faceAndVisor();
    const double gap = 0.1;
    const TextureParts parts = planParts(scene, PartGrouping::Material, gap, kPartGapCells);
    ASSERT_EQ(parts.parts.size(), 2u);
    const auto rest = scene.primitives[1].mesh.positions;
    ASSERT_TRUE(applyParts(scene, parts));
    Aabb a, b;
    for (int p : {0, 2})
        for (const auto& v : scene.primitives[size_t(p)].mesh.positions) a.extend({v[0], v[1], v[2]});
    for (const auto& v : scene.primitives[1].mesh.positions) b.extend({v[0], v[1], v[2]});
    EXPECT_TRUE(boxesApart(a, b, gap * 0.999));
    EXPECT_EQ(scene.primitives[1].posedPositions, rest);
    Aabb all = a;
    all.extend(b.min);
    all.extend(b.max);
    EXPECT_EQ(scene.bounds.min, all.min);
    EXPECT_EQ(scene.bounds.max, all.max);
}

TEST(TextureParts, AModelWhosePartIsMissingIsRefusedNamingIt) {
    GltfScene scene = faceAndVisor();
    const TextureParts parts = planParts(scene, PartGrouping::Mesh, 0.1, kPartGapCells);
    scene.primitives[1].meshName = "renamed";
    const Status s = applyParts(scene, parts);
    EXPECT_EQ(s.code(), Errc::InvalidData);
    EXPECT_NE(s.message().find("'renamed' is not one of the texture's parts"), std::string::npos) << s.message();
}

TEST(TextureParts, TheMetadataMemberRoundTripsExactlyAndRefusesWhatItCannotRead) {
    TextureParts parts;
    parts.by = PartGrouping::Node;
    parts.gapCells = 4;
    parts.parts = {{"a", {0.1, -1e-17, 3.0000000000000004}}, {"b \"quoted\"", {0, 0, 0}}};
    const Result<TextureParts> back = partsFromMetadata("{\"parts\":" + partsToJson(parts) + "}");
    ASSERT_TRUE(back) << back.status().message();
    EXPECT_EQ(back->by, parts.by);
    EXPECT_EQ(back->gapCells, 4);
    ASSERT_EQ(back->parts.size(), 2u);
    for (size_t p = 0; p < 2; ++p) {
        EXPECT_EQ(back->parts[p].name, parts.parts[p].name);
        EXPECT_EQ(back->parts[p].translation, parts.parts[p].translation);
    }
    EXPECT_EQ(partsFromMetadata("{}")->by, PartGrouping::None);
    for (const char* bad : {R"({"parts":{"version":2,"by":"node","list":[]}})", R"({"parts":{"by":"node","list":[]}})",
                            R"({"parts":{"version":1,"by":"none","list":[]}})",
                            R"({"parts":{"version":1,"by":"mesh","list":[{"name":"a"}]}})",
                            R"({"parts":{"version":1,"by":"mesh","list":[{"name":"a","translation":[1,2]}]}})",
                            R"({"parts":{"version":1,"by":"mesh","list":[{"name":"a","translation":[0,0,0]},)"
                            R"({"name":"a","translation":[0,0,0]}]}})",
                            R"({"parts":[1]})"})
        EXPECT_EQ(partsFromMetadata(bad).status().code(), Errc::InvalidData) << bad;
}

// Bakes the scene's baseColor at depth 6 with the parts given.
struct Baked {
    Octree tree;
    RasterReport raster;
    std::unique_ptr<UvBakeJob> job;
};
Baked bake(GltfScene& scene, PartGrouping by) {
    UvBakePlan plan;
    plan.parts = by;
    Result<std::unique_ptr<UvBakeJob>> job = prepareUvBake(scene, GltfMapRole::BaseColor, 6, plan);
    EXPECT_TRUE(job) << job.status().message();
    RasterReport raster;
    Result<Octree> tree = bakeUvMaps((*job)->input(), &raster);
    EXPECT_TRUE(tree) << tree.status().message();
    return {std::move(tree).value(), raster, std::move(job).value()};
}

TEST(TextureParts, ASheetHalfACellAboveAnotherPartConflictsUnlessThePartsAreMovedApart) {
    GltfScene together = faceAndVisor(), apart = faceAndVisor();
    const Baked none = bake(together, PartGrouping::None), material = bake(apart, PartGrouping::Material);
    // One surface per material: with --parts none the visor shares every cell
    // with the face, which is half of the face's surface.
    ASSERT_EQ(none.raster.conflictArea.size(), 2u);
    EXPECT_NEAR(none.raster.conflictArea[1] / none.raster.surfaceArea[1], 1.0, 1e-9);
    EXPECT_NEAR(none.raster.conflictArea[0] / none.raster.surfaceArea[0], 0.5, 1e-9);
    ASSERT_EQ(material.raster.conflictArea.size(), 2u);
    for (int s = 0; s < 2; ++s) EXPECT_EQ(material.raster.conflictArea[s], 0.0);
    EXPECT_EQ(material.job->surfaceParts, (std::vector<std::string>{"Face", "Visor"}));
    // Moved apart, each part keeps its own colour: red on the face, blue on the visor.
    const OctreeAccess access(material.tree);
    Sampler sampler(access);
    for (int p = 0; p < 2; ++p) {
        const auto& v = apart.primitives[size_t(p)].mesh.positions;
        const std::array<double, 3> centre{(v[0][0] + v[2][0]) / 2.0, (v[0][1] + v[2][1]) / 2.0, v[0][2]};
        float rgb[3];
        ASSERT_TRUE(sampler.sample(centre, Filter::Smooth, rgb));
        EXPECT_NEAR(rgb[0], p == 0 ? 1.0f : 0.0f, 1e-4f);
        EXPECT_NEAR(rgb[2], p == 0 ? 0.0f : 1.0f, 1e-4f);
    }
}

TEST(TextureParts, AModelWithOnePartBakesTheSameTreeAsWithoutParts) {
    GltfScene one = faceAndVisor(), none = faceAndVisor();
    one.materials.pop_back();
    none.materials.pop_back();
    one.primitives[1].material = none.primitives[1].material = 0;
    one.primitives[2].material = none.primitives[2].material = 0;
    const Baked a = bake(one, PartGrouping::Material), b = bake(none, PartGrouping::None);
    EXPECT_TRUE(a.tree == b.tree);
    ASSERT_EQ(a.job->parts.parts.size(), 1u);
    EXPECT_EQ(a.job->parts.parts[0].translation, (std::array<double, 3>{0, 0, 0}));
}

}  // namespace
}  // namespace octex
