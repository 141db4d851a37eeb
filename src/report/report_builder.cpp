#include "report/report_builder.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/core_json.hpp"
#include "proof/local_proof.hpp"
#include "proof/proof_output.hpp"
#include "report/json_figures.hpp"
#include "report/rules_summary.hpp"
#include "report/run_directory.hpp"
#include "report/run_facts.hpp"
#include "report/state_graph_figures.hpp"
#include "rules/behaviour.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"
#include "unique/static_set.hpp"
#include "unique/unique_output.hpp"
#include "unique/uniqueness.hpp"

namespace swarmform::report {

using support::InputError;
using core::Pattern;
using rules::RuleSet;
using rules::rules_config_json;
using unique::StaticSet;
using unique::UniqueReport;
using unique::UniqueSearchOptions;
using unique::UniqueSearchResult;
using unique::check_uniqueness;
using unique::unique_report_json;

ReportInput pattern_report_input(const RuleSet& rules, const Pattern& pattern, const PatternReportOptions& options) {
  ReportInput in;
  in.title = fmt::format("swarmform report: {}", options.pattern_file.empty() ? std::string("pattern") : options.pattern_file);
  in.source = fmt::format("{} robots, layout {}, behaviour {}", pattern.size(), rules.layout().name(),
                          rules.behaviour().label());
  in.pattern = pattern;
  in.behaviour = rules.behaviour().label();
  RulesSummaryOptions ro;
  ro.table_limit = options.table_limit;
  in.rules.data = rules_summary_json(rules, &pattern, ro);
  if (!options.pattern_file.empty()) in.rules.data["pattern_file"] = options.pattern_file;
  if (options.run_proof) try {
    const proof::ProofReport report = proof::prove(rules);
    in.proof.data = proof::proof_json(rules, report);
    // As `swarmform prove --format json` writes it: with the rules it was checked under.
    in.proof.data["rules"] = rules_config_json(rules);
    in.graphs = state_graph_figures(rules, report, options.around);
  } catch (const InputError& e) {
    in.proof.unavailable = fmt::format("proof not run: {}", e.what());
  } else {
    in.proof.unavailable = "proof not run (--skip proof)";
  }
  if (options.run_unique) try {
    const StaticSet statics = StaticSet::from_rules(rules);
    UniqueSearchOptions uo;
    uo.threads = options.threads;
    uo.progress = options.progress;
    uo.max_seconds = options.unique_seconds;
    uo.max_kept = options.max_counter_examples + 1;  // the desired pattern may be among them
    uo.up_to_turns = rules.no_north();
    uo.method = unique::CountMethod::automatic;  // by rows where the search would be large (docs/unique.md)
    const UniqueSearchResult result = check_uniqueness(rules.layout(), statics, &pattern, uo);
    UniqueReport ur;
    ur.layout = &rules.layout();
    ur.rules = &rules;
    ur.desired = &pattern;
    ur.pattern_source = options.pattern_file;
    ur.static_source = "rules";
    ur.statics = &statics;
    ur.robots = pattern.size();
    ur.threads = options.threads;
    ur.result = &result;
    in.unique.data = unique_report_json(ur);
  } catch (const InputError& e) {
    // e.g. a layout too large for the search: the page says why instead of failing.
    in.unique.unavailable = fmt::format("uniqueness search not run: {}", e.what());
  } else {
    in.unique.unavailable = "uniqueness search not run (--skip unique)";
  }
  return in;
}

ReportInput study_report_input(const std::vector<RuleSet>& rules, const Pattern& pattern,
                               const PatternReportOptions& options) {
  if (rules.empty()) throw InputError("report: no behaviour to report on");
  ReportInput in;
  std::vector<std::string> labels;
  for (const auto& r : rules) {
    ReportInput one = pattern_report_input(r, pattern, options);
    if (in.presets.empty()) in = one;
    PresetReport p;
    p.preset = one.behaviour;
    p.rules = std::move(one.rules);
    p.proof = std::move(one.proof);
    p.unique = std::move(one.unique);
    p.graphs = std::move(one.graphs);
    // The neighbourhood figures of the main behaviour only (they are the largest part of a
    // page); every behaviour keeps its witness subgraphs.
    if (!in.presets.empty() && p.graphs.is_object()) p.graphs["around"] = nlohmann::json::array();
    labels.push_back(p.preset);
    in.presets.push_back(std::move(p));
  }
  in.source = fmt::format("{} robots, layout {}, behaviours {}", pattern.size(), rules.front().layout().name(),
                          fmt::join(labels, ", "));
  return in;
}

namespace {

// The parts of behaviour `label`, or null when the report does not show it.
ReportPart* global_slot(ReportInput& in, const std::string& label, PresetReport** preset) {
  *preset = nullptr;
  if (in.presets.empty()) return label == in.behaviour ? &in.global : nullptr;
  for (auto& p : in.presets)
    if (p.preset == label) {
      *preset = &p;
      return &p.global;
    }
  return nullptr;
}

std::string shown_behaviours(const ReportInput& in) {
  if (in.presets.empty()) return in.behaviour;
  std::vector<std::string> labels;
  for (const auto& p : in.presets) labels.push_back(p.preset);
  return fmt::format("{}", fmt::join(labels, ", "));
}

void check_pattern(const ReportInput& in, const std::optional<Pattern>& other, const std::string& source) {
  if (!in.pattern) return;
  if (!other) throw InputError(fmt::format("{}: names no pattern, so it cannot be checked against {}", source, in.title));
  if (!(*other == *in.pattern))
    throw InputError(fmt::format("{}: is about another pattern ({} robots:\n{}) than this report ({} robots:\n{})",
                                 source, other->size(), other->ascii(), in.pattern->size(), in.pattern->ascii()));
}

}  // namespace

void attach_global(ReportInput& in, nlohmann::json global, const std::string& source) {
  if (!global.is_object() || !global.contains("nodes") || !global.contains("behaviour"))
    throw InputError(fmt::format("{}: not a `swarmform global --format json` document", source));
  std::optional<Pattern> p;
  if (global.contains("pattern"))
    if (auto cells = arrangement_from_json(global["pattern"]); cells && !cells->empty()) p = Pattern(*cells);
  check_pattern(in, p, source);
  const std::string label = global["behaviour"].value("label", std::string());
  PresetReport* preset = nullptr;
  ReportPart* slot = global_slot(in, label, &preset);
  if (!slot)
    throw InputError(fmt::format("{}: a global analysis under {}; this report shows {}", source,
                                 label.empty() ? std::string("an unnamed behaviour") : label, shown_behaviours(in)));
  slot->data = std::move(global);
  if (preset && preset == &in.presets.front()) in.global = *slot;
}

namespace {

// How to show a run of preset `label` (nothing for a behaviour that is not a preset).
std::string preset_hint(const std::string& label) {
  const auto& names = rules::Behaviour::preset_names();
  if (std::find(names.begin(), names.end(), label) == names.end()) return {};
  return fmt::format(" (--variant {0} or --presets ...,{0} shows it)", label);
}

}  // namespace

void attach_run(ReportInput& in, nlohmann::json run) {
  const RunFacts f = run_facts(run);
  const std::string source = f.dir.empty() ? std::string("run directory") : f.dir;
  check_pattern(in, f.pattern, source);
  if (in.pattern) {
    PresetReport* preset = nullptr;
    if (!global_slot(in, f.behaviour, &preset))
      throw InputError(fmt::format("{}: a {} run under {}; this report shows {}{}", source, f.command,
                                   f.behaviour.empty() ? std::string("an unnamed behaviour") : f.behaviour,
                                   shown_behaviours(in), preset_hint(f.behaviour)));
  }
  in.runs.push_back(std::move(run));
}

ReportInput run_report_input(const std::filesystem::path& dir) {
  ReportInput in;
  in.runs.push_back(read_run_directory(dir));
  const auto& m = in.runs.back()["manifest"];
  in.title = fmt::format("swarmform report: {} run", m.value("command", std::string("?")));
  in.source = dir.string();
  return in;
}

}  // namespace swarmform::report
