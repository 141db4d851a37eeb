// swarmform global: the whole pattern graph G_P of a small swarm, checked, with reachability
// and the exact expected steps to form the pattern (docs/method.md §11).
#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/imported_rules.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "global/global_analysis.hpp"
#include "global/global_output.hpp"
#include "rules/policy.hpp"

namespace swarmform::cli {

using core::Layout;
using rules::RuleSet;
using global::GlobalOptions;
using global::global_report_json;
using global::global_report_text;
using global::run_global_analysis;

namespace {

struct GlobalArgs {
  std::string pattern;
  RuleOptions rules;
  std::string import_path;
  std::string start;
  std::string format = "text";
  int threads = 1;
  bool no_expected = false;
  bool no_symmetry = false;
  double tolerance = 1e-9;
  double relaxation = global::ExpectedStepsOptions::kDefaultRelaxation;
  int max_iterations = 5000;
  std::size_t show = 5;
  std::string policy;
  bool quiet = false;
};

void run_global(const GlobalArgs& args, bool solver_bounds_from_user, CommandContext& context) {
  const Layout layout = args.rules.build_layout();
  const auto pattern = load_pattern(args.pattern, layout);
  const RuleSet rules = rules_or_import(args.rules, args.import_path, pattern.pattern);
  GlobalOptions options;
  options.progress = !args.quiet;
  options.threads = args.threads;
  options.expected_steps = !args.no_expected;
  options.solver.tolerance = args.tolerance;
  options.solver.max_iterations = args.max_iterations;
  options.solver.use_symmetry = !args.no_symmetry;
  options.solver.relaxation = args.relaxation;
  options.show = args.show;
  if (!args.policy.empty()) {
    options.policy = rules::read_policy_file(args.policy, rules);
    options.policy_source = args.policy;
  }
  if (!args.start.empty()) {
    const auto start = load_pattern(args.start, layout);
    options.start = start.pattern;
    options.start_source = start.source;
  }
  const auto result = run_global_analysis(rules, pattern.pattern, options);
  if (args.format == "json") {
    auto j = global_report_json(result, rules, pattern.pattern, options);
    j["pattern_file"] = pattern.source;
    if (options.policy)
      j["policy"] = {{"source", options.policy_source}, {"uniform", options.policy->is_uniform()}};
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("pattern    {}\n", pattern.source);
    if (options.policy)
      fmt::print("policy     {} ({})\n", options.policy_source,
                 options.policy->is_uniform() ? "uniform" : "action probabilities of the file");
    fmt::print("{}", global_report_text(result, rules, pattern.pattern, options));
  }
  switch (global::global_outcome(result, solver_bounds_from_user)) {
    case global::GlobalOutcome::holds: context.exit_code = 0; break;
    case global::GlobalOutcome::fails: context.exit_code = 1; break;
    case global::GlobalOutcome::solver_limit:
      // Ours: the default bounds did not suffice. Exit 3, as an internal error.
      fmt::print(stderr,
                 "swarmform: limit: the expected-steps solve did not converge within the default bounds ({} "
                 "iterations, relative residual below {:g}); --max-iterations or --tolerance sets them\n",
                 options.solver.max_iterations, options.solver.tolerance);
      context.exit_code = 3;
      break;
  }
}

}  // namespace

void register_global_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<GlobalArgs>();
  auto* cmd = app.add_subcommand(
      "global",
      "Build G_P (every connected arrangement of the pattern's robots, every safe action an edge), check it, and "
      "compute reachability and the exact expected steps to form the pattern. Exit 1 when an edge is unsafe, "
      "another arrangement has no active robot, some arrangement cannot reach the pattern, or the solve does not "
      "converge within the --max-iterations and --tolerance given; exit 3 when it does not converge within the "
      "default bounds (a limit of swarmform).");
  add_pattern_argument(*cmd, args->pattern);
  args->rules.add_to(*cmd);
  cmd->add_option("--import", args->import_path,
                  "Analyse a swarmulator rule table instead of derived rules (PATTERN names the desired states)");
  cmd->add_option("--start", args->start, "A start arrangement (pattern file) for the expected steps");
  cmd->add_option("--format", args->format, "Output: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Worker threads (results do not depend on it)");
  cmd->add_flag("--no-expected", args->no_expected, "Skip the expected-steps solve");
  cmd->add_flag("--no-symmetry", args->no_symmetry,
                "Solve one unknown per chain state, not one per orbit of the pattern's symmetries (slower; for comparison)");
  cmd->add_option("--tolerance", args->tolerance, "Relative residual the solve must reach")
      ->check(finite_positive())
      ->capture_default_str();
  cmd->add_option("--relaxation", args->relaxation,
                  "Relaxation factor of the preconditioner's sweeps, above 0 and below 2 (1: symmetric Gauss-Seidel; "
                  "the answer is the same to the tolerance, only the iterations change)")
      ->check(finite_between(0, 2))
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Most solver iterations")
      ->check(whole_number(1, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->add_option("--show", args->show, "Most arrangements drawn per list")->check(whole_number(0))->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--policy", args->policy,
                  "Action probabilities for the expected steps (a policy file of swarmform optimise; default uniform)");
  cmd->callback([args, cmd, &context] {
    run_global(*args, cmd->count("--max-iterations") + cmd->count("--tolerance") > 0, context);
  });
}

}  // namespace swarmform::cli
