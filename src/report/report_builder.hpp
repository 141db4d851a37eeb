#pragma once
// Builds the ReportInput of a pattern (rules summary, proof, uniqueness, state graphs) under
// one behaviour or several side by side, or of a run directory, from the producers compiled
// into this build; adds the documents and runs given on the command line, checking that
// they are about the same pattern and one of the report's behaviours.
#include <filesystem>
#include <string>
#include <vector>

#include "core/pattern.hpp"
#include "report/report_input.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::report {

struct PatternReportOptions {
  std::string pattern_file;      // shown on the page
  std::size_t table_limit = 2000;  // rows of the state-action table kept
  // The uniqueness search: stop after this many seconds (0: no limit; an unfinished search
  // is shown as such), keep this many counter-examples (the count is always exact).
  double unique_seconds = 60;
  std::size_t max_counter_examples = 1000;
  int threads = 1;
  bool run_proof = true, run_unique = true;
  bool progress = false;  // the uniqueness count's progress on stderr (it can take seconds)
  // States whose neighbourhood in G1 + G2 + G3 is drawn; empty: the desired states.
  std::vector<core::State> around;
};

ReportInput pattern_report_input(const rules::RuleSet& rules, const core::Pattern& pattern, const PatternReportOptions& options);
// The pattern under each behaviour of `rules` (the first is the main one), side by side.
ReportInput study_report_input(const std::vector<rules::RuleSet>& rules, const core::Pattern& pattern,
                               const PatternReportOptions& options);
ReportInput run_report_input(const std::filesystem::path& dir);

// A `swarmform global --format json` document (read from `source`), given to the behaviour
// it names. Throws InputError naming `source` when it is about another pattern or a
// behaviour the report does not show.
void attach_global(ReportInput& input, nlohmann::json global, const std::string& source);
// A run directory (read_run_directory) of a pattern report: the same check.
void attach_run(ReportInput& input, nlohmann::json run);

}  // namespace swarmform::report
