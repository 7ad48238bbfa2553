// InputFiles: identities compared by device and inode, so links and other names of a file count.
#include "input_files.h"

#include "octex_cli/exit_codes.h"

namespace octex::cli::detail {

void InputFiles::note(const std::string& name, const std::optional<FileIdentity>& id) {
    if (id) m_files.emplace_back(name, *id);
}

Status InputFiles::checkNotInput(const std::string& output, const std::optional<FileIdentity>& id) const {
    if (!id) return Status::ok();
    for (const auto& [name, input] : m_files)
        if (input == *id)
            return usageError(output + ": is " +
                              (name == output ? "also an input" : "the same file as the input " + name) +
                              " of this run: refusing to overwrite it");
    return Status::ok();
}

}  // namespace octex::cli::detail
