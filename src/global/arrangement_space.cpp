#include "global/arrangement_space.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "support/input_error.hpp"

namespace swarmform::global {

using support::InputError;
using core::Cell;
using core::Layout;
using core::Offset;

namespace {

std::uint64_t hash_key(ArrangementKey key) {
  std::uint64_t lo = static_cast<std::uint64_t>(key), hi = static_cast<std::uint64_t>(key >> 64);
  std::uint64_t h = lo * 0x9E3779B97F4A7C15ULL ^ (hi + 0x632BE59BD9B4E019ULL) * 0xC2B2AE3D27D4EB4FULL;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 32;
  return h;
}

int layout_reach(const Layout& layout) {
  int r = 0;
  for (auto o : layout.offsets()) r = std::max({r, std::abs(o.x), std::abs(o.y)});
  return r;
}

// Redelmeier's enumeration of fixed polyplets on the grid with the given neighbour offsets:
// cells are numbered on a grid whose first allowed cell (the origin) is the smallest cell
// of each arrangement in (y, x) order, so each arrangement is produced exactly once.
class Redelmeier {
 public:
  Redelmeier(const std::vector<Offset>& neighbours, int robots, int reach)
      : robots_(robots), span_((robots - 1) * reach), side_(2 * span_ + 1 + 2 * reach), margin_(reach) {
    for (auto o : neighbours) steps_.push_back(o.y * side_ + o.x);
    seen_.assign(static_cast<std::size_t>(side_) * (span_ + 1 + 2 * reach), 0);
    cells_.resize(static_cast<std::size_t>(robots));
  }

  template <class Emit>
  void run(Emit&& emit) {
    const int origin = index_of({0, 0});
    seen_[origin] = 1;
    std::vector<int> untried{origin};
    recurse(untried, 0, emit);
  }

 private:
  int index_of(Cell c) const { return (c.y + margin_) * side_ + (c.x + span_ + margin_); }
  Cell cell_of(int i) const { return {i % side_ - span_ - margin_, i / side_ - margin_}; }
  bool allowed(int i) const {
    const Cell c = cell_of(i);
    return c.y > 0 || (c.y == 0 && c.x >= 0);
  }

  template <class Emit>
  void recurse(std::vector<int> untried, int size, Emit& emit) {
    while (!untried.empty()) {
      const int c = untried.back();
      untried.pop_back();
      cells_[size] = cell_of(c);
      if (size + 1 == robots_) {
        emit(cells_);
        continue;
      }
      std::vector<int> next = untried;
      const std::size_t first_new = next.size();
      for (int step : steps_) {
        const int d = c + step;
        if (!seen_[d] && allowed(d)) {
          seen_[d] = 1;
          next.push_back(d);
        }
      }
      recurse(next, size + 1, emit);
      for (std::size_t k = first_new; k < next.size(); ++k) seen_[next[k]] = 0;
    }
  }

