#pragma once
// Every connected arrangement of N robots up to translation (docs/method.md §11: the nodes of G_P),
// under a layout's link relation: fixed polyplets. Each arrangement is translated so its
// smallest x and y are 0 and packed into a 128-bit key (bit y*B + x for a B x B box that
// holds any connected arrangement of N robots). Nodes are numbered in key order; a hash
// table finds a key's node.
//
// Up to turns (without North, docs/method.md §10): one node per class of arrangements under
// quarter turns and translation, keyed by the smallest of the keys of its (up to 4) turns.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/cell.hpp"
#include "core/layout.hpp"

namespace swarmform::global {

__extension__ typedef unsigned __int128 ArrangementKey;

class ArrangementSpace {
 public:
  // Enumerates every connected arrangement of `robots` robots (Redelmeier's method: each
  // arrangement is produced once). Throws InputError when the box does not fit 128 bits.
  // With up_to_turns only the smallest key of each class under quarter turns is kept (the
  // layout's link relation must be closed under a quarter turn).
  static ArrangementSpace enumerate(const core::Layout& layout, int robots, bool up_to_turns = false);
  // From a given sorted, duplicate-free key list (the brute-force test path).
  static ArrangementSpace from_keys(const core::Layout& layout, int robots, std::vector<ArrangementKey> keys,
                                    bool up_to_turns = false);
  // The side of the box every arrangement of `robots` robots fits in: reach*(N-1)+1.
  static int box_side_for(const core::Layout& layout, int robots);
  static int max_robots(const core::Layout& layout);

  int robots() const { return robots_; }
  int box_side() const { return box_; }
  std::size_t size() const { return keys_.size(); }
  ArrangementKey key(std::size_t node) const { return keys_[node]; }
  const std::vector<ArrangementKey>& keys() const { return keys_; }

  bool up_to_turns() const { return turns_; }
  // The node's key: encode() with North; without it the smallest key of the turns of the
  // cells, `turns` (if given) set to the smallest k whose turn gives it, and `bit` (if given,
  // with `which` >= 0) to the bit of cells[which] in that key.
  std::optional<ArrangementKey> node_key(const core::Cell* cells, int count, int* turns = nullptr, int which = -1,
                                         int* bit = nullptr) const;
  std::optional<ArrangementKey> node_key(const std::vector<core::Cell>& cells) const {
    return node_key(cells.data(), static_cast<int>(cells.size()));
  }
  // node_key with every cell's robot number in the node's numbering: numbers[i] for cells[i]
  // (robots are numbered in the key's bit order).
  std::optional<ArrangementKey> numbered_node_key(const core::Cell* cells, int count, std::uint8_t* numbers) const;
  // The number of the robot at bit `bit` of a node's key: the set bits below it.
  static int robot_at_bit(ArrangementKey key, int bit);
  // How many arrangements up to translation a node stands for: 1 with North; without it
  // the number of distinct turns (1, 2 or 4).
  int orbit_size(std::size_t node) const;

  // The node of a key, or nullopt.
  std::optional<std::uint32_t> find(ArrangementKey key) const;
  // Finds many keys at once, overlapping their memory accesses; kMissing for a key not found.
  static constexpr std::uint32_t kMissing = 0xFFFFFFFFu;
  void find_many(const ArrangementKey* keys, std::size_t count, std::uint32_t* nodes) const;
  // Translates the cells to smallest x and y 0 and packs them; nullopt when they do not fit
  // the box (then they cannot be a connected arrangement of this size).
  std::optional<ArrangementKey> encode(const core::Cell* cells, int count) const;
  std::optional<ArrangementKey> encode(const std::vector<core::Cell>& cells) const {
    return encode(cells.data(), static_cast<int>(cells.size()));
  }
  // The cells of a key in bit order (y ascending, then x ascending); `out` holds robots().
  void decode(ArrangementKey key, core::Cell* out) const;
  std::vector<core::Cell> cells(std::size_t node) const;

  std::size_t memory_bytes() const;

 private:
  ArrangementSpace(int robots, int box, std::vector<ArrangementKey> keys, bool up_to_turns);
  void build_index();
  // The bit of cells[which] once the cells are translated so their smallest x and y are 0.
  int bit_of(const core::Cell* cells, int count, int which) const;

  int robots_ = 0;
  int box_ = 0;
  std::vector<ArrangementKey> keys_;
  std::vector<std::uint32_t> table_;  // open addressing: node + 1, 0 = empty
  std::uint64_t mask_ = 0;
  bool turns_ = false;
};

// The symmetric neighbour offsets of the link relation (O and -O, without duplicates).
std::vector<core::Offset> link_neighbour_offsets(const core::Layout& layout);

}  // namespace swarmform::global
