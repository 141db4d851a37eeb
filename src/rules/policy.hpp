#pragma once
// A stochastic policy (docs/optimise.md): for every active state of a rule set, one
// probability per allowed action (all positive, summing to 1 per state). The uniform
// policy is the behaviour of docs/method.md §8 (a uniformly random allowed action); a
// policy changes only how likely each allowed action is, never which actions are allowed.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "rules/rule_set.hpp"

namespace swarmform::rules {

class Policy {
 public:
  static constexpr double kDefaultMinProbability = 1e-3;

  // Uniform over each active state's allowed actions. InputError when the layout is not
  // tabulated or the rules have no North (policies are per state, with North).
  static Policy uniform(const RuleSet& rules);

  const std::string& layout_name() const { return layout_name_; }
  const core::ActionSpace& action_space() const { return action_space_; }
  const std::string& behaviour_label() const { return behaviour_label_; }
  // The active states, ascending.
  const std::vector<core::State>& states() const { return states_; }
  // The allowed actions of s, ascending (the order of probabilities(s)).
  const std::vector<int>& actions(core::State s) const { return actions_[s]; }
  // One probability per allowed action of s (empty for a state that is not active).
  const std::vector<double>& probabilities(core::State s) const { return probabilities_[s]; }
  double probability(core::State s, int action) const;
  // True when every probability of s is exactly 1/k (k its allowed actions): then samplers
  // use the uniform draw of docs/method.md §8 so results are those of no policy bit for bit.
  bool uniform_at(core::State s) const { return uniform_[s] != 0; }
  bool is_uniform() const;
  // The floor every probability respects (checked when read).
  double min_probability() const { return min_probability_; }
  // The smallest probability of any action.
  double smallest() const;

  // Sets the probabilities of s (InputError naming the state when they do not fit).
  void set(core::State s, const std::vector<double>& probabilities, const std::string& source = "policy");
  void set_min_probability(double p, const std::string& source = "policy");

 private:
  explicit Policy(const RuleSet& rules);
  // What the policy needs of its rules (a copy, so the policy does not point into them).
  std::string layout_name_, behaviour_label_;
  core::ActionSpace action_space_;
  double min_probability_ = kDefaultMinProbability;
  std::vector<core::State> states_;
  std::vector<std::vector<int>> actions_;          // by state id
  std::vector<std::vector<double>> probabilities_;  // by state id
  std::vector<std::uint8_t> uniform_;               // by state id
};

// JSON form: {"format": "swarmform-policy", "version": 1, "layout", "actions",
// "min_probability", "states": [{"state", "actions": [{"action", "label", "probability"}]}]}.
// Every active state is written.
nlohmann::json policy_json(const Policy& policy);
// The swarmulator-style table with probabilities: one line per active state,
// "id a1:p1 a2:p2 ...", actions numbered in link order (0 = N) as the rule table.
std::string write_policy_table(const Policy& policy);

// Reads a policy for `rules` from text: JSON (first character '{') or the table. States
// not listed keep the uniform probabilities. InputError (naming the source and the state)
// when a state is not an active state of the rules, an action is not allowed there or is
// missing, a probability is below the floor (the JSON's "min_probability", or
// `min_probability` when the file gives none; never zero), or they do not sum to 1.
Policy parse_policy(std::string_view text, const std::string& source, const RuleSet& rules,
                    double min_probability = Policy::kDefaultMinProbability);
Policy read_policy_file(const std::string& path, const RuleSet& rules,
                        double min_probability = Policy::kDefaultMinProbability);

}  // namespace swarmform::rules
