// Validity for minification in the .octr render file (formats/octr/SPEC.md §7.3):
// a 2.0 file's flags bit 7 is minifiableNodes() of the tree for the writer's
// tolerance; unpacking restores every mip value whatever the bit says; a 1.0
// file (tests/data/octr-1.0, written by the 1.0 writer) reads with validity
// derived from its normal flags.
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <random>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"

namespace octex {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const ChannelLayout kRgb8{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false};

// SPEC.md §3, §6, §7 offsets this test edits.
constexpr size_t kOffVersionMajor = 8, kOffTileCount = 88, kOffIndexOffset = 96, kOffTilesOffset = 104, kEntry = 32,
                 kTileHeader = 16;

uint64_t get(const std::vector<uint8_t>& b, size_t at, int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= uint64_t(b[at + size_t(i)]) << (8 * i);
    return v;
}
void put(std::vector<uint8_t>& b, size_t at, uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// Calls f(flags byte) on every node record of every tile of a raw file, then
// rewrites the tiles' and the directory's checksums, so only the flags lie.
void editFlags(std::vector<uint8_t>& b, const std::function<void(uint8_t&)>& f) {
    const uint64_t tiles = get(b, kOffTileCount, 4), index = get(b, kOffIndexOffset, 8);
    for (uint64_t t = 0; t < tiles; ++t) {
        const size_t entry = size_t(index + kEntry * t);
        const size_t offset = size_t(get(b, entry, 8)), stored = size_t(get(b, entry + 8, 4));
        ASSERT_EQ(b[entry + 16], 0) << "raw tiles only";
        const size_t levels = b[offset + 1], nodes = size_t(get(b, offset + 4, 4));
        const size_t records = offset + kTileHeader + 4 * levels;
        for (size_t n = 0; n < nodes; ++n) f(b[records + 3 * n + 2]);
        put(b, entry + 24, XXH3_64bits(b.data() + offset, stored), 8);
    }
    put(b, b.size() - 8, XXH3_64bits(b.data(), size_t(get(b, kOffTilesOffset, 8))), 8);
}

// A tree with random masks and normal flags (most nodes hold opposite
// directions), whose nodes' leaves are, at random, all one colour, that
// colour or one code value more per channel, or anything: so tolerance 0,
// 1/255 and infinity each mark different nodes valid.
Octree opposingTree(uint32_t seed, const ChannelLayout& layout, int maxDepth) {
    std::mt19937 rng(seed);
    OctreeAssembler a(layout, RootCube{{-1.0, -1.0, -1.0}, 2.0}, maxDepth);
    const size_t bpv = layout.bytesPerValue();
    std::vector<uint8_t> values(8 * bpv);
    while (!a.complete()) {
        const int depth = a.nextDepth();
        const uint8_t child = uint8_t(rng() | 1u);
        uint8_t leaf = depth + 1 >= maxDepth ? child : uint8_t(child & rng() & 0x0f);
        if (depth == 0) leaf = 0;
        const int mode = int(rng() % 3);
        for (size_t i = 0; i < values.size(); ++i)
            values[i] = mode == 0 ? uint8_t(100) : mode == 1 ? uint8_t(100 + rng() % 2) : uint8_t(rng());
        const Status s = a.addNode(child, leaf, uint8_t(rng() & kNormalAll), nullptr, nullptr, values.data());
        EXPECT_TRUE(s) << s.message();
    }
    Octree tree = std::move(a).finish().value();
    computeMipValues(tree);
    return tree;
}

std::vector<uint8_t> pack(const Octree& tree, int tileDepth, const Minifiability* validity) {
    MemoryOutputStream out;
    OctrWriteOptions o;
    o.tileDepth = tileDepth;
    o.validity = validity;
    const Status s = writeOctr(out, tree, "{}", o);
    EXPECT_TRUE(s) << s.message();
    return out.release();
}

std::unique_ptr<OctrFile> open(std::vector<uint8_t> bytes) {
    auto f = OctrFile::fromBytes(std::move(bytes), "t.octr");
    EXPECT_TRUE(f) << f.status().message();
    return f ? std::move(*f) : nullptr;
}

// Walks the tree and the file's blocks together: f(node of the tree, its record as the file's reader decoded it).
void walk(const Octree& tree, Octree::NodeIndex n, NodeSession& session, const NodeBlock& b, uint32_t i, int depth,
          const std::function<void(Octree::NodeIndex, const NodeHeader&)>& f) {
    f(n, b.nodes[i]);
    for (int c = 0; c < 8; ++c) {
        if (!(tree.interiorMask(n) >> c & 1u)) continue;
        if (depth == b.linkDepth) {
            auto linked = session.linked(b.child(i, c));
            ASSERT_TRUE(linked) << linked.status().message();
            walk(tree, tree.childNode(n, c), session, **linked, 0, depth + 1, f);
        } else {
            walk(tree, tree.childNode(n, c), session, b, b.child(i, c), depth + 1, f);
        }
    }
}
void walk(const Octree& tree, const OctrFile& file,
          const std::function<void(Octree::NodeIndex, const NodeHeader&)>& f) {
    const std::unique_ptr<NodeSession> session = file.newSession();
    walk(tree, Octree::kRoot, *session, session->top(), 0, 0, f);
}

uint64_t invalidInTiles(const OctrFile& f) {
    uint64_t invalid = 0;
    for (uint32_t t = 0; t < f.header().tileCount; ++t) {
        auto info = f.tileInfo(t);
        EXPECT_TRUE(info) << info.status().message();
        if (!info) return UINT64_MAX;
        for (const uint32_t n : info->invalidPerLevel) invalid += n;
    }
    return invalid;
}

TEST(OctrValidity, Bit7IsMinifiableNodesForTheWritersTolerance) {
    uint64_t invalidAt0 = 0, invalidAtDefault = 0, exempted = 0;
    for (uint32_t seed = 1; seed <= 4; ++seed) {
        const Octree tree = opposingTree(seed, kRgb8, 5);
        for (const double tolerance : {0.0, kDefaultBleedTolerance, 0.5, kInf}) {
            const Minifiability rule = minifiableNodes(tree, tolerance);
            for (const int tileDepth : {1, 2, 4}) {
                const auto f = open(pack(tree, tileDepth, &rule));
                ASSERT_TRUE(f);
                EXPECT_EQ(f->header().versionMajor, 2);
                size_t nodes = 0;
                walk(tree, *f, [&](Octree::NodeIndex n, const NodeHeader& h) {
                    ++nodes;
                    EXPECT_EQ(h.hasMip(), bool(rule.valid[n])) << "tolerance " << tolerance << ", node " << n;
                    EXPECT_EQ(h.flags & kNormalAll, tree.normalFlags(n));
                });
                EXPECT_EQ(nodes, tree.nodeCount());
                EXPECT_EQ(invalidInTiles(*f), rule.invalid);
            }
            if (tolerance == 0.0) invalidAt0 += rule.invalid;
            if (tolerance == kDefaultBleedTolerance) {
                invalidAtDefault += rule.invalid;
                for (size_t n = 0; n < tree.nodeCount(); ++n)
                    exempted += hasOpposingNormals(tree.normalFlags(Octree::NodeIndex(n))) && rule.valid[n];
            }
            if (tolerance == kInf) {
                EXPECT_EQ(rule.invalid, 0u);
            }
        }
        // Without validity, the writer applies the default tolerance.
        const auto byDefault = pack(tree, 2, nullptr);
        const Minifiability rule = minifiableNodes(tree, kDefaultBleedTolerance);
        EXPECT_EQ(byDefault, pack(tree, 2, &rule));
    }
    // The trees exercise the rule: some nodes are invalid, and the tolerance exempts others.
    EXPECT_GT(invalidAt0, invalidAtDefault);
    EXPECT_GT(invalidAtDefault, 0u);
    EXPECT_GT(exempted, 0u);
}

// Filtered look-ups read validity through bit 7 only: from the file they equal the in-memory tree's.
TEST(OctrValidity, FilteredLookUpsEqualTheInMemoryTreesForTheSameTolerance) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> any(-1.0, 1.0);
    for (uint32_t seed = 1; seed <= 2; ++seed) {
        const Octree tree = opposingTree(seed, kRgb8, 5);
        for (const double tolerance : {0.0, kDefaultBleedTolerance, kInf}) {
            const Minifiability rule = minifiableNodes(tree, tolerance);
            const auto f = open(pack(tree, 2, &rule));
            ASSERT_TRUE(f);
            const OctreeAccess memory(tree, tolerance);
            Sampler fromFile(*f), fromMemory(memory);
            for (int i = 0; i < 400; ++i) {
                const std::array<double, 3> p{any(rng), any(rng), any(rng)};
                const double width = std::ldexp(2.0, -int(rng() % 6)) * (0.6 + 0.1 * double(rng() % 5));
                float a[3], b[3];
                ASSERT_TRUE(fromFile.sample(p, width, Filter::Smooth, a));
                ASSERT_TRUE(fromMemory.sample(p, width, Filter::Smooth, b));
                for (int c = 0; c < 3; ++c)
                    EXPECT_TRUE(a[c] == b[c] || (std::isnan(a[c]) && std::isnan(b[c])))
                        << "tolerance " << tolerance << ", width " << width << ": " << a[c] << " vs " << b[c];
            }
        }
    }
}

TEST(OctrValidity, UnpackRestoresEveryMipValueWhateverBit7Says) {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        const Octree tree = opposingTree(seed, kRgb8, 5);
        const Minifiability rule = minifiableNodes(tree, 0.0);
        ASSERT_GT(rule.invalid, 0u);
        const auto f = open(pack(tree, 2, &rule));
        ASSERT_TRUE(f);
        auto back = f->toOctree();
        ASSERT_TRUE(back) << back.status().message();
        EXPECT_EQ(back->stats().mipValues, tree.nodeCount());
        EXPECT_TRUE(*back == tree);
        MemoryOutputStream a, b;
        ASSERT_TRUE(writeOct(a, tree, "{}"));
        ASSERT_TRUE(writeOct(b, *back, f->metadata()));
        EXPECT_EQ(a.bytes(), b.bytes());
    }
}

