// swarmform grid: Monte Carlo batches in the discrete grid world (docs/method.md §8).
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "core/layout.hpp"
#include "rules/policy.hpp"
#include "rules/policy_transfer.hpp"
#include "sim/grid/grid_batch.hpp"
#include "sim/grid/grid_output.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"
#include "support/shard.hpp"
#include "support/text_file.hpp"
#include "support/work_pool.hpp"

namespace swarmform::cli {

using core::Layout;
using sim::BatchSpec;
using sim::BatchSummary;
using sim::read_manifest;
using sim::run_batch;
using sim::grid::GridBatchConfig;
using support::InputError;
using support::write_text_file;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct GridArgs {
  std::string pattern;
  RuleOptions rules;
  std::size_t trials = 100;
  std::uint64_t seed = 1;
  int threads = 1;
  std::uint64_t max_steps = 10'000'000;
  std::string init = "random";
  std::string out;
  std::string resume;
  std::string shard;
  bool trace = false;
  bool full_checks = false;
  bool quiet = false;
  std::string policy;
  bool policy_transfer = false;
  sim::grid::GridSensingNoise noise;
};

GridBatchConfig config_from_args(const GridArgs& args) {
  if (args.pattern.empty()) throw InputError("grid: a PATTERN is needed (or --resume DIR)");
  if (args.max_steps == 0) throw InputError("--max-steps: must be at least 1");
  GridBatchConfig c;
  const Layout layout = args.rules.build_layout();
  const auto file = load_pattern(args.pattern, layout);
  // --exempt auto is resolved once here; the manifest records the list.
  c.rule_spec = resolve_auto_exempt(args.rules, file.pattern);
  c.pattern_source = file.source;
  c.desired = file.pattern;
  if (args.init != "random") {
    const auto start = load_pattern(args.init, layout);
    c.start = start.pattern.cells();
    c.start_source = start.source;
  }
  c.max_steps = args.max_steps;
  c.trace = args.trace;
  c.full_checks = args.full_checks;
  c.noise = args.noise;
  c.finish();
  if (!args.policy.empty()) {
    // Checked against the rules, then kept in the manifest's JSON form (for --resume).
    if (args.policy_transfer) {
      std::vector<core::State> left_out;
      const auto text = support::read_text_file(args.policy, "policy");
      c.policy_json = rules::policy_json(rules::transfer_policy(text, args.policy, *c.rules, left_out));
      fmt::print(stderr, "grid: --policy-transfer: {} state(s) of {} left out (not active under these rules){}{}\n",
                 left_out.size(), args.policy, left_out.empty() ? "" : ": ", fmt::join(left_out, ", "));
    } else {
      c.policy_json = rules::policy_json(rules::read_policy_file(args.policy, *c.rules));
    }
    c.policy_source = args.policy;
    c.finish();
  }
  return c;
}

void run_grid(const GridArgs& args, const CLI::App& cmd, CommandContext& context) {
  GridBatchConfig config;
  BatchSpec spec;
  if (!args.resume.empty()) {
    reject_with_resume(cmd,
                       {"pattern", "--layout", "--actions", "--variant", "--no-repeat", "--allow-repeat",
                        "--max-neighbours", "--require-cardinal", "--allow-non-cardinal", "--cardinal-connected",
                        "--allow-disconnected", "--exempt", "--no-north", "--trials", "--seed", "--max-steps", "--init",
                        "--out", "--trace", "--checked", "--policy", "--policy-transfer", "--shard", "--misread-occupied",
                        "--misread-empty", "--unsafe-moves"},
                       fmt::format("the configuration comes from {}/manifest.json", args.resume));
    const json manifest = read_manifest(args.resume);
    config = GridBatchConfig::from_manifest(manifest, args.resume);
    spec.out_dir = args.resume;
    spec.master_seed = manifest.at("master_seed").get<std::uint64_t>();
    spec.trials = manifest.at("trials").get<std::size_t>();
    spec.threads = cmd.count("--threads") > 0 ? args.threads : manifest.value("threads", 1);
    spec.resume = true;
  } else {
    config = config_from_args(args);
    // As sim: the default run directory is out/grid-<pattern>.
    spec.out_dir = args.out.empty() ? fs::path("out") / fmt::format("grid-{}", fs::path(config.pattern_source).stem().string())
                                    : fs::path(args.out);
    spec.master_seed = args.seed;
    spec.trials = args.trials;
    spec.threads = args.threads;
    if (!args.shard.empty()) spec.shard = support::parse_shard(args.shard);
  }
  if (spec.trials == 0) throw InputError("--trials: must be at least 1");
  spec.command = "grid";
  spec.configuration = config.configuration();
  spec.measure_name = "steps";
  spec.columns = sim::grid::grid_trial_columns(config.noise.any());
  spec.quiet = args.quiet;
  spec.command_line = context.command_line;
  std::optional<RunDirectoryGuard> guard;
  if (!spec.resume && support::is_root()) guard.emplace(spec.out_dir);
  if (config.trace) {
    std::error_code ec;
    fs::create_directories(spec.out_dir / "traces", ec);
    if (ec) throw InputError(fmt::format("{}: cannot create ({})", (spec.out_dir / "traces").string(), ec.message()));
  }

  const fs::path trace_dir = spec.out_dir / "traces";
  spec.run_trial = [&config, trace_dir](std::size_t index, std::uint64_t seed) {
    return run_grid_batch_trial(config, trace_dir, index, seed);
  };

  const BatchSummary summary = guard ? guard->run([&] { return run_batch(spec); }) : run_batch(spec);
  if (guard) guard->keep();
  if (!support::is_root()) return;  // an MPI worker rank: the root writes the run directory
  write_text_file(spec.out_dir / "steps.svg", grid_steps_histogram(config, summary));
  fmt::print("{}", grid_batch_text(config, spec.out_dir, spec.master_seed, summary));
  // The check a batch makes: does the pattern form? Exit 1 when no trial formed it.
  const auto formed = summary.outcomes.find("formed");
  context.exit_code = formed != summary.outcomes.end() && formed->second > 0 ? 0 : 1;
}

}  // namespace

