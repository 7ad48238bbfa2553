// TileCache: the decoded tiles of an open .octr, shared by its look-up sessions (internal).
//
// A look-up asks for a tile at most once per session between releases (the
// session keeps what it was given), so the cache's work is one pin per tile
// a session meets. A pin of a resident tile takes no lock: each tile has a
// slot holding the decoded tile's address and a count of the sessions
// pinning it. The pin raises the count, then reads the address; an eviction
// clears the address, then reads the count, and evicts only at 0, putting the
// address back otherwise. Both in sequentially consistent order, one of the
// two sees the other: a pinned tile is never freed. Loads and evictions take
// the lock; a tile is decoded outside it, so other threads' look-ups go on.
// Eviction is the clock (second-chance) order: a tile pinned since the hand
// last passed it is kept one more turn, a pinned tile is never evicted.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "octex/octr_file.h"
#include "octr_tile.h"

namespace octex::octr {

class TileCache {
public:
    /// Decodes tile `tile` (verified), or says why not.
    using Decode = std::function<Result<std::shared_ptr<const DecodedTile>>(uint32_t tile)>;

    /// A cache of tiles 0..tiles-1 keeping about `budgetBytes` of decoded tiles.
    TileCache(uint32_t tiles, size_t budgetBytes);

    /// Tile `tile`, resident and pinned for the caller until unpin(tile):
    /// decoded with `decode` when it is not resident. `hit` says whether it was.
    Result<const DecodedTile*> pin(uint32_t tile, const Decode& decode, bool& hit);
    /// Lets go of one pin of `tile`.
    void unpin(uint32_t tile);
    /// Evicts what the budget calls for, if the last eviction was stopped by
    /// pinned tiles (a session calls it after letting go of its pins).
    void trim();
    /// Adds `n` requests answered without a load (the sessions count their own).
    void addHits(uint64_t n) { m_hits.fetch_add(n, std::memory_order_relaxed); }

    OctrCacheStats stats() const;

private:
    struct Slot {
        std::atomic<const DecodedTile*> tile{nullptr};  // resident, or nullptr
        std::atomic<uint32_t> pins{0};                  // pins held by sessions
        std::atomic<bool> referenced{false};            // pinned since the clock hand passed
    };

    // Takes the lock, counting the times it had to wait for it.
    std::unique_lock<std::mutex> lock() const;
    // Evicts unpinned tiles until the resident ones fit the budget or none can go (under the lock).
    void evictOverBudget();

    size_t m_budget;
    std::unique_ptr<Slot[]> m_slots;
    mutable std::mutex m_mutex;
    // Under m_mutex: the owners of the resident tiles, the clock, the counters.
    std::vector<std::shared_ptr<const DecodedTile>> m_owners;
    std::vector<uint32_t> m_resident;  // the clock's order
    size_t m_hand = 0;
    OctrCacheStats m_stats;
    std::atomic<uint64_t> m_hits{0};
    std::atomic<bool> m_overBudget{false};  // the last eviction left more than the budget resident
    mutable std::atomic<uint64_t> m_lockAcquisitions{0}, m_lockWaits{0};
};

}  // namespace octex::octr
