#include "sim/grid/grid_batch.hpp"

#include <memory>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "core/pattern_check.hpp"
#include "rules/rules_json.hpp"
#include "sim/grid/grid_rng.hpp"
#include "sim/grid/grid_start.hpp"
#include "sim/grid/grid_trial.hpp"
#include "sim/runner/headings.hpp"
#include "sim/runner/trace_writer.hpp"
#include "support/input_error.hpp"
#include "support/svg_histogram.hpp"

namespace swarmform::sim::grid {

using core::Cell;
using core::Pattern;
using core::cells_json;
using core::pattern_json;
using rules::RuleSpec;
using rules::rules_config_json;
using support::InputError;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<Cell> cells_of(const json& j, const std::string& dir) {
  auto cells = core::cells_from_json(j);
  if (!cells) throw InputError(fmt::format("--resume {}: manifest.json: cells are not [x, y] pairs of whole numbers", dir));
  return *cells;
}

}  // namespace

void GridBatchConfig::finish() {
  rules.emplace(rule_spec.build_rules(desired));
  policy.reset();
  if (policy_json) policy.emplace(rules::parse_policy(policy_json->dump(), policy_source, *rules));
  noise.validate("grid");
  if (noise.any() && policy_json)
    throw InputError("--policy: sensing errors (--misread-occupied, --misread-empty) take the uniform action draw only");
  if (start && start->size() != desired.size())
    throw InputError(fmt::format("--init {}: holds {} robots but the pattern {} has {}", start_source, start->size(),
                                 pattern_source, desired.size()));
}

json GridBatchConfig::configuration() const {
  json init = start ? json{{"kind", "file"}, {"source", start_source}, {"cells", cells_json(*start)}}
                    : json{{"kind", "random"},
                           {"rule", "grow from (0,0): each next robot at a uniformly random empty cell linked to the "
                                    "group; redraw if the desired pattern"}};
  json c = {{"pattern_source", pattern_source},
          {"pattern", pattern_json(desired)},
          {"rule_options", rule_spec.to_json()},
          {"rules", rules_config_json(*rules)},
          {"max_steps", max_steps},
          {"init", init},
          {"trace", trace},
          {"full_checks", full_checks},
          {"step_rule", "uniform eligible mover (no-repeat rule of the behaviour), then uniform allowed action"},
          {"rng", "xoshiro256** seeded by splitmix64 from the trial seed; start drawn from start_seed(trial seed)"}};
  // Recorded when it says anything (a sweep's base may hold only unsafe_moves "end").
  if (noise.any() || noise.unsafe_moves != "refuse")
    c["sensing_noise"] = {{"misread_occupied", noise.misread_occupied},
                          {"misread_empty", noise.misread_empty},
                          {"unsafe_moves", noise.unsafe_moves}};
  if (noise.any()) {
    c["step_rule"] = "rounds: every robot reads its state with each link misread (occupied read empty with "
                     "probability misread_occupied, empty read occupied with misread_empty; noise_seed(trial seed)); "
                     "a uniform eligible robot among those whose reading allows an action (no-repeat rule) takes a "
                     "uniform action of its reading; a move unsafe in the true arrangement is " +
                     std::string(noise.unsafe_moves == "end" ? "made and ends the trial" : "refused and counted");
  }
  if (policy) {
    c["policy_source"] = policy_source;
    c["policy"] = rules::policy_json(*policy);
    c["step_rule"] = "uniform eligible mover (no-repeat rule of the behaviour), then an allowed action drawn with the "
                     "policy's probabilities (the uniform draw in states where the policy is uniform)";
  }
  if (rules->no_north())
    c["headings"] = "without North: robot i's own North is turned clockwise by h_i quarter turns, h_i the i-th "
                    "uniform draw from 0..3 seeded by heading_seed(trial seed); it senses and acts in that frame; "
                    "formed in any rotation";
  return c;
}

