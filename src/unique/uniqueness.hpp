#pragma once
// Is the desired pattern the only arrangement in which every robot is static? (docs/method.md §7,
// the paper's section 5.) The four outcomes and the entry points of `swarmform unique`.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/pattern.hpp"
#include "rules/rule_set.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/static_set.hpp"

namespace swarmform::unique {

enum class UniqueOutcome { no_pattern, only_undesired, desired_with_others, desired_unique };
// The paper's wording: "no pattern possible", "only undesired patterns",
// "desired pattern possible (with others)", "desired pattern possible and unique".
const char* to_string(UniqueOutcome);
// A short identifier for JSON: "no_pattern", "only_undesired", ...
const char* outcome_id(UniqueOutcome);

// How the arrangements are counted (docs/unique.md, "Which method counts"): `search` visits
// every one; `rows` counts them row by row (row_transfer_count.hpp: the layouts
// row_count_unsupported accepts, no stop at the first counter-example; without North the classes
// by Burnside's lemma, quarter_turn_count.hpp); `automatic` counts by rows where
// that applies and the search is estimated large (choose_count_method), else searches.
enum class CountMethod { search, rows, automatic };
const char* to_string(CountMethod);  // "search", "rows", "auto"

struct UniqueSearchOptions {
  std::size_t robots = 0;  // N (0: the desired pattern's size)
  int threads = 1;
  std::size_t max_kept = std::numeric_limits<std::size_t>::max();  // arrangements stored; count is always exact
  bool progress = false;   // progress on stderr
  double max_seconds = 0;  // > 0: stop after this long (the result is then incomplete)
  bool stop_at_counter_example = false;  // stop at the first counter-example (incomplete)
  // Without North (docs/method.md §10): arrangements are equal up to rotation and translation;
  // each class is counted once and the desired pattern counts in any turn. Set by
  // check_uniqueness(rules, ...) from the rule set.
  bool up_to_turns = false;
  TurnMethod turn_method = TurnMethod::automatic;  // up to turns (arrangement_search.hpp)
  bool closing_bound = true;  // arrangement_search.hpp; off only to measure it (bench_unique)
  // rows: count by rows (row_transfer_count.hpp) instead of visiting every arrangement: the
  // count is exact, the arrangements kept are the search's first max_kept (one thread). Layouts
  // the row count takes (InputError otherwise); up to turns the classes by Burnside's lemma.
  // automatic: choose_count_method.
  CountMethod method = CountMethod::search;
  int row_split = 0;  // by rows: RowCountOptions::split_width (0: by the shorter side)
};

struct UniqueSearchResult {
  std::uint64_t count = 0;            // every arrangement found (incl. the desired one); classes up to turns
  std::uint64_t fixed_count = 0;      // arrangements up to translation only (= count with North)
  bool up_to_turns = false;
  std::vector<core::Pattern> arrangements;  // up to max_kept, deterministic order (up to turns: one turn per class)
  std::vector<int> orbit_sizes;       // per arrangement: the arrangements up to translation its class holds
  bool desired_found = false;
  UniqueOutcome outcome = UniqueOutcome::no_pattern;
  double seconds = 0;
  std::uint64_t nodes = 0;  // search nodes (robots whose state was chosen)
  bool by_root_class = false;  // up to turns: the method that searched (TurnMethod::root_class, else leaf_filter)
  // False when stopped early (max_seconds or stop_at_counter_example): count is then a lower bound, and the outcome is
  // only certain when a counter-example was found (the desired pattern is not unique).
  bool complete = true;
  // Counted by rows (count_by_rows): the row states the count went through; nodes and the
  // arrangements are then those of the short search that found the first ones.
  bool by_rows = false;
  CountMethod method_asked = CountMethod::search;  // options.method
  double estimated_nodes = -1;  // automatic: the estimate the choice was made on (-1: none made)
  std::uint64_t row_states = 0;
  double row_seconds = 0;
  // By rows (RowCountResult): the split, the arrangements by the width of their bounding box up
  // to split_width, the wider ones by height up to split_height, and the ones wider and taller.
  int row_split_width = 0, row_split_height = 0;
  bool row_shorter_side = false;  // each in the orientation of its shorter side (split 0 and 0)
  std::vector<std::uint64_t> by_width;
  std::vector<std::uint64_t> wide_by_height;
  std::uint64_t wide_and_tall = 0;
  // By rows up to turns: the arrangements up to translation that a half turn (a quarter turn)
  // maps onto themselves; count = (fixed_count + half + 2 quarter) / 4 (Burnside).
  std::uint64_t half_turn_symmetric = 0, quarter_turn_symmetric = 0;
};

UniqueOutcome classify_outcome(std::uint64_t count, bool desired_found);

// What CountMethod::automatic does for these options: rows when the count by rows applies (no
// stop at the first counter-example, row_count_unsupported empty) and Knuth's estimate of the
// search from kMethodProbes descents is at least kRowsFromNodes nodes; otherwise search. The
// estimate is made only when rows apply (and reported, else -1). Measured in docs/unique.md:
// below that size the search takes under a second and the count by rows saves nothing.
struct MethodChoice {
  CountMethod method = CountMethod::search;
  double estimated_nodes = -1;
};
inline constexpr double kRowsFromNodes = 1e5;
inline constexpr std::size_t kMethodProbes = 1000;
MethodChoice choose_count_method(const core::Layout& layout, const StaticSet& statics, std::size_t robots,
                                 const UniqueSearchOptions& options);

// The uniqueness verdict of a finished search (a whole one, or subtrees joined): its counts,
// arrangements, nodes and method, the outcome classified; seconds and complete as the search says.
UniqueSearchResult unique_result_of(ArrangementSearchResult found, bool up_to_turns);

// S_static of the rule set (actions_of(s) == 0), N robots, compared against `desired`.
UniqueSearchResult check_uniqueness(const rules::RuleSet& rules, const core::Pattern& desired, const UniqueSearchOptions& options);
// The same search on an explicit static set. `desired` may be null: nothing is compared and
// the outcome is no_pattern or only_undesired (options.robots must then be set).
UniqueSearchResult check_uniqueness(const core::Layout& layout, const StaticSet& statics, const core::Pattern* desired,
                                    const UniqueSearchOptions& options);

}  // namespace swarmform::unique
