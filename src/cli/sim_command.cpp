// swarmform sim: batches of continuous-time, continuous-space trials with asynchronous
// robots (docs/method.md §9). The simulator is in src/sim/continuous/, the batch runner in src/sim/runner/.
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "cli/paper_notes.hpp"
#include "cli/rule_options.hpp"
#include "core/layout.hpp"
#include "rules/policy.hpp"
#include "rules/policy_transfer.hpp"
#include "sim/continuous/sim_batch.hpp"
#include "sim/continuous/sim_output.hpp"
#include "sim/continuous/sim_trial.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"
#include "support/json_file.hpp"
#include "support/shard.hpp"
#include "support/text_file.hpp"
#include "support/work_pool.hpp"

namespace swarmform::cli {

using core::Layout;
using sim::BatchSpec;
using sim::BatchSummary;
using sim::run_batch;
using sim::continuous::SimBatchTotals;
using sim::continuous::SimConfig;
using sim::continuous::SimTrialSetup;
using sim::continuous::sim_config_documentation;
using sim::continuous::sim_trial_columns;
using support::InputError;
using support::read_json_file;
using support::write_text_file;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SimArgs {
  std::string pattern;
  RuleOptions rules;
  std::string import_path;
  std::string profile;
  std::string config_path;
  bool print_config = false;
  std::size_t trials = 50;
  std::uint64_t seed = 1;
  int threads = 1;
  double time_limit = 0;  // 0: the configuration's
  std::string out;
  std::string resume;
  std::string shard;
  bool trace = false;
  bool quiet = false;
  std::string policy;
  bool policy_transfer = false;
};

// The resolved configuration as JSON (stdout: usable as a --config file) and what each key
// means (stderr).
void print_config(const SimConfig& config) {
  fmt::print("{}\n", config.to_json().dump(2));
  std::string doc = "# swarmform sim configuration keys (a --config file may give any subset):\n";
  for (auto& [key, text] : sim_config_documentation()) doc += fmt::format("#   {:36} {}\n", key, text);
  fmt::print(stderr, "{}", doc);
}

// The start arrangement of placement kind "pattern": read once, kept in the configuration.
void resolve_placement(SimConfig& config, std::size_t robots) {
  auto& p = config.placement;
  if (p.kind != "pattern") return;
  if (p.cells.empty()) {
    const auto file = load_pattern(p.file, Layout::moore());
    p.cells = file.pattern.cells();
  }
  if (p.cells.size() != robots)
    throw InputError(fmt::format("placement: the start arrangement has {} robots, the pattern {}", p.cells.size(), robots));
}

// The configuration from --profile, --config, --variant and --time-limit, in that order.
SimConfig resolved_config(const SimArgs& args, const CLI::App& cmd) {
  return resolved_sim_config(args.profile, args.config_path, args.rules.variant, args.time_limit, cmd);
}

// Whether any behaviour option was given (they do not apply to an imported table).
bool rules_options_given(const CLI::App& cmd) {
  for (const char* name : {"--variant", "--no-repeat", "--allow-repeat", "--max-neighbours", "--require-cardinal",
                           "--allow-non-cardinal", "--cardinal-connected", "--allow-disconnected", "--exempt"})
    if (cmd.count(name) > 0) return true;
  return false;
}

void run_sim(const SimArgs& args, CommandContext& context, const CLI::App& cmd) {
  if (args.print_config) {
    print_config(resolved_config(args, cmd));
    context.exit_code = 0;
    return;
  }
  json configuration;
  std::size_t trials = args.trials;
  std::uint64_t seed = args.seed;
  fs::path out_dir;
  const bool resume = !args.resume.empty();
  if (resume) {
    reject_with_resume(cmd,
                       {"pattern", "--config", "--profile", "--import", "--layout", "--actions", "--variant", "--no-repeat",
                        "--allow-repeat", "--max-neighbours", "--require-cardinal", "--allow-non-cardinal", "--cardinal-connected", "--allow-disconnected", "--exempt", "--no-north",
                        "--trials", "--seed", "--time-limit", "--out", "--trace", "--policy", "--policy-transfer",
                        "--shard"},
                       "the batch's own settings are in its manifest");
    out_dir = args.resume;
    const json manifest = sim::continuous::read_sim_manifest(out_dir);
    configuration = manifest.at("configuration");
    trials = manifest.at("trials").get<std::size_t>();
    seed = manifest.at("master_seed").get<std::uint64_t>();
  } else {
    if (args.pattern.empty()) throw InputError("sim: a PATTERN is needed (or --print-config, or --resume DIR)");
    const auto file = load_pattern(args.pattern, Layout::moore());
    SimConfig config = resolved_config(args, cmd);
    resolve_placement(config, file.pattern.size());
    if (args.trials < 1) throw InputError("--trials: must be at least 1");
    sim::continuous::SimRulesSource rules{args.rules, "", ""};
    if (!args.import_path.empty()) {
      if (rules_options_given(cmd))
        throw InputError("--import: behaviour options do not apply to an imported rule table");
      rules.table_source = args.import_path;
      rules.table_text = support::read_text_file(args.import_path, "rule table");
    } else {
      // The configuration's exemption list unless --exempt names one; "auto" is resolved
      // once here and the manifest records the list.
      rules.spec.variant = config.variant;
      if (rules.spec.exempt.empty()) rules.spec.exempt = config.exempt;
      rules.spec = resolve_auto_exempt(rules.spec, file.pattern, args.threads);
    }
    configuration = sim::continuous::sim_batch_configuration(file.source, file.pattern, config, rules, args.trace);
    if (args.policy_transfer && args.policy.empty()) throw InputError("--policy-transfer: needs --policy FILE");
    if (!args.policy.empty()) {
      // Checked against the batch's rules, then kept in the manifest (for --resume); the
      // robots draw their actions by it (docs/optimise.md).
      const auto batch_rules = sim::continuous::sim_batch_rules(configuration, file.pattern, config);
      if (args.policy_transfer) {
        std::vector<core::State> left_out;
        const auto text = support::read_text_file(args.policy, "policy");
        configuration["policy"] = rules::policy_json(rules::transfer_policy(text, args.policy, *batch_rules, left_out));
        fmt::print(stderr, "sim: --policy-transfer: {} state(s) of {} left out (not active under these rules){}{}\n",
                   left_out.size(), args.policy, left_out.empty() ? "" : ": ", fmt::join(left_out, ", "));
      } else {
        configuration["policy"] = rules::policy_json(rules::read_policy_file(args.policy, *batch_rules));
      }
      configuration["policy_source"] = args.policy;
    }
    out_dir = args.out.empty() ? fs::path("out") / fmt::format("sim-{}", fs::path(file.source).stem().string()) : fs::path(args.out);
  }

  const SimTrialSetup setup = sim::continuous::sim_setup_from_configuration(configuration, out_dir);
  std::optional<RunDirectoryGuard> guard;
  if (!resume && support::is_root()) guard.emplace(out_dir);
  for (const auto& dir : {setup.trace_dir, setup.forensics_dir}) {
    if (!dir) continue;
    std::error_code ec;
    fs::create_directories(*dir, ec);
    if (ec) throw InputError(fmt::format("{}: cannot create ({})", dir->string(), ec.message()));
  }

  BatchSpec spec;
  spec.out_dir = out_dir;
  spec.command = "sim";
  spec.configuration = configuration;
  spec.master_seed = seed;
  spec.trials = trials;
  spec.threads = args.threads;
  spec.measure_name = "time_s";
  spec.columns = sim_trial_columns();
  spec.resume = resume;
  if (!resume && !args.shard.empty()) spec.shard = support::parse_shard(args.shard);
  spec.quiet = args.quiet;
  spec.command_line = context.command_line;
  spec.run_trial = [&setup](std::size_t index, std::uint64_t trial_seed) {
    return to_trial_result(run_sim_trial(setup, index, trial_seed));
  };
  const double time_limit = setup.config.time_limit;
  const fs::path forensics_dir = setup.forensics_dir.value_or(fs::path());
  spec.extend_summary = [time_limit, forensics_dir](const BatchSummary& summary, json& summary_json) {
    sim::continuous::add_sim_totals(summary_json, sim::continuous::sim_batch_totals(summary), summary, time_limit,
                                    forensics_dir);
  };
  const BatchSummary summary = guard ? guard->run([&] { return run_batch(spec); }) : run_batch(spec);
  if (guard) guard->keep();
  if (!support::is_root()) return;  // an MPI worker rank: the root writes the run directory

  // Figures and the simulator's own totals.
  const SimBatchTotals totals = sim::continuous::sim_batch_totals(summary);
  const std::string name = fs::path(configuration["pattern"].value("source", "")).filename().string();
  write_text_file(out_dir / "times.svg", sim::continuous::sim_times_histogram(name, totals, summary, time_limit));
  if (setup.trace_dir && !summary.rows.empty())
    write_text_file(out_dir / "trajectories.svg",
                    sim::continuous::sim_trajectories(name, totals, summary, *setup.trace_dir));
  fmt::print("{}", sim::continuous::sim_batch_text(configuration["pattern"].value("source", ""), seed, time_limit,
                                                   out_dir, summary, totals));
  print_paper_lines(sim_paper_lines(setup.pattern, setup.rules->behaviour().label(), totals.formed_times.size(),
                                    summary.rows.size()));
  // A batch of measurements: exit 0 whatever the outcomes (docs/sim.md; unlike grid).
  context.exit_code = 0;
}

}  // namespace

