// The files a glTF's buffer and image URIs name. Private to formats/gltf.
#pragma once

#include <string>

namespace octex::gltf_detail {

/// Whether `uri` is a data URI ("data:..."): its bytes are inside the file.
bool isDataUri(const std::string& uri);

/// `uri` with every %XX escape decoded (RFC 3986; a '+' stays a '+').
std::string percentDecode(const std::string& uri);

/// Whether the decoded reference `path` names a file outside the model's
/// folder and its subfolders: an absolute path, or one whose ".." segments
/// climb above the folder ("../x.bin", "a/../../x.bin"; "a/../x.bin" stays in).
/// Symbolic links are not followed: a link inside the folder is inside.
bool leavesFolder(const std::string& path);

/// The file the decoded reference `path` names: itself when absolute, else
/// `path` under `baseDir` (the model's folder, "" for the current one).
std::string resolveReference(const std::string& baseDir, const std::string& path);

}  // namespace octex::gltf_detail
