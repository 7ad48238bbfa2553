// Textures read from a stream (issue 9, item 4): `oct-sample - < /dev/zero` grew to
// 4.9 GiB in 5 s because stdin was read whole before its magic number was checked.
// OctrFile::read and openTextureFile on a pipe check the magic (and a .octr's header)
// first, refuse what is neither format at once, and read no more than the limit.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <optional>
#include <thread>

#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/procedural.h"
#include "octex/texture_file.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

constexpr size_t kOffTilesBytes = 112;

std::vector<uint8_t> shellOctr() {
    Octree tree = makeSphereShellTexture(5).value();
    computeMipValues(tree);
    MemoryOutputStream out;
    EXPECT_TRUE(writeOctr(out, tree, "{}"));
    return out.release();
}

/// `prefix`, `step` bytes at a time, then `fill` bytes without end (or the end of
/// the stream when there is no fill); counts what it gave.
class TrickleStream final : public InputStream {
public:
    TrickleStream(std::vector<uint8_t> prefix, std::optional<uint8_t> fill, size_t step = 4096)
        : m_prefix(std::move(prefix)), m_fill(fill), m_step(step) {}
    Result<size_t> read(void* data, size_t n) override {
        n = std::min(n, m_step);
        if (!m_fill) n = std::min<uint64_t>(n, m_prefix.size() - m_read);
        auto* out = static_cast<uint8_t*>(data);
        for (size_t i = 0; i < n; ++i, ++m_read) out[i] = m_read < m_prefix.size() ? m_prefix[m_read] : *m_fill;
        return n;
    }
    uint64_t bytesRead() const override { return m_read; }
    const std::string& name() const override { return m_name; }

private:
    std::vector<uint8_t> m_prefix;
    std::optional<uint8_t> m_fill;
    size_t m_step;
    uint64_t m_read = 0;
    std::string m_name = "<stdin>";
};

TEST(OctrStream, ZerosAreRefusedAfterTheHeaderWithoutReadingOn) {
    TrickleStream zeros({}, 0);
    const auto f = OctrFile::read(zeros);
    ASSERT_FALSE(f);
    EXPECT_EQ(f.status().code(), Errc::InvalidData);
    EXPECT_EQ(f.status().message(), "<stdin>: not an .octr file (bad magic number)");
    EXPECT_LE(zeros.bytesRead(), 4096u);
}

TEST(OctrStream, AHeaderOverTheLimitIsRefusedAtOnce) {
    std::vector<uint8_t> bytes = shellOctr();
    bytes.resize(136);  // the 2.1 header
    for (int i = 0; i < 8; ++i) bytes[kOffTilesBytes + size_t(i)] = uint8_t((uint64_t(1) << 40) >> (8 * i));
    TrickleStream lying(bytes, 0);
    const auto f = OctrFile::read(lying);  // the default limit: 16 GiB
    ASSERT_FALSE(f);
    EXPECT_EQ(f.status().code(), Errc::LimitExceeded);
    EXPECT_EQ(f.status().message().rfind("<stdin>: the header says the file holds ", 0), 0u) << f.status().message();
    EXPECT_LE(lying.bytesRead(), 4096u);

    // A real file one byte over the limit, and exactly at it.
    const std::vector<uint8_t> real = shellOctr();
    OctrReadOptions o;
    o.maxStreamBytes = real.size() - 1;
    MemoryInputStream over(real, "<stdin>");
    EXPECT_EQ(OctrFile::read(over, o).status().code(), Errc::LimitExceeded);
    o.maxStreamBytes = real.size();
    MemoryInputStream at(real, "<stdin>");
    EXPECT_TRUE(OctrFile::read(at, o));
}

TEST(OctrStream, AStreamGoingOnPastTheFileIsRefusedAfterOneMoreByte) {
    const std::vector<uint8_t> real = shellOctr();
    TrickleStream trailing(real, 0x5a, 1000);
    const auto f = OctrFile::read(trailing);
    ASSERT_FALSE(f);
    EXPECT_EQ(f.status().message(), "<stdin>: unexpected bytes after the trailer");
    EXPECT_LE(trailing.bytesRead(), real.size() + 1000);
}

