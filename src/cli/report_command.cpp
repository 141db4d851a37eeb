// swarmform report: one self-contained HTML page about a pattern (rules, proof, uniqueness)
// or about a `grid` / `sim` run directory.
#include <algorithm>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "cli/paper_notes.hpp"
#include "cli/rule_options.hpp"
#include "optimise/policy_summary.hpp"
#include "paper/paper_claims.hpp"
#include "report/report_builder.hpp"
#include "report/report_page.hpp"
#include "report/run_directory.hpp"
#include "report/study.hpp"
#include "rules/policy.hpp"
#include "support/input_error.hpp"
#include "support/json_file.hpp"
#include "support/text_file.hpp"

namespace swarmform::cli {

using support::InputError;
using support::read_json_file;
using support::write_text_file;
using core::Layout;
using core::PatternFile;
using report::PatternReportOptions;
using report::ReportInput;
using report::is_run_directory;
using report::pattern_report_input;
using report::read_run_directory;
using report::report_html;
using report::run_report_input;
using report::attach_global;
using report::attach_run;
using report::study_report_input;

namespace {

struct ReportArgs {
  std::string target;
  std::string out = "report.html";
  RuleOptions rules;
  std::string proof_json, unique_json;
  std::vector<std::string> runs;
  std::vector<std::string> presets;
  std::vector<std::string> global_json;
  std::string around;
  bool variant_given = false;
  std::vector<std::string> skip;
  double unique_time_limit = 60;
  std::size_t max_counter_examples = 1000;
  int threads = 1;
  bool quiet = false;
  std::string policy;
};

void run_report(const ReportArgs& args, CommandContext& context) {
  ReportInput input;
  // report --policy: the policy's part (docs/optimise.md), for the main behaviour's rules.
  std::optional<rules::RuleSet> main_rules;
  std::optional<core::Pattern> main_pattern;
  if (is_run_directory(args.target)) {
    if (!args.policy.empty())
      throw InputError("--policy: for a pattern report (the report of a run directory names the policy it ran with)");
    input = run_report_input(args.target);
  } else {
    std::error_code ec;
    if (std::filesystem::is_directory(args.target, ec))
      throw InputError(fmt::format("{}: a directory without manifest.json is not a swarmform run directory", args.target));
    const Layout layout = args.rules.build_layout();
    const PatternFile pattern = load_pattern(args.target, layout);
    PatternReportOptions options;
    options.pattern_file = pattern.source;
    if (args.unique_time_limit < 0) throw InputError("--unique-time-limit: must be >= 0 seconds");
    options.unique_seconds = args.unique_time_limit;
    options.max_counter_examples = args.max_counter_examples;
    options.threads = args.threads;
    options.progress = !args.quiet;
    for (const auto& part : args.skip) {
      if (part == "proof")
        options.run_proof = false;
      else if (part == "unique")
        options.run_unique = false;
    }
    if (!args.presets.empty() && args.variant_given)
      throw InputError("--presets and --variant: give one (--presets names the behaviours of the report)");
    if (!args.around.empty()) options.around = rules::parse_state_ids(args.around, "--around");
    main_pattern = pattern.pattern;
    if (args.presets.empty()) {
      main_rules = args.rules.build_rules(pattern.pattern);
      input = pattern_report_input(*main_rules, pattern.pattern, options);
    } else {
      // Every preset side by side, each with the other rule options of the command line.
      std::vector<rules::RuleSet> sets;
      std::vector<std::string> names = args.presets;
      if (names.size() == 1 && names[0] == "all") names = rules::Behaviour::preset_names();
      for (const auto& name : names) {
        RuleOptions spec = args.rules;
        spec.variant = name;
        sets.push_back(spec.build_rules(pattern.pattern));
      }
      main_rules = sets.front();
      input = study_report_input(sets, pattern.pattern, options);
    }
  }
  if (!args.policy.empty()) {
    // Exit 2 naming the state when the policy does not fit the rules (rules::read_policy_file).
    const rules::Policy policy = rules::read_policy_file(args.policy, *main_rules);
    optimise::PolicySummaryOptions po;
    po.source = args.policy;
    po.exact = std::find(args.skip.begin(), args.skip.end(), "policy-exact") == args.skip.end();
    po.exact_options.threads = args.threads;
    input.policy.data = optimise::policy_summary(*main_rules, *main_pattern, policy, po);
  }
  for (const auto& file : args.global_json)
    attach_global(input, read_json_file(file, "global JSON"), file);
  for (const auto& dir : args.runs) {
    if (!is_run_directory(dir)) throw InputError(fmt::format("--run {}: not a run directory (no manifest.json)", dir));
    if (input.pattern)
      attach_run(input, read_run_directory(dir));
    else
      input.runs.push_back(read_run_directory(dir));
  }
  // Documents given on the command line replace what this build computes.
  if (!args.proof_json.empty()) input.proof.data = read_json_file(args.proof_json, "proof JSON");
  if (!args.unique_json.empty()) input.unique.data = read_json_file(args.unique_json, "uniqueness JSON");
  write_text_file(args.out, report_html(input));
  fmt::print("{}\n", args.out);
  // Where the report's results differ from the paper's, one line each (as on the page).
  print_paper_lines(paper::paper_difference_lines(report::paper_results(input)));
  context.exit_code = 0;
}

}  // namespace

void register_report_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand(
      "report", "Write one self-contained HTML report of a pattern (rules, proof, uniqueness) or of a grid/sim run directory");
  cmd->add_option("target", args->target,
                  "A pattern file (or bundled pattern name such as triangle9), or a run directory of swarmform grid/sim")
      ->required();
  cmd->add_option("--out,-o", args->out, "The HTML file to write")->capture_default_str();
  args->rules.add_to(*cmd);
  cmd->add_option("--proof-json", args->proof_json,
                  "Show this proof document (swarmform prove --format json) instead of computing one");
  cmd->add_option("--unique-json", args->unique_json,
                  "Show this uniqueness document (swarmform unique --format json) instead of computing one");
  cmd->add_option("--run", args->runs,
                  "Add a grid/sim run directory of this pattern to a pattern report (repeat for several); it must be "
                  "of the report's pattern and one of its behaviours");
  cmd->add_option("--presets", args->presets,
                  "Report on several presets side by side (comma-separated, or all: baseline,alt1,...,alt4); the first "
                  "is the main one")
      ->delimiter(',');
  cmd->add_option("--global-json", args->global_json,
                  "Add a global analysis (swarmform global --format json) of this pattern under one of the report's "
                  "behaviours (repeat for several)");
  cmd->add_option("--around", args->around,
                  "States whose neighbourhood in G1 + G2 + G3 is drawn (comma-separated ids; default: the desired states)");
  cmd->add_option("--skip", args->skip, "Parts of a pattern report not to compute: proof, unique, policy-exact")
      ->delimiter(',')
      ->check(CLI::IsMember({"proof", "unique", "policy-exact"}));
  cmd->add_option("--policy", args->policy,
                  "Add a section about this policy file (JSON or table, docs/optimise.md): its most changed states "
                  "against uniform, drawn, the exact expected moves of uniform and of the policy (growth start, line, "
                  "all starts; skip with --skip policy-exact), and whether the report's --run batches ran with it");
  cmd->add_option("--unique-time-limit", args->unique_time_limit,
                  "Stop the uniqueness search after this many seconds (0: no limit); an unfinished search is shown as such")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->add_option("--max-counter-examples", args->max_counter_examples,
                  "Counter-examples of the uniqueness search kept in the page (the count is always exact)")
      ->check(whole_number(0))
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Threads for the uniqueness search");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, cmd, &context] {
    args->variant_given = cmd->get_option("--variant")->count() > 0;
    run_report(*args, context);
  });
}

}  // namespace swarmform::cli
