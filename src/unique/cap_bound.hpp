#pragma once
// A lower bound for the uniqueness search (docs/unique.md, "The closing bound"): how many new
// robots a completion needs at least, from the distances between the frontier robots.
#include <cstddef>

#include "core/layout.hpp"
#include "unique/static_set.hpp"

namespace swarmform::unique {

// The fewest robots of a "cap": a connected set K of robots, every one of them in a static
// state, next to one robot f and to no other robot (so each state is read off K and f
// alone; f's own state is not asked). max_size + 1 when there is none of at most max_size.
// Layouts of reach 1 (moore, vonneumann, and offsets within one cell).
int smallest_cap(const core::Layout& layout, const StaticSet& statics, int max_size);

}  // namespace swarmform::unique
