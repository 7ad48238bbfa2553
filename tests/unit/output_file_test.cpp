// OutputFile (formats/include/octex/output_file.h): complete or absent, links
// followed, devices and FIFOs written in place, temporaries a signal handler removes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "octex/output_file.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(OutputFile, AppearsOnlyWhenCommitted) {
    ScratchDir dir;
    auto out = OutputFile::create(dir.file("a.txt"));
    ASSERT_TRUE(out) << out.status().message();
    ASSERT_TRUE((*out)->write("hello", 5));
    ASSERT_TRUE((*out)->finish());
    EXPECT_FALSE(std::filesystem::exists(dir.file("a.txt")));  // finished is not committed
    ASSERT_EQ(dir.entries().size(), 1u);
    ASSERT_TRUE((*out)->commit());
    EXPECT_EQ(slurp(dir.file("a.txt")), "hello");
    EXPECT_EQ(dir.entries(), std::set<std::string>{"a.txt"});
    EXPECT_TRUE((*out)->commit());  // a second commit is a no-op
}

TEST(OutputFile, DiscardedLeavesTheOldFile) {
    ScratchDir dir;
    std::ofstream(dir.file("a.txt")) << "old";
    {
        auto out = OutputFile::create(dir.file("a.txt"));
        ASSERT_TRUE(out);
        ASSERT_TRUE((*out)->write("new", 3));
    }  // destroyed uncommitted
    EXPECT_EQ(slurp(dir.file("a.txt")), "old");
    EXPECT_EQ(dir.entries(), std::set<std::string>{"a.txt"});
}

TEST(OutputFile, TemporaryNameStaysWithin255Bytes) {
    ScratchDir dir;
    const std::string name = std::string(240, 'n') + ".oct";  // legal: 244 bytes
    auto out = OutputFile::create(dir.file(name));
    ASSERT_TRUE(out) << out.status().message();
    for (const std::string& entry : dir.entries()) {
        EXPECT_LE(entry.size(), 255u);
        EXPECT_EQ(entry[0], '.');
        EXPECT_NE(entry.find(".tmp." + std::to_string(::getpid()) + "."), std::string::npos) << entry;
    }
    ASSERT_TRUE((*out)->commit());
    EXPECT_TRUE(std::filesystem::exists(dir.file(name)));
}

TEST(OutputFile, MultibyteNamesAreCutOnACharacterBoundary) {
    ScratchDir dir;
    std::string name;
    while (name.size() < 250) name += "\xc3\xa9";  // é, two bytes
    auto out = OutputFile::create(dir.file(name.substr(0, 250)));
    ASSERT_TRUE(out) << out.status().message();
    for (const std::string& entry : dir.entries()) {
        const size_t tmp = entry.find(".tmp.");
        ASSERT_NE(tmp, std::string::npos);
        EXPECT_EQ((tmp - 1) % 2, 0u) << "cut inside a character: " << entry;
    }
}

TEST(OutputFile, FollowsSymbolicLinks) {
    ScratchDir dir;
    std::filesystem::create_directory(dir.file("real"));
    std::filesystem::create_symlink("real/target.txt", dir.file("link.txt"));  // dangling
    auto out = OutputFile::create(dir.file("link.txt"));
    ASSERT_TRUE(out) << out.status().message();
    ASSERT_TRUE((*out)->write("x", 1));
    ASSERT_TRUE((*out)->commit());
    EXPECT_TRUE(std::filesystem::is_symlink(dir.file("link.txt")));
    EXPECT_EQ(slurp(dir.file("real/target.txt")), "x");
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"link.txt", "real"}));  // the temporary went beside the target
}

TEST(OutputFile, RefusesWhatCannotBeWritten) {
    ScratchDir dir;
    EXPECT_EQ(OutputFile::create("").status().code(), Errc::InvalidArgument);
    EXPECT_EQ(OutputFile::create(dir.path).status().code(), Errc::Io);
    EXPECT_EQ(OutputFile::create(dir.path + "/").status().code(), Errc::Io);
    EXPECT_EQ(OutputFile::create(dir.file("missing/a.txt")).status().code(), Errc::Io);
    std::filesystem::create_symlink("loop2", dir.file("loop1"));
    std::filesystem::create_symlink("loop1", dir.file("loop2"));
    const auto loop = OutputFile::create(dir.file("loop1"));
    EXPECT_EQ(loop.status().code(), Errc::Io);
    EXPECT_NE(loop.status().message().find("loop1"), std::string::npos);
}

TEST(OutputFile, WritesAFifoInPlace) {
    ScratchDir dir;
    const std::string fifo = dir.file("fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // A reader on the other end, opened non-blocking so open() for writing does not wait.
    const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(reader, 0);
    ASSERT_TRUE(writeFileAtomically(fifo, "bytes", 5));
    char got[8] = {};
    EXPECT_EQ(::read(reader, got, sizeof got), 5);
    EXPECT_STREQ(got, "bytes");
    ::close(reader);
    struct stat st;
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    EXPECT_EQ(dir.entries(), std::set<std::string>{"fifo"});
}

TEST(OutputFile, SignalHandlersRemovePendingTemporaries) {
    ScratchDir dir;
    auto a = OutputFile::create(dir.file("a.txt"));
    auto b = OutputFile::create(dir.file("b.txt"));
    auto c = OutputFile::create(dir.file("c.txt"));
    ASSERT_TRUE(a && b && c);
    ASSERT_TRUE((*c)->commit());  // committed: off the list
    ASSERT_TRUE((*b)->finish());  // finished but not renamed: still listed
    EXPECT_EQ(dir.entries().size(), 3u);
    removeTemporaryOutputs();
    EXPECT_EQ(dir.entries(), std::set<std::string>{"c.txt"});
}

TEST(OutputFile, IdentityOfRegularFilesOnly) {
    ScratchDir dir;
    std::ofstream(dir.file("a")) << "a";
    std::filesystem::create_hard_link(dir.file("a"), dir.file("b"));
    std::filesystem::create_symlink("a", dir.file("c"));
    ASSERT_TRUE(regularFileIdentity(dir.file("a")));
    EXPECT_EQ(regularFileIdentity(dir.file("a")), regularFileIdentity(dir.file("b")));
    EXPECT_EQ(regularFileIdentity(dir.file("a")), regularFileIdentity(dir.file("c")));
    EXPECT_FALSE(regularFileIdentity(dir.file("missing")));
    EXPECT_FALSE(regularFileIdentity(dir.path));
    auto out = OutputFile::create(dir.file("c"));
    ASSERT_TRUE(out);
    EXPECT_EQ((*out)->existingTarget(), regularFileIdentity(dir.file("a")));
}

TEST(StatusContext, NamesTheFileOnce) {
    const Status s = ioError("out.oct: write failed: No space left on device");
    EXPECT_EQ(s.withContext("out.oct").message(), "out.oct: write failed: No space left on device");
    EXPECT_EQ(s.withContext("model.gltf").message(), "model.gltf: out.oct: write failed: No space left on device");
    EXPECT_EQ(invalidData("out.octx: bad").withContext("out.oct").message(), "out.oct: out.octx: bad");
}

}  // namespace
}  // namespace octex
