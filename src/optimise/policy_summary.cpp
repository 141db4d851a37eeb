#include "optimise/policy_summary.hpp"

#include <algorithm>
#include <cmath>

#include "core/local_state.hpp"
#include "support/input_error.hpp"
#include "support/limit_error.hpp"

namespace swarmform::optimise {

using nlohmann::json;
using rules::Policy;
using rules::RuleSet;

namespace {

json number_json(double v) { return std::isfinite(v) ? json(v) : json("infinite"); }
json number_json(const std::optional<double>& v) { return v ? number_json(*v) : json(nullptr); }

}  // namespace

std::vector<PolicyChange> changed_states(const PolicyLayout& layout, const Policy& reference,
                                         const std::vector<double>& probabilities, const std::vector<double>& weights,
                                         std::size_t show) {
  std::vector<PolicyChange> changes;
  for (std::size_t i = 0; i < layout.states.size(); ++i) {
    const core::State s = layout.states[i];
    double tv = 0, w = 0;
    for (auto j = layout.offset[i]; j < layout.offset[i + 1]; ++j) {
      tv += std::abs(probabilities[j] - reference.probabilities(s)[j - layout.offset[i]]);
      w += weights.empty() ? 1.0 : weights[j];
    }
    changes.push_back({s, tv / 2, w});
  }
  std::sort(changes.begin(), changes.end(), [](const PolicyChange& a, const PolicyChange& b) {
    const double x = a.total_variation * a.weight, y = b.total_variation * b.weight;
    return x != y ? x > y : a.state < b.state;
  });
  if (changes.size() > show) changes.resize(show);
  return changes;
}

json changes_json(const std::vector<PolicyChange>& changes, const RuleSet& rules, const Policy& reference,
                  const Policy& policy, const std::string& weight_name) {
  json changed = json::array();
  for (const auto& c : changes) {
    json acts = json::array();
    const auto& a = policy.actions(c.state);
    for (std::size_t j = 0; j < a.size(); ++j)
      acts.push_back({{"action", a[j]},
                      {"label", rules.actions().label(a[j])},
                      {"before", reference.probabilities(c.state)[j]},
                      {"after", policy.probabilities(c.state)[j]}});
    changed.push_back({{"state", c.state},
                       {"picture", core::state_picture(rules.layout(), c.state)},
                       {"total_variation", c.total_variation},
                       {weight_name, c.weight},
                       {"actions", acts}});
  }
  return changed;
}

json exact_value_json(const ExactValue& v) {
  return {{"objective", number_json(v.objective)},
          {"growth", number_json(v.growth)},
          {"uniform", number_json(v.uniform)},
          {"line", number_json(v.line)},
          {"start", number_json(v.start)},
          {"forward_iterations", v.forward_iterations},
          {"forward_residual", v.forward_residual},
          {"adjoint_iterations", v.adjoint_iterations},
          {"adjoint_residual", v.adjoint_residual},
          {"converged", v.converged}};
}

json policy_summary(const RuleSet& rules, const core::Pattern& pattern, const Policy& policy,
                    const PolicySummaryOptions& options) {
  const Policy uniform = Policy::uniform(rules);
  const PolicyLayout layout = PolicyLayout::of(uniform);
  const auto flat = layout.flatten(policy);
  std::size_t non_uniform = 0;
  for (core::State s : policy.states()) non_uniform += !policy.uniform_at(s);
  json exact = {{"measured", false}};
  std::vector<double> weights;
  if (!options.exact) {
    exact["why_not"] = "not asked";
  } else {
    try {
      ExactObjective objective(rules, pattern, StartSpec{}, options.exact_options);
      const auto u = objective.evaluate(layout.flatten(uniform), false);
      const auto p = objective.evaluate(flat, true);
      weights = objective.visits();
      exact = {{"measured", true},
               {"start", "growth"},
               {"arrangements", objective.nodes()},
               {"unknowns", objective.unknowns()},
               {"transitions", objective.entries()},
               {"store", objective.store()},
               {"uniform_policy", exact_value_json(u)},
               {"policy", exact_value_json(p)}};
    } catch (const support::LimitError& e) {
      exact["why_not"] = e.what();
    } catch (const support::InputError& e) {
      exact["why_not"] = e.what();
    }
  }
  const std::string weight_name = weights.empty() ? "parameters" : "expected_uses";
  const auto changes = changed_states(layout, uniform, flat, weights, options.show);
  return {{"source", options.source},
          {"behaviour", policy.behaviour_label()},
          {"layout", policy.layout_name()},
          {"min_probability", policy.min_probability()},
          {"states", policy.states().size()},
          {"non_uniform_states", non_uniform},
          {"smallest_probability", policy.smallest()},
          {"exact", exact},
          {"weight", weight_name},
          {"changed", changes_json(changes, rules, uniform, policy, weight_name)},
          {"policy", rules::policy_json(policy)}};
}

}  // namespace swarmform::optimise
