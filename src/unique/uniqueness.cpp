#include "unique/uniqueness.hpp"

#include "support/input_error.hpp"
#include "unique/arrangement_search.hpp"

namespace swarmform::unique {

using support::InputError;
using core::Layout;
using core::Pattern;
using rules::RuleSet;

const char* to_string(UniqueOutcome o) {
  switch (o) {
    case UniqueOutcome::no_pattern: return "no pattern possible";
    case UniqueOutcome::only_undesired: return "only undesired patterns";
    case UniqueOutcome::desired_with_others: return "desired pattern possible (with others)";
    case UniqueOutcome::desired_unique: return "desired pattern possible and unique";
  }
  return "?";
}

const char* outcome_id(UniqueOutcome o) {
  switch (o) {
    case UniqueOutcome::no_pattern: return "no_pattern";
    case UniqueOutcome::only_undesired: return "only_undesired";
    case UniqueOutcome::desired_with_others: return "desired_with_others";
    case UniqueOutcome::desired_unique: return "desired_unique";
  }
  return "?";
}

UniqueOutcome classify_outcome(std::uint64_t count, bool desired_found) {
  if (count == 0) return UniqueOutcome::no_pattern;
  if (!desired_found) return UniqueOutcome::only_undesired;
  return count == 1 ? UniqueOutcome::desired_unique : UniqueOutcome::desired_with_others;
}

UniqueSearchResult check_uniqueness(const Layout& layout, const StaticSet& statics, const Pattern* desired,
                                    const UniqueSearchOptions& options) {
  std::size_t robots = options.robots;
  if (robots == 0) {
    if (!desired) throw InputError("unique: give the number of robots (-n N) when there is no desired pattern");
    robots = desired->size();
  }
  ArrangementSearchOptions search;
  search.threads = options.threads;
  search.max_kept = options.max_kept;
  search.progress = options.progress;
  search.max_seconds = options.max_seconds;
  search.stop_at_counter_example = options.stop_at_counter_example;
  search.up_to_turns = options.up_to_turns;
  search.turn_method = options.turn_method;
  search.closing_bound = options.closing_bound;
  return unique_result_of(search_arrangements(layout, statics, robots, desired, search), options.up_to_turns);
}

UniqueSearchResult unique_result_of(ArrangementSearchResult found, bool up_to_turns) {
  UniqueSearchResult result;
  result.count = found.count;
  result.fixed_count = found.fixed_count;
  result.up_to_turns = up_to_turns;
  result.arrangements = std::move(found.arrangements);
  result.orbit_sizes = std::move(found.orbit_sizes);
  result.desired_found = found.desired_found;
  result.outcome = classify_outcome(result.count, result.desired_found);
  result.seconds = found.seconds;
  result.nodes = found.nodes;
  result.by_root_class = found.by_root_class;
  result.complete = found.complete;
  return result;
}

UniqueSearchResult check_uniqueness(const RuleSet& rules, const Pattern& desired, const UniqueSearchOptions& options) {
  const StaticSet statics = StaticSet::from_rules(rules);
  UniqueSearchOptions o = options;
  o.up_to_turns = rules.no_north();
  return check_uniqueness(rules.layout(), statics, &desired, o);
}

}  // namespace swarmform::unique
