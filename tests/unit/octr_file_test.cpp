// The .octr render file: lossless round trips at every tile depth, determinism,
// rejection of every truncation and flipped byte, crafted tiles, look-ups equal
// to the in-memory tree's, and the tile cache's behaviour.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <xxhash.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <thread>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/procedural.h"
#include "octex/texture_file.h"
#include "scratch_dir.h"

namespace octex {
namespace {

// Header and index offsets of SPEC.md §3 and §6.
constexpr size_t kOffVersionMajor = 8, kOffHeaderSize = 12, kOffNodeCount = 56, kOffLeafCount = 64, kOffHeldCount = 72,
                 kOffMipCount = 80, kOffTileCount = 88, kOffMetadataBytes = 92, kOffIndexOffset = 96,
                 kOffTilesOffset = 104, kOffTilesBytes = 112, kHeaderSize = 136, kEntry = 32;

uint64_t get64(const std::vector<uint8_t>& b, size_t at) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(b[at + size_t(i)]) << (8 * i);
    return v;
}
uint32_t get32(const std::vector<uint8_t>& b, size_t at) { return uint32_t(get64(b, at) & 0xffffffffu); }
void put(std::vector<uint8_t>& b, size_t at, uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// Rewrites the directory checksum in the trailer, so that only the edited field
// lies: over the first `directory` bytes (by default, as the header says).
void fixDirectory(std::vector<uint8_t>& b, size_t directory = 0) {
    if (directory == 0) directory = get64(b, kOffTilesOffset);
    put(b, b.size() - 8, XXH3_64bits(b.data(), directory), 8);
}
// Rewrites tile t's checksum in the index (then the directory's).
void fixTile(std::vector<uint8_t>& b, uint32_t t) {
    const size_t entry = get64(b, kOffIndexOffset) + kEntry * t;
    const uint64_t offset = get64(b, entry), stored = get32(b, entry + 8);
    put(b, entry + 24, XXH3_64bits(b.data() + offset, stored), 8);
    fixDirectory(b);
}

// A random tree with leaves at mixed depths and held values on some nodes.
Octree randomTree(uint32_t seed, const ChannelLayout& layout, int maxDepth, bool mips = true) {
    std::mt19937 rng(seed);
    OctreeAssembler a(layout, RootCube{{-1.5, 2.0, 0.25}, 3.0}, maxDepth);
    std::vector<uint8_t> values(10 * 16);
    while (!a.complete()) {
        const int depth = a.nextDepth();
        const uint8_t child = uint8_t(rng() | 1u);
        uint8_t leaf = depth + 1 >= maxDepth ? child : uint8_t(child & rng());
        if (depth == 0) leaf &= 0x0f;
        if (depth >= 3) leaf |= uint8_t(child & (child - 1));
        for (auto& v : values) v = uint8_t(rng());
        const bool held = rng() % 3 == 0, mip = rng() % 2 == 0;
        const Status s = a.addNode(child, leaf, uint8_t(rng() & kNormalAll), held ? values.data() : nullptr,
                                   mip ? values.data() + 16 : nullptr, values.data() + 32);
        EXPECT_TRUE(s) << s.message();
    }
    Octree tree = std::move(a).finish().value();
    if (mips) computeMipValues(tree);
    return tree;
}

const char* kMeta = R"({"history":[{"tool":"test","version":"0","settings":{}}]})";

std::vector<uint8_t> pack(const Octree& tree, int tileDepth, bool compress = false) {
    MemoryOutputStream out;
    OctrWriteOptions o;
    o.tileDepth = tileDepth;
    o.compress = compress;
    const Status s = writeOctr(out, tree, kMeta, o);
    EXPECT_TRUE(s) << s.message();
    return out.release();
}

Result<std::unique_ptr<OctrFile>> open(std::vector<uint8_t> bytes, const OctrReadOptions& o = {}) {
    return OctrFile::fromBytes(std::move(bytes), "t.octr", o);
}

// Opens and verifies every tile: the first error, or ok.
Status openAndVerify(std::vector<uint8_t> bytes) {
    auto f = open(std::move(bytes));
    if (!f) return f.status();
    return (*f)->verifyAllTiles();
}

struct LayoutCase {
    ChannelLayout layout;
    int maxDepth;
};

class OctrRoundTrip : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(OctrRoundTrip, UnpackGivesTheTreeWithItsMipValuesAtEveryTileDepth) {
    const LayoutCase& c = GetParam();
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        const Octree tree = randomTree(seed, c.layout, c.maxDepth);
        MemoryOutputStream oct;
        ASSERT_TRUE(writeOct(oct, tree, kMeta));
        MemoryInputStream octIn(oct.bytes());
        const std::string octMetadata = readOct(octIn)->metadata;  // the same canonical text
        for (const int td : std::set<int>{0, 1, 2, c.maxDepth - 1, c.maxDepth}) {
            for (const bool compress : {false, true}) {
                auto f = open(pack(tree, td, compress));
                ASSERT_TRUE(f) << f.status().message();
                EXPECT_EQ((*f)->header().tileDepth, td == 0 ? chooseOctrTileDepth(tree) : td);
                EXPECT_EQ((*f)->header().nodeCount, tree.nodeCount());
                EXPECT_TRUE((*f)->verifyAllTiles());
                auto back = (*f)->toOctree();
                ASSERT_TRUE(back) << back.status().message();
                EXPECT_TRUE(*back == tree) << "tile depth " << td;
                EXPECT_EQ((*f)->metadata(), octMetadata);
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Layouts, OctrRoundTrip,
                         ::testing::Values(LayoutCase{{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false}, 6},
                                           LayoutCase{{4, SampleType::U16, ColorSpace::Srgb, Role::BaseColor, true}, 5},
                                           LayoutCase{{1, SampleType::F16, ColorSpace::Data, Role::Occlusion, false},
                                                      4},
                                           LayoutCase{{2, SampleType::F32, ColorSpace::Linear, Role::Emissive, true},
                                                      2},
                                           LayoutCase{{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false},
                                                      20}));

TEST(OctrFile, AnEmptyTextureRoundTrips) {
    Octree tree(ChannelLayout{}, RootCube{}, 3);
    computeMipValues(tree);
    for (const int td : {1, 3}) {
        auto f = open(pack(tree, td));
        ASSERT_TRUE(f) << f.status().message();
        EXPECT_EQ((*f)->header().tileCount, 1u);
        EXPECT_TRUE(*(*f)->toOctree() == tree);
    }
}

TEST(OctrFile, WriterIsDeterministicWhateverTheThreadCount) {
    const Octree tree = makeSphereShellTexture(6).value();
    Octree withMips = tree;
    computeMipValues(withMips);
    const auto many = pack(withMips, 2, true);
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        EXPECT_EQ(pack(withMips, 2, true), many);
    }
    EXPECT_EQ(pack(withMips, 2, true), many);
    EXPECT_NE(pack(withMips, 3, true), many);
}

TEST(OctrFile, WriterRefusesMissingMipValuesAndBadTileDepths) {
    const Octree noMips = randomTree(4, ChannelLayout{}, 5, false);
    MemoryOutputStream out;
    const Status s = writeOctr(out, noMips, "{}");
    EXPECT_EQ(s.code(), Errc::InvalidArgument);
    EXPECT_NE(s.message().find("mip"), std::string::npos);
    const Octree tree = randomTree(4, ChannelLayout{}, 5);
    for (const int td : {-1, 6, 21}) {
        OctrWriteOptions o;
        o.tileDepth = td;
        EXPECT_EQ(writeOctr(out, tree, "{}", o).code(), Errc::InvalidArgument) << td;
    }
    EXPECT_EQ(writeOctr(out, tree, "[1]").code(), Errc::InvalidArgument);
}

TEST(OctrFile, AutomaticTileDepthFollowsTheRule) {
    for (const int depth : {4, 6, 8}) {
        Octree tree = makeSphereShellTexture(depth).value();
        const OctreeStats s = tree.stats();
        const int t = chooseOctrTileDepth(tree);
        ASSERT_GE(t, 1);
        ASSERT_LE(t, depth);
        const auto mean = [&](int d) { return double(s.leaves) / double(1 + s.nodesPerDepth[size_t(d)]); };
        EXPECT_LE(mean(t), double(kOctrAutoTileLeaves)) << depth;
        for (int shallower = 1; shallower < t; ++shallower) EXPECT_GT(mean(shallower), double(kOctrAutoTileLeaves));
    }
}

TEST(OctrFile, SizeIsUnderFivePointThreeBytesPerRgb8Leaf) {
    Octree tree = makeSphereShellTexture(8).value();
    computeMipValues(tree);
    const auto bytes = pack(tree, 0);
    EXPECT_LT(double(bytes.size()) / double(tree.leafCount()), 5.3);
}

TEST(OctrFile, ReadsANewerMinorVersionWithALargerHeaderAndRefusesANewerMajor) {
    const Octree tree = randomTree(2, ChannelLayout{}, 4);
    const auto bytes = pack(tree, 2);
    auto newer = bytes;
    newer[kOffVersionMajor] = kOctrVersionMajor + 1;
    put(newer, 10, 0, 2);
    fixDirectory(newer);
    auto r = open(newer);
    EXPECT_EQ(r.status().code(), Errc::Unsupported);
    EXPECT_NE(r.status().message().find(std::to_string(kOctrVersionMajor + 1) + ".0"), std::string::npos);

    // A later minor version whose header grew by 16 bytes past this version's:
    // every later offset moves by 16.
    std::vector<uint8_t> grown(bytes.begin(), bytes.begin() + kHeaderSize);
    grown.insert(grown.end(), 16, 0xab);
    grown.insert(grown.end(), bytes.begin() + kHeaderSize, bytes.end());
    put(grown, 10, kOctrVersionMinor + 1, 2);
    put(grown, kOffHeaderSize, kHeaderSize + 16, 4);
    put(grown, kOffIndexOffset, get64(grown, kOffIndexOffset) + 16, 8);
    put(grown, kOffTilesOffset, get64(grown, kOffTilesOffset) + 16, 8);
    const uint32_t tiles = get32(grown, kOffTileCount);
    for (uint32_t t = 0; t < tiles; ++t) {
        const size_t entry = get64(grown, kOffIndexOffset) + kEntry * t;
        put(grown, entry, get64(grown, entry) + 16, 8);
    }
    fixDirectory(grown);
    auto g = open(grown);
    ASSERT_TRUE(g) << g.status().message();
    EXPECT_EQ((*g)->header().versionMinor, kOctrVersionMinor + 1);
    EXPECT_TRUE(*(*g)->toOctree() == tree);
}

TEST(OctrFile, RefusesTheEditingFileAndBadMagic) {
    MemoryOutputStream oct;
    ASSERT_TRUE(writeOct(oct, randomTree(1, ChannelLayout{}, 3), "{}"));
    auto r = open(oct.release());
    EXPECT_EQ(r.status().code(), Errc::InvalidData);
    EXPECT_NE(r.status().message().find(".oct editing file"), std::string::npos);
    EXPECT_EQ(open({}).status().code(), Errc::InvalidData);
    EXPECT_EQ(open({0x89, 'O', 'C', 'X'}).status().code(), Errc::InvalidData);
}

// Small files with several tiles: raw and compressed, with held values.
std::vector<std::vector<uint8_t>> smallFiles() {
    const Octree tree = randomTree(7, ChannelLayout{}, 4);
    Octree shell = makeSphereShellTexture(3).value();
    computeMipValues(shell);
    return {pack(tree, 2), pack(tree, 1, true), pack(shell, 2)};
}

TEST(OctrFile, EveryTruncationIsRefusedAtOpen) {
    for (const auto& bytes : smallFiles()) {
        ASSERT_TRUE(openAndVerify(bytes));
        for (size_t n = 0; n < bytes.size(); ++n) {
            auto r = open(std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(n)));
            ASSERT_FALSE(r) << "truncated to " << n;
            EXPECT_EQ(r.status().code(), Errc::InvalidData) << n << ": " << r.status().message();
        }
        auto longer = bytes;
        longer.push_back(0);
        EXPECT_EQ(open(longer).status().code(), Errc::InvalidData);
    }
}

TEST(OctrFile, EveryFlippedByteIsRefusedAtOpenOrByVerifyAllTiles) {
    for (const auto& bytes : smallFiles()) {
        for (size_t i = 0; i < bytes.size(); ++i) {
            for (const uint8_t flip : {uint8_t(0x01), uint8_t(0xff)}) {
                auto bad = bytes;
                bad[i] ^= flip;
                const Status s = openAndVerify(bad);
                ASSERT_FALSE(s) << "byte " << i << " ^ " << int(flip);
                EXPECT_TRUE(s.code() == Errc::InvalidData || s.code() == Errc::Unsupported ||
                            s.code() == Errc::LimitExceeded)
                    << s.message();
                EXPECT_EQ(s.message().rfind("t.octr: ", 0), 0u) << s.message();
            }
        }
    }
}

// Sample points around the unit sphere, and a few anywhere in and around the cube.
std::vector<std::array<double, 3>> shellPoints(size_t count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> radius(0.97, 1.03), any(-1.2, 1.2);
    std::vector<std::array<double, 3>> points;
    for (size_t i = 0; i < count; ++i) {
        if (i % 16 == 15) {
            points.push_back({any(rng), any(rng), any(rng)});
            continue;
        }
        std::array<double, 3> p{normal(rng), normal(rng), normal(rng)};
        const double r = radius(rng) / std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& x : p) x *= r;
        points.push_back(p);
    }
    return points;
}

// Every look-up of `points`, bit patterns of the floats (NaN compares equal to NaN).
Result<std::vector<uint32_t>> lookups(const TextureAccess& texture, const std::vector<std::array<double, 3>>& points,
                                      Filter filter) {
    Sampler sampler(texture);
    const int channels = texture.info().layout.channels;
    std::vector<uint32_t> bits;
    float out[4];
    for (const auto& p : points) {
        OCTEX_RETURN_IF_ERROR(sampler.sample(p, filter, out));
        for (int c = 0; c < channels; ++c) {
            uint32_t b;
            std::memcpy(&b, &out[c], 4);
            bits.push_back(std::isnan(out[c]) ? 0x7fc00000u : b);
        }
    }
    return bits;
}

TEST(OctrFile, CraftedTilesWithValidChecksumsNeverCrashALookUp) {
    const Octree tree = randomTree(11, ChannelLayout{}, 4);
    for (const bool compress : {false, true}) {
        const auto bytes = pack(tree, 2, compress);
        const uint32_t tiles = get32(bytes, kOffTileCount);
        const auto points = shellPoints(64, 5);
        const auto scaled = [&] {
            std::vector<std::array<double, 3>> p;
            for (const auto& q : points) p.push_back({q[0] * 1.5, q[1] * 1.5 + 3.5, q[2] * 1.5 + 1.75});
            return p;
        }();
        size_t accepted = 0, refused = 0;
        for (uint32_t t = 0; t < tiles; t += 3) {
            const size_t entry = get64(bytes, kOffIndexOffset) + kEntry * t;
            const size_t offset = get64(bytes, entry), stored = get32(bytes, entry + 8);
            for (size_t i = offset; i < offset + stored; ++i) {
                for (const uint8_t flip : {uint8_t(0x01), uint8_t(0x10), uint8_t(0xff)}) {
                    auto bad = bytes;
                    bad[i] ^= flip;
                    fixTile(bad, t);
                    auto f = open(bad);
                    if (!f) {
                        ++refused;
                        EXPECT_EQ(f.status().message().find("t.octr: tile 0: "), 0u) << f.status().message();
                        continue;
                    }
                    // Whatever the tile holds now, look-ups either answer or name the tile.
                    for (const Filter filter : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
                        auto r = lookups(**f, scaled, filter);
                        if (!r) {
                            EXPECT_NE(r.status().message().find("tile " + std::to_string(t)), std::string::npos);
                        }
                    }
                    if ((*f)->verifyAllTiles()) {
                        ++accepted;  // a value or flag byte: still a valid tree
                        EXPECT_TRUE((*f)->toOctree());
                    } else {
                        ++refused;
                    }
                }
            }
        }
        EXPECT_GT(accepted, 0u);
        EXPECT_GT(refused, 0u);
    }
}

TEST(OctrFile, TheLeafDepthAndHeldValuePromisesAreStoredAndHeld) {
    Octree shell = makeSphereShellTexture(5).value();
    computeMipValues(shell);
    const auto uniform = pack(shell, 2);
    auto u = open(uniform);
    ASSERT_TRUE(u);
    EXPECT_EQ((*u)->header().leafDepth, 5);
    EXPECT_EQ((*u)->info().leafDepth, 5);
    EXPECT_FALSE((*u)->info().hasHeldValues);
    const Octree mixed = randomTree(3, ChannelLayout{}, 5);
    ASSERT_GT(mixed.stats().heldValues, 0u);
    auto m = open(pack(mixed, 2));
    ASSERT_TRUE(m);
    EXPECT_EQ((*m)->header().leafDepth, 0);
    EXPECT_EQ((*m)->info().leafDepth, -1);
    EXPECT_TRUE((*m)->info().hasHeldValues);

    // A header that breaks either promise is refused when the tile that contradicts it loads.
    auto lying = uniform;
    lying[23] = 4;
    fixDirectory(lying);
    const Status s = openAndVerify(lying);
    EXPECT_EQ(s.code(), Errc::InvalidData);
    EXPECT_NE(s.message().find("every leaf is at depth 4"), std::string::npos) << s.message();
    auto noHeld = pack(mixed, 2);
    put(noHeld, kOffHeldCount, 0, 8);
    fixDirectory(noHeld);
    const Status h = openAndVerify(noHeld);
    EXPECT_EQ(h.code(), Errc::InvalidData);
    EXPECT_NE(h.message().find("held value"), std::string::npos) << h.message();
}

TEST(OctrFile, TheColourDepthPromiseIsStoredAndHeld) {
    // Leaves at depth 5 only, then held values on nodes at depth 3 (randomTree
    // puts leaves at depth 3 and deeper): the header says the shallowest.
    Octree shell = makeSphereShellTexture(5).value();
    computeMipValues(shell);
    const auto bytes = pack(shell, 2);
    EXPECT_EQ(bytes[128], 5);  // SPEC §3: colour_depth
    for (size_t b = 129; b < 136; ++b) EXPECT_EQ(bytes[b], 0) << "reserved byte " << b;
    auto f = open(bytes);
    ASSERT_TRUE(f);
    EXPECT_EQ((*f)->header().colourDepth, 5);
    EXPECT_EQ((*f)->info().colourDepth, 5);
    const Octree mixed = randomTree(3, ChannelLayout{}, 5);
    auto m = open(pack(mixed, 2));
    ASSERT_TRUE(m);
    EXPECT_EQ((*m)->info().colourDepth, colourDepthOf(mixed));
    EXPECT_EQ(OctreeAccess(mixed).info().colourDepth, colourDepthOf(mixed));

    // A header saying colour begins deeper than it does is refused when the
    // tile that contradicts it loads; one past the maximum depth at open.
    auto lying = bytes;
    lying[128] = 6;
    fixDirectory(lying);
    EXPECT_EQ(open(lying).status().code(), Errc::InvalidData);
    EXPECT_NE(open(lying).status().message().find("colour depth 6 is over the maximum depth"), std::string::npos);
    const Octree shallow = randomTree(5, ChannelLayout{}, 6);
    const int truth = colourDepthOf(shallow);
    ASSERT_GE(truth, 1);
    auto deeper = pack(shallow, 2);
    deeper[128] = uint8_t(truth + 1);
    fixDirectory(deeper);
    const Status s = openAndVerify(deeper);
    EXPECT_EQ(s.code(), Errc::InvalidData);
    EXPECT_NE(s.message().find("none lies above depth " + std::to_string(truth + 1)), std::string::npos) << s.message();
    auto reserved = bytes;
    reserved[131] = 1;
    fixDirectory(reserved);
    EXPECT_EQ(open(reserved).status().code(), Errc::InvalidData);
    // Version 2.0 has no extension: its colour depth is unknown (0), whatever follows byte 127.
    auto older = bytes;
    put(older, 10, 0, 2);
    fixDirectory(older);
    auto o = open(older);
    ASSERT_TRUE(o) << o.status().message();
    EXPECT_EQ((*o)->info().colourDepth, 0);
}

TEST(OctrFile, AbsurdCountsFailCleanlyWithoutHugeAllocations) {
    const auto bytes = pack(randomTree(5, ChannelLayout{}, 4), 2);
    // Header fields set to all ones (the checksum fixed, so only the field lies).
    for (const auto& [at, size] : std::vector<std::pair<size_t, int>>{{kOffNodeCount, 8},
                                                                      {kOffLeafCount, 8},
                                                                      {kOffHeldCount, 8},
                                                                      {kOffMipCount, 8},
                                                                      {kOffTileCount, 4},
                                                                      {kOffMetadataBytes, 4},
                                                                      {kOffIndexOffset, 8},
                                                                      {kOffTilesOffset, 8},
                                                                      {kOffTilesBytes, 8}}) {
        auto bad = bytes;
        put(bad, at, ~uint64_t(0), size);
        fixDirectory(bad, get64(bytes, kOffTilesOffset));
        const Status s = openAndVerify(bad);
        EXPECT_FALSE(s) << "field at " << at;
        EXPECT_NE(s.code(), Errc::Internal);
    }
    // An index entry claiming a huge decoded size, and a tile header claiming huge counts.
    auto huge = bytes;
    const size_t entry = get64(huge, kOffIndexOffset) + kEntry;
    huge[entry + 16] = 1;  // zstd
    put(huge, entry + 12, 0xffffffffu, 4);
    fixDirectory(huge);
    EXPECT_EQ(open(huge).status().code(), Errc::LimitExceeded);
    auto counts = bytes;
    const size_t tile1 = get64(counts, entry);
    put(counts, tile1 + 4, 0xffffffffu, 4);
    fixTile(counts, 1);
    const Status s = openAndVerify(counts);
    EXPECT_EQ(s.code(), Errc::InvalidData);
    EXPECT_NE(s.message().find("tile 1"), std::string::npos) << s.message();
}

TEST(OctrFile, ACorruptTileFoundDuringLookUpsIsAnErrorNamingTheTile) {
    Octree tree = makeSphereShellTexture(5).value();
    computeMipValues(tree);
    auto bytes = pack(tree, 2);
    const uint32_t tiles = get32(bytes, kOffTileCount);
    ASSERT_GT(tiles, 10u);
    const uint32_t victim = tiles / 2;
    const size_t entry = get64(bytes, kOffIndexOffset) + kEntry * victim;
    bytes[get64(bytes, entry) + get32(bytes, entry + 8) - 1] ^= 0x40;  // a leaf value
    auto f = open(bytes);
    ASSERT_TRUE(f) << f.status().message();  // the directory and tile 0 are fine
    Sampler sampler(**f);
    float out[3];
    Status failed;
    for (const auto& p : shellPoints(4000, 9)) {
        failed = sampler.sample(p, Filter::Smooth, out);
        if (!failed) break;
    }
    ASSERT_FALSE(failed);
    EXPECT_NE(failed.message().find("t.octr: tile " + std::to_string(victim) + ": checksum mismatch"),
              std::string::npos)
        << failed.message();
    EXPECT_FALSE((*f)->verifyAllTiles());
}

TEST(OctrFile, LookUpsEqualTheInMemoryTreeAtEveryTileDepth) {
    Octree tree = makeSphereShellTexture(6).value();
    computeMipValues(tree);
    const OctreeAccess memory(tree);
    const auto points = shellPoints(3000, 1);
    for (const Filter filter : {Filter::Smooth, Filter::Quartic, Filter::Nearest}) {
        const auto want = lookups(memory, points, filter);
        ASSERT_TRUE(want);
        for (const int td : {0, 1, 2, 3, 5, 6}) {
            for (const bool compress : {false, true}) {
                auto f = open(pack(tree, td, compress));
                ASSERT_TRUE(f);
                const auto got = lookups(**f, points, filter);
                ASSERT_TRUE(got) << got.status().message();
                EXPECT_EQ(*got, *want) << toString(filter) << " tile depth " << td;
            }
        }
    }
}

TEST(OctrFile, HeldValuesShallowerThanEveryLeafAreFoundInEveryTile) {
    // A tile tells the look-up the shallowest depth holding colour
    // (NodeBlock::colourDepth), which skips looking for held values above it:
    // held values far above the leaves, in tile 0 and in deeper tiles, must
    // still be found, as from the tree in memory.
    Octree tree = makeSphereShellTexture(6).value();
    std::vector<uint8_t> value(tree.bytesPerValue(), 200);
    struct Pick {
        const Octree& t;
        std::vector<Octree::NodeIndex>& out;
        void node(Octree::NodeIndex n, const CellCoord& c) {
            if ((c.depth == 2 && c.i == 0) || (c.depth == 4 && c.i % 4 == 1)) out.push_back(n);
        }
        void leaf(Octree::NodeIndex, int, const CellCoord&, const uint8_t*) {}
    };
    std::vector<Octree::NodeIndex> nodes;
    tree.visitDepthFirst(Pick{tree, nodes});
    ASSERT_FALSE(nodes.empty());
    for (const Octree::NodeIndex n : nodes) tree.setHeldValue(n, value.data());
    computeMipValues(tree);
    const OctreeAccess memory(tree);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<std::array<double, 3>> points = shellPoints(2000, 2);
    for (int k = 0; k < 2000; ++k) points.push_back({u(rng), u(rng), u(rng)});  // the empty space around the shell
    for (const Filter filter : {Filter::Smooth, Filter::Quartic}) {
        const auto want = lookups(memory, points, filter);
        ASSERT_TRUE(want);
        for (const int td : {1, 3, 5}) {
            auto f = open(pack(tree, td));
            ASSERT_TRUE(f);
            const auto got = lookups(**f, points, filter);
            ASSERT_TRUE(got) << got.status().message();
            EXPECT_EQ(*got, *want) << toString(filter) << " tile depth " << td;
        }
    }
}

TEST(OctrFile, ACacheSmallerThanTheTextureStillAnswersCorrectly) {
    Octree tree = makeSphereShellTexture(7).value();
    computeMipValues(tree);
    const OctreeAccess memory(tree);
    const auto bytes = pack(tree, 3);
    OctrReadOptions small;
    small.cacheBytes = 64 << 10;  // a few tiles of ~350
    auto f = open(bytes, small);
    ASSERT_TRUE(f);
    const auto points = shellPoints(5000, 2);
    const auto want = lookups(memory, points, Filter::Smooth);
    const auto got = lookups(**f, points, Filter::Smooth);
    ASSERT_TRUE(got) << got.status().message();
    EXPECT_EQ(*got, *want);
    const OctrCacheStats s = (*f)->cacheStats();
    EXPECT_GT(s.evictions, 0u);
    EXPECT_LE(s.residentBytes, small.cacheBytes);
    EXPECT_GT(s.tilesLoaded, s.residentTiles);

    // Many threads sharing one small cache give the same answers as one thread.
    std::vector<double> xyz;
    for (const auto& p : points) xyz.insert(xyz.end(), p.begin(), p.end());
    std::vector<float> batch(points.size() * 3), single(points.size() * 3);
    BatchOptions o;
    o.pointsPerTask = 64;
    ASSERT_TRUE(sampleBatch(**f, xyz.data(), points.size(), Filter::Smooth, batch.data(), o));
    ASSERT_TRUE(sampleBatch(memory, xyz.data(), points.size(), Filter::Smooth, single.data(), o));
    EXPECT_EQ(std::memcmp(batch.data(), single.data(), batch.size() * 4), 0);
}

// Threads pinning, releasing and evicting tiles of one cache far smaller than
// the texture all get the in-memory tree's values: a pinned tile is never
// freed under a look-up (octr_tile_cache.h; the same run under ThreadSanitizer
// reports nothing, and reports use-after-free when eviction ignores the pins).
TEST(OctrFile, ThreadsSharingATinyCacheAlwaysReadLiveTiles) {
    Octree tree = makeSphereShellTexture(7).value();
    computeMipValues(tree);
    const OctreeAccess memory(tree);
    OctrReadOptions tiny;
    tiny.cacheBytes = 48 << 10;
    auto f = open(pack(tree, 3), tiny);
    ASSERT_TRUE(f);
    std::atomic<int> mismatches{0}, failures{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            std::mt19937 rng{uint32_t(t)};
            std::normal_distribution<double> n;
            Sampler fromFile(**f), fromMemory(memory);
            for (int i = 0; i < 6000; ++i) {
                std::array<double, 3> p{n(rng), n(rng), n(rng)};
                const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
                for (double& x : p) x /= r;
                float a[3], b[3];
                if (!fromFile.sample(p, Filter::Smooth, a) || !fromMemory.sample(p, Filter::Smooth, b)) {
                    ++failures;
                    continue;
                }
                mismatches += std::memcmp(a, b, sizeof a) != 0;
                if (i % 1000 == 999) fromFile.reset();  // lets go of its pins: evictions follow
            }
        });
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(failures.load(), 0);
    EXPECT_EQ(mismatches.load(), 0);
    const OctrCacheStats s = (*f)->cacheStats();
    EXPECT_GT(s.evictions, 100u);
    EXPECT_LE(s.residentBytes, tiny.cacheBytes + (64u << 10));  // over the budget by pinned tiles at most
    EXPECT_GT(s.hits, 0u);
    EXPECT_GT(s.lockAcquisitions, 0u);
}

