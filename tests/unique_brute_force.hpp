#pragma once
// The slow, obviously-correct reference for the uniqueness search: grow every connected
// arrangement (polyplet under the layout's link relation) one robot at a time, keep each
// once by its normalised Pattern, then keep those whose robots are all static.
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "core/pattern.hpp"
#include "unique/static_set.hpp"

namespace swarmform::testing {

// Every connected arrangement of n robots, each once up to translation (sorted).
inline std::vector<core::Pattern> all_polyplets(const core::Layout& layout, std::size_t n) {
  std::vector<core::Offset> neighbours = layout.offsets();
  for (auto o : layout.offsets())
    if (!layout.contains(-o)) neighbours.push_back(-o);
  std::set<std::vector<core::Cell>> level{{core::Cell{0, 0}}};
  for (std::size_t size = 1; size < n; ++size) {
    std::set<std::vector<core::Cell>> next;
    for (const auto& cells : level)
      for (auto c : cells)
        for (auto o : neighbours) {
          const core::Cell add = c + o;
          if (std::find(cells.begin(), cells.end(), add) != cells.end()) continue;
          auto grown = cells;
          grown.push_back(add);
          next.insert(core::Pattern(grown).cells());
        }
    level = std::move(next);
  }
  std::vector<core::Pattern> out;
  for (const auto& cells : level) out.emplace_back(cells);
  return out;
}

inline std::vector<core::Pattern> brute_force_arrangements(const core::Layout& layout, const unique::StaticSet& statics, std::size_t n) {
  std::vector<core::Pattern> out;
  for (auto& p : all_polyplets(layout, n)) {
    const auto states = p.states(layout);
    if (std::all_of(states.begin(), states.end(), [&](core::State s) { return statics.contains(s); })) out.push_back(p);
  }
  return out;
}

// A random subset of the states that occur in the given arrangements (so that it leaves some
// of them standing): each kept with probability `keep`.
inline unique::StaticSet random_static_subset(const core::Layout& layout, const std::vector<core::Pattern>& arrangements,
                                              double keep, unsigned seed) {
  std::vector<core::State> seen;
  for (const auto& p : arrangements)
    for (core::State s : p.states(layout)) seen.push_back(s);
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  std::mt19937 rng(seed);
  std::bernoulli_distribution pick(keep);
  std::vector<core::State> ids;
  for (core::State s : seen)
    if (s != 0 && pick(rng)) ids.push_back(s);  // the empty state (asymmetric layouts) is never in S
  return unique::StaticSet::from_ids(layout, ids);
}

inline std::vector<std::vector<core::Cell>> sorted_cells(const std::vector<core::Pattern>& patterns) {
  std::vector<std::vector<core::Cell>> out;
  for (const auto& p : patterns) out.push_back(p.cells());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace swarmform::testing
