// The .oct editing file: round trips, determinism, and rejection of every kind of bad stream.
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cstring>
#include <random>

#include "octex/oct_file.h"

namespace octex {
namespace {

// A random tree with leaves at mixed depths and held and mip values on some nodes.
Octree randomTree(uint32_t seed, const ChannelLayout& layout, int maxDepth) {
    std::mt19937 rng(seed);
    OctreeAssembler a(layout, RootCube{{-1.5, 2.0, 0.25}, 3.0}, maxDepth);
    std::vector<uint8_t> values(10 * 16);
    while (!a.complete()) {
        const int depth = a.nextDepth();
        uint8_t child = uint8_t(rng() | 1u);
        uint8_t leaf = depth + 1 >= maxDepth ? child : uint8_t(child & rng());
        if (depth == 0) leaf &= 0x0f;                          // keep some nodes below the root
        if (depth >= 3) leaf |= uint8_t(child & (child - 1));  // below depth 3, one path goes on
        for (auto& v : values) v = uint8_t(rng());
        const bool held = rng() % 3 == 0, mip = rng() % 2 == 0;
        const Status s = a.addNode(child, leaf, uint8_t(rng() & kNormalAll), held ? values.data() : nullptr,
                                   mip ? values.data() + 16 : nullptr, values.data() + 32);
        EXPECT_TRUE(s) << s.message();
    }
    return std::move(a).finish().value();
}

std::vector<uint8_t> write(const Octree& t, const std::string& metadata, OctBodyEncoding enc) {
    MemoryOutputStream out;
    OctWriteOptions o;
    o.encoding = enc;
    const Status s = writeOct(out, t, metadata, o);
    EXPECT_TRUE(s) << s.message();
    return out.release();
}

Result<OctFile> read(const std::vector<uint8_t>& bytes, const OctReadOptions& o = {}) {
    MemoryInputStream in(bytes);
    return readOct(in, o);
}

// Rewrites the trailer checksum so that only the edited field lies.
void fixChecksum(std::vector<uint8_t>& b) {
    const uint64_t h = XXH3_64bits(b.data(), b.size() - 8);
    for (int i = 0; i < 8; ++i) b[b.size() - 8 + i] = uint8_t(h >> (8 * i));
}

const char* kMeta = R"({"history":[{"tool":"test","version":"0","settings":{"depth":4}}]})";

struct LayoutCase {
    ChannelLayout layout;
    int maxDepth;
};

void PrintTo(const LayoutCase& c, std::ostream* os) {
    *os << int(c.layout.channels) << "x" << toString(c.layout.type) << " " << toString(c.layout.space)
        << (c.layout.hasAlpha ? " alpha" : "") << " depth " << c.maxDepth;
}

class OctRoundTrip : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(OctRoundTrip, ReadGivesTheIdenticalTreeAndWritingAgainTheIdenticalBytes) {
    const LayoutCase& c = GetParam();
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        const Octree tree = randomTree(seed, c.layout, c.maxDepth);
        for (OctBodyEncoding enc : {OctBodyEncoding::Raw, OctBodyEncoding::Zstd}) {
            const std::vector<uint8_t> bytes = write(tree, kMeta, enc);
            auto file = read(bytes);
            ASSERT_TRUE(file) << file.status().message();
            EXPECT_TRUE(file->tree == tree);
            EXPECT_EQ(file->fileBytes, bytes.size());
            EXPECT_EQ(file->header.encoding, enc);
            EXPECT_EQ(write(file->tree, file->metadata, enc), bytes);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Layouts, OctRoundTrip,
                         ::testing::Values(LayoutCase{{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false}, 6},
                                           LayoutCase{{4, SampleType::U16, ColorSpace::Srgb, Role::BaseColor, true}, 5},
                                           LayoutCase{{1, SampleType::F16, ColorSpace::Data, Role::Occlusion, false},
                                                      4},
                                           LayoutCase{{2, SampleType::F32, ColorSpace::Linear, Role::Emissive, true},
                                                      3},
                                           LayoutCase{{3, SampleType::U8, ColorSpace::Srgb, Role::BaseColor, false},
                                                      20}));

TEST(OctFile, MetadataIsCanonicalAndCarriesTheLayout) {
    const Octree tree = randomTree(3, ChannelLayout{}, 4);
    const auto a = write(tree, R"({"b": 1, "a": {"y": 2, "x": 3}})", OctBodyEncoding::Raw);
    const auto b = write(tree, "{\"a\":{\"x\":3,\"y\":2},\n \"b\":1}", OctBodyEncoding::Raw);
    EXPECT_EQ(a, b);
    auto file = read(a);
    ASSERT_TRUE(file);
    EXPECT_NE(file->metadata.find("\"layout\":{\"alpha\":false,\"channels\":3"), std::string::npos);
    MemoryOutputStream out;
    EXPECT_EQ(writeOct(out, tree, "[1,2]").code(), Errc::InvalidArgument);
    EXPECT_EQ(writeOct(out, tree, "{").code(), Errc::InvalidArgument);
}

TEST(OctFile, CompressionShrinksASmoothTexture) {
    std::vector<LeafSample> samples;
    for (uint32_t i = 0; i < 64; ++i)
        for (uint32_t j = 0; j < 64; ++j) {
            LeafSample s;
            s.cell = {6, i, j, 32};
            s.value = {uint8_t(i * 4), uint8_t(j * 4), 128};
            samples.push_back(s);
        }
    auto tree = buildOctree(ChannelLayout{}, RootCube{}, 6, samples);
    ASSERT_TRUE(tree);
    EXPECT_LT(write(*tree, "{}", OctBodyEncoding::Zstd).size(), write(*tree, "{}", OctBodyEncoding::Raw).size() / 2);
}

TEST(OctFile, RejectsBadMagicAndTheRenderFile) {
    auto bytes = write(randomTree(1, ChannelLayout{}, 3), "{}", OctBodyEncoding::Raw);
    auto bad = bytes;
    bad[1] = 'X';
    auto r = read(bad);
    EXPECT_EQ(r.status().code(), Errc::InvalidData);
    EXPECT_NE(r.status().message().find("magic"), std::string::npos);
    const uint8_t render[8] = {0x89, 'O', 'C', 'T', 'R', '\r', '\n', 0x1A};
    std::memcpy(bad.data(), render, 8);
    EXPECT_NE(read(bad).status().message().find(".octr"), std::string::npos);
    EXPECT_EQ(read({}).status().code(), Errc::InvalidData);
}

TEST(OctFile, RefusesANewerMajorVersionAndReadsANewerMinorWithALargerHeader) {
    const Octree tree = randomTree(2, ChannelLayout{}, 4);
    auto bytes = write(tree, "{}", OctBodyEncoding::Raw);
    auto newer = bytes;
    newer[8] = 2;  // major 2
    fixChecksum(newer);
    auto r = read(newer);
    EXPECT_EQ(r.status().code(), Errc::Unsupported);
    EXPECT_NE(r.status().message().find("2.0"), std::string::npos);

    // A 1.1 file whose header grew by 16 bytes of fields this reader does not know.
    auto grown = bytes;
    grown[10] = 1;
    grown[12] = 96 + 16;
    grown.insert(grown.begin() + 96, 16, uint8_t(0xab));
    fixChecksum(grown);
    auto g = read(grown);
    ASSERT_TRUE(g) << g.status().message();
    EXPECT_TRUE(g->tree == tree);
    EXPECT_EQ(g->header.versionMinor, 1);
}

TEST(OctFile, EveryTruncationIsAnError) {
    for (OctBodyEncoding enc : {OctBodyEncoding::Raw, OctBodyEncoding::Zstd}) {
        const auto bytes = write(randomTree(4, ChannelLayout{}, 4), kMeta, enc);
        for (size_t n = 0; n < bytes.size(); ++n) {
            std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + long(n));
            auto r = read(cut);
            ASSERT_FALSE(r) << "accepted a truncation to " << n << " of " << bytes.size() << " bytes";
            EXPECT_EQ(r.status().code(), Errc::InvalidData) << n << ": " << r.status().message();
        }
    }
}

TEST(OctFile, EveryFlippedBitIsAnError) {
    for (OctBodyEncoding enc : {OctBodyEncoding::Raw, OctBodyEncoding::Zstd}) {
        const auto bytes = write(randomTree(5, ChannelLayout{}, 4), kMeta, enc);
        for (size_t n = 0; n < bytes.size(); ++n) {
            for (int bit = 0; bit < 8; ++bit) {
                auto flipped = bytes;
                flipped[n] ^= uint8_t(1u << bit);
                auto r = read(flipped);
                ASSERT_FALSE(r) << "accepted a flip of bit " << bit << " of byte " << n;
                EXPECT_NE(r.status().code(), Errc::Internal) << r.status().message();
            }
        }
    }
}

TEST(OctFile, TrailingBytesAreAnError) {
    auto bytes = write(randomTree(6, ChannelLayout{}, 3), "{}", OctBodyEncoding::Raw);
    bytes.push_back(0);
    EXPECT_EQ(read(bytes).status().code(), Errc::InvalidData);
}

TEST(OctFile, AbsurdCountsInTheHeaderFailAtTheEndNotInMalloc) {
    const auto bytes = write(randomTree(7, ChannelLayout{}, 4), "{}", OctBodyEncoding::Raw);
    for (size_t offset : {56u, 64u, 72u, 80u}) {  // node, leaf, held and mip counts
        auto lying = bytes;
        for (int i = 0; i < 8; ++i) lying[offset + i] = 0xff;
        fixChecksum(lying);
        auto r = read(lying);
        EXPECT_EQ(r.status().code(), Errc::InvalidData);
        EXPECT_NE(r.status().message().find("header says"), std::string::npos) << r.status().message();
    }
    // A metadata length of 4 GiB - 1: over the caller's limit before anything is read.
    auto meta = bytes;
    for (int i = 0; i < 4; ++i) meta[88 + i] = 0xff;
    EXPECT_EQ(read(meta).status().code(), Errc::LimitExceeded);
    // Under a generous limit it fails as truncated, having allocated only what arrived.
    OctReadOptions o;
    o.maxMetadataBytes = 0xffffffffu;
    EXPECT_EQ(read(meta, o).status().code(), Errc::InvalidData);
}

TEST(OctFile, TheReadersMemoryLimitBoundsTheTree) {
    const Octree tree = randomTree(8, ChannelLayout{}, 6);
    const auto bytes = write(tree, "{}", OctBodyEncoding::Zstd);
    OctReadOptions o;
    o.limits.maxMemoryBytes = tree.memoryBytes() - 1;
    EXPECT_EQ(read(bytes, o).status().code(), Errc::LimitExceeded);
    o.limits.maxMemoryBytes = tree.memoryBytes();
    EXPECT_TRUE(read(bytes, o));
}

}  // namespace
}  // namespace octex

