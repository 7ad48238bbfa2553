// What a tool's body receives from Command::run(): the common flags' values,
// messages on stderr, inputs and outputs opened by the conventions of
// DESIGN.md §11, progress bars, and the gate-failure exit.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "octex/status.h"
#include "octex/stream.h"
#include "octex_cli/atomic_output.h"
#include "octex_cli/progress.h"

namespace octex::cli {

namespace detail {
class InputFiles;
class StderrLine;
}  // namespace detail

/// How much a tool says on stderr. Errors are always printed.
enum class Verbosity {
    Quiet,    ///< -q: errors only, no progress bars
    Normal,   ///< warnings, errors and progress bars
    Verbose,  ///< -v: also info() messages
};

/// The run-time state of one tool invocation. Messages may be printed from any
/// thread; the rest is for the thread running the body.
class Context {
public:
    /// `threads`: the --threads value (0 = all cores); `json`: --json was given.
    Context(std::string toolName, Verbosity verbosity, unsigned threads, bool json);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    const std::string& toolName() const { return m_toolName; }
    Verbosity verbosity() const { return m_verbosity; }
    /// The --threads value as given: 0 means all cores. Always 0 for a tool
    /// that did not call Command::addThreads().
    unsigned threads() const { return m_threads; }
    /// Whether --json asked for a machine-readable report (see json_report.h).
    bool json() const { return m_json; }

    /// `TOOL: error: MESSAGE` on stderr, whatever the verbosity. Does not
    /// change the exit code: that comes from the Status the body returns.
    void error(const std::string& message) const;
    /// `TOOL: warning: MESSAGE` on stderr, unless -q.
    void warn(const std::string& message) const;
    /// `TOOL: MESSAGE` on stderr, only with -v (stage summaries, statistics).
    void info(const std::string& message) const;

    /// Records that a gate (`--max-rmse`, `--max-ratio`) failed and prints
    /// `TOOL: gate failed: MESSAGE` on stderr, whatever the verbosity. The body
    /// carries on (finishes and commits its outputs, prints its report) and
    /// returns Status::ok(); run() then exits with kExitGate. An error Status
    /// returned by the body takes precedence.
    void failGate(const std::string& message);
    bool gateFailed() const { return m_gateFailed; }

    /// Opens an input: "-" is stdin, named "<stdin>"; anything else a path,
    /// named by that path in messages. Either is recorded as an input (noteInput).
    ///  - Usage when `path` is "-" and `binary` and stdin is a
    ///    terminal ("refusing to read binary data from a terminal"), or when
    ///    stdin was already opened (at most one input may be "-").
    ///  - Io naming the path and the system's reason when it cannot be opened
    ///    or is a directory.
    /// `binary` false is for text inputs (oct-sample's points) that a user may
    /// type at a terminal.
    Result<std::unique_ptr<InputStream>> openInput(const std::string& path, bool binary = true);

    /// Records a file the run reads by a path it did not open through
    /// openInput(): a model's buffers and maps, a texture or a camera file
    /// opened by the library. No output may replace it (openOutput, commit).
    /// A path that does not exist is ignored.
    void noteInput(const std::string& path);

    /// Opens an output: "-" is stdout, anything else a path written atomically
    /// (AtomicOutput). Call commit() (or commitAll()) on it before returning
    /// success: an output dropped uncommitted is discarded. Open outputs after
    /// the inputs are known, so a clash is found before the work.
    ///  - Usage when `path` is empty; when it is "-" and `binary`
    ///    and stdout is a terminal ("refusing to write binary data to a
    ///    terminal; use -o FILE"), or stdout was already opened; when it names
    ///    a file the run reads (openInput, noteInput), by any path or link.
    ///  - Io naming the path when its temporary file cannot be created.
    /// Opening "-" makes stdoutCarriesData() true.
    Result<std::unique_ptr<AtomicOutput>> openOutput(const std::string& path, bool binary);

    /// Whether an output has been opened on stdout, so text and JSON reports
    /// must go to stderr instead (DESIGN.md §11).
    bool stdoutCarriesData() const { return m_stdoutOpened; }

    /// A progress bar for one stage of `total` units (0: unknown). It draws
    /// only when stderr is a terminal and the verbosity is not Quiet.
    Progress progress(const std::string& label, uint64_t total);

private:
    void print(const std::string& text) const;

    const std::string m_toolName;
    const Verbosity m_verbosity;
    const unsigned m_threads;
    const bool m_json;
    std::unique_ptr<detail::StderrLine> m_stderr;
    std::unique_ptr<detail::InputFiles> m_inputs;
    bool m_gateFailed = false;
    bool m_stdinOpened = false;
    bool m_stdoutOpened = false;
};

}  // namespace octex::cli
