// The stderr progress bar: rate-limited, thread-safe, silent off a terminal.
#include "octex_cli/progress.h"

#include <chrono>
#include <cstdio>

#include "stderr_line.h"

namespace octex::cli {
namespace {

constexpr int64_t kRedrawIntervalNs = 100'000'000;  // ~10 Hz
constexpr int kBarColumns = 30;
constexpr std::size_t kMaxLabelColumns = 32;

int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

Progress::Progress(detail::StderrLine* line, std::string label, uint64_t total)
    : m_line(line),
      m_label(label.substr(0, kMaxLabelColumns)),
      m_total(total),
      m_nextDrawNs(nowNs() + kRedrawIntervalNs) {}  // a stage shorter than that never flashes a bar

Progress::~Progress() { finish(); }

void Progress::update(uint64_t done) {
    uint64_t seen = m_done.load(std::memory_order_relaxed);
    while (done > seen && !m_done.compare_exchange_weak(seen, done, std::memory_order_relaxed)) {
    }
    maybeDraw();
}

void Progress::advance(uint64_t units) {
    m_done.fetch_add(units, std::memory_order_relaxed);
    maybeDraw();
}

void Progress::finish() {
    if (!m_line) return;
    std::lock_guard<std::mutex> lock(m_drawMutex);
    if (m_finished) return;
    m_finished = true;
    m_line->clearBar();
}

void Progress::maybeDraw() {
    if (!m_line) return;
    const int64_t now = nowNs();
    int64_t next = m_nextDrawNs.load(std::memory_order_relaxed);
    // One thread wins each redraw slot; the others return at once.
    if (now < next || !m_nextDrawNs.compare_exchange_strong(next, now + kRedrawIntervalNs, std::memory_order_relaxed))
        return;
    std::lock_guard<std::mutex> lock(m_drawMutex);
    if (!m_finished) m_line->drawBar(render(m_done.load(std::memory_order_relaxed)));
}

std::string Progress::render(uint64_t done) const {
    char text[128];
    if (m_total == 0) {
        std::snprintf(text, sizeof text, "%s %llu", m_label.c_str(), static_cast<unsigned long long>(done));
        return text;
    }
    const double fraction = done >= m_total ? 1.0 : static_cast<double>(done) / m_total;
    const int filled = static_cast<int>(fraction * kBarColumns);
    std::string bar(filled, '#');
    bar.resize(kBarColumns, '.');
    std::snprintf(text, sizeof text, "%s [%s] %3d%%", m_label.c_str(), bar.c_str(), static_cast<int>(fraction * 100));
    return text;
}

}  // namespace octex::cli
