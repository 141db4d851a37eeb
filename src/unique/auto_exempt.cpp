#include "unique/auto_exempt.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>

#include "support/input_error.hpp"
#include "unique/uniqueness.hpp"

namespace swarmform::unique {

using core::Pattern;
using core::State;
using rules::Behaviour;
using rules::RuleSet;

namespace {

RuleSet with_exempt(const RuleSet& base, const std::vector<State>& exempt) {
  Behaviour b = base.behaviour();
  b.exempt = exempt;
  return RuleSet(base.layout(), base.actions(), base.north_desired(), b);
}

}  // namespace

AutoExemptResult auto_exempt(const RuleSet& rules, const Pattern& desired, int threads) {
  if (rules.imported())
    throw support::InputError("--exempt auto: an imported rule table has no exemption list");
  if (!rules.behaviour().require_cardinal && !rules.behaviour().cardinal_connected)
    throw support::InputError(
        "--exempt auto: the behaviour has neither require-cardinal nor cardinal-connected, so exempting a state "
        "changes nothing");
  AutoExemptResult result;
  result.exempt = rules.north_exempt();
  const Pattern target(desired.cells());
  // Each round exempts one more state of the layout, so the loop ends.
  for (;;) {
    const RuleSet current = with_exempt(rules, result.exempt);
    UniqueSearchOptions options;
    options.threads = threads;
    const UniqueSearchResult search = check_uniqueness(current, target, options);
    ++result.rounds;
    if (search.outcome == UniqueOutcome::desired_unique) {
      result.unique = true;
      return result;
    }
    // How many other all-static arrangements hold each candidate state.
    std::map<State, std::size_t> holders;
    std::size_t rivals = 0;
    for (const Pattern& p : search.arrangements) {
      if (p == target) continue;
      ++rivals;
      const auto states = p.states(current.layout());
      for (State s : std::set<State>(states.begin(), states.end())) {
        if (current.is_desired(s) || current.is_active(s)) continue;
        ++holders[s];
      }
    }
    result.rivals.push_back(rivals);
    State best = 0;
    std::size_t best_count = 0;
    for (auto [s, count] : holders) {
      if (count <= best_count) continue;
      std::vector<State> trial = result.exempt;
      trial.push_back(s);
      if (!with_exempt(rules, trial).is_active(s)) continue;  // no safe move: exempting does not help
      best = s;
      best_count = count;
    }
    if (best_count == 0) return result;  // nothing left to exempt: not unique
    result.exempt.push_back(best);
  }
}

std::string describe(const AutoExemptResult& r) {
  std::string ids;
  for (State s : r.exempt) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(s);
  }
  if (ids.empty()) ids = "none";
  return fmt::format("--exempt auto: {} ({} after {} uniqueness search{})", ids,
                     r.unique ? "the pattern is unique" : "NOT unique: no blocked state left to exempt", r.rounds,
                     r.rounds == 1 ? "" : "es");
}

}  // namespace swarmform::unique
