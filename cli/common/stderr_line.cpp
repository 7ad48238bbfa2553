// Serialised stderr writes with an in-place progress bar.
#include "stderr_line.h"

#include <unistd.h>

#include <cstdio>

namespace octex::cli::detail {

StderrLine::StderrLine() : m_isTerminal(::isatty(STDERR_FILENO) == 1) {}

void StderrLine::printLine(const std::string& text) {
    std::lock_guard<std::mutex> lock(m_mutex);
    clearBarLocked();
    std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
}

void StderrLine::drawBar(const std::string& text) {
    std::lock_guard<std::mutex> lock(m_mutex);
    // Pad with spaces over the longer previous bar rather than relying on ANSI
    // erase sequences, which TERM=dumb terminals do not understand.
    const std::size_t width = text.size() > m_barWidth ? text.size() : m_barWidth;
    std::fprintf(stderr, "\r%-*s", static_cast<int>(width), text.c_str());
    std::fflush(stderr);
    m_barWidth = width;
}

void StderrLine::clearBar() {
    std::lock_guard<std::mutex> lock(m_mutex);
    clearBarLocked();
}

void StderrLine::clearBarLocked() {
    if (m_barWidth == 0) return;
    std::fprintf(stderr, "\r%*s\r", static_cast<int>(m_barWidth), "");
    std::fflush(stderr);
    m_barWidth = 0;
}

}  // namespace octex::cli::detail
