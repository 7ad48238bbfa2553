#include "gltf_output_files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

namespace octex::gltf_detail {

namespace fs = std::filesystem;

std::string encodeUri(const std::string& name) {
    static const char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : name) {
        if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
            c == '_' || c == '~') {
            out += static_cast<char>(c);
        } else {
            out += '%';
            out += kHex[c >> 4];
            out += kHex[c & 15];
        }
    }
    return out;
}

Result<TempDir> TempDir::create(const std::string& dir, const std::string& outName, const std::string& outPath) {
    std::string pattern = dir + "/." + outName + ".tmp." + std::to_string(static_cast<long>(::getpid())) + ".XXXXXX";
    std::vector<char> temp(pattern.begin(), pattern.end());
    temp.push_back('\0');
    if (!::mkdtemp(temp.data()))
        return ioError(outPath + ": cannot create a temporary directory: " + std::strerror(errno));
    return TempDir(temp.data());
}

TempDir::TempDir(TempDir&& other) noexcept : m_path(std::exchange(other.m_path, std::string())) {}

TempDir::~TempDir() {
    if (m_path.empty()) return;
    std::error_code ec;
    fs::remove_all(m_path, ec);
}

Result<uintmax_t> writtenSize(const std::string& path, const std::string& name) {
    std::error_code ec;
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) return ioError(name + ": cannot write: " + ec.message());
    return size;
}

Status writeWholeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return ioError(path + ": cannot create: " + std::strerror(errno));
    const bool written = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int writeErrno = errno;
    const bool closed = std::fclose(f) == 0;
    if (!written) return ioError(path + ": cannot write: " + std::strerror(writeErrno));
    if (!closed) return ioError(path + ": cannot write: " + std::strerror(errno));
    return Status::ok();
}

Status moveInto(const std::string& from, const std::string& to) {
    if (std::rename(from.c_str(), to.c_str()) != 0)
        return ioError(to + ": cannot rename the temporary file: " + std::strerror(errno));
    return Status::ok();
}

}  // namespace octex::gltf_detail