namespace octex {
namespace {

TEST(OctFile, WriterRefusesWhatNoReaderWouldAccept) {
    MemoryOutputStream out;
    ChannelLayout five;
    five.channels = 5;
    EXPECT_EQ(writeOct(out, Octree(five, RootCube{}, 4), "{}").code(), Errc::InvalidArgument);
    EXPECT_EQ(writeOct(out, Octree(ChannelLayout{}, RootCube{}, 21), "{}").code(), Errc::InvalidArgument);
    EXPECT_EQ(writeOct(out, Octree(ChannelLayout{}, RootCube{{0, 0, 0}, -1.0}, 4), "{}").code(), Errc::InvalidArgument);
    EXPECT_EQ(writeOct(out, Octree(ChannelLayout{}, RootCube{{1e308, 0, 0}, 1e308}, 4), "{}").code(),
              Errc::InvalidArgument);
    const std::string deep = std::string(100, '[') + std::string(100, ']');
    EXPECT_EQ(writeOct(out, Octree(ChannelLayout{}, RootCube{}, 4), "{\"a\":" + deep + "}").code(),
              Errc::InvalidArgument);
    EXPECT_EQ(out.bytesWritten(), 0u);
    EXPECT_TRUE(writeOct(out, Octree(ChannelLayout{}, RootCube{}, 4), R"({"a":"[[[[\"]]"})"));
}

}  // namespace
}  // namespace octex
