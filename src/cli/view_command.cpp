// swarmform view: a self-contained HTML animation of a grid or continuous trace.
#include <fstream>

#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "report/trace_classes.hpp"
#include "report/trace_policy.hpp"
#include "report/view_page.hpp"
#include "rules/policy.hpp"
#include "sim/runner/trace_reader.hpp"
#include "support/input_error.hpp"
#include "support/text_file.hpp"

namespace swarmform::cli {

using support::write_text_file;
using rules::RuleSet;
using sim::Trace;
using sim::read_trace;
using report::classify_trace;
using report::rules_for_trace;
using report::view_html;

namespace {

struct ViewArgs {
  std::string trace;
  std::string out = "view.html";
  std::string policy;
};

void run_view(const ViewArgs& args, CommandContext& context) {
  const Trace trace = read_trace(args.trace);
  const RuleSet rules = rules_for_trace(trace);
  const auto classes = classify_trace(trace, rules);
  std::string html;
  if (args.policy.empty()) {
    html = view_html(trace, classes);
  } else {
    // Exit 2 naming the state when the policy does not fit the trace's rules.
    const auto policy = rules::read_policy_file(args.policy, rules);
    const auto data = report::trace_policy_json(trace, rules, policy, args.policy);
    html = view_html(trace, classes, &data);
  }
  write_text_file(args.out, html);
  fmt::print("{}\n", args.out);
  context.exit_code = 0;
}

}  // namespace

void register_view_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand("view", "Write a self-contained HTML animation of a grid or continuous trace (JSONL)");
  cmd->add_option("trace", args->trace, "A trace file written by swarmform grid --trace or swarmform sim --trace")
      ->required();
  cmd->add_option("--out,-o", args->out, "The HTML file to write")->capture_default_str();
  cmd->add_option("--policy", args->policy,
                  "A policy file (JSON or table, docs/optimise.md) of the trace's rules: the page shows each move's "
                  "probability under it and its state's policy row (continuous traces: the acting robots' rows)");
  cmd->callback([args, &context] { run_view(*args, context); });
}

}  // namespace swarmform::cli