  int robots_, span_, side_, margin_;
  std::vector<int> steps_;
  std::vector<unsigned char> seen_;
  std::vector<Cell> cells_;
};

}  // namespace

std::vector<Offset> link_neighbour_offsets(const Layout& layout) {
  std::vector<Offset> result;
  for (auto o : layout.offsets())
    for (auto d : {o, -o})
      if (std::find(result.begin(), result.end(), d) == result.end()) result.push_back(d);
  return result;
}

int ArrangementSpace::box_side_for(const Layout& layout, int robots) {
  return layout_reach(layout) * (robots - 1) + 1;
}

int ArrangementSpace::max_robots(const Layout& layout) {
  int n = 1;
  while (box_side_for(layout, n + 1) * box_side_for(layout, n + 1) <= 128) ++n;
  return n;
}

ArrangementSpace::ArrangementSpace(int robots, int box, std::vector<ArrangementKey> keys, bool up_to_turns)
    : robots_(robots), box_(box), keys_(std::move(keys)), turns_(up_to_turns) {
  build_index();
}

ArrangementSpace ArrangementSpace::enumerate(const Layout& layout, int robots, bool up_to_turns) {
  if (robots < 1 || robots > max_robots(layout))
    throw InputError(fmt::format("global: {} robots is out of range for layout {} (1 to {}: each arrangement "
                                 "is packed into a 128-bit key)",
                                 robots, layout.name(), max_robots(layout)));
  if (up_to_turns) {
    const auto problem = core::quarter_turn_problem(link_neighbour_offsets(layout), fmt::format("the link relation of layout {}", layout.name()));
    if (!problem.empty()) throw InputError(fmt::format("global: {}", problem));
  }
  const int box = box_side_for(layout, robots);
  ArrangementSpace space(robots, box, {}, up_to_turns);
  std::vector<ArrangementKey> keys;
  if (robots == 1) {
    keys.push_back(1);
  } else {
    Redelmeier r(link_neighbour_offsets(layout), robots, layout_reach(layout));
    // Up to turns each class once: the turn whose key is the smallest.
    r.run([&](const std::vector<Cell>& cells) {
      const ArrangementKey key = *space.encode(cells);
      if (!up_to_turns || *space.node_key(cells) == key) keys.push_back(key);
    });
  }
  std::sort(keys.begin(), keys.end());
  return ArrangementSpace(robots, box, std::move(keys), up_to_turns);
}

ArrangementSpace ArrangementSpace::from_keys(const Layout& layout, int robots, std::vector<ArrangementKey> keys,
                                             bool up_to_turns) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return ArrangementSpace(robots, box_side_for(layout, robots), std::move(keys), up_to_turns);
}

std::optional<ArrangementKey> ArrangementSpace::node_key(const Cell* cells, int count, int* turns, int which,
                                                         int* bit) const {
  constexpr int kMaxCells = 128;
  if (!turns_ || count > kMaxCells) {
    const auto key = encode(cells, count);
    if (turns) *turns = 0;
    if (key && which >= 0 && bit) *bit = bit_of(cells, count, which);
    return key;
  }
  Cell turned[kMaxCells];
  std::optional<ArrangementKey> best;
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < count; ++i) turned[i] = core::turn(cells[i], k);
    const auto key = encode(turned, count);
    if (!key) return std::nullopt;
    if (best && *key >= *best) continue;
    best = key;
    if (turns) *turns = k;
    if (which >= 0 && bit) *bit = bit_of(turned, count, which);
  }
  return best;
}

int ArrangementSpace::bit_of(const Cell* cells, int count, int which) const {
  int min_x = cells[0].x, min_y = cells[0].y;
  for (int i = 1; i < count; ++i) {
    min_x = std::min(min_x, cells[i].x);
    min_y = std::min(min_y, cells[i].y);
  }
  return (cells[which].y - min_y) * box_ + (cells[which].x - min_x);
}

std::optional<ArrangementKey> ArrangementSpace::numbered_node_key(const Cell* cells, int count,
                                                                  std::uint8_t* numbers) const {
  constexpr int kMaxCells = 128;
  if (count > kMaxCells) return std::nullopt;
  int turns = 0;
  const auto key = node_key(cells, count, &turns);
  if (!key) return key;
  // The cells as the node's key packs them: turned by `turns` (0 with North), translated.
  Cell turned[kMaxCells];
  for (int i = 0; i < count; ++i) turned[i] = core::turn(cells[i], turns);
  for (int i = 0; i < count; ++i) numbers[i] = static_cast<std::uint8_t>(robot_at_bit(*key, bit_of(turned, count, i)));
  return key;
}

int ArrangementSpace::robot_at_bit(ArrangementKey key, int bit) {
  const ArrangementKey below = key & ((ArrangementKey{1} << bit) - 1);
  return std::popcount(static_cast<std::uint64_t>(below)) + std::popcount(static_cast<std::uint64_t>(below >> 64));
}

