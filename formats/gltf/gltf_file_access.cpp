#include "gltf_file_access.h"

#include "../image/regular_file.h"
#include "gltf_uri.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace octex::gltf_detail {
namespace {

ModelFileAccess& accessOf(void* user) { return *static_cast<ModelFileAccess*>(user); }

/// Ok for a regular file; otherwise records the first refusal of one that
/// exists but is not regular.
Status regularFile(ModelFileAccess& access, const std::string& path) {
    const Status regular = detail::requireRegularFile(path).withContext(path);
    if (!regular && regular.code() == Errc::InvalidData && access.refused) access.refused = regular;
    return regular;
}

bool fileExists(const std::string& path, void* user) {
    std::error_code ec;
    return std::filesystem::exists(path, ec) && regularFile(accessOf(user), path);
}

std::string expandFilePath(const std::string& path, void* user) {
    return resolveReference(accessOf(user).baseDir, path);
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    ModelFileAccess& access = accessOf(user);
    if (const Status regular = regularFile(access, path); !regular) {
        *err = regular.message();
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        *err = std::string("cannot open: ") + std::strerror(errno);
        return false;
    }
    out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) {
        *err = std::string("cannot read: ") + std::strerror(errno);
        return false;
    }
    access.read.push_back(path);
    return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    *err = "the glTF reader writes no files";
    return false;
}

}  // namespace

tinygltf::FsCallbacks confinedFileCallbacks(ModelFileAccess& access) {
    tinygltf::FsCallbacks callbacks;
    callbacks.FileExists = fileExists;
    callbacks.ExpandFilePath = expandFilePath;
    callbacks.ReadWholeFile = readWholeFile;
    callbacks.WriteWholeFile = refuseWrite;
    callbacks.user_data = &access;
    return callbacks;
}

}  // namespace octex::gltf_detail
