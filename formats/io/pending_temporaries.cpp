// A list a signal handler can walk: nodes are only ever added at the head and
// never freed; a node taken off the list is marked dead and reused later.
#include "pending_temporaries.h"

#include <unistd.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <mutex>

namespace octex::pending_temporaries {

struct Entry {
    std::atomic<bool> live{false};
    std::unique_ptr<char[]> path;  // NUL-terminated
    size_t capacity = 0;
    Entry* next = nullptr;
};

namespace {

static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler reads the flags");
static_assert(std::atomic<Entry*>::is_always_lock_free, "a signal handler reads the list");

std::atomic<Entry*> g_head{nullptr};
std::mutex g_mutex;  // orders add() and remove(); the handler never takes it

}  // namespace

Entry* add(const std::string& path) {
    std::lock_guard<std::mutex> lock(g_mutex);
    Entry* entry = nullptr;
    for (Entry* e = g_head.load(std::memory_order_acquire); e && !entry; e = e->next)
        if (!e->live.load(std::memory_order_relaxed) && e->capacity > path.size()) entry = e;
    if (!entry) {
        entry = new Entry;  // never freed: a handler may be walking the list
        entry->capacity = path.size() + 1;
        entry->path = std::make_unique<char[]>(entry->capacity);
        entry->next = g_head.load(std::memory_order_relaxed);
        std::memcpy(entry->path.get(), path.c_str(), path.size() + 1);
        entry->live.store(true, std::memory_order_release);
        g_head.store(entry, std::memory_order_release);
        return entry;
    }
    std::memcpy(entry->path.get(), path.c_str(), path.size() + 1);
    entry->live.store(true, std::memory_order_release);
    return entry;
}

void remove(Entry* entry) {
    if (!entry) return;
    std::lock_guard<std::mutex> lock(g_mutex);
    entry->live.store(false, std::memory_order_release);
}

void unlinkAll() noexcept {
    for (Entry* e = g_head.load(std::memory_order_acquire); e; e = e->next)
        if (e->live.load(std::memory_order_acquire)) ::unlink(e->path.get());
}

}  // namespace octex::pending_temporaries