TEST(OctrStream, AFileReadFromAStreamEqualsTheSameBytesInMemory) {
    const std::vector<uint8_t> real = shellOctr();
    for (const size_t step : {size_t(1), size_t(7), size_t(1) << 20}) {
        TrickleStream whole(real, std::nullopt, step);
        const auto f = OctrFile::read(whole);
        ASSERT_TRUE(f) << f.status().message();
        EXPECT_EQ((*f)->fileBytes(), real.size());
        EXPECT_TRUE((*f)->verifyAllTiles());
        EXPECT_EQ((*f)->name(), "<stdin>");
    }
    // A truncated stream and a .oct are refused as fromBytes() refuses them.
    std::vector<uint8_t> cut(real.begin(), real.end() - 5);
    MemoryInputStream truncated(cut, "<stdin>");
    EXPECT_EQ(OctrFile::read(truncated).status().message(), OctrFile::fromBytes(cut, "<stdin>").status().message());
}

// A pipe endlessly fed with `fill` after `prefix`, as `cat /dev/zero | tool`.
class EndlessFifo {
public:
    EndlessFifo(const std::string& path, std::vector<uint8_t> prefix, uint8_t fill) : m_path(path) {
        EXPECT_EQ(::mkfifo(path.c_str(), 0600), 0);
        m_writer = std::thread([this, prefix = std::move(prefix), fill] {
            std::FILE* f = std::fopen(m_path.c_str(), "wb");
            if (!f) return;
            if (!prefix.empty()) std::fwrite(prefix.data(), 1, prefix.size(), f);
            const std::vector<uint8_t> chunk(1 << 16, fill);
            // Until the reader closes its end (EPIPE), at most 4 GiB.
            while (std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size() && m_written < (uint64_t(1) << 32))
                m_written += chunk.size();
            std::fclose(f);
        });
    }
    ~EndlessFifo() { m_writer.join(); }
    uint64_t written() const { return m_written; }

private:
    std::string m_path;
    std::thread m_writer;
    std::atomic<uint64_t> m_written{0};
};

TEST(OctrStream, OpenTextureFileRefusesAnEndlessPipeOfZerosAtOnce) {
    const auto previousSigpipe = ::signal(SIGPIPE, SIG_IGN);  // the writers stop on EPIPE
    ScratchDir dir;
    const std::string path = dir.file("zeros");
    uint64_t written = 0;
    {
        EndlessFifo fifo(path, {}, 0);
        const auto t = openTextureFile(path);
        ASSERT_FALSE(t);
        EXPECT_EQ(t.status().code(), Errc::InvalidData);
        EXPECT_EQ(t.status().message(), path + ": neither an .oct nor an .octr file (bad magic number)");
    }
    // A .octr header claiming 1 TiB, then zeros: refused from the header.
    std::vector<uint8_t> header = shellOctr();
    header.resize(136);  // the 2.1 header
    for (int i = 0; i < 8; ++i) header[kOffTilesBytes + size_t(i)] = uint8_t((uint64_t(1) << 40) >> (8 * i));
    const std::string lying = dir.file("lying");
    {
        EndlessFifo fifo(lying, header, 0);
        const auto t = openTextureFile(lying);
        ASSERT_FALSE(t);
        EXPECT_EQ(t.status().code(), Errc::LimitExceeded) << t.status().message();
        written = fifo.written();
    }
    EXPECT_LT(written, uint64_t(1) << 30);
    // A .oct: streamed into its tree under the memory limit.
    Octree tree = makeSphereShellTexture(6).value();
    MemoryOutputStream oct;
    ASSERT_TRUE(writeOct(oct, tree, "{}"));
    const std::string octPath = dir.file("oct");
    {
        EndlessFifo fifo(octPath, oct.bytes(), 0);
        TextureOpenOptions o;
        o.oct.limits.maxMemoryBytes = tree.memoryBytes() / 2;
        const auto t = openTextureFile(octPath, o);
        ASSERT_FALSE(t);
        EXPECT_EQ(t.status().code(), Errc::LimitExceeded) << t.status().message();
        EXPECT_EQ(t.status().message().rfind(octPath + ": ", 0), 0u) << t.status().message();
    }
    ::signal(SIGPIPE, previousSigpipe);
}

}  // namespace
}  // namespace octex
