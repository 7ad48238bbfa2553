// TileCache: lock-free pins of resident tiles, loads and clock eviction under one lock.
#include "octr_tile_cache.h"

namespace octex::octr {

TileCache::TileCache(uint32_t tiles, size_t budgetBytes)
    : m_budget(budgetBytes), m_slots(std::make_unique<Slot[]>(tiles)), m_owners(tiles) {}

std::unique_lock<std::mutex> TileCache::lock() const {
    m_lockAcquisitions.fetch_add(1, std::memory_order_relaxed);
    std::unique_lock<std::mutex> held(m_mutex, std::try_to_lock);
    if (!held.owns_lock()) {
        m_lockWaits.fetch_add(1, std::memory_order_relaxed);
        held.lock();
    }
    return held;
}

Result<const DecodedTile*> TileCache::pin(uint32_t tile, const Decode& decode, bool& hit) {
    Slot& slot = m_slots[tile];
    slot.pins.fetch_add(1);  // sequentially consistent, as the eviction's reads (see the header)
    if (const DecodedTile* resident = slot.tile.load()) {
        slot.referenced.store(true, std::memory_order_relaxed);
        hit = true;
        return resident;
    }
    slot.pins.fetch_sub(1);
    hit = false;
    {
        std::unique_lock<std::mutex> held = lock();
        if (const DecodedTile* resident = slot.tile.load()) {  // loaded by another session meanwhile
            slot.pins.fetch_add(1);                            // under the lock, which evictions take: it stays
            slot.referenced.store(true, std::memory_order_relaxed);
            hit = true;
            return resident;
        }
    }
    // Decoded outside the lock; two sessions missing the same tile both
    // decode it, and the first to install it wins.
    OCTEX_ASSIGN_OR_RETURN(std::shared_ptr<const DecodedTile> decoded, decode(tile));
    std::unique_lock<std::mutex> held = lock();
    const DecodedTile* resident = slot.tile.load();
    if (!resident) {
        resident = decoded.get();
        m_stats.residentBytes += decoded->memoryBytes();
        ++m_stats.residentTiles;
        ++m_stats.tilesLoaded;
        m_owners[tile] = std::move(decoded);
        m_resident.push_back(tile);
        slot.tile.store(resident);
    }
    slot.pins.fetch_add(1);
    slot.referenced.store(true, std::memory_order_relaxed);
    evictOverBudget();
    return resident;
}

void TileCache::unpin(uint32_t tile) { m_slots[tile].pins.fetch_sub(1); }

void TileCache::trim() {
    if (!m_overBudget.load(std::memory_order_relaxed)) return;
    std::unique_lock<std::mutex> held = lock();
    evictOverBudget();
}

void TileCache::evictOverBudget() {
    // Two turns of the hand without an eviction end it: the first clears the
    // referenced marks it passes, so only pinned tiles are left.
    for (size_t passed = 0;
         m_stats.residentBytes > m_budget && m_resident.size() > 1 && passed < 2 * m_resident.size();) {
        if (m_hand >= m_resident.size()) m_hand = 0;
        const uint32_t tile = m_resident[m_hand];
        Slot& slot = m_slots[tile];
        if (slot.pins.load() > 0 || slot.referenced.exchange(false, std::memory_order_relaxed)) {
            ++m_hand;
            ++passed;
            continue;
        }
        const DecodedTile* resident = slot.tile.exchange(nullptr);
        if (slot.pins.load() > 0) {  // a session pinned it meanwhile: it read the address, so it stays
            slot.tile.store(resident);
            ++m_hand;
            ++passed;
            continue;
        }
        passed = 0;
        m_stats.residentBytes -= resident->memoryBytes();
        --m_stats.residentTiles;
        ++m_stats.evictions;
        m_owners[tile].reset();
        m_resident[m_hand] = m_resident.back();  // the hand now points at the moved tile
        m_resident.pop_back();
    }
    m_overBudget.store(m_stats.residentBytes > m_budget && m_resident.size() > 1, std::memory_order_relaxed);
}

OctrCacheStats TileCache::stats() const {
    OctrCacheStats s;
    {
        std::unique_lock<std::mutex> held(m_mutex);
        s = m_stats;
    }
    s.hits = m_hits.load(std::memory_order_relaxed);
    s.lockAcquisitions = m_lockAcquisitions.load(std::memory_order_relaxed);
    s.lockWaits = m_lockWaits.load(std::memory_order_relaxed);
    return s;
}

}  // namespace octex::octr
