#pragma once
// Pairing of the new facets' sub-ridges in the two incremental 6-D hulls
// (epa_epsilon.cpp, hull_volume.cpp): every sub-ridge through the inserted
// point, keyed by its four other vertex ids packed in 16 bits each, must occur
// exactly twice. An open-addressing hash whose slots are invalidated by an
// epoch stamp, not cleared, so a round costs nothing for the table's size; a
// slot's key, value and stamp share one 16-byte record (one cache line).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace graspx::planner::internal {

class SubRidgeTable {
 public:
  static constexpr int kFirst = -1;  ///< Add: the key's first occurrence
  static constexpr int kThird = -2;  ///< Add: a third occurrence (not a ball)

  /// Starts a round of at most `n` keys.
  void Begin(size_t n) {
    size_t cap = 64;
    while (cap < 2 * n) cap <<= 1;
    if (slots_.size() < cap) slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    ++epoch_;
    unpaired_ = 0;
  }

  /// Records occurrence `r` of `key`: kFirst, the index of the key's first
  /// occurrence (the pair is complete), or kThird.
  int Add(uint64_t key, int r) {
    size_t slot = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 40) & mask_;
    while (true) {
      Slot& s = slots_[slot];
      if (s.stamp != epoch_) {
        s = Slot{key, r, epoch_};
        ++unpaired_;
        return kFirst;
      }
      if (s.key == key) {
        const int o = s.val;
        if (o < 0) return kThird;
        s.val = -1;
        --unpaired_;
        return o;
      }
      slot = (slot + 1) & mask_;
    }
  }

  /// Keys seen once only in this round.
  int unpaired() const { return unpaired_; }

 private:
  struct Slot {
    uint64_t key = 0;
    int val = 0;
    uint32_t stamp = 0;
  };
  std::vector<Slot> slots_;
  uint32_t epoch_ = 0;
  size_t mask_ = 0;
  int unpaired_ = 0;
};

}  // namespace graspx::planner::internal
