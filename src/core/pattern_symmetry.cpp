#include "core/pattern_symmetry.hpp"

namespace swarmform::core {

const std::array<GridSymmetry, 8>& grid_symmetries() {
  // Clockwise by 90 degrees: N (0,1) -> E (1,0), i.e. (x, y) -> (y, -x) (docs/method.md §10).
  static const std::array<GridSymmetry, 8> symmetries{{
      {1, 0, 0, 1, "identity"},
      {0, 1, -1, 0, "rotated 90 degrees clockwise"},
      {-1, 0, 0, -1, "rotated 180 degrees"},
      {0, -1, 1, 0, "rotated 90 degrees anticlockwise"},
      {-1, 0, 0, 1, "mirrored East-West (about a North-South axis)"},
      {1, 0, 0, -1, "mirrored North-South (about an East-West axis)"},
      {0, 1, 1, 0, "mirrored about the South-West to North-East diagonal"},
      {0, -1, -1, 0, "mirrored about the North-West to South-East diagonal"},
  }};
  return symmetries;
}

bool same_map(const GridSymmetry& s, const GridSymmetry& t) {
  return s.a == t.a && s.b == t.b && s.c == t.c && s.d == t.d;
}

GridSymmetry compose(const GridSymmetry& o, const GridSymmetry& i) {
  const GridSymmetry product{o.a * i.a + o.b * i.c, o.a * i.b + o.b * i.d, o.c * i.a + o.d * i.c, o.c * i.b + o.d * i.d, ""};
  for (const auto& s : grid_symmetries())
    if (same_map(s, product)) return s;
  return product;  // unreachable: the eight form a group
}

Pattern transformed(const Pattern& pattern, const GridSymmetry& symmetry) {
  std::vector<Cell> cells;
  cells.reserve(pattern.size());
  for (auto c : pattern.cells()) cells.push_back(symmetry.apply(c));
  return Pattern(std::move(cells));
}

std::optional<std::string> symmetry_relation(const Pattern& arrangement, const Pattern& desired) {
  if (arrangement.size() != desired.size()) return std::nullopt;
  for (const auto& s : grid_symmetries())
    if (transformed(desired, s) == arrangement)
      return &s == &grid_symmetries()[0] ? std::string("the desired pattern")
                                         : std::string("the desired pattern ") + s.name;
  return std::nullopt;
}

}  // namespace swarmform::core