TEST(OctrFile, ALookUpLoadsOnlyTheTilesItTouches) {
    Octree tree = makeSphereShellTexture(7).value();
    computeMipValues(tree);
    const auto bytes = pack(tree, 3);
    size_t inTiles = 0;
    for (const auto& p : shellPoints(60, 3)) {
        auto file = open(bytes);
        ASSERT_TRUE(file);
        // Nearest descends through the one depth-3 cell holding the point: its tile, if it roots one.
        const auto at = tree.locate(p, 3);
        const bool tiled = at && at->kind == Octree::Location::Kind::Node && at->cell.depth == 3;
        inTiles += tiled ? 1 : 0;
        Sampler nearest(**file);
        float out[3];
        ASSERT_TRUE(nearest.sample(p, Filter::Nearest, out));
        EXPECT_EQ((*file)->cacheStats().tilesLoaded, tiled ? 1u : 0u);
        // Smooth reads the nodes holding the 3×3×3 leaves around the point (every
        // leaf is at one depth): at most 8 tiles, and only the point's own tile
        // when those 27 cells lie inside it.
        auto fresh = open(bytes);
        ASSERT_TRUE(fresh);
        Sampler smooth(**fresh);
        ASSERT_TRUE(smooth.sample(p, Filter::Smooth, out));
        const CellCoord centre = *tree.root().cellAt(p, 7);
        bool oneTile = true;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const CellCoord n{7, centre.i + uint32_t(dx), centre.j + uint32_t(dy), centre.k + uint32_t(dz)};
                    oneTile = oneTile && n.ancestor(3) == centre.ancestor(3);
                }
        EXPECT_LE((*fresh)->cacheStats().tilesLoaded, 8u);
        if (oneTile) {
            EXPECT_EQ((*fresh)->cacheStats().tilesLoaded, tiled ? 1u : 0u);
        }
        // Quartic reads the 5×5×5 cells around it at the tile depth at most.
        Sampler quartic(**file);
        ASSERT_TRUE(quartic.sample(p, Filter::Quartic, out));
        EXPECT_LE((*file)->cacheStats().tilesLoaded, 125u);
        EXPECT_LT((*file)->cacheStats().tilesLoaded, (*file)->header().tileCount - 1);
    }
    EXPECT_GT(inTiles, 30u);
}