void register_sim_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand("sim", "Continuous-time simulation of asynchronous robots (method §9): batches of trials");
  add_pattern_argument(*cmd, args->pattern, false);
  args->rules.add_to(*cmd);
  cmd->add_option("--import", args->import_path,
                  "Use a swarmulator rule table instead of derived rules (PATTERN names the desired states)");
  cmd->add_option("--profile", args->profile,
                  "Named simulator model the --config file overrides: robust (default), paper, swarmulator-si");
  cmd->add_option("--config", args->config_path, "JSON file of simulator parameters (any subset; see --print-config)");
  cmd->add_flag("--print-config", args->print_config,
                "Print the resolved configuration (--profile, --config, --variant) as JSON (stdout) and what "
                "every key means (stderr)");
  cmd->add_option("--trials", args->trials, "Number of trials")->check(whole_number(1))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Master seed (trial i uses a seed derived from it)")
      ->check(whole_number(0))
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Worker threads (results do not depend on it)");
  cmd->add_option("--time-limit", args->time_limit, "Simulated seconds per trial (overrides the configuration's time_limit)")
      ->check(finite_positive());
  cmd->add_option("--out", args->out, "Run directory (default out/sim-<pattern>)");
  cmd->add_option("--policy", args->policy,
                  "Action probabilities (a policy file of swarmform optimise, JSON or table; default uniform)");
  cmd->add_flag("--policy-transfer", args->policy_transfer,
                "With --policy: leave out the file's states that are not active under these rules (a policy "
                "optimised for another pattern)");
  cmd->add_option("--resume", args->resume, "Finish the batch in this run directory (its manifest gives the settings)");
  add_shard_option(*cmd, args->shard);
  cmd->add_flag("--trace", args->trace, "Write traces/trial-<i>.jsonl and trajectories.svg");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &context, cmd] { run_sim(*args, context, *cmd); });
}

}  // namespace swarmform::cli