TEST(OctrValidity, InfiniteToleranceMarksEveryNodeValidNaNValuesIncluded) {
    const ChannelLayout f32{1, SampleType::F32, ColorSpace::Data, Role::Other, false};
    OctreeAssembler a(f32, RootCube{}, 2);
    const float leaves[8] = {0.0f, std::nanf(""), 1.0f, 0.5f, 0.0f, 0.0f, 0.0f, 0.0f};
    ASSERT_TRUE(a.addNode(0x0f, 0x0f, uint8_t(kNormalPosX | kNormalNegX), nullptr, nullptr,
                          reinterpret_cast<const uint8_t*>(leaves)));
    Octree tree = std::move(a).finish().value();
    computeMipValues(tree);
    EXPECT_EQ(minifiableNodes(tree, kDefaultBleedTolerance).invalid, 1u);
    const Minifiability off = minifiableNodes(tree, kInf);
    EXPECT_EQ(off.invalid, 0u);
    const auto f = open(pack(tree, 1, &off));
    ASSERT_TRUE(f);
    EXPECT_EQ(invalidInTiles(*f), 0u);
}

TEST(OctrValidity, WriterRefusesValidityOfAnotherTree) {
    const Octree tree = opposingTree(1, kRgb8, 4);
    Minifiability rule = minifiableNodes(tree, kDefaultBleedTolerance);
    rule.valid.pop_back();
    MemoryOutputStream out;
    OctrWriteOptions o;
    o.validity = &rule;
    EXPECT_EQ(writeOctr(out, tree, "{}", o).code(), Errc::InvalidArgument);
}

