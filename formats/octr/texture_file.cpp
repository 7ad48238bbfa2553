// openTextureFile, readTextureStream: a .oct or .octr by its magic, as a TextureAccess.
#include "octex/texture_file.h"

#include <cstring>

#include "../io/header_start.h"

namespace octex {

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

/// A .oct read from `in` (from its start), its errors named by the file (a read error already names it).
Result<std::unique_ptr<TextureAccess>> readOctTexture(InputStream& in, const std::string& name,
                                                      const OctReadOptions& options) {
    auto file = readOct(in, options);
    if (!file) return file.status().code() == Errc::Io ? file.status() : file.status().withContext(name);
    return std::unique_ptr<TextureAccess>(new OctTexture(std::move(file).value()));
}

}  // namespace

Result<std::unique_ptr<TextureAccess>> readTextureStream(InputStream& in, const TextureOpenOptions& options,
                                                         TextureFormat* format) {
    // Its magic number first, refused at once when it is neither format.
    uint8_t magic[8];
    OCTEX_ASSIGN_OR_RETURN(const size_t got, readUpTo(in, magic, sizeof magic));
    PrefixedInputStream stream(std::vector<uint8_t>(magic, magic + got), in);
    if (hasMagic(magic, got, container::kOctrMagic)) {
        if (format) *format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::read(stream, options.octr));
        return std::unique_ptr<TextureAccess>(std::move(f));
    }
    if (!hasMagic(magic, got, container::kOctMagic))
        return invalidData(in.name() + ": neither an .oct nor an .octr file (bad magic number)");
    if (format) *format = TextureFormat::Oct;
    return readOctTexture(stream, in.name(), options.oct);
}

Result<std::unique_ptr<TextureAccess>> openTextureFile(std::unique_ptr<InputFile> file,
                                                       const TextureOpenOptions& options, TextureFormat* format) {
    if (!file->isRegular()) return readTextureStream(*file, options, format);  // a pipe or a device
    uint8_t magic[8];
    const auto got = file->readAt(0, magic, sizeof magic);
    if (!got) return ioError(file->name() + ": read failed: " + got.status().message());
    if (hasMagic(magic, *got, container::kOctrMagic)) {
        if (format) *format = TextureFormat::Octr;
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OctrFile> f, OctrFile::open(std::move(file), options.octr));
        return std::unique_ptr<TextureAccess>(std::move(f));
    }
    // Anything else is read as a .oct, whose reader names what it is instead.
    if (format) *format = TextureFormat::Oct;
    return readOctTexture(*file, file->name(), options.oct);
}

Result<std::unique_ptr<TextureAccess>> openTextureFile(const std::string& path, const TextureOpenOptions& options,
                                                       TextureFormat* format) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<InputFile> file, InputFile::open(path));
    return openTextureFile(std::move(file), options, format);
}

}  // namespace octex
