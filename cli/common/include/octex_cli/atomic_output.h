// A tool's output (DESIGN.md §11): a file that appears complete or not at all
// (octex::OutputFile), or stdout; and the commit of a run's outputs as a set.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "octex/output_file.h"
#include "octex/status.h"
#include "octex/stream.h"

namespace octex::cli {

namespace detail {
class InputFiles;
}
class AtomicOutput;

/// Commits a run's outputs as a set: finishes every one (every byte written
/// and closed), checks none is one of the run's inputs, and only then renames
/// each into place. On a failure none is renamed (their temporaries are
/// removed when the outputs are destroyed); the first error is returned.
Status commitAll(const std::vector<AtomicOutput*>& outputs);

/// An OutputStream to a path or to stdout, from Context::openOutput().
///
/// To a path: an OutputFile (symbolic links followed, devices and FIFOs written
/// directly, anything else through a temporary renamed into place by commit()).
/// An AtomicOutput destroyed uncommitted (an error, an exception) removes its
/// temporary file; a signal that kills the tool removes it too (Command::run).
///
/// To stdout: written through; commit() flushes. Bytes already written to a
/// pipe cannot be taken back.
///
/// Not thread-safe: one writer at a time.
class AtomicOutput final : public OutputStream {
public:
    /// Io naming `path` as OutputFile::create; Usage when the path names one of
    /// `inputs` (it would replace a file the run reads).
    static Result<std::unique_ptr<AtomicOutput>> create(const std::string& path, const detail::InputFiles& inputs);

    /// Writes to stdout, named "<stdout>" in messages.
    static std::unique_ptr<AtomicOutput> toStdout();

    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    ~AtomicOutput() override;

    /// Io on a failed write (a full disk).
    Status write(const void* data, size_t n) override;
    Status flush() override;
    uint64_t bytesWritten() const override;

    /// Writes out and closes the file without renaming it into place
    /// (OutputFile::finish); stdout: flushes. commitAll() finishes every output
    /// before it renames any. A file is closed by it, so a run writing many
    /// files (a turntable's frames) finishes each when written.
    Status finish();

    /// commitAll({this}): finishes, checks again that the output is not one of
    /// the run's inputs (some are known only after the output was opened), and
    /// renames the file into place. Io (Usage for an input) naming the
    /// final path, after which the final path is untouched. A second call after
    /// a successful one returns ok.
    Status commit();

    /// The path as given, or "<stdout>".
    const std::string& name() const { return m_name; }

private:
    friend Status commitAll(const std::vector<AtomicOutput*>& outputs);
    AtomicOutput(std::unique_ptr<OutputFile> file, const detail::InputFiles* inputs);
    Status checkNotInput() const;
    AtomicOutput();

    std::unique_ptr<OutputFile> m_file;  // null: stdout
    const detail::InputFiles* m_inputs = nullptr;
    const std::string m_name;
    FileOutputStream m_stdout;
};

}  // namespace octex::cli