int ArrangementSpace::orbit_size(std::size_t node) const {
  if (!turns_) return 1;
  std::vector<Cell> c = cells(node), t(c.size());
  std::vector<ArrangementKey> seen;
  for (int k = 0; k < 4; ++k) {
    for (std::size_t i = 0; i < c.size(); ++i) t[i] = core::turn(c[i], k);
    const ArrangementKey key = *encode(t);
    if (std::find(seen.begin(), seen.end(), key) == seen.end()) seen.push_back(key);
  }
  return static_cast<int>(seen.size());
}

void ArrangementSpace::build_index() {
  std::size_t slots = 16;
  while (slots < 2 * keys_.size()) slots *= 2;
  table_.assign(slots, 0);
  mask_ = slots - 1;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    std::uint64_t h = hash_key(keys_[i]) & mask_;
    while (table_[h] != 0) h = (h + 1) & mask_;
    table_[h] = static_cast<std::uint32_t>(i + 1);
  }
}

std::optional<std::uint32_t> ArrangementSpace::find(ArrangementKey key) const {
  std::uint64_t h = hash_key(key) & mask_;
  while (true) {
    const std::uint32_t v = table_[h];
    if (v == 0) return std::nullopt;
    if (keys_[v - 1] == key) return v - 1;
    h = (h + 1) & mask_;
  }
}

void ArrangementSpace::find_many(const ArrangementKey* keys, std::size_t count, std::uint32_t* nodes) const {
  constexpr std::size_t kBatch = 32;
  std::uint64_t slot[kBatch];
  for (std::size_t start = 0; start < count; start += kBatch) {
    const std::size_t n = std::min(kBatch, count - start);
    for (std::size_t i = 0; i < n; ++i) {
      slot[i] = hash_key(keys[start + i]) & mask_;
      __builtin_prefetch(&table_[slot[i]]);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (table_[slot[i]]) __builtin_prefetch(&keys_[table_[slot[i]] - 1]);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t h = slot[i];
      nodes[start + i] = kMissing;
      for (std::uint32_t v; (v = table_[h]) != 0; h = (h + 1) & mask_)
        if (keys_[v - 1] == keys[start + i]) {
          nodes[start + i] = v - 1;
          break;
        }
    }
  }
}

std::optional<ArrangementKey> ArrangementSpace::encode(const Cell* cells, int count) const {
  int min_x = std::numeric_limits<int>::max(), min_y = min_x, max_x = std::numeric_limits<int>::min(),
      max_y = max_x;
  for (int i = 0; i < count; ++i) {
    min_x = std::min(min_x, cells[i].x);
    min_y = std::min(min_y, cells[i].y);
    max_x = std::max(max_x, cells[i].x);
    max_y = std::max(max_y, cells[i].y);
  }
  if (max_x - min_x >= box_ || max_y - min_y >= box_) return std::nullopt;
  ArrangementKey key = 0;
  for (int i = 0; i < count; ++i)
    key |= ArrangementKey{1} << ((cells[i].y - min_y) * box_ + (cells[i].x - min_x));
  return key;
}

void ArrangementSpace::decode(ArrangementKey key, Cell* out) const {
  int n = 0;
  for (int half = 0; half < 2; ++half) {
    std::uint64_t bits = static_cast<std::uint64_t>(key >> (64 * half));
    while (bits) {
      const int b = std::countr_zero(bits) + 64 * half;
      bits &= bits - 1;
      out[n++] = {b % box_, b / box_};
    }
  }
}

std::vector<Cell> ArrangementSpace::cells(std::size_t node) const {
  std::vector<Cell> out(static_cast<std::size_t>(std::popcount(static_cast<std::uint64_t>(keys_[node])) +
                                                 std::popcount(static_cast<std::uint64_t>(keys_[node] >> 64))));
  decode(keys_[node], out.data());
  return out;
}

std::size_t ArrangementSpace::memory_bytes() const {
  return keys_.capacity() * sizeof(ArrangementKey) + table_.capacity() * sizeof(std::uint32_t);
}

}  // namespace swarmform::global
