// A tool's outputs over octex::OutputFile, and their commit as a set.
#include "octex_cli/atomic_output.h"

#include <cstdio>

#include "input_files.h"

namespace octex::cli {

Result<std::unique_ptr<AtomicOutput>> AtomicOutput::create(const std::string& path, const detail::InputFiles& inputs) {
    OCTEX_ASSIGN_OR_RETURN(std::unique_ptr<OutputFile> file, OutputFile::create(path));
    OCTEX_RETURN_IF_ERROR(inputs.checkNotInput(path, file->existingTarget()));
    return std::unique_ptr<AtomicOutput>(new AtomicOutput(std::move(file), &inputs));
}

std::unique_ptr<AtomicOutput> AtomicOutput::toStdout() { return std::unique_ptr<AtomicOutput>(new AtomicOutput()); }

AtomicOutput::AtomicOutput(std::unique_ptr<OutputFile> file, const detail::InputFiles* inputs)
    : m_file(std::move(file)), m_inputs(inputs), m_name(m_file->name()), m_stdout(stdout, m_name) {}

AtomicOutput::AtomicOutput() : m_name("<stdout>"), m_stdout(stdout, m_name) {}

AtomicOutput::~AtomicOutput() = default;

Status AtomicOutput::write(const void* data, size_t n) {
    return m_file ? m_file->write(data, n) : m_stdout.write(data, n);
}

Status AtomicOutput::flush() { return m_file ? m_file->flush() : m_stdout.flush(); }

uint64_t AtomicOutput::bytesWritten() const { return m_file ? m_file->bytesWritten() : m_stdout.bytesWritten(); }

Status AtomicOutput::finish() { return m_file ? m_file->finish() : m_stdout.flush(); }

Status AtomicOutput::checkNotInput() const {
    return m_file ? m_inputs->checkNotInput(m_name, m_file->existingTarget()) : Status::ok();
}

Status AtomicOutput::commit() { return commitAll({this}); }

Status commitAll(const std::vector<AtomicOutput*>& outputs) {
    // Every output written and closed, none an input, before any is renamed: on
    // a failure the destructors remove every temporary and no final path changes.
    for (AtomicOutput* out : outputs) OCTEX_RETURN_IF_ERROR(out->finish());
    for (AtomicOutput* out : outputs) OCTEX_RETURN_IF_ERROR(out->checkNotInput());
    for (AtomicOutput* out : outputs)
        if (out->m_file) OCTEX_RETURN_IF_ERROR(out->m_file->commit());
    return Status::ok();
}

}  // namespace octex::cli
