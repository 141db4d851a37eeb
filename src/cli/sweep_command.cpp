// swarmform sweep: one batch per value of one parameter, one table and one figure
// (docs/noise.md, "Sweeps"). The sweep runner is in src/sim/runner/sweep.*, each simulator's
// side in src/sim/continuous/sim_sweep.* and src/sim/grid/grid_sweep.*.
#include <algorithm>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "core/layout.hpp"
#include "sim/continuous/sim_batch.hpp"
#include "sim/continuous/sim_config.hpp"
#include "sim/continuous/sim_sweep.hpp"
#include "sim/continuous/sim_trial.hpp"
#include "sim/grid/grid_batch.hpp"
#include "sim/grid/grid_sweep.hpp"
#include "sim/runner/sweep.hpp"
#include "support/input_error.hpp"
#include "support/json_file.hpp"

namespace swarmform::cli {

using core::Layout;
using sim::SweepSpec;
using sim::continuous::SimConfig;
using support::InputError;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SweepArgs {
  std::string pattern;
  std::string simulator = "sim";
  std::string param;
  std::string values;
  RuleOptions rules;
  std::string profile;
  std::string config_path;
  double time_limit = 0;
  std::uint64_t max_steps = 10'000'000;
  double misread_occupied = 0, misread_empty = 0;
  std::string unsafe_moves = "refuse";
  std::size_t trials = 50;
  std::uint64_t seed = 1;
  int threads = 1;
  std::string out;
  std::string resume;
  bool quiet = false;
};

// The sim batch configuration every point starts from: as `swarmform sim` builds it from
// --profile, --config, --variant, --exempt and --time-limit.
json sim_base(const SweepArgs& args, const CLI::App& cmd) {
  const auto file = load_pattern(args.pattern, Layout::moore());
  SimConfig config = resolved_sim_config(args.profile, args.config_path, args.rules.variant, args.time_limit, cmd);
  if (config.placement.kind == "pattern" && config.placement.cells.empty())
    config.placement.cells = load_pattern(config.placement.file, Layout::moore()).pattern.cells();
  if (config.placement.kind == "pattern" && config.placement.cells.size() != file.pattern.size())
    throw InputError("placement: the start arrangement and the pattern have different numbers of robots");
  sim::continuous::SimRulesSource rules{args.rules, "", ""};
  rules.spec.variant = config.variant;
  if (rules.spec.exempt.empty()) rules.spec.exempt = config.exempt;
  rules.spec = resolve_auto_exempt(rules.spec, file.pattern, args.threads);
  return sim::continuous::sim_batch_configuration(file.source, file.pattern, config, rules, false);
}

json grid_base(const SweepArgs& args) {
  const Layout layout = args.rules.build_layout();
  const auto file = load_pattern(args.pattern, layout);
  sim::grid::GridBatchConfig c;
  c.rule_spec = resolve_auto_exempt(args.rules, file.pattern, args.threads);
  c.pattern_source = file.source;
  c.desired = file.pattern;
  c.max_steps = args.max_steps;
  c.noise = {args.misread_occupied, args.misread_empty, args.unsafe_moves};
  c.noise.validate("sweep");
  c.finish();
  return c.configuration();
}

// The simulator's side of a sweep: how a value becomes a point, and a point's trials.
void bind_simulator(SweepSpec& spec) {
  if (spec.simulator == "sim") {
    const json base = spec.base;
    const std::string key = spec.parameter;
    spec.point_configuration = [base, key](double v) { return sim::continuous::sim_sweep_point(base, key, v); };
    spec.make_point = [](const json& c, const fs::path& dir) { return sim::continuous::sim_sweep_runner(c, dir); };
    spec.measure_name = "time_s";
    spec.columns = sim::continuous::sim_trial_columns();
    spec.measure_label = "time to form (s of simulated time)";
  } else if (spec.simulator == "grid") {
    const json base = spec.base;
    const std::string key = spec.parameter;
    spec.point_configuration = [base, key](double v) { return sim::grid::grid_sweep_point(base, key, v); };
    spec.make_point = [](const json& c, const fs::path& dir) { return sim::grid::grid_sweep_runner(c, dir); };
    spec.measure_name = "steps";
    spec.columns = sim::grid::grid_trial_columns(true);  // a point without errors has its own (GridSweepRunner)
    spec.summed_columns = {"would_collide", "would_separate", "misread_moves"};
    spec.measure_label = "moves to form";
  } else {
    throw InputError(fmt::format("--simulator: \"{}\" is neither sim nor grid", spec.simulator));
  }
}

void run_sweep_command(const SweepArgs& args, const CLI::App& cmd, CommandContext& context) {
  SweepSpec spec;
  if (!args.resume.empty()) {
    reject_with_resume(cmd,
                       {"pattern", "--simulator", "--param", "--values", "--layout", "--actions", "--variant",
                        "--no-repeat", "--allow-repeat", "--max-neighbours", "--require-cardinal", "--allow-non-cardinal",
                        "--cardinal-connected", "--allow-disconnected", "--exempt", "--no-north", "--profile", "--config",
                        "--time-limit", "--max-steps", "--misread-occupied", "--misread-empty", "--unsafe-moves",
                        "--trials", "--seed", "--out"},
                       fmt::format("the sweep's settings are in {}/manifest.json", args.resume));
    const json m = sim::read_sweep_manifest(args.resume);
    spec.out_dir = args.resume;
    spec.simulator = m.at("simulator").get<std::string>();
    spec.parameter = m.at("parameter").get<std::string>();
    spec.values = m.at("values").get<std::vector<double>>();
    spec.base = m.at("configuration");
    spec.master_seed = m.at("master_seed").get<std::uint64_t>();
    spec.trials = m.at("trials").get<std::size_t>();
    spec.resume = true;
  } else {
    if (args.pattern.empty()) throw InputError("sweep: a PATTERN is needed (or --resume DIR)");
    if (args.param.empty()) throw InputError("sweep: --param KEY is needed");
    if (args.values.empty()) throw InputError("sweep: --values LIST is needed");
    spec.simulator = args.simulator;
    spec.parameter = args.param;
    spec.values = sim::parse_sweep_values(args.values, "--values");
    if (spec.simulator == "sim") {
      for (const char* grid_only : {"--max-steps", "--misread-occupied", "--misread-empty", "--unsafe-moves"})
        if (cmd.count(grid_only) > 0) throw InputError(fmt::format("{}: only with --simulator grid", grid_only));
      spec.base = sim_base(args, cmd);
    } else if (spec.simulator == "grid") {
      for (const char* sim_only : {"--profile", "--config", "--time-limit"})
        if (cmd.count(sim_only) > 0) throw InputError(fmt::format("{}: only with --simulator sim", sim_only));
      spec.base = grid_base(args);
    } else {
      throw InputError(fmt::format("--simulator: \"{}\" is neither sim nor grid", spec.simulator));
    }
    spec.master_seed = args.seed;
    spec.trials = args.trials;
    spec.out_dir = args.out.empty() ? fs::path("out") / fmt::format("sweep-{}-{}", fs::path(args.pattern).stem().string(),
                                                                  args.param)
                                    : fs::path(args.out);
  }
  spec.threads = args.threads;
  spec.quiet = args.quiet;
  spec.command_line = context.command_line;
  bind_simulator(spec);
  const std::string source = spec.simulator == "sim" ? spec.base.at("pattern").value("source", "")
                                                     : spec.base.value("pattern_source", "");
  spec.title = fmt::format("{} ({}): success against {}", fs::path(source).stem().string(), spec.simulator, spec.parameter);

  std::optional<RunDirectoryGuard> guard;
  if (!spec.resume) guard.emplace(spec.out_dir);
  const sim::SweepResult result = guard ? guard->run([&] { return sim::run_sweep(spec); }) : sim::run_sweep(spec);
  if (guard) guard->keep();

  fmt::print("sweep {} ({}): {} = {} value{}, {} trials each, seed {} -> {}\n", source, spec.simulator, spec.parameter,
             spec.values.size(), spec.values.size() == 1 ? "" : "s", spec.trials, spec.master_seed, spec.out_dir.string());
  // The first column is as wide as the parameter's name (never cut) or its widest value.
  std::size_t width = spec.parameter.size();
  for (const auto& r : result.rows) width = std::max(width, fmt::format("{}", r.value).size());
  fmt::print("  {:>{}}  {:>8}  {:>17}  {:>12}  {}\n", spec.parameter, width, spec.success_outcome, "95 % interval",
             "median", "other outcomes");
  for (const auto& r : result.rows) {
    std::string others;
    for (const auto& [o, n] : r.outcomes)
      if (o != spec.success_outcome) others += fmt::format("{}{} {}", others.empty() ? "" : ", ", o, n);
    fmt::print("  {:>{}}  {:>4}/{:<3}  [{:.3f}, {:.3f}]  {:>12}  {}\n", r.value, width, r.successes, r.trials, r.ci_low,
               r.ci_high, r.measure.count ? fmt::format("{:.6g}", r.measure.median) : std::string("-"), others);
  }
  fmt::print("  table {}, {}; figure {}\n", (spec.out_dir / "sweep.csv").string(), (spec.out_dir / "sweep.json").string(),
             (spec.out_dir / "sweep.svg").string());
  // A batch of measurements: exit 0 whatever the outcomes (as sim).
  context.exit_code = 0;
}

}  // namespace

