// The files of a glTF output, written in a temporary folder beside the
// output and renamed into place, so a failure leaves no partial output.
// Private to formats/gltf.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "octex/status.h"

namespace octex::gltf_detail {

/// Percent-encodes everything but RFC 3986's unreserved characters, so a file
/// name is a valid relative URI reference (tinygltf decodes it when loading).
std::string encodeUri(const std::string& name);

/// A hidden temporary folder `.NAME.tmp.PID.XXXXXX` in `dir` for the output
/// file NAME, removed with whatever is left in it on destruction.
class TempDir {
public:
    /// Io naming `outPath` when the folder cannot be created.
    static Result<TempDir> create(const std::string& dir, const std::string& outName, const std::string& outPath);
    TempDir(TempDir&& other) noexcept;
    TempDir& operator=(TempDir&&) = delete;
    TempDir(const TempDir&) = delete;
    ~TempDir();

    const std::string& path() const { return m_path; }
    /// `path()/name`.
    std::string file(const std::string& name) const { return m_path + "/" + name; }

private:
    explicit TempDir(std::string path) : m_path(std::move(path)) {}
    std::string m_path;
};

/// The size of the file at `path` (tinygltf reports no failed write, a full
/// disk among them: the caller checks what landed); Io naming `name` when it
/// cannot be examined.
Result<uintmax_t> writtenSize(const std::string& path, const std::string& name);

/// Writes `bytes` to the new file `path`, checking every write and the close.
Status writeWholeFile(const std::string& path, const std::vector<uint8_t>& bytes);

/// Renames `from` to `to`; Io naming `to` on failure.
Status moveInto(const std::string& from, const std::string& to);

}  // namespace octex::gltf_detail
