// Input files as owned streams.
#include "input_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace octex::cli::detail {
namespace {

/// A FileInputStream that owns (and closes) its FILE*.
class OwnedFileInputStream final : public InputStream {
public:
    OwnedFileInputStream(std::FILE* file, const std::string& path)
        : m_file(file), m_stream(file, path) {}
    ~OwnedFileInputStream() override { std::fclose(m_file); }
    OwnedFileInputStream(const OwnedFileInputStream&) = delete;
    OwnedFileInputStream& operator=(const OwnedFileInputStream&) = delete;

    Result<size_t> read(void* data, size_t n) override { return m_stream.read(data, n); }
    uint64_t bytesRead() const override { return m_stream.bytesRead(); }
    const std::string& name() const override { return m_stream.name(); }

private:
    std::FILE* m_file;
    FileInputStream m_stream;
};

}  // namespace

Result<std::unique_ptr<InputStream>> openInputFile(const std::string& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) return ioError(path + ": " + std::strerror(errno));
    // fopen() opens a directory for reading on Linux; the first read would fail.
    struct stat st;
    if (::fstat(::fileno(file), &st) == 0 && S_ISDIR(st.st_mode)) {
        std::fclose(file);
        return ioError(path + ": is a directory");
    }
    return std::unique_ptr<InputStream>(new OwnedFileInputStream(file, path));
}

}  // namespace octex::cli::detail
