#pragma once
// `swarmform view --policy FILE` (docs/optimise.md, "view --policy"): for every move of a grid
// trace, the moving robot's local state before it, the action it took and that action's
// probability under the policy; for every frame of a continuous trace, the acting robots
// and their states; and each such state's policy row (its allowed actions with the policy's
// and the uniform probability). The viewer shows them beside the scene.
#include <string>

#include <nlohmann/json.hpp>

#include "rules/policy.hpp"
#include "rules/rule_set.hpp"
#include "sim/runner/trace_reader.hpp"

namespace swarmform::report {

// {"source", "nonUniform" (states), "rows": {"<state>": [[action, label, p, uniform], ...]},
//  grid: "moves": [[state, action, p], ...] per move (action -1 and p null when the move is
//  not an allowed action of its state, e.g. a trace of other rules);
//  continuous: "acting": per frame [[robot, state], ...]}.
// Throws InputError when a grid move's displacement is not an action of the action space.
nlohmann::json trace_policy_json(const sim::Trace& trace, const rules::RuleSet& rules, const rules::Policy& policy,
                                 const std::string& source);

}  // namespace swarmform::report
