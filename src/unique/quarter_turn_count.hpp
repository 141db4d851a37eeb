#pragma once
// The all-static arrangements that a quarter turn maps onto themselves, counted up to
// translation: with the count by rows and its half-turn count, they give the number of classes
// under turns by Burnside's lemma (docs/unique.md, "Without North, by rows"). Such an
// arrangement is a union of orbits of four cells about the centre of its bounding box (and that
// centre cell), so it is found among few candidates: every set of N / 4 orbits that is joined in
// the graph of orbits, checked whole.
#include <cstddef>
#include <cstdint>

#include "core/layout.hpp"
#include "unique/static_set.hpp"

namespace swarmform::unique {

struct QuarterTurnCount {
  std::uint64_t count = 0;       // connected, all static, a quarter turn maps it onto itself
  std::uint64_t candidates = 0;  // sets of orbits checked
  double seconds = 0;
  bool complete = true;  // false: stopped by max_seconds, count is a lower bound
};

// InputError when the layout or the static set is not closed under quarter turns. max_seconds
// > 0: stop after about that long (checked every 4,096 sets).
QuarterTurnCount count_quarter_turn_symmetric(const core::Layout& layout, const StaticSet& statics,
                                              std::size_t robots, double max_seconds = 0);

}  // namespace swarmform::unique
