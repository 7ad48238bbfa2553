// Private to cli/common: the files a run reads, so that no output replaces one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "octex/output_file.h"
#include "octex/status.h"

namespace octex::cli::detail {

/// The identities of the files a run has read or will read. Not thread-safe.
class InputFiles {
public:
    /// Records the file `name` (a path, or "<stdin>") with identity `id`; nullopt is ignored.
    void note(const std::string& name, const std::optional<FileIdentity>& id);

    /// Usage when `id` is one of the inputs: writing the output
    /// `output` would replace it. Ok for nullopt (a file that does not exist yet).
    Status checkNotInput(const std::string& output, const std::optional<FileIdentity>& id) const;

private:
    std::vector<std::pair<std::string, FileIdentity>> m_files;
};

}  // namespace octex::cli::detail