void register_sweep_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "One batch (grid or sim) per value of one parameter: success rate with "
                                          "confidence intervals and time to form, as a table and a figure");
  add_pattern_argument(*cmd, args->pattern, false);
  cmd->add_option("--simulator", args->simulator, "sim (continuous, default) or grid")->capture_default_str();
  cmd->add_option("--param", args->param,
                  "The swept key: a numeric sim configuration key (e.g. noise_bearing_sd_deg), or for grid "
                  "misread_occupied, misread_empty or misread (both)");
  cmd->add_option("--values", args->values, "Comma-separated values of the key, e.g. 0,5,10,15,20");
  args->rules.add_to(*cmd);
  cmd->add_option("--profile", args->profile, "sim: named simulator model (as swarmform sim; default robust)");
  cmd->add_option("--config", args->config_path, "sim: JSON file of simulator parameters (as swarmform sim)");
  cmd->add_option("--time-limit", args->time_limit, "sim: simulated seconds per trial")->check(finite_positive());
  cmd->add_option("--max-steps", args->max_steps, "grid: step cap per trial")->check(whole_number(1))->capture_default_str();
  cmd->add_option("--misread-occupied", args->misread_occupied,
                  "grid: probability that a reading sees an occupied link empty (the value of the key not swept)")
      ->check(finite_at_least(0));
  cmd->add_option("--misread-empty", args->misread_empty, "grid: probability that a reading sees an empty link occupied")
      ->check(finite_at_least(0));
  cmd->add_option("--unsafe-moves", args->unsafe_moves,
                  "grid: refuse (default: the world refuses a move unsafe in the true arrangement and counts it) or "
                  "end (the move happens: the trial ends as collision or separated)")
      ->capture_default_str();
  cmd->add_option("--trials", args->trials, "Trials per value")->check(whole_number(1))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Master seed of every point (trial i of each point uses the same seed)")
      ->check(whole_number(0))
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Worker threads (results do not depend on it)");
  cmd->add_option("--out", args->out, "Sweep directory (default out/sweep-<pattern>-<param>)");
  cmd->add_option("--resume", args->resume, "Finish the sweep in this directory (its manifest gives the settings)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, cmd, &context] { run_sweep_command(*args, *cmd, context); });
}

}  // namespace swarmform::cli
