#include "report/json_common.hpp"

#include <bit>
#include <sstream>

namespace swarmform {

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

json behaviour_json(const Behaviour& b, const Layout& layout) {
  return {{"preset", b.preset},
          {"label", b.label()},
          {"no_repeat", b.no_repeat},
          {"max_neighbours", b.max_neighbours ? json(*b.max_neighbours) : json(nullptr)},
          {"require_cardinal", b.require_cardinal},
          // The exemption list only means something while require-cardinal is on.
          {"exempt", b.require_cardinal ? json(exempt_states(b, layout)) : json(nullptr)},
          {"description", b.describe(layout)}};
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

json rules_config_json(const RuleSet& rules) {
  return {{"layout", layout_json(rules.layout())},
          {"actions", actions_json(rules.actions())},
          {"behaviour", behaviour_json(rules.behaviour(), rules.layout())},
          {"desired", rules.desired()}};
}

json action_list_json(const ActionSpace&, ActionMask mask) {
  json list = json::array();
  for (ActionMask m = mask; m; m &= m - 1) list.push_back(std::countr_zero(m));
  return list;
}

}  // namespace swarmform
