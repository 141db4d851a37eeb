#pragma once
// A rule set as the user names it: layout, actions, behaviour preset and the separate rules,
// as text (what the options say and a run manifest records). One place turns it into the
// one RuleSet.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/action_space.hpp"
#include "core/layout.hpp"
#include "core/pattern.hpp"
#include "core/state.hpp"
#include "rules/behaviour.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::rules {

struct RuleSpec {
  std::string layout = "moore";
  std::string actions;  // empty: the layout's own action space
  std::string variant = "baseline";
  bool no_repeat = false, allow_repeat = false;
  std::string max_neighbours;  // "" unset, "none", or K
  bool require_cardinal = false, allow_non_cardinal = false;
  bool cardinal_connected = false, allow_disconnected = false;
  std::string exempt;  // "" unset, "none", "default", "auto" (resolved by unique::resolve_auto_exempt), or ids
  bool no_north = false;  // robots without a compass (docs/method.md §10)

  // Whether any option that changes the behaviour preset was given (they do not apply to an
  // imported rule table).
  bool has_behaviour_options() const;

  // Each throws InputError naming the option (--layout, --max-neighbours, ...) it rejects.
  core::Layout build_layout() const;
  core::ActionSpace build_actions(const core::Layout& layout) const;
  Behaviour build_behaviour() const;
  RuleSet build_rules(const core::Pattern& pattern) const;

  // Every field by name; from_json throws nlohmann::json::exception when one is missing
  // (no_north and cardinal_connected, added later, default to false so that older manifests still read).
  nlohmann::json to_json() const;
  static RuleSpec from_json(const nlohmann::json& j);
};

// Comma-separated state ids ("3,28,96"), or "none" for an empty list.
std::vector<core::State> parse_state_ids(const std::string& text, const std::string& what);

}  // namespace swarmform::rules
