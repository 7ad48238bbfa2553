// InputFile (the one way formats/ opens a path for reading) and the texture
// readers over it: a regular file read at offsets, a directory refused, a
// texture from a stream or an open file, and no meaning for "-".
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "octex/input_file.h"
#include "octex/mip.h"
#include "octex/oct_file.h"
#include "octex/octr_file.h"
#include "octex/procedural.h"
#include "octex/texture_file.h"
#include "octex/versions.h"
#include "scratch_dir.h"

namespace octex {
namespace {

using test_support::ScratchDir;

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

std::vector<uint8_t> shell(bool render) {
    Octree tree = makeSphereShellTexture(4).value();
    MemoryOutputStream out;
    if (render) {
        computeMipValues(tree);
        EXPECT_TRUE(writeOctr(out, tree, "{}"));
    } else {
        EXPECT_TRUE(writeOct(out, tree, "{}"));
    }
    return out.release();
}

TEST(InputFile, ReadsARegularFileAsAStreamAndAtOffsets) {
    ScratchDir dir;
    writeBytes(dir.file("a.bin"), {1, 2, 3, 4, 5});
    auto file = InputFile::open(dir.file("a.bin"));
    ASSERT_TRUE(file) << file.status().message();
    EXPECT_TRUE((*file)->isRegular());
    EXPECT_EQ((*file)->size(), 5u);
    EXPECT_EQ((*file)->name(), dir.file("a.bin"));
    uint8_t b[8];
    auto at = (*file)->readAt(3, b, sizeof b);  // fewer where the file ends
    ASSERT_TRUE(at);
    EXPECT_EQ(*at, 2u);
    EXPECT_EQ(b[0], 4);
    auto got = (*file)->read(b, 2);  // readAt did not move the stream
    ASSERT_TRUE(got);
    EXPECT_EQ(*got, 2u);
    EXPECT_EQ(b[0], 1);
    EXPECT_EQ((*file)->bytesRead(), 2u);
}

TEST(InputFile, RefusesADirectoryAndNamesAMissingFile) {
    ScratchDir dir;
    auto directory = InputFile::open(dir.path);
    ASSERT_FALSE(directory);
    EXPECT_EQ(directory.status().code(), Errc::Io);
    EXPECT_EQ(directory.status().message(), dir.path + ": is a directory");
    auto missing = InputFile::open(dir.file("none"));
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.status().code(), Errc::Io);
    EXPECT_EQ(missing.status().message(), dir.file("none") + ": No such file or directory");
}

TEST(InputFile, APipeIsAStreamOnly) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    ASSERT_EQ(::write(fds[1], "xy", 2), 2);
    ::close(fds[1]);
    auto file = InputFile::open("/dev/fd/" + std::to_string(fds[0]));
    ::close(fds[0]);  // the InputFile has its own descriptor
    ASSERT_TRUE(file) << file.status().message();
    EXPECT_FALSE((*file)->isRegular());
    EXPECT_EQ((*file)->size(), 0u);
    char b[4];
    auto got = (*file)->read(b, sizeof b);
    ASSERT_TRUE(got);
    EXPECT_EQ(*got, 2u);
}

TEST(TextureStream, ReadsEitherFormatFromAStreamNamedByIt) {
    for (const bool render : {false, true}) {
        const std::vector<uint8_t> bytes = shell(render);
        MemoryInputStream in(bytes, "<stdin>");
        auto texture = readTextureStream(in);
        ASSERT_TRUE(texture) << texture.status().message();
        EXPECT_EQ((*texture)->format(), render ? TextureFormat::Octr : TextureFormat::Oct);
        EXPECT_EQ((*texture)->info().maxDepth, 4);
    }
    const std::vector<uint8_t> text = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
    MemoryInputStream in(text, "<stdin>");
    auto refused = readTextureStream(in);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.status().message(), "<stdin>: neither an .oct nor an .octr file (bad magic number)");
    EXPECT_EQ(in.bytesRead(), 8u);  // refused after the magic number
}

TEST(TextureFile, OpensAnInputFileAndKnowsNoDash) {
    ScratchDir dir;
    writeBytes(dir.file("a.octr"), shell(true));
    auto file = InputFile::open(dir.file("a.octr"));
    ASSERT_TRUE(file);
    auto texture = openTextureFile(std::move(file).value());
    ASSERT_TRUE(texture) << texture.status().message();
    EXPECT_EQ((*texture)->format(), TextureFormat::Octr);

    // "-" is a file name like any other here: the tools read stdin for it.
    const std::string cwd = std::filesystem::current_path().string();
    std::filesystem::current_path(dir.path);
    auto dash = openTextureFile("-");
    std::filesystem::current_path(cwd);
    ASSERT_FALSE(dash);
    EXPECT_EQ(dash.status().message(), "-: No such file or directory");
}

TEST(TextureFile, FormatVersionsAreThoseWritten) {
    EXPECT_EQ(formatVersion(TextureFormat::Oct),
              std::to_string(kOctVersionMajor) + "." + std::to_string(kOctVersionMinor));
    EXPECT_EQ(formatVersion(TextureFormat::Octr),
              std::to_string(kOctrVersionMajor) + "." + std::to_string(kOctrVersionMinor));
    EXPECT_EQ(formatVersion(2, 13), "2.13");
    EXPECT_STREQ(toString(TextureFormat::Octr), "octr");
}

}  // namespace
}  // namespace octex
