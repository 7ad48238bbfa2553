// A progress bar on stderr (DESIGN.md §11), drawn only when stderr is a
// terminal and the tool is not -q: with stderr redirected it prints nothing.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace octex::cli {

namespace detail {
class StderrLine;
}

/// One stage's progress, from Context::progress(). Redraws in place with `\r`
/// at most about ten times a second, first after a tenth of a second (a quick
/// stage shows nothing), and erases itself on finish() or
/// destruction. Messages from Context::warn()/info() erase it first and it
/// reappears at the next redraw.
///
/// Thread safety: update(), advance() and finish() may be called concurrently
/// from any thread (a library's worker threads); updates between redraws cost
/// one atomic operation.
class Progress {
public:
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    /// Erases the bar (finish()).
    ~Progress();

    /// Reports `done` units of the total done. The bar never goes backwards: a
    /// smaller value than one already reported (from a slower thread) is ignored.
    void update(uint64_t done);

    /// Adds `units` to the units done.
    void advance(uint64_t units = 1);

    /// Erases the bar; later updates draw nothing.
    void finish();

private:
    friend class Context;
    /// `line` null: a silent progress (stderr not a terminal, or -q). `total` 0:
    /// unknown, the bar shows the count alone.
    Progress(detail::StderrLine* line, std::string label, uint64_t total);

    void maybeDraw();
    std::string render(uint64_t done) const;

    detail::StderrLine* const m_line;
    const std::string m_label;
    const uint64_t m_total;
    std::atomic<uint64_t> m_done{0};
    std::atomic<int64_t> m_nextDrawNs;  // steady-clock time of the next allowed redraw
    std::mutex m_drawMutex;             // orders redraws against finish()
    bool m_finished = false;            // guarded by m_drawMutex
};

}  // namespace octex::cli
