#include "sim/continuous/sim_batch.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "core/pattern_check.hpp"
#include "rules/policy.hpp"
#include "rules/rule_table_file.hpp"
#include "sim/continuous/trajectory_svg.hpp"
#include "support/input_error.hpp"
#include "support/json_file.hpp"
#include "support/svg_histogram.hpp"

namespace swarmform::sim::continuous {

using core::Cell;
using core::Pattern;
using core::pattern_json;
using support::InputError;

namespace fs = std::filesystem;
using nlohmann::json;

json sim_batch_configuration(const std::string& pattern_source, const Pattern& pattern, const SimConfig& config,
                             const SimRulesSource& rules, bool trace) {
  rules::RuleSpec spec = rules.spec;
  spec.variant = config.variant;
  if (spec.exempt.empty()) spec.exempt = config.exempt;
  json c = {{"pattern", {{"source", pattern_source}, {"cells", pattern_json(pattern)["cells"]}}},
            {"rules", spec.to_json()},
            {"sim", config.to_json()},
            {"trace", trace}};
  if (!rules.table_source.empty()) c["rules_table"] = {{"source", rules.table_source}, {"text", rules.table_text}};
  // The rules are built once here, so that a bad combination fails before the run starts.
  (void)sim_batch_rules(c, pattern, config);
  return c;
}

std::shared_ptr<const rules::RuleSet> sim_batch_rules(const json& configuration, const Pattern& pattern,
                                                      const SimConfig& config) {
  // Manifests written before the rules were recorded name only the variant.
  rules::RuleSpec spec;
  if (configuration.contains("rules")) spec = rules::RuleSpec::from_json(configuration.at("rules"));
  spec.variant = config.variant;
  if (spec.exempt.empty()) spec.exempt = config.exempt;
  const core::Layout layout = spec.build_layout();
  const core::ActionSpace actions = spec.build_actions(layout);
  if (layout.name() != "moore" || actions.name() != "moore")
    throw InputError(fmt::format("sim: the continuous world senses the moore layout and takes moore actions "
                                 "(got --layout {}, actions {})", layout.name(), actions.name()));
  if (configuration.contains("rules_table")) {
    const auto& t = configuration.at("rules_table");
    const std::string source = t.at("source").get<std::string>();
    auto table = rules::parse_swarmulator_table(t.at("text").get<std::string>(), source, layout, actions);
    return std::make_shared<const rules::RuleSet>(
        rules::RuleSet::from_table(layout, actions, pattern.desired_states(layout), table, spec.no_north));
  }
  if (spec.exempt == "auto")
    throw InputError("sim: \"exempt\": \"auto\" must be resolved before the run (swarmform sim does it; "
                     "a library caller uses the list of unique::auto_exempt)");
  return std::make_shared<const rules::RuleSet>(spec.build_rules(pattern));
}

SimTrialSetup sim_setup_from_configuration(const json& configuration, const fs::path& out_dir) {
  SimTrialSetup setup;
  try {
    const auto cells = core::cells_from_json(configuration.at("pattern").at("cells"));
    if (!cells)
      throw InputError(fmt::format("{}: manifest.json: the pattern's cells are not [x, y] pairs of whole numbers",
                                   out_dir.string()));
    setup.pattern = core::checked_pattern(*cells, core::Layout::moore(),
                                          fmt::format("{}: manifest.json: the pattern", out_dir.string()));
    setup.config = SimConfig::from_json(configuration.at("sim"), "configuration");
    if (configuration.value("trace", false)) setup.trace_dir = out_dir / "traces";
    setup.forensics_dir = out_dir / "separations";
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: manifest.json has no complete sim configuration ({})", out_dir.string(), e.what()));
  } catch (const std::invalid_argument& e) {
    // Pattern(cells) rejects two robots on one cell: the manifest is broken, not swarmform.
    throw InputError(fmt::format("{}: manifest.json holds an invalid pattern ({})", out_dir.string(), e.what()));
  }
  try {
    setup.rules = sim_batch_rules(configuration, setup.pattern, setup.config);
    if (configuration.contains("policy"))
      setup.policy = std::make_shared<const rules::Policy>(rules::parse_policy(
          configuration.at("policy").dump(), configuration.value("policy_source", "policy"), *setup.rules));
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: manifest.json has malformed rules ({})", out_dir.string(), e.what()));
  }
  return setup;
}

json read_sim_manifest(const fs::path& dir) {
  json manifest = read_manifest(dir);
  const auto command = manifest.find("command");
  if (command == manifest.end() || !command->is_string() || *command != "sim")
    throw InputError(fmt::format("{}: not a swarmform sim run directory", dir.string()));
  return manifest;
}

SimBatchTotals sim_batch_totals(const BatchSummary& summary) {
  SimBatchTotals t;
  t.min_distance = std::numeric_limits<double>::infinity();
  const auto& columns = sim_trial_columns();
  auto column = [&](const BatchRow& r, const std::string& name) {
    const auto k = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
    return r.result.fields.at(k);
  };
  for (auto& r : summary.rows) {
    if (r.result.outcome == "formed") {
      t.formed_times.push_back(r.result.measure);
      if (t.first_formed < 0) t.first_formed = static_cast<long>(r.index);
    }
    if (r.result.outcome == "separated") t.separation_times.push_back(r.result.measure);
    if (r.result.outcome != "formed" && !column(r, "formed_states_s").empty()) ++t.states_only;
    t.started += std::stoull(column(r, "actions_started"));
    t.interrupted += std::stoull(column(r, "actions_interrupted"));
    t.concurrent += std::stoull(column(r, "actions_concurrent"));
    t.pattern_ok += column(r, "final_is_pattern") == "1" ? 1 : 0;
    t.min_distance = std::min(t.min_distance, std::stod(column(r, "min_distance_m")));
  }
  return t;
}

void add_sim_totals(json& s, const SimBatchTotals& t, const BatchSummary& summary, double time_limit,
                    const fs::path& forensics_dir) {
  s["actions_started_total"] = t.started;
  s["actions_interrupted_total"] = t.interrupted;
  s["actions_concurrent_total"] = t.concurrent;
  s["final_is_pattern_trials"] = t.pattern_ok;
  s["min_distance_m"] = summary.rows.empty() ? json(nullptr) : json(t.min_distance);
  s["time_limit_s"] = time_limit;
  s["states_only_trials"] = t.states_only;
  // Time to separation apart from time to form: the two are never mixed.
  if (!t.separation_times.empty()) {
    std::vector<double> v = t.separation_times;
    std::sort(v.begin(), v.end());
    s["separation_time_s"] = {{"count", v.size()}, {"min", v.front()}, {"median", v[v.size() / 2]}, {"max", v.back()}};
  }
  if (forensics_dir.empty()) return;
  json separations = json::array();
  for (auto& r : summary.rows) {
    if (r.result.outcome != "separated") continue;
    const fs::path file = forensics_dir / fmt::format("trial-{}.json", r.index);
    std::error_code ec;
    if (!fs::exists(file, ec)) continue;
    separations.push_back(support::read_json_file(file.string(), "separation record"));
  }
  s["separations"] = separations;
}

std::string sim_times_histogram(const std::string& name, const SimBatchTotals& t, const BatchSummary& summary,
                                double time_limit) {
  support::HistogramOptions h;
  h.title = fmt::format("swarmform sim {}: time to form", name);
  h.x_label = "simulated time to form (s)";
  h.note = fmt::format("{} of {} trials formed; time limit {} s", t.formed_times.size(), summary.trials, time_limit);
  return support::histogram_svg(t.formed_times, h);
}

std::size_t shown_trial(const SimBatchTotals& t, const BatchSummary& summary) {
  return t.first_formed >= 0 ? static_cast<std::size_t>(t.first_formed) : summary.rows.front().index;
}

std::string sim_trajectories(const std::string& name, const SimBatchTotals& t, const BatchSummary& summary,
                             const fs::path& trace_dir) {
  const std::size_t shown = shown_trial(t, summary);
  // Rows are in trial order but need not start at trial 0 (a shard, docs/cluster.md).
  const auto& row = *std::find_if(summary.rows.begin(), summary.rows.end(),
                                  [&](const BatchRow& r) { return r.index == shown; });
  TrajectoryOptions o;
  o.title = fmt::format("swarmform sim {}: trial {} trajectories", name, shown);
  o.note = fmt::format("{} at {:.1f} s simulated; seed {}", row.result.outcome, row.result.measure, row.seed);
  return trajectory_svg(read_trace_paths(trace_dir / fmt::format("trial-{}.jsonl", shown)), o);
}

}  // namespace swarmform::sim::continuous
