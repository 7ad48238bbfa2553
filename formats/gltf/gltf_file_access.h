// tinygltf's access to the files a model names, confined and recorded.
// Private to formats/gltf.
//
// tinygltf reads external buffers and images itself, looking for each in the
// folder it is given and then in the current directory ("."), by whatever
// path the URI spells. These callbacks resolve every name against the model's
// folder alone (gltf_uri.h: resolveReference; the "." search then finds the
// same file), refuse what is not a regular file (a device would be read
// forever), and record every file read.
#pragma once

#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "octex/status.h"

namespace octex::gltf_detail {

/// What the callbacks share: where the model lies, and what happened.
struct ModelFileAccess {
    std::string baseDir;            ///< the model's folder ("" for the current one)
    std::vector<std::string> read;  ///< every file read, resolved, in the order read
    Status refused;                 ///< the first path refused for not being a regular file
};

/// Callbacks for tinygltf::TinyGLTF::SetFsCallbacks over `access`, which must
/// outlive the load. Give tinygltf "" as its base directory: names come to
/// the callbacks as the URI spells them (percent-decoded by tinygltf).
/// Writing is refused.
tinygltf::FsCallbacks confinedFileCallbacks(ModelFileAccess& access);

}  // namespace octex::gltf_detail