// A 1.x file sets bit 7 everywhere; the reader clears it where the normal flags oppose.
TEST(OctrValidity, A1xFileDerivesValidityFromTheNormalFlagsAndMustSetBit7) {
    const Octree tree = opposingTree(2, kRgb8, 5);
    const Minifiability rule = minifiableNodes(tree, kInf);  // 2.0: every node valid
    auto bytes = pack(tree, 2, &rule);
    put(bytes, kOffVersionMajor, 1, 2);
    editFlags(bytes, [](uint8_t&) {});
    const auto f = open(bytes);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->header().versionMajor, 1);
    uint64_t opposing = 0;
    walk(tree, *f, [&](Octree::NodeIndex n, const NodeHeader& h) {
        EXPECT_EQ(h.hasMip(), !hasOpposingNormals(tree.normalFlags(n))) << "node " << n;
        opposing += hasOpposingNormals(tree.normalFlags(n));
    });
    EXPECT_GT(opposing, 0u);
    EXPECT_EQ(invalidInTiles(*f), opposing);
    EXPECT_TRUE(*f->toOctree() == tree);

    // T12 still holds for 1.x: a node without bit 7 is refused, where 2.0 accepts it.
    auto clear = bytes;
    editFlags(clear, [](uint8_t& flags) { flags &= uint8_t(~NodeHeader::kMipBit); });
    auto refused = OctrFile::fromBytes(clear, "t.octr");
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.status().code(), Errc::InvalidData);
    EXPECT_NE(refused.status().message().find("has no mip value"), std::string::npos) << refused.status().message();
    put(clear, kOffVersionMajor, 2, 2);
    editFlags(clear, [](uint8_t&) {});
    const auto accepted = open(clear);
    ASSERT_TRUE(accepted);
    EXPECT_EQ(invalidInTiles(*accepted), tree.nodeCount());
}