GridBatchConfig GridBatchConfig::from_manifest(const json& manifest, const std::string& dir) {
  const auto command = manifest.find("command");
  if (command == manifest.end() || !command->is_string() || *command != "grid")
    throw InputError(fmt::format("--resume {}: not a grid run directory", dir));
  GridBatchConfig c;
  try {
    const json& j = manifest.at("configuration");
    c.pattern_source = j.at("pattern_source").get<std::string>();
    c.rule_spec = RuleSpec::from_json(j.at("rule_options"));
    // The cells pass the checks of a pattern file (limits, distinct, connected).
    const core::Layout layout = c.rule_spec.build_layout();
    c.desired = core::checked_pattern(cells_of(j.at("pattern").at("cells"), dir), layout,
                                      fmt::format("--resume {}: manifest.json: the pattern", dir));
    const json& init = j.at("init");
    if (init.at("kind") == "file") {
      c.start = cells_of(init.at("cells"), dir);
      (void)core::checked_pattern(*c.start, layout, fmt::format("--resume {}: manifest.json: the start", dir));
      c.start_source = init.at("source").get<std::string>();
    }
    // get<std::uint64_t>() of a fraction converts it, and of 1e300 is undefined behaviour.
    if (!j.at("max_steps").is_number_unsigned())
      throw InputError(fmt::format("--resume {}: manifest.json: max_steps is not a whole number of steps", dir));
    c.max_steps = j.at("max_steps").get<std::uint64_t>();
    c.trace = j.at("trace").get<bool>();
    c.full_checks = j.at("full_checks").get<bool>();
    if (j.contains("sensing_noise")) {
      const json& n = j.at("sensing_noise");
      c.noise.misread_occupied = n.at("misread_occupied").get<double>();
      c.noise.misread_empty = n.at("misread_empty").get<double>();
      c.noise.unsafe_moves = n.at("unsafe_moves").get<std::string>();
    }
    if (j.contains("policy")) {
      c.policy_json = j.at("policy");
      c.policy_source = j.value("policy_source", "policy");
    }
  } catch (const json::exception& e) {
    throw InputError(fmt::format("--resume {}: manifest.json has no complete grid configuration ({})", dir, e.what()));
  } catch (const std::invalid_argument& e) {
    // Pattern(cells) rejects two robots on one cell: the manifest is broken, not swarmform.
    throw InputError(fmt::format("--resume {}: manifest.json holds an invalid pattern ({})", dir, e.what()));
  }
  c.finish();
  return c;
}

TrialResult run_grid_batch_trial(const GridBatchConfig& config, const fs::path& trace_dir, std::size_t index,
                                 std::uint64_t seed) {
  const rules::RuleSet& rules = *config.rules;
  std::vector<Cell> cells;
  if (config.start) {
    cells = *config.start;
  } else {
    GridRng start_rng(start_seed(seed));
    cells = random_connected_start(rules.layout(), config.desired.size(), &config.desired, start_rng, rules.no_north());
  }
  std::unique_ptr<GridTraceWriter> writer;
  GridTrialOptions options;
  options.max_steps = config.max_steps;
  options.full_checks = config.full_checks;
  options.policy = config.policy ? &*config.policy : nullptr;
  // Without North every robot has its own fixed heading, drawn from the trial seed.
  if (rules.no_north()) options.headings = robot_headings(cells.size(), seed);
  if (config.trace) {
    writer = std::make_unique<GridTraceWriter>((trace_dir / fmt::format("trial-{}.jsonl", index)).string(), index, seed,
                                               rules, config.desired, cells, options.headings);
    options.trace = writer.get();
  }
  options.noise = config.noise;
  const auto r = run_grid_trial(rules, config.desired, cells, seed, options);
  TrialResult result{to_string(r.outcome), static_cast<double>(r.steps),
                     {arrangement_rows(cells), arrangement_rows(r.final_cells)}};
  if (config.noise.any())
    for (auto v : {r.rounds, r.would_collide, r.would_separate, r.misread_moves}) result.fields.push_back(std::to_string(v));
  result.checked_moves = r.checked_moves;
  result.globally_checked_moves = r.globally_checked_moves;
  return result;
}

const std::vector<std::string>& grid_trial_columns(bool noisy) {
  static const std::vector<std::string> plain{"start", "final"};
  static const std::vector<std::string> with_noise{"start", "final", "rounds", "would_collide", "would_separate",
                                                   "misread_moves"};
  return noisy ? with_noise : plain;
}

std::string grid_steps_histogram(const GridBatchConfig& config, const BatchSummary& summary) {
  std::vector<double> formed;
  for (auto& row : summary.rows)
    if (row.result.outcome == "formed") formed.push_back(row.result.measure);
  support::HistogramOptions h;
  h.title = fmt::format("{} ({} robots), {}: steps to form", fs::path(config.pattern_source).stem().string(),
                        config.desired.size(), config.rules->behaviour().label());
  h.x_label = "steps to form";
  h.y_label = "trials";
  const std::size_t not_formed = summary.trials - formed.size();
  h.note = fmt::format("{} of {} trials formed", formed.size(), summary.trials);
  if (not_formed) {
    auto count = [&](const char* k) { return summary.outcomes.count(k) ? summary.outcomes.at(k) : std::size_t{0}; };
    h.note += fmt::format("; {} capped at {} steps, {} stuck (not shown)", count("capped"), config.max_steps,
                          count("stuck"));
  }
  return support::histogram_svg(formed, h);
}

}  // namespace swarmform::sim::grid
