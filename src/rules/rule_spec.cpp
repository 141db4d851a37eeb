#include "rules/rule_spec.hpp"

#include <charconv>

#include <fmt/format.h>

#include "support/input_error.hpp"

namespace swarmform::rules {

using core::ActionSpace;
using core::Layout;
using core::Pattern;
using core::State;
using support::InputError;

Layout RuleSpec::build_layout() const { return Layout::parse(layout); }

ActionSpace RuleSpec::build_actions(const Layout& l) const {
  return actions.empty() ? ActionSpace::for_layout(l) : ActionSpace::parse(actions);
}

std::vector<State> parse_state_ids(const std::string& text, const std::string& what) {
  std::vector<State> ids;
  if (text == "none") return ids;
  std::size_t start = 0;
  while (start <= text.size()) {
    auto end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    State value = 0;
    auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size())
      throw InputError(fmt::format("{}: '{}' is not a state id (write ids separated by commas, or none)", what, item));
    ids.push_back(value);
    start = end + 1;
  }
  return ids;
}

Behaviour RuleSpec::build_behaviour() const {
  Behaviour b = Behaviour::from_preset(variant);
  if (no_repeat) b.no_repeat = true;
  if (allow_repeat) b.no_repeat = false;
  if (!max_neighbours.empty()) {
    if (max_neighbours == "none") {
      b.max_neighbours.reset();
    } else {
      int k = 0;
      auto [ptr, ec] = std::from_chars(max_neighbours.data(), max_neighbours.data() + max_neighbours.size(), k);
      if (ec != std::errc() || ptr != max_neighbours.data() + max_neighbours.size() || k < 0)
        throw InputError(fmt::format("--max-neighbours: '{}' is not a whole number >= 0 or none", max_neighbours));
      b.max_neighbours = k;
    }
  }
  if (require_cardinal) b.require_cardinal = true;
  if (allow_non_cardinal) b.require_cardinal = false;
  if (cardinal_connected) b.cardinal_connected = true;
  if (allow_disconnected) b.cardinal_connected = false;
  if (!exempt.empty()) {
    if (exempt == "auto")
      throw InputError("--exempt auto: the list is found by the uniqueness search, which this command does not run");
    if (exempt == "default")
      b.exempt.reset();
    else
      b.exempt = parse_state_ids(exempt, "--exempt");
  }
  b.no_north = no_north;
  return b;
}

bool RuleSpec::has_behaviour_options() const {
  const RuleSpec defaults;
  return variant != defaults.variant || no_repeat || allow_repeat || !max_neighbours.empty() || require_cardinal ||
         allow_non_cardinal || cardinal_connected || allow_disconnected || !exempt.empty();
}

RuleSet RuleSpec::build_rules(const Pattern& pattern) const {
  Layout l = build_layout();
  ActionSpace a = build_actions(l);
  auto desired = pattern.desired_states(l);
  return RuleSet(std::move(l), std::move(a), std::move(desired), build_behaviour());
}

nlohmann::json RuleSpec::to_json() const {
  return {{"layout", layout},
          {"actions", actions},
          {"variant", variant},
          {"no_repeat", no_repeat},
          {"allow_repeat", allow_repeat},
          {"max_neighbours", max_neighbours},
          {"require_cardinal", require_cardinal},
          {"allow_non_cardinal", allow_non_cardinal},
          {"cardinal_connected", cardinal_connected},
          {"allow_disconnected", allow_disconnected},
          {"exempt", exempt},
          {"no_north", no_north}};
}

RuleSpec RuleSpec::from_json(const nlohmann::json& o) {
  RuleSpec r;
  r.layout = o.at("layout").get<std::string>();
  r.actions = o.at("actions").get<std::string>();
  r.variant = o.at("variant").get<std::string>();
  r.no_repeat = o.at("no_repeat").get<bool>();
  r.allow_repeat = o.at("allow_repeat").get<bool>();
  r.max_neighbours = o.at("max_neighbours").get<std::string>();
  r.require_cardinal = o.at("require_cardinal").get<bool>();
  r.allow_non_cardinal = o.at("allow_non_cardinal").get<bool>();
  r.exempt = o.at("exempt").get<std::string>();
  r.no_north = o.value("no_north", false);
  r.cardinal_connected = o.value("cardinal_connected", false);
  r.allow_disconnected = o.value("allow_disconnected", false);
  return r;
}

}  // namespace swarmform::rules
