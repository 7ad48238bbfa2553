// openTextureFile: a .oct or .octr file by its magic, as a TextureAccess.
#include "octex/texture_file.h"

#include <sys/stat.h>

#include <algorithm>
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

bool hasMagic(const uint8_t* bytes, size_t size, const uint8_t (&magic)[8]) {
    return size >= 8 && std::memcmp(bytes, magic, 8) == 0;
}

Status notATexture(const std::string& name) {
    return invalidData(name + ": neither an .oct nor an .octr file (bad magic number)");
}


/// A .oct reader's error, named by the file (a read error already names it).
Status octError(const Status& s, const std::string& name) {
    return s.code() == Errc::Io ? s : s.withContext(name);
}

/// A texture from a stream (stdin, a pipe, a device), which cannot seek: its magic
/// number first, refused at once when it is neither format; then a .octr read whole
/// under options.octr.maxStreamBytes, or a .oct streamed into a tree under
/// options.oct's memory limit.
Result<std::unique_ptr<TextureAccess>> fromStream(InputStream& in, const TextureOpenOptions& options,
                                                  TextureFormat* format) {
    uint8_t magic[8];
    OCTEX_ASSIGN_OR_RETURN(const size_t got, readUpTo(in, magic, sizeof magic));
    PrefixedInputStream stream(std::vector<uint8_t>(magic, magic + got), in);
    if (hasMagic(magic, got, octrwire::kMagic)) {
        if (format) *format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::read(stream, options.octr));
        return std::unique_ptr<TextureAccess>(std::move(f));
    }
    if (!hasMagic(magic, got, octrwire::kEditMagic)) return notATexture(in.name());
    if (format) *format = TextureFormat::Oct;
    auto file = readOct(stream, options.oct);
    if (!file) return octError(file.status(), in.name());
    return std::unique_ptr<TextureAccess>(new OctTexture(std::move(file).value()));
}

}  // namespace

Result<std::unique_ptr<TextureAccess>> openTextureFile(const std::string& pathOrDash,
                                                       const TextureOpenOptions& options, TextureFormat* format) {
    if (pathOrDash == "-") {
        FileInputStream in(stdin, "<stdin>");
        return fromStream(in, options, format);
    }
    std::FILE* file = std::fopen(pathOrDash.c_str(), "rb");
    if (!file) return ioError(pathOrDash + ": " + std::strerror(errno));
    struct stat st;
    const bool statOk = ::fstat(::fileno(file), &st) == 0;
    if (statOk && S_ISDIR(st.st_mode)) {
        std::fclose(file);
        return ioError(pathOrDash + ": is a directory");
    }
    if (!statOk || !S_ISREG(st.st_mode)) {  // a pipe or a device
        FileInputStream in(file, pathOrDash);
        auto texture = fromStream(in, options, format);
        std::fclose(file);
        return texture;
    }
    uint8_t magic[8];
    const size_t got = std::fread(magic, 1, sizeof magic, file);
    if (hasMagic(magic, got, octrwire::kMagic)) {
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
