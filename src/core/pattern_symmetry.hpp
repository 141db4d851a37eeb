#pragma once
// The eight symmetries of the square grid (quarter turns and mirror images) applied to
// patterns, and the question "is this arrangement the desired pattern turned or mirrored?"
// (docs/method.md §2.3: while North is known, a turned copy is a different pattern; a
// report says when an arrangement that is not the pattern is one of these copies).
#include <array>
#include <optional>
#include <string>

#include "core/pattern.hpp"

namespace swarmform::core {

// A symmetry of the grid: (x, y) -> (a x + b y, c x + d y), entries 0 or +-1.
struct GridSymmetry {
  int a = 1, b = 0, c = 0, d = 1;
  const char* name = "";  // e.g. "rotated 90 degrees clockwise"
  Cell apply(Cell p) const { return {a * p.x + b * p.y, c * p.x + d * p.y}; }
};

// The identity first, then the three turns (90, 180, 270 degrees clockwise), then the four
// mirror images (North-South axis, East-West axis, the two diagonals).
const std::array<GridSymmetry, 8>& grid_symmetries();

// Whether two symmetries are the same map (names aside).
bool same_map(const GridSymmetry& s, const GridSymmetry& t);
// `inner` first, then `outer`, named as in grid_symmetries().
GridSymmetry compose(const GridSymmetry& outer, const GridSymmetry& inner);

Pattern transformed(const Pattern& pattern, const GridSymmetry& symmetry);

// How `arrangement` relates to `desired`: nullopt when it is no symmetric image of it;
// otherwise the first symmetry (in grid_symmetries() order) that maps desired onto it, e.g.
// "the desired pattern rotated 180 degrees"; "the desired pattern" for the identity.
std::optional<std::string> symmetry_relation(const Pattern& arrangement, const Pattern& desired);

}  // namespace swarmform::core
