#include "core/core_json.hpp"

#include <bit>
#include <climits>
#include <cstdint>
#include <sstream>

#include <fmt/format.h>

#include "support/input_error.hpp"

namespace swarmform::core {

using support::InputError;

using nlohmann::json;

json layout_json(const Layout& layout) {
  json links = json::array();
  for (auto o : layout.offsets()) links.push_back({o.x, o.y});
  return {{"name", layout.name()}, {"links", links}, {"symmetric", layout.symmetric()}};
}

json actions_json(const ActionSpace& actions) {
  json moves = json::array();
  for (auto m : actions.moves()) moves.push_back({m.x, m.y});
  return {{"name", actions.name()}, {"moves", moves}};
}

json pattern_json(const Pattern& pattern) {
  json cells = json::array();
  for (auto c : pattern.cells()) cells.push_back({c.x, c.y});
  json rows = json::array();
  std::istringstream in(pattern.ascii());
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return {{"robots", pattern.size()}, {"width", pattern.width()}, {"height", pattern.height()},
          {"cells", cells}, {"ascii", rows}};
}

json action_list_json(const ActionSpace&, ActionMask mask) {
  json list = json::array();
  for (ActionMask m = mask; m; m &= m - 1) list.push_back(std::countr_zero(m));
  return list;
}

json cells_json(const std::vector<Cell>& cells) {
  json a = json::array();
  for (auto c : cells) a.push_back({c.x, c.y});
  return a;
}

namespace {

// A JSON whole number that fits an int (a larger one would wrap silently in get<int>()).
bool int_coordinate(const json& v) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned()) return v.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX);
  const auto x = v.get<std::int64_t>();
  return x >= INT_MIN && x <= INT_MAX;
}

}  // namespace

std::optional<std::vector<Cell>> cells_from_json(const json& j) {
  if (!j.is_array()) return std::nullopt;
  std::vector<Cell> cells;
  cells.reserve(j.size());
  for (const auto& c : j) {
    if (!c.is_array() || c.size() != 2 || !int_coordinate(c[0]) || !int_coordinate(c[1])) return std::nullopt;
    cells.push_back({c[0].get<int>(), c[1].get<int>()});
  }
  return cells;
}

Layout layout_from_json(const json& j, const std::string& where) {
  try {
    if (j.is_string()) return Layout::parse(j.get<std::string>());
    if (j.is_object()) {
      if (j.contains("links")) {
        auto links = cells_from_json(j["links"]);
        if (!links || links->empty()) throw InputError(fmt::format("{}: layout links are not a list of [dx,dy]", where));
        const std::string name = j.value("name", std::string("offsets"));
        // A built-in name gives the built-in layout (same offsets, its own action space).
        try {
          Layout named = Layout::parse(name);
          if (named.offsets() == *links) return named;
        } catch (const InputError&) {
        }
        return Layout::from_offsets(*links, name);
      }
      if (j.contains("name") && j["name"].is_string()) return Layout::parse(j["name"].get<std::string>());
    }
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  }
  throw InputError(fmt::format("{}: 'layout' is neither a layout name nor a layout object", where));
}

}  // namespace swarmform::core
