#include "gltf_model_load.h"

#include "../image/regular_file.h"
#include "gltf_validate.h"

#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <vector>

namespace octex::gltf_detail {
namespace {

/// tinygltf's messages are multi-line: one line, separated by "; ".
std::string oneLine(const std::string& text) {
    std::string out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (line.empty()) continue;
        if (!out.empty()) out += "; ";
        out += line;
    }
    return out.empty() ? "malformed glTF" : out;
}

/// Keeps the encoded bytes of embedded images (no URI), decodes nothing.
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    if (image->uri.empty() && bytes && size > 0) {
        image->image.assign(bytes, bytes + size);
        image->as_is = true;
    }
    return true;
}

}  // namespace

Status loadTinyGltfModel(const std::string& path, bool allowOutsidePaths, ModelFileAccess& access,
                         tinygltf::Model& model) {
    OCTEX_RETURN_IF_ERROR(detail::requireRegularFile(path));
    std::ifstream in(path, std::ios::binary);
    if (!in) return ioError("cannot open the file");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return ioError("cannot read the file");
    if (bytes.size() > std::numeric_limits<unsigned int>::max()) return invalidData("file is too large");
    OCTEX_RETURN_IF_ERROR(validateGltf(bytes, allowOutsidePaths));

    access.baseDir = std::filesystem::path(path).parent_path().string();
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepEncodedImage, nullptr);
    loader.SetFsCallbacks(confinedFileCallbacks(access));
    std::string err, warn;
    bool ok = false;
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    try {
        // No base directory: the callbacks resolve every name against the model's folder.
        if (glb)
            ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()),
                                             "");
        else
            ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                            static_cast<unsigned int>(bytes.size()), "");
    } catch (const std::exception& e) {
        return invalidData(std::string("malformed glTF: ") + e.what());
    }
    if (!access.refused) return access.refused;
    if (!ok) return invalidData(oneLine(err.empty() ? warn : err));
    return Status::ok();
}

}  // namespace octex::gltf_detail
