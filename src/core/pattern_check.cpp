#include "core/pattern_check.hpp"

#include <algorithm>
#include <cstdint>
#include <set>

#include <fmt/format.h>

#include "core/pattern_file.hpp"
#include "support/input_error.hpp"

namespace swarmform::core {

using support::InputError;

Pattern checked_pattern(const std::vector<Cell>& cells, const Layout& layout, const std::string& what) {
  if (cells.size() < 2) throw InputError(fmt::format("{}: {} robots; a pattern needs at least 2", what, cells.size()));
  if (cells.size() > PatternLimits::kMaxRobots)
    throw InputError(fmt::format("{}: {} robots; the limit is {} robots", what, cells.size(), PatternLimits::kMaxRobots));
  std::int64_t min_x = cells[0].x, max_x = cells[0].x, min_y = cells[0].y, max_y = cells[0].y;
  for (auto c : cells) {
    min_x = std::min<std::int64_t>(min_x, c.x);
    max_x = std::max<std::int64_t>(max_x, c.x);
    min_y = std::min<std::int64_t>(min_y, c.y);
    max_y = std::max<std::int64_t>(max_y, c.y);
  }
  const std::int64_t width = max_x - min_x + 1, height = max_y - min_y + 1;
  if (width > static_cast<std::int64_t>(PatternLimits::kMaxColumns) ||
      height > static_cast<std::int64_t>(PatternLimits::kMaxRows))
    throw InputError(fmt::format("{}: the robots span {} x {} cells; the limit is {} x {}", what, width, height,
                                 PatternLimits::kMaxColumns, PatternLimits::kMaxRows));
  if (std::set<Cell>(cells.begin(), cells.end()).size() != cells.size())
    throw InputError(fmt::format("{}: two robots on one cell", what));
  Pattern pattern(cells);
  if (!pattern.is_connected(layout))
    throw InputError(fmt::format("{}: the robots are not connected under layout {}", what, layout.name()));
  return pattern;
}

}  // namespace swarmform::core
