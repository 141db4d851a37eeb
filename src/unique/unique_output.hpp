#pragma once
// What `swarmform unique` prints: a text summary with the first counter-examples drawn,
// or JSON with the first --max-listed of them.
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/layout.hpp"
#include "core/pattern.hpp"
#include "rules/rule_set.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/match_matrices.hpp"
#include "unique/uniqueness.hpp"

namespace swarmform::unique {

struct UniqueReport {
  const core::Layout* layout = nullptr;
  const rules::RuleSet* rules = nullptr;          // null when the static set did not come from rules
  const core::Pattern* desired = nullptr;        // null when no pattern was given
  std::string pattern_source;
  std::string static_source;               // "rules", "--static-states ...", "--all-static"
  const StaticSet* statics = nullptr;
  std::size_t robots = 0;
  int threads = 1;
  const UniqueSearchResult* result = nullptr;
  const MatchMatrices* matrices = nullptr; // optional
  std::size_t show = 5;                    // counter-examples drawn in text
};

// The arrangements other than the desired pattern, in search order.
std::vector<const core::Pattern*> counter_examples(const UniqueReport& report);
std::string unique_report_text(const UniqueReport& report);
// The report as JSON, with the first `listed` counter-examples (all by default).
nlohmann::json unique_report_json(const UniqueReport& report,
                                  std::size_t listed = std::numeric_limits<std::size_t>::max());
// The same document as unique_report_json(report, listed).dump(2), handed to `write` in pieces,
// one counter-example at a time: a report of 100,000 counter-examples as one JSON document took
// a gigabyte (docs/unique.md).
void write_unique_report_json(const UniqueReport& report, std::size_t listed,
                              const std::function<void(std::string_view)>& write);
// One subtree's result as a line of a run directory's subtrees.jsonl (docs/cluster.md), with
// its index; the reader returns nullopt for anything else (a line cut short, another shape).
nlohmann::json subtree_result_json(std::size_t index, const SubtreeResult& result);
std::optional<SubtreeResult> subtree_result_from_json(const nlohmann::json& j, std::size_t& index);
// ASCII pictures side by side, each with a label above it, wrapped at `width` columns.
std::string patterns_side_by_side(const std::vector<const core::Pattern*>& patterns, const std::vector<std::string>& labels,
                                  std::size_t width = 100);

}  // namespace swarmform::unique
