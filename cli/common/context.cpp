// The body's view of one tool run: messages, inputs, outputs, progress, gates.
#include "octex_cli/context.h"

#include <unistd.h>

#include <cstdio>

#include "input_files.h"
#include "octex/input_file.h"
#include "octex_cli/exit_codes.h"
#include "stderr_line.h"

namespace octex::cli {

Context::Context(std::string toolName, Verbosity verbosity, unsigned threads, bool json)
    : m_toolName(std::move(toolName)),
      m_verbosity(verbosity),
      m_threads(threads),
      m_json(json),
      m_stderr(std::make_unique<detail::StderrLine>()),
      m_inputs(std::make_unique<detail::InputFiles>()) {}

Context::~Context() = default;

void Context::print(const std::string& text) const { m_stderr->printLine(m_toolName + ": " + text); }

void Context::error(const std::string& message) const { print("error: " + message); }

void Context::warn(const std::string& message) const {
    if (m_verbosity != Verbosity::Quiet) print("warning: " + message);
}

void Context::info(const std::string& message) const {
    if (m_verbosity == Verbosity::Verbose) print(message);
}

void Context::failGate(const std::string& message) {
    m_gateFailed = true;
    print("gate failed: " + message);
}

Result<std::unique_ptr<InputStream>> Context::openInput(const std::string& path, bool binary) {
    if (path != "-") {
        noteInput(path);
        OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<InputFile> file, InputFile::open(path));
        return std::unique_ptr<InputStream>(std::move(file));
    }
    if (m_stdinOpened) return usageError("stdin ('-') given as more than one input");
    if (binary && ::isatty(STDIN_FILENO) == 1) return usageError("refusing to read binary data from a terminal");
    m_stdinOpened = true;
    m_inputs->note("<stdin>", regularFileIdentity(STDIN_FILENO));
    return std::unique_ptr<InputStream>(new FileInputStream(stdin, "<stdin>"));
}

void Context::noteInput(const std::string& path) {
    if (path != "-") m_inputs->note(path, regularFileIdentity(path));
}

Result<std::unique_ptr<AtomicOutput>> Context::openOutput(const std::string& path, bool binary) {
    if (path.empty()) return usageError("an output path is empty");
    if (path != "-") return AtomicOutput::create(path, *m_inputs);
    if (m_stdoutOpened) return usageError("stdout ('-') given as more than one output");
    if (binary && ::isatty(STDOUT_FILENO) == 1)
        return usageError("refusing to write binary data to a terminal; use -o FILE");
    m_stdoutOpened = true;
    return AtomicOutput::toStdout();
}

Progress Context::progress(const std::string& label, uint64_t total) {
    const bool draw = m_stderr->isTerminal() && m_verbosity != Verbosity::Quiet;
    return Progress(draw ? m_stderr.get() : nullptr, label, total);
}

}  // namespace octex::cli
