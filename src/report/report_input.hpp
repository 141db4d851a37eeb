#pragma once
// What a report page is made of: JSON documents from the producers (rules summary, proof,
// uniqueness search, global analysis, run directory). The section renderers draw whatever
// these hold; a part whose producer is missing carries the reason instead, and the page
// says so.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pattern.hpp"

namespace swarmform::report {

struct ReportPart {
  nlohmann::json data;       // null when not available
  std::string unavailable;   // why, when data is null (e.g. "uniqueness search not available in this build")
  bool available() const { return !data.is_null(); }
};

// The parts of one behaviour of the pattern.
struct PresetReport {
  std::string preset;  // the behaviour's label ("baseline", "alt4", "alt4+exempt none")
  ReportPart rules;    // rules_summary_json
  ReportPart proof;    // `swarmform prove --format json`
  ReportPart unique;   // `swarmform unique --format json`
  ReportPart global;   // `swarmform global --format json` (given on the command line)
  // State-graph figures (state_graph_figures): {"around": [...], "witnesses": [...]}, each
  // item with "graph" (nodes and edges) and "svg"; null when the proof was not computed here.
  nlohmann::json graphs;
};

struct ReportInput {
  std::string title;
  std::string source;  // the pattern file or run directory the report is about
  std::optional<core::Pattern> pattern;  // a pattern report's pattern (runs and documents must match it)
  std::string behaviour;                 // the main behaviour's label
  ReportPart rules;    // rules_summary_json (of the main behaviour)
  ReportPart proof;    // `swarmform prove --format json`
  ReportPart unique;   // `swarmform unique --format json`
  ReportPart global;   // `swarmform global --format json`
  nlohmann::json graphs;
  // A study: the pattern under several behaviours side by side; presets[0] is the main one
  // (the parts above are its parts). Empty for a report of one behaviour.
  std::vector<PresetReport> presets;
  // report --policy (optimise::policy_summary, docs/optimise.md): the policy, its most
  // changed states and its exact expected moves; null without --policy.
  ReportPart policy;
  // Run directories (read_run_directory): one for a run report; a pattern report may add the
  // runs of its pattern (e.g. the main job's grid batches).
  std::vector<nlohmann::json> runs;
};

}  // namespace swarmform::report
