#include "core/pattern.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_set>

namespace swarmform::core {

Pattern::Pattern(std::vector<Cell> cells) : cells_(std::move(cells)) {
  if (cells_.empty()) return;
  int min_x = std::numeric_limits<int>::max(), min_y = min_x;
  int max_x = std::numeric_limits<int>::min(), max_y = max_x;
  for (auto c : cells_) {
    min_x = std::min(min_x, c.x);
    min_y = std::min(min_y, c.y);
    max_x = std::max(max_x, c.x);
    max_y = std::max(max_y, c.y);
  }
  for (auto& c : cells_) c = {c.x - min_x, c.y - min_y};
  std::sort(cells_.begin(), cells_.end());
  if (std::adjacent_find(cells_.begin(), cells_.end()) != cells_.end())
    throw std::invalid_argument("Pattern: two robots on one cell");
  width_ = max_x - min_x + 1;
  height_ = max_y - min_y + 1;
}

bool Pattern::contains(Cell c) const { return std::binary_search(cells_.begin(), cells_.end(), c); }

std::vector<State> Pattern::states(const Layout& layout) const {
  std::unordered_set<Cell, CellHash> occupied(cells_.begin(), cells_.end());
  std::vector<State> result;
  result.reserve(cells_.size());
  for (auto c : cells_) result.push_back(state_at(layout, occupied, c));
  return result;
}

std::vector<State> Pattern::desired_states(const Layout& layout) const {
  auto s = states(layout);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

int Pattern::first_unconnected(const Layout& layout) const {
  if (cells_.empty()) return -1;
  // A depth-first search from cells()[0]. Robots at a and b are linked when b - a or a - b
  // is an offset of the layout, so the robots linked to a are at a + o and a - o, each looked
  // up in a hash table of the cells (open addressing, at most half full): O(n k) for n robots
  // and k offsets.
  const std::size_t n = cells_.size();
  std::size_t slots = 4;
  while (slots < 2 * n) slots *= 2;
  std::vector<std::int32_t> table(slots, -1);
  const CellHash hash;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = hash(cells_[i]) & (slots - 1);
    while (table[k] >= 0) k = (k + 1) & (slots - 1);
    table[k] = static_cast<std::int32_t>(i);
  }
  const auto index_of = [&](long long x, long long y) -> std::int32_t {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;  // normalised: all in the box
    const Cell c{static_cast<int>(x), static_cast<int>(y)};
    for (std::size_t k = hash(c) & (slots - 1);; k = (k + 1) & (slots - 1))
      if (table[k] < 0 || cells_[static_cast<std::size_t>(table[k])] == c) return table[k];
  };
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const Cell a = cells_[stack.back()];
    stack.pop_back();
    for (const Offset o : layout.offsets())
      for (const int sign : {1, -1}) {
        const auto j = index_of(static_cast<long long>(a.x) + sign * o.x, static_cast<long long>(a.y) + sign * o.y);
        if (j >= 0 && !seen[static_cast<std::size_t>(j)]) {
          seen[static_cast<std::size_t>(j)] = 1;
          stack.push_back(static_cast<std::size_t>(j));
        }
      }
  }
  for (std::size_t j = 0; j < n; ++j)
    if (!seen[j]) return static_cast<int>(j);
  return -1;
}

bool Pattern::is_connected(const Layout& layout) const { return first_unconnected(layout) < 0; }

std::string Pattern::ascii() const {
  // Rows of width '.' and a newline, North row (y = height - 1) first; then each robot's '#'.
  const auto row_length = static_cast<std::size_t>(width_) + 1;
  std::string out(row_length * static_cast<std::size_t>(height_), '.');
  for (std::size_t r = 1; r <= static_cast<std::size_t>(height_); ++r) out[r * row_length - 1] = '\n';
  for (auto c : cells_)
    out[static_cast<std::size_t>(height_ - 1 - c.y) * row_length + static_cast<std::size_t>(c.x)] = '#';
  return out;
}

}  // namespace swarmform::core