void register_grid_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<GridArgs>();
  auto* cmd = app.add_subcommand("grid", "Monte Carlo trials in the discrete grid world: steps until the pattern forms");
  add_pattern_argument(*cmd, args->pattern, false);
  args->rules.add_to(*cmd);
  cmd->add_option("--trials", args->trials, "Number of trials")->check(whole_number(1))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Master seed (trial i runs with trial_seed(seed, i))")
      ->check(whole_number(0))
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Worker threads (results do not depend on it)");
  cmd->add_option("--max-steps", args->max_steps, "Step cap per trial (then the outcome is capped)")
      ->check(whole_number(1))
      ->capture_default_str();
  cmd->add_option("--init", args->init, "Start: random (connected growth, method §8) or a pattern FILE")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Run directory: manifest.json, trials.csv, summary.json, steps.svg (default out/grid-<pattern>)");
  cmd->add_option("--resume", args->resume, "Finish the interrupted batch in DIR (configuration from its manifest)");
  add_shard_option(*cmd, args->shard);
  cmd->add_flag("--trace", args->trace, "Write traces/trial-<i>.jsonl (every move; large for long trials)");
  cmd->add_flag("--checked", args->full_checks,
                "Recompute every state and check global connectivity after every step (slow)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--policy", args->policy,
                  "Action probabilities (a policy file of swarmform optimise, JSON or table; default uniform)");
  cmd->add_flag("--policy-transfer", args->policy_transfer,
                "With --policy: leave out the file's states that are not active under these rules (a policy "
                "optimised for another pattern)");
  cmd->add_option("--misread-occupied", args->noise.misread_occupied,
                  "Sensing errors (docs/noise.md): probability that a reading sees an occupied link empty")
      ->check(finite_at_least(0));
  cmd->add_option("--misread-empty", args->noise.misread_empty,
                  "Sensing errors: probability that a reading sees an empty link occupied")
      ->check(finite_at_least(0));
  cmd->add_option("--unsafe-moves", args->noise.unsafe_moves,
                  "With sensing errors, a move unsafe in the true arrangement: refuse (the world refuses and counts it) "
                  "or end (it happens: the trial ends as collision or separated)")
      ->capture_default_str();
  cmd->callback([args, cmd, &context] { run_grid(*args, *cmd, context); });
}

}  // namespace swarmform::cli
