// Private to cli/common: the one writer of stderr lines, so that messages from
// any thread and a progress bar drawn in place never garble each other.
#pragma once

#include <cstddef>
#include <mutex>
#include <string>

namespace octex::cli::detail {

/// Serialises writes to stderr. Thread-safe.
class StderrLine {
public:
    /// Whether stderr is a terminal (progress bars are drawn only then).
    StderrLine();

    bool isTerminal() const { return m_isTerminal; }

    /// Writes `text` and a newline, first erasing a progress bar if one is drawn
    /// (the bar reappears at its next redraw).
    void printLine(const std::string& text);

    /// Draws `text` (one line, no newline) in place of the current bar.
    void drawBar(const std::string& text);

    /// Erases the bar if one is drawn.
    void clearBar();

private:
    void clearBarLocked();

    const bool m_isTerminal;
    std::mutex m_mutex;
    std::size_t m_barWidth = 0;  // columns the drawn bar covers; 0 = none drawn
};

}  // namespace octex::cli::detail
