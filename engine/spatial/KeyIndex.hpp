#pragma once
// The one hash table of the engine's voxel grids: 64-bit keys (spatial::packVoxel) to dense
// indices 0, 1, 2, ... in the order keys were first inserted. Open addressing with linear
// probing; each slot holds its key and index together, so a lookup costs one cache line
// (std::unordered_map costs a bucket, a node and a division). Grows by doubling at a load of
// 1/2. Keys are arbitrary 64-bit values; a lookup never allocates. Not thread-safe for
// writing; const lookups may run concurrently.
//
//   KeyIndex index;
//   auto [i, added] = index.insert(packVoxel(x, y, z));   // i: the key's dense index
//   if (index.find(key) == KeyIndex::kNone) ...
#include <cstdint>
#include <utility>
#include <vector>

namespace traverse::spatial {

// splitmix64's finaliser: spreads neighbouring voxel keys over the table.
inline std::uint64_t mixKey(std::uint64_t k) {
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ull;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebull;
  return k ^ (k >> 31);
}

class KeyIndex {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  KeyIndex() = default;
  explicit KeyIndex(std::size_t expected) { reserve(expected); }

  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }
  // The keys by index (insertion order).
  const std::vector<std::uint64_t>& keys() const { return keys_; }

  // The index of `key`, or kNone.
  std::uint32_t find(std::uint64_t key) const {
    if (slots_.empty()) return kNone;
    for (std::uint64_t h = mixKey(key) & mask_;; h = (h + 1) & mask_) {
      const Slot& s = slots_[h];
      if (s.index == kNone || s.key == key) return s.index;
    }
  }
  // The index of `key`, added as index size() when it is new (second: true then).
  std::pair<std::uint32_t, bool> insert(std::uint64_t key) {
    if (2 * (keys_.size() + 1) > slots_.size()) rehash(slots_.empty() ? 64 : 2 * slots_.size());
    std::uint64_t h = mixKey(key) & mask_;
    for (;; h = (h + 1) & mask_) {
      const Slot& s = slots_[h];
      if (s.index == kNone) break;
      if (s.key == key) return {s.index, false};
    }
    const auto index = static_cast<std::uint32_t>(keys_.size());
    slots_[h] = {key, index};
    keys_.push_back(key);
    return {index, true};
  }
  // Room for `n` keys without growing.
  void reserve(std::size_t n) {
    std::size_t slots = 64;
    while (slots < 2 * n) slots *= 2;
    if (slots > slots_.size()) rehash(slots);
    keys_.reserve(n);
  }
  // Empties it, keeping its room (a table reused per sweep allocates once).
  void clear() {
    if (8 * keys_.size() < slots_.size()) {
      for (const std::uint64_t key : keys_) slots_[slotOf(key)] = Slot{};
    } else {
      slots_.assign(slots_.size(), Slot{});
    }
    keys_.clear();
  }
  // Removes `key` (present) and gives its index to the last key, so indices stay dense: the
  // caller moves its own entry `size()` (before the call, minus one) to the returned index.
  std::uint32_t eraseMovingLast(std::uint64_t key) {
    std::uint64_t hole = slotOf(key);
    const std::uint32_t freed = slots_[hole].index;
    // Backward-shift deletion: later entries of the probe run move up into the hole when
    // their home slot allows it, so no tombstones are needed.
    for (std::uint64_t h = (hole + 1) & mask_; slots_[h].index != kNone; h = (h + 1) & mask_) {
      const std::uint64_t home = mixKey(slots_[h].key) & mask_;
      if (((h - home) & mask_) >= ((h - hole) & mask_)) {
        slots_[hole] = slots_[h];
        hole = h;
      }
    }
    slots_[hole] = Slot{};
    const auto last = static_cast<std::uint32_t>(keys_.size() - 1);
    if (freed != last) {
      keys_[freed] = keys_[last];
      slots_[slotOf(keys_[freed])].index = freed;
    }
    keys_.pop_back();
    return freed;
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t index = kNone;
  };
  std::uint64_t slotOf(std::uint64_t key) const {  // the slot of a present key
    std::uint64_t h = mixKey(key) & mask_;
    while (slots_[h].key != key || slots_[h].index == kNone) h = (h + 1) & mask_;
    return h;
  }
  void rehash(std::size_t slots) {
    slots_.assign(slots, Slot{});
    mask_ = slots - 1;
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      std::uint64_t h = mixKey(keys_[i]) & mask_;
      while (slots_[h].index != kNone) h = (h + 1) & mask_;
      slots_[h] = {keys_[i], static_cast<std::uint32_t>(i)};
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<Slot> slots_;
  std::uint64_t mask_ = 0;
};

}  // namespace traverse::spatial
