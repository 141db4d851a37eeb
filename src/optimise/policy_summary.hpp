#pragma once
// What a policy changes (docs/optimise.md, "What a policy changes"): the states whose
// probabilities differ most from a reference policy (total variation, weighted by how often
// the state acts), and the summary of one policy that `swarmform report --policy` draws: its
// most changed states against uniform and the exact expected moves of uniform and of the
// policy (growth start, line, all starts) where the exact objective's chain fits. Shared by
// `swarmform optimise` and `swarmform report`.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pattern.hpp"
#include "optimise/exact_objective.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::optimise {

struct PolicyChange {
  core::State state = 0;
  double total_variation = 0;  // between the reference and the policy, in [0, 1]
  double weight = 0;           // how often the state acts (summed over its parameters)
};

// The `show` states with the largest total variation times weight (ties: lower state id
// first). `weights` is per flat parameter of `layout` (expected uses, PageRank, ...); empty:
// 1 per parameter.
std::vector<PolicyChange> changed_states(const PolicyLayout& layout, const rules::Policy& reference,
                                         const std::vector<double>& probabilities, const std::vector<double>& weights,
                                         std::size_t show);

// The JSON of changed states: state, picture (core::state_picture rows), total_variation,
// the weight under `weight_name`, and per allowed action its label and the probabilities
// "before" (reference) and "after" (policy).
nlohmann::json changes_json(const std::vector<PolicyChange>& changes, const rules::RuleSet& rules,
                            const rules::Policy& reference, const rules::Policy& policy, const std::string& weight_name);

// The JSON of one ExactValue's starts: growth, line, uniform (all starts), solver figures.
nlohmann::json exact_value_json(const ExactValue& v);

struct PolicySummaryOptions {
  std::string source;        // the policy file, shown
  std::size_t show = 8;      // changed states kept
  bool exact = true;         // measure the exact expected moves (false: not asked)
  ExactOptions exact_options;
};

// {"source", "behaviour", "layout", "min_probability", "states" (active), "non_uniform_states",
//  "smallest_probability", "exact": {"measured", "why_not" | "arrangements", "unknowns",
//  "transitions", "store", "uniform_policy", "policy"}, "weight" ("expected_uses" when measured,
//  else "parameters"), "changed" (changes_json against uniform), "policy" (policy_json)}.
nlohmann::json policy_summary(const rules::RuleSet& rules, const core::Pattern& pattern, const rules::Policy& policy,
                              const PolicySummaryOptions& options);

}  // namespace swarmform::optimise