std::vector<uint8_t> readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in) << path;
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Points near the sphere shell of tests/data/octr-1.0 and a few anywhere in its cube.
std::vector<std::array<double, 3>> shellPoints(size_t count) {
    std::mt19937 rng(9);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> radius(0.95, 1.05), any(-1.1, 1.1);
    std::vector<std::array<double, 3>> points;
    for (size_t i = 0; i < count; ++i) {
        std::array<double, 3> p{normal(rng), normal(rng), normal(rng)};
        const double r = radius(rng) / std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& x : p) x *= r;
        points.push_back(i % 8 == 7 ? std::array<double, 3>{any(rng), any(rng), any(rng)} : p);
    }
    return points;
}

// A .octr of tests/data and the .oct it was packed from (NAME.oct, NAME.octr in `folder`).
struct CommittedPair {
    std::vector<uint8_t> octBytes;
    std::optional<OctFile> oct;
    std::unique_ptr<OctrFile> octr;
};

CommittedPair openCommitted(const std::string& folder, const std::string& name) {
    const std::string dir = std::string(OCTEX_SOURCE_DIR) + "/tests/data/" + folder + "/";
    CommittedPair pair;
    pair.octBytes = readFile(dir + name + ".oct");
    MemoryInputStream octIn(pair.octBytes);
    auto oct = readOct(octIn);
    EXPECT_TRUE(oct) << oct.status().message();
    if (oct) pair.oct.emplace(std::move(oct).value());
    auto opened = OctrFile::open(dir + name + ".octr");
    EXPECT_TRUE(opened) << opened.status().message();
    if (opened) pair.octr = std::move(opened).value();
    return pair;
}

// Unpacking gives the original tree, and the .oct's bytes.
void expectUnpacksToTheOct(const CommittedPair& pair) {
    auto back = pair.octr->toOctree();
    ASSERT_TRUE(back) << back.status().message();
    EXPECT_TRUE(*back == pair.oct->tree);
    MemoryOutputStream again;
    ASSERT_TRUE(writeOct(again, *back, pair.octr->metadata()));
    EXPECT_EQ(again.bytes(), pair.octBytes);
}

