// openTextureFile: a .oct or .octr file by its magic, as a TextureAccess.
#include "octex/texture_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "octr_wire.h"

namespace octex {

const char* toString(TextureFormat f) { return f == TextureFormat::Octr ? "octr" : "oct"; }

namespace {

/// A .oct texture read whole, kept with the access that walks it.
class OctTexture final : public TextureAccess {
public:
    explicit OctTexture(OctFile file) : m_file(std::move(file)), m_access(m_file.tree) {}
    const TextureInfo& info() const override { return m_access.info(); }
    std::unique_ptr<NodeSession> newSession() const override { return m_access.newSession(); }

private:
    OctFile m_file;
    OctreeAccess m_access;
};

bool isRenderFile(const uint8_t* bytes, size_t size) {
    return size >= 8 && std::memcmp(bytes, octrwire::kMagic, 8) == 0;
}

/// Reads all of `file` (stdin, or a path that cannot be mapped, such as a pipe).
Result<std::vector<uint8_t>> readAll(std::FILE* file, const std::string& name) {
    std::vector<uint8_t> bytes;
    uint8_t chunk[1 << 16];
    for (;;) {
        const size_t n = std::fread(chunk, 1, sizeof chunk, file);
        bytes.insert(bytes.end(), chunk, chunk + n);
        if (n < sizeof chunk) break;
    }
    if (std::ferror(file)) return ioError(name + ": read failed: " + std::strerror(errno));
    return bytes;
}

/// A .oct reader's error, named by the file (a read error already names it).
Status octError(const Status& s, const std::string& name) {
    return s.code() == Errc::Io ? s : s.withContext(name);
}

Result<std::unique_ptr<TextureAccess>> fromBytes(std::vector<uint8_t> bytes, const std::string& name,
                                                 const TextureOpenOptions& options, TextureFormat* format) {
    if (isRenderFile(bytes.data(), bytes.size())) {
        if (format) *format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::fromBytes(std::move(bytes), name, options.octr));
        return std::unique_ptr<TextureAccess>(std::move(f));
    }
    if (format) *format = TextureFormat::Oct;
    MemoryInputStream in(bytes, name);
    auto file = readOct(in, options.oct);
    if (!file) return octError(file.status(), name);
    return std::unique_ptr<TextureAccess>(new OctTexture(std::move(file).value()));
}

}  // namespace

Result<std::unique_ptr<TextureAccess>> openTextureFile(const std::string& pathOrDash,
                                                       const TextureOpenOptions& options, TextureFormat* format) {
    if (pathOrDash == "-") {
        OCTEX_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, readAll(stdin, "<stdin>"));
        return fromBytes(std::move(bytes), "<stdin>", options, format);
    }
    std::FILE* file = std::fopen(pathOrDash.c_str(), "rb");
    if (!file) return ioError(pathOrDash + ": " + std::strerror(errno));
    struct stat st;
    const bool statOk = ::fstat(::fileno(file), &st) == 0;
    if (statOk && S_ISDIR(st.st_mode)) {
        std::fclose(file);
        return ioError(pathOrDash + ": is a directory");
    }
    if (!statOk || !S_ISREG(st.st_mode)) {  // a pipe or a device: read it whole
        auto bytes = readAll(file, pathOrDash);
        std::fclose(file);
        if (!bytes) return bytes.status();
        return fromBytes(std::move(bytes).value(), pathOrDash, options, format);
    }
    uint8_t magic[8];
    const size_t got = std::fread(magic, 1, sizeof magic, file);
    if (isRenderFile(magic, got)) {
        std::fclose(file);
        if (format) *format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::open(pathOrDash, options.octr));
        return std::unique_ptr<TextureAccess>(std::move(f));
    }
    if (format) *format = TextureFormat::Oct;
    std::rewind(file);
    FileInputStream in(file, pathOrDash);
    auto oct = readOct(in, options.oct);
    std::fclose(file);
    if (!oct) return octError(oct.status(), pathOrDash);
    return std::unique_ptr<TextureAccess>(new OctTexture(std::move(oct).value()));
}

}  // namespace octex
