#pragma once
// JSON forms of the core objects, shared by every command's --format json.
#include <nlohmann/json.hpp>

#include "core/layout.hpp"
#include "core/pattern.hpp"
#include "rules/rule_set.hpp"

namespace swarmform {

nlohmann::json layout_json(const Layout& layout);
nlohmann::json actions_json(const ActionSpace& actions);
nlohmann::json behaviour_json(const Behaviour& behaviour, const Layout& layout);
nlohmann::json pattern_json(const Pattern& pattern);
// Layout, actions, behaviour and desired states: what fixes a rule set.
nlohmann::json rules_config_json(const RuleSet& rules);
nlohmann::json action_list_json(const ActionSpace& actions, ActionMask mask);

}  // namespace swarmform
