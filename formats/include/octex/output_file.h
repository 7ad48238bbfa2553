// Output files that appear complete or not at all (DESIGN.md §11).
//
// Every file an octex tool or the formats library writes goes through
// OutputFile: the bytes go to a hidden temporary file beside the target,
// renamed over it once they are all written and closed. A failed run leaves
// no partial file under the final name and an existing file there untouched.
//
// What the path names decides how it is written:
//  - a symbolic link is followed to its final target, which is replaced (the
//    link stays a link, as with the shell's `>`);
//  - a character or block device, a FIFO or a socket is written directly, with
//    no temporary and no rename (`-o /dev/null` works, a FIFO's reader gets the
//    bytes as they are written);
//  - anything else (a regular file, a name that does not exist yet) through
//    the temporary `.NAME.tmp.PID.XXXXXX` in the target's folder (NAME cut so
//    the whole stays within 255 bytes).
//
// Temporaries not yet renamed are listed for removeTemporaryOutputs(), which
// a program calls from its signal handlers: tools interrupted by SIGINT,
// SIGTERM, SIGHUP and the like leave nothing behind. SIGKILL cannot be caught:
// its leftovers are recognisable by their name, hidden, and never end in the
// target's extension.
#pragma once

#include <sys/types.h>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "octex/status.h"
#include "octex/stream.h"

namespace octex {

namespace pending_temporaries {
struct Entry;
}

/// A file's identity (device and inode), to tell whether two paths are one file.
struct FileIdentity {
    dev_t device = 0;
    ino_t inode = 0;
    bool operator==(const FileIdentity& o) const { return device == o.device && inode == o.inode; }
};

/// The identity of the regular file `path` names, following symbolic links;
/// nullopt when it does not exist, cannot be examined or is not a regular file
/// (a device or a FIFO is written in place, never replaced by an output).
std::optional<FileIdentity> regularFileIdentity(const std::string& path);

/// The same for an open file descriptor (stdin).
std::optional<FileIdentity> regularFileIdentity(int fd);

/// One output file. Not thread-safe: one writer at a time.
class OutputFile final : public OutputStream {
public:
    /// Prepares `path` for writing (see above). Failures, naming `path`:
    ///  - InvalidArgument: `path` is empty;
    ///  - Io: it is a directory, a symbolic link loop, or the temporary (or the
    ///    device) cannot be opened: a missing or read-only folder.
    /// Reads the process umask the first time it is called (newFileMode()):
    /// call it before starting threads that create files.
    static Result<std::unique_ptr<OutputFile>> create(const std::string& path);

    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    /// Removes the temporary file unless committed.
    ~OutputFile() override;

    /// Io naming the path on a failed write (a full disk); Internal once
    /// finished or discarded.
    Status write(const void* data, size_t n) override;
    Status flush() override;
    uint64_t bytesWritten() const override { return m_written; }

    /// Writes out and closes the file (every byte accepted by the system, or
    /// Io naming the path), without renaming it into place yet: a run writing
    /// several files finishes them all, then commits them all, so that a
    /// failure leaves none. On failure the temporary is removed. A second
    /// call does nothing.
    Status finish();

    /// finish(), then renames the temporary over the target. Io naming the
    /// path on failure, after which the temporary is gone and the target
    /// untouched. A second call after a successful one returns ok.
    Status commit();

    /// Removes the temporary; later writes fail. A direct target (a device, a
    /// FIFO) keeps what was written: bytes sent cannot be taken back.
    void discard();

    /// The path as given, for messages.
    const std::string& name() const { return m_name; }
    /// Whether the target is written directly (a device, a FIFO, a socket).
    bool direct() const { return m_temporary.empty(); }
    /// The target's identity when it existed as a regular file as the output was created.
    const std::optional<FileIdentity>& existingTarget() const { return m_existing; }

private:
    OutputFile(std::FILE* file, std::string name, std::string target, std::string temporary,
               pending_temporaries::Entry* pending, std::optional<FileIdentity> existing);
    enum class State { Open, Finished, Committed, Discarded };
    Status closeFile();

    std::FILE* m_file;  // null once closed
    const std::string m_name;
    const std::string m_target;             // the path after following symbolic links
    const std::string m_temporary;          // empty: written directly
    pending_temporaries::Entry* m_pending;  // the temporary's entry in the signal handler's list
    const std::optional<FileIdentity> m_existing;
    uint64_t m_written = 0;
    State m_state = State::Open;
};

/// Writes `n` bytes to `path` through an OutputFile and commits it.
Status writeFileAtomically(const std::string& path, const void* data, size_t n);

/// Removes every temporary an OutputFile has created and not yet renamed or
/// removed. Async-signal-safe (it only calls unlink): for signal handlers.
void removeTemporaryOutputs() noexcept;

}  // namespace octex
