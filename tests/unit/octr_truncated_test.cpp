// A .octr file truncated or rewritten while a reader has it open (issue 9, item 10):
// `cp` over a file being read killed the reader with SIGBUS while it mapped the file.
// Tiles are now read with pread, so a tile past the file's new end is an I/O error
// naming the file and the tile, a tile whose bytes changed fails its checksum, and
// the tiles already in the cache still answer.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "octex/lookup.h"
#include "octex/mip.h"
#include "octex/octr_file.h"
#include "octex/procedural.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

// The sphere-shell texture at depth 6 as a .octr tiled at depth 2 (tens of tiles).
std::string writeShell(const ScratchDir& dir) {
    Octree tree = makeSphereShellTexture(6).value();
    computeMipValues(tree);
    MemoryOutputStream out;
    OctrWriteOptions o;
    o.tileDepth = 2;
    EXPECT_TRUE(writeOctr(out, tree, "{}", o));
    const std::string path = dir.file("shell.octr");
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(out.bytes().data()), std::streamsize(out.bytes().size()));
    return path;
}

// Points on the unit sphere, where the texture has colour.
std::vector<std::array<double, 3>> spherePoints(size_t count) {
    std::mt19937 rng(12);
    std::normal_distribution<double> normal;
    std::vector<std::array<double, 3>> points;
    for (size_t i = 0; i < count; ++i) {
        std::array<double, 3> p{normal(rng), normal(rng), normal(rng)};
        const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& x : p) x /= r;
        points.push_back(p);
    }
    return points;
}

void truncateTo(const std::string& path, off_t bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, bytes), 0);
    ::close(fd);
}

TEST(OctrTruncated, ATileNotYetLoadedIsAnIoErrorNamingTheFileAndTheTile) {
    ScratchDir dir;
    const std::string path = writeShell(dir);
    auto file = OctrFile::open(path);
    ASSERT_TRUE(file) << file.status().message();
    const OctrFile& f = **file;
    ASSERT_GT(f.header().tileCount, 8u);
    // Keeps the directory and tile 0 (decoded at open); cuts every other tile off.
    truncateTo(path, off_t(f.tiles()[1].offset));

    Status failed;
    Sampler sampler(f);
    float out[4];
    for (const auto& p : spherePoints(200)) {
        failed = sampler.sample(p, Filter::Nearest, out);
        if (!failed) break;
    }
    ASSERT_FALSE(failed) << "no look-up needed a tile";
    EXPECT_EQ(failed.code(), Errc::Io);
    EXPECT_EQ(failed.message().rfind(path + ": tile ", 0), 0u) << failed.message();
    EXPECT_NE(failed.message().find("truncated or replaced while open"), std::string::npos) << failed.message();
    EXPECT_EQ(failed.message().find('\n'), std::string::npos);

    const Status all = f.verifyAllTiles();
    EXPECT_EQ(all.code(), Errc::Io);
    EXPECT_EQ(all.message().rfind(path + ": tile 1: ", 0), 0u) << all.message();
    EXPECT_EQ(f.tileInfo(2).status().code(), Errc::Io);
    EXPECT_TRUE(f.tileInfo(0));  // read again from the file's first bytes, still there
}

TEST(OctrTruncated, TilesInTheCacheStillAnswerAndRewrittenTilesFailTheirChecksum) {
    ScratchDir dir;
    const std::string path = writeShell(dir);
    auto file = OctrFile::open(path);
    ASSERT_TRUE(file);
    const OctrFile& f = **file;
    const auto points = spherePoints(300);
    std::vector<float> before(points.size() * 4);
    {
        Sampler sampler(f);
        for (size_t i = 0; i < points.size(); ++i)
            ASSERT_TRUE(sampler.sample(points[i], Filter::Nearest, &before[4 * i]));
    }
    const uint64_t loaded = f.cacheStats().tilesLoaded;
    ASSERT_GT(loaded, 0u);

    // `cp` over it: truncated to nothing, then other bytes of the same size.
    const uint64_t size = f.fileBytes();
    truncateTo(path, 0);
    std::ofstream(path, std::ios::binary) << std::string(size_t(size), 'x');
    Sampler sampler(f);
    for (size_t i = 0; i < points.size(); ++i) {
        float out[4];
        ASSERT_TRUE(sampler.sample(points[i], Filter::Nearest, out));  // every tile they need is cached
        for (int c = 0; c < f.info().layout.channels; ++c) {
            if (std::isnan(before[4 * i + size_t(c)])) continue;
            EXPECT_EQ(out[c], before[4 * i + size_t(c)]);
        }
    }
    EXPECT_EQ(f.cacheStats().tilesLoaded, loaded);
    const Status all = f.verifyAllTiles();  // outside the cache: read from the file as it is now
    EXPECT_EQ(all.code(), Errc::InvalidData);
    EXPECT_NE(all.message().find(path + ": tile 1: checksum mismatch"), std::string::npos) << all.message();
}

TEST(OctrTruncated, AFileTruncatedBeforeOpenIsRefusedAtOpen) {
    ScratchDir dir;
    const std::string path = writeShell(dir);
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const off_t size = off_t(in.tellg());
    for (const off_t cut : {off_t(0), off_t(7), off_t(100), size / 2, size - 1}) {
        truncateTo(path, cut);
        const auto file = OctrFile::open(path);
        ASSERT_FALSE(file) << cut;
        EXPECT_EQ(file.status().code(), Errc::InvalidData) << file.status().message();
        EXPECT_EQ(file.status().message().rfind(path + ": ", 0), 0u) << file.status().message();
    }
}

}  // namespace
}  // namespace octex
