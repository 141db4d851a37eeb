#include "unique/uniqueness.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "support/input_error.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/quarter_turn_count.hpp"
#include "unique/row_transfer_count.hpp"

namespace swarmform::unique {

using support::InputError;
using core::Layout;
using core::Pattern;
using core::State;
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

const char* to_string(CountMethod m) {
  switch (m) {
    case CountMethod::search: return "search";
    case CountMethod::rows: return "rows";
    case CountMethod::automatic: return "auto";
  }
  return "?";
}

MethodChoice choose_count_method(const Layout& layout, const StaticSet& statics, std::size_t robots,
                                 const UniqueSearchOptions& options) {
  MethodChoice choice;
  if (options.stop_at_counter_example || robots < 2 ||
      !row_count_unsupported(layout, robots).empty())
    return choice;
  choice.estimated_nodes = estimate_arrangements(layout, statics, robots, kMethodProbes).nodes;
  if (choice.estimated_nodes >= kRowsFromNodes) choice.method = CountMethod::rows;
  return choice;
}

UniqueOutcome classify_outcome(std::uint64_t count, bool desired_found) {
  if (count == 0) return UniqueOutcome::no_pattern;
  if (!desired_found) return UniqueOutcome::only_undesired;
  return count == 1 ? UniqueOutcome::desired_unique : UniqueOutcome::desired_with_others;
}

namespace {

// The first arrangements by a search that stops once it has them, the count by rows, and
// whether the desired pattern is one by its own states (it is when every one is static). A time
// limit covers both: the search first (it settles "not unique" when it finds another), the rows
// in the time left; stopped, the count is the larger lower bound of the two. Up to turns the
// classes follow from Burnside's lemma (docs/unique.md, "Without North, by rows"): each class
// of arrangements up to translation is counted once by (F0 + F180 + 2 F90) / 4, F0 the
// arrangements, F180 and F90 those that a half turn and a quarter turn map onto themselves.
UniqueSearchResult count_by_rows(const Layout& layout, const StaticSet& statics, const Pattern* desired,
                                 std::size_t robots, const UniqueSearchOptions& options) {
  if (options.stop_at_counter_example)
    throw InputError("counting by rows: the count does not stop at a counter-example (no --first)");
  const auto start = std::chrono::steady_clock::now();
  const auto seconds_left = [&] {
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::max(options.max_seconds - spent, 1e-3);
  };
  UniqueSearchResult result;
  result.by_rows = true;
  result.up_to_turns = options.up_to_turns;
  if (options.max_kept > 0) {
    ArrangementSearchOptions search;
    search.max_kept = options.max_kept;
    search.stop_once_kept = true;
    search.threads = options.threads;
    search.max_seconds = options.max_seconds;
    search.progress = options.progress;  // listing 100,000 can take seconds too
    search.up_to_turns = options.up_to_turns;
    // Up to turns the leaf filter unless asked otherwise: the first classes are found at once, and
    // choosing the smaller tree (two estimates, one table per class of states) would cost more.
    search.turn_method = options.turn_method == TurnMethod::automatic ? TurnMethod::leaf_filter : options.turn_method;
    const ArrangementSearchResult first = search_arrangements(layout, statics, robots, desired, search);
    result.arrangements = first.arrangements;
    result.orbit_sizes = first.orbit_sizes;
    result.nodes = first.nodes;
    result.seconds = first.seconds;
    result.by_root_class = first.by_root_class;
    result.count = first.arrangements.size();
  }
  RowCountOptions rows;
  rows.threads = options.threads;
  rows.progress = options.progress;
  rows.split_width = options.row_split;  // 0: by the shorter side; else the wider ones all transposed
  rows.half_turns = options.up_to_turns;
  if (options.max_seconds > 0) rows.max_seconds = seconds_left();
  const RowCountResult counted = count_arrangements_by_rows(layout, statics, robots, rows);
  result.complete = counted.complete;
  result.row_states = counted.states;
  result.row_seconds = counted.seconds;
  result.row_split_width = counted.split_width;
  result.row_split_height = counted.split_height;
  result.row_shorter_side = counted.shorter_side;
  result.by_width = counted.by_width;
  result.wide_by_height = counted.wide_by_height;
  result.wide_and_tall = counted.wide_and_tall;
  // Whole, the count by rows is exact; stopped, both are lower bounds.
  if (!options.up_to_turns) {
    result.count = result.fixed_count =
        counted.complete ? counted.count : std::max<std::uint64_t>(result.count, counted.count);
  } else {
    // Up to turns the quarter turns too, in the time left.
    const QuarterTurnCount quarter =
        counted.complete ? count_quarter_turn_symmetric(layout, statics, robots,
                                                        options.max_seconds > 0 ? seconds_left() : 0)
                         : QuarterTurnCount{};
    result.row_seconds += quarter.seconds;
    if (counted.complete && quarter.complete) {
      result.half_turn_symmetric = counted.half_turn_symmetric;
      result.quarter_turn_symmetric = quarter.count;
      const std::uint64_t turned = counted.count + counted.half_turn_symmetric + 2 * quarter.count;
      if (turned % 4 != 0)
        throw std::logic_error(fmt::format("classes by rows: {} + {} + 2 x {} is not a multiple of 4", counted.count,
                                           counted.half_turn_symmetric, quarter.count));
      result.count = turned / 4;
      result.fixed_count = counted.count;
    } else {
      // Stopped: a class holds at most four arrangements up to translation.
      result.complete = false;
      std::uint64_t listed_fixed = 0;
      for (int k : result.orbit_sizes) listed_fixed += static_cast<std::uint64_t>(k);
      result.fixed_count = std::max(listed_fixed, counted.count);
      result.count = std::max<std::uint64_t>(result.count, (counted.count + 3) / 4);
    }
  }
  if (desired && desired->size() == robots && desired->is_connected(layout)) {
    const auto states = desired->states(layout);
    result.desired_found = std::all_of(states.begin(), states.end(), [&](State s) { return statics.contains(s); });
  }
  result.seconds += result.row_seconds;  // the rows and, up to turns, the quarter turns
  result.outcome = classify_outcome(result.count, result.desired_found);
  return result;
}

UniqueSearchResult search_all(const Layout& layout, const StaticSet& statics, const Pattern* desired,
                              std::size_t robots, const UniqueSearchOptions& options) {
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

}  // namespace

UniqueSearchResult check_uniqueness(const Layout& layout, const StaticSet& statics, const Pattern* desired,
                                    const UniqueSearchOptions& options) {
  std::size_t robots = options.robots;
  if (robots == 0) {
    if (!desired) throw InputError("unique: give the number of robots (-n N) when there is no desired pattern");
    robots = desired->size();
  }
  MethodChoice choice{options.method, -1};
  if (options.method == CountMethod::automatic) choice = choose_count_method(layout, statics, robots, options);
  UniqueSearchResult result = choice.method == CountMethod::rows
                                  ? count_by_rows(layout, statics, desired, robots, options)
                                  : search_all(layout, statics, desired, robots, options);
  result.method_asked = options.method;
  result.estimated_nodes = choice.estimated_nodes;
  return result;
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
