#include "unique/cap_bound.hpp"

#include <algorithm>
#include <set>
#include <vector>

namespace swarmform::unique {

int smallest_cap(const core::Layout& layout, const StaticSet& statics, int max_size) {
  using core::Cell;
  const auto& offsets = layout.offsets();
  auto state_of = [&](Cell c, const std::vector<Cell>& occupied) {
    core::State s = 0;
    for (std::size_t k = 0; k < offsets.size(); ++k)
      if (std::binary_search(occupied.begin(), occupied.end(), c + offsets[k])) s |= layout.bit(static_cast<int>(k));
    return s;
  };
  // Every connected K (sorted cells) with a cell next to f = (0, 0), grown one cell at a time.
  const Cell f{0, 0};
  std::set<std::vector<Cell>> level;
  for (auto o : offsets) level.insert({f + o});
  for (int size = 1; size <= max_size; ++size) {
    for (const auto& k : level) {
      std::vector<Cell> with_f = k;
      with_f.insert(std::lower_bound(with_f.begin(), with_f.end(), f), f);
      if (std::all_of(k.begin(), k.end(), [&](Cell c) { return statics.contains(state_of(c, with_f)); })) return size;
    }
    if (size == max_size) break;
    std::set<std::vector<Cell>> next;
    for (const auto& k : level)
      for (Cell c : k)
        for (auto o : offsets) {
          const Cell n = c + o;
          if (n == f || std::binary_search(k.begin(), k.end(), n)) continue;
          std::vector<Cell> grown = k;
          grown.insert(std::lower_bound(grown.begin(), grown.end(), n), n);
          next.insert(std::move(grown));
        }
    level = std::move(next);
  }
  return max_size + 1;
}

}  // namespace swarmform::unique
