// swarmform rules: derive and print the rules for a pattern (or read a rule table back).
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "report/rules_summary.hpp"
#include "rules/rule_table_file.hpp"
#include "support/input_error.hpp"
#include "support/text_file.hpp"

namespace swarmform::cli {

using support::InputError;
using support::read_text_file;
using core::ActionSpace;
using core::Layout;
using core::Pattern;
using core::PatternFile;
using core::State;
using rules::RuleSet;
using rules::parse_swarmulator_table;
using rules::write_swarmulator_table;
using report::RulesSummaryOptions;
using report::rules_summary_json;
using report::rules_summary_text;

namespace {

struct RulesArgs {
  std::string pattern;
  RuleOptions rules;
  std::string format = "text";
  std::string import_path;
  std::size_t table_limit = 100000;
};

void run_rules(const RulesArgs& args, CommandContext& context) {
  const Layout layout = args.rules.build_layout();
  std::optional<PatternFile> pattern;
  if (!args.pattern.empty()) pattern = load_pattern(args.pattern, layout);

  std::optional<RuleSet> rules;
  if (!args.import_path.empty()) {
    if (args.rules.has_behaviour_options())
      throw InputError("--import: behaviour options do not apply to an imported rule table");
    const auto text = read_text_file(args.import_path, "rule table");
    const ActionSpace actions = args.rules.build_actions(layout);
    auto table = parse_swarmulator_table(text, args.import_path, layout, actions);
    std::vector<State> desired = pattern ? pattern->pattern.desired_states(layout) : std::vector<State>{};
    rules.emplace(RuleSet::from_table(layout, actions, desired, table, args.rules.no_north));
  } else {
    if (!pattern) throw InputError("rules: a PATTERN is needed (or --import FILE)");
    rules.emplace(args.rules.build_rules(pattern->pattern));
  }

  const Pattern* shown = pattern ? &pattern->pattern : nullptr;
  RulesSummaryOptions options;
  options.table_limit = args.table_limit;
  if (args.format == "text") {
    if (pattern) fmt::print("pattern    {}\n", pattern->source);
    if (!args.import_path.empty()) fmt::print("imported   {}\n", args.import_path);
    fmt::print("{}", rules_summary_text(*rules, shown, options));
  } else if (args.format == "json") {
    auto j = rules_summary_json(*rules, shown, options);
    if (pattern) j["pattern_file"] = pattern->source;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}", write_swarmulator_table(*rules));
  }
  context.exit_code = 0;
}

}  // namespace

void register_rules_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<RulesArgs>();
  auto* cmd = app.add_subcommand("rules", "Derive the local rules of a pattern: S_des, Q_safe, state classes");
  add_pattern_argument(*cmd, args->pattern, false);
  args->rules.add_to(*cmd);
  cmd->add_option("--format", args->format, "Output: text, json, or swarmulator (the authors' rule-table format)")
      ->check(CLI::IsMember({"text", "json", "swarmulator"}))
      ->capture_default_str();
  cmd->add_option("--import", args->import_path,
                  "Read a swarmulator rule table instead of deriving the rules (PATTERN, if given, names the desired states)");
  cmd->add_option("--table-limit", args->table_limit, "Most rows of the state-action table to print")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->callback([args, &context] { run_rules(*args, context); });
}

}  // namespace swarmform::cli