TEST(OctrFile, TileInfoAndCountsAgreeWithTheTree) {
    Octree tree = makeSphereShellTexture(6).value();
    computeMipValues(tree);
    auto f = open(pack(tree, 2));
    ASSERT_TRUE(f);
    const OctreeStats s = tree.stats();
    std::vector<uint64_t> nodes(7), leaves(8);
    for (uint32_t t = 0; t < (*f)->header().tileCount; ++t) {
        auto info = (*f)->tileInfo(t);
        ASSERT_TRUE(info);
        EXPECT_EQ(info->rootDepth, t == 0 ? 0 : 2);
        for (size_t l = 0; l < info->nodesPerLevel.size(); ++l) {
            nodes[size_t(info->rootDepth) + l] += info->nodesPerLevel[l];
            leaves[size_t(info->rootDepth) + l + 1] += info->leavesPerLevel[l];
        }
    }
    for (int d = 0; d <= 6; ++d) {
        EXPECT_EQ(nodes[size_t(d)], s.nodesPerDepth[size_t(d)]) << d;
        EXPECT_EQ(leaves[size_t(d)], s.leavesPerDepth[size_t(d)]) << d;
    }
    EXPECT_EQ((*f)->header().tileCount, 1 + s.nodesPerDepth[2]);
    EXPECT_FALSE((*f)->tileInfo((*f)->header().tileCount));
}

