// An output file that appears complete or not at all (DESIGN.md §11): bytes go
// to a temporary file next to the final path, renamed over it by commit().
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "octex/status.h"
#include "octex/stream.h"

namespace octex::cli {

/// An OutputStream to a path or to stdout, from Context::openOutput().
///
/// To a path: the bytes go to `.NAME.tmp.PID.XXXXXX` in the same directory
/// (so the rename cannot cross file systems), created with the permissions a
/// new file would get (0666 less the umask). commit() renames it over the
/// final path; until then an existing file at that path is untouched, and an
/// AtomicOutput destroyed uncommitted (an error, an exception) removes its
/// temporary file. A killed process may leave the hidden temporary behind,
/// never a partial file under the final name.
///
/// To stdout: written through; commit() flushes. Bytes already written to a
/// pipe cannot be taken back.
///
/// Not thread-safe: one writer at a time.
class AtomicOutput final : public OutputStream {
public:
    /// Creates the temporary file for `path`. Io naming `path` when `path` is a
    /// directory or the temporary cannot be created (a missing or read-only
    /// directory). Reads the process umask the first time it is called:
    /// call it before starting threads that create files.
    static Result<std::unique_ptr<AtomicOutput>> create(const std::string& path);

    /// Writes to stdout, named "<stdout>" in messages.
    static std::unique_ptr<AtomicOutput> toStdout();

    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    /// Removes the temporary file unless committed.
    ~AtomicOutput() override;

    /// Io on a failed write (a full disk); Internal after commit() was called.
    Status write(const void* data, size_t n) override;
    /// Io on failure; Internal after commit() was called.
    Status flush() override;
    uint64_t bytesWritten() const override { return m_stream.bytesWritten(); }

    /// Flushes, closes and renames the temporary file to the final path (to
    /// stdout: flushes). Io naming the final path on any failure, after which
    /// the temporary file is gone and the final path untouched. A second call
    /// after a successful one returns ok and does nothing; after a failed one,
    /// Internal. Not synced to disk: the rename protects
    /// against failed runs, not against power loss.
    Status commit();

    /// The final path, or "<stdout>".
    const std::string& name() const { return m_name; }

private:
    AtomicOutput(std::FILE* file, std::string name, std::string tempPath);
    enum class State { Open, Committed, Discarded };
    Status notOpen() const;
    void discard();

    std::FILE* m_file;        // null once closed
    const std::string m_name;
    const std::string m_tempPath;  // empty for stdout
    FileOutputStream m_stream;
    State m_state = State::Open;
};

}  // namespace octex::cli