TEST(OctrValidity, TheCommitted10FileReadsAsTheOctItWasPackedFrom) {
    const CommittedPair pair = openCommitted("octr-1.0", "sphere-d5");
    ASSERT_TRUE(pair.oct && pair.octr);
    const Octree& tree = pair.oct->tree;
    const OctrFile& f = *pair.octr;
    EXPECT_EQ(f.header().versionMajor, 1);
    EXPECT_EQ(f.header().versionMinor, 0);
    ASSERT_TRUE(f.verifyAllTiles());

    // Validity derived from the normal flags alone (SPEC.md §7.3).
    uint64_t invalid = 0;
    walk(tree, f, [&](Octree::NodeIndex n, const NodeHeader& h) {
        EXPECT_EQ(h.hasMip(), !hasOpposingNormals(tree.normalFlags(n))) << "node " << n;
        invalid += !h.hasMip();
    });
    EXPECT_GT(invalid, 0u);  // the root holds every direction
    EXPECT_EQ(invalidInTiles(f), invalid);

    // Point look-ups equal the .oct's.
    const OctreeAccess memory(tree);
    Sampler fromFile(f), fromMemory(memory);
    for (const Filter filter : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
        for (const auto& p : shellPoints(2000)) {
            float a[3], b[3];
            ASSERT_TRUE(fromFile.sample(p, filter, a));
            ASSERT_TRUE(fromMemory.sample(p, filter, b));
            for (int c = 0; c < 3; ++c) EXPECT_TRUE(a[c] == b[c] || (std::isnan(a[c]) && std::isnan(b[c])));
        }
    }

    expectUnpacksToTheOct(pair);
}

// A 2.0 file (tests/data/octr-2.0, written by the 2.0 writer: mixed depths,
// held values, zstd tiles) reads under 2.1: no colour depth said, so look-ups
// take the general descent from the root, and equal the .oct's in memory,
// which take the ancestor boxes above its colour depth.
TEST(OctrValidity, TheCommitted20FileReadsAsTheOctItWasPackedFrom) {
    const CommittedPair pair = openCommitted("octr-2.0", "mixed-held");
    ASSERT_TRUE(pair.oct && pair.octr);
    const Octree& tree = pair.oct->tree;
    const OctrFile& f = *pair.octr;
    EXPECT_EQ(f.header().versionMajor, 2);
    EXPECT_EQ(f.header().versionMinor, 0);
    EXPECT_EQ(f.header().headerSize, 128u);
    EXPECT_EQ(f.info().colourDepth, 0);
    ASSERT_TRUE(f.verifyAllTiles());
    const OctreeAccess memory(tree);
    EXPECT_EQ(memory.info().colourDepth, 5);
    EXPECT_GT(tree.stats().heldValues, 0u);

    // Points within a few finest cells of random leaves.
    struct Centres {
        const RootCube& root;
        std::vector<std::array<double, 3>> at;
        void node(Octree::NodeIndex, const CellCoord&) {}
        void leaf(Octree::NodeIndex, int, const CellCoord& c, const uint8_t*) { at.push_back(root.cellCenter(c)); }
    };
    Centres leaves{tree.root(), {}};
    tree.visitDepthFirst(leaves);
    std::mt19937 rng(23);
    const double reach = 3.0 * tree.root().cellEdge(tree.maxDepth());
    std::uniform_real_distribution<double> jitter(-reach, reach);
    Sampler fromFile(f), fromMemory(memory);
    for (const Filter filter : {Filter::Nearest, Filter::Smooth, Filter::Quartic}) {
        size_t coloured = 0;
        for (int n = 0; n < 20000; ++n) {
            std::array<double, 3> p = leaves.at[rng() % leaves.at.size()];
            for (double& x : p) x += jitter(rng);
            float a[3], b[3];
            ASSERT_TRUE(fromFile.sample(p, filter, a));
            ASSERT_TRUE(fromMemory.sample(p, filter, b));
            ASSERT_EQ(std::memcmp(a, b, sizeof a), 0) << toString(filter);
            coloured += !std::isnan(a[0]);
        }
        EXPECT_GT(coloured, 100u) << toString(filter);
    }

    // Unpacking gives the original tree and the .oct's bytes; packed again it is a 2.1 file.
    expectUnpacksToTheOct(pair);
    MemoryOutputStream repacked;
    ASSERT_TRUE(writeOctr(repacked, tree, f.metadata()));
    auto newer = OctrFile::fromBytes(repacked.release(), "repacked.octr");
    ASSERT_TRUE(newer) << newer.status().message();
    EXPECT_EQ((*newer)->header().versionMinor, kOctrVersionMinor);
    EXPECT_EQ((*newer)->info().colourDepth, 5);
}

}  // namespace
}  // namespace octex