TEST(TextureFile, OpensEitherFormatByItsMagic) {
    test_support::ScratchDir dir;
    Octree tree = makeSphereShellTexture(4).value();
    computeMipValues(tree);
    {
        MemoryOutputStream oct;
        ASSERT_TRUE(writeOct(oct, tree, kMeta));
        std::FILE* f = std::fopen(dir.file("a.oct").c_str(), "wb");
        std::fwrite(oct.bytes().data(), 1, oct.bytes().size(), f);
        std::fclose(f);
        const auto octr = pack(tree, 2);
        f = std::fopen(dir.file("a.octr").c_str(), "wb");
        std::fwrite(octr.data(), 1, octr.size(), f);
        std::fclose(f);
    }
    auto a = openTextureFile(dir.file("a.oct"));
    ASSERT_TRUE(a) << a.status().message();
    EXPECT_EQ((*a)->format(), TextureFormat::Oct);
    auto b = openTextureFile(dir.file("a.octr"));
    ASSERT_TRUE(b) << b.status().message();
    EXPECT_EQ((*b)->format(), TextureFormat::Octr);
    const auto points = shellPoints(500, 4);
    EXPECT_EQ(*lookups(**a, points, Filter::Smooth), *lookups(**b, points, Filter::Smooth));
    auto missing = openTextureFile(dir.file("none.octr"));
    EXPECT_EQ(missing.status().code(), Errc::Io);
    EXPECT_NE(missing.status().message().find("none.octr"), std::string::npos);
    auto notATexture = openTextureFile(dir.path);
    EXPECT_EQ(notATexture.status().code(), Errc::Io);
}

}  // namespace
}  // namespace octex
