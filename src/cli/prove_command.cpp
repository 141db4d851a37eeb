// swarmform prove: the local proof of docs/method.md §6 for a pattern's rules, condition by condition.
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/imported_rules.hpp"
#include "cli/option_checks.hpp"
#include "cli/paper_notes.hpp"
#include "cli/rule_options.hpp"
#include "core/core_json.hpp"
#include "proof/dot_export.hpp"
#include "proof/local_proof.hpp"
#include "proof/north_comparison.hpp"
#include "proof/proof_output.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"

namespace swarmform::cli {

using support::InputError;
using core::Layout;
using core::PatternFile;
using rules::parse_state_ids;
using core::State;
using core::pattern_json;
using rules::RuleSet;
using rules::rules_config_json;

namespace {

struct ProveArgs {
  std::string pattern;
  RuleOptions rules;
  std::string format = "text";
  std::string dot_dir;
  std::string around;
  std::string import_path;
  std::vector<std::string> weaker;
  int witnesses = 3;
  std::uint64_t max_failures = 0;
};

void write_dot(const RuleSet& rules, const std::string& dir, const std::vector<State>& around) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("--dot: cannot create directory '{}': {}", dir, ec.message()));
  const proof::LocalGraphBuilder builder(rules);
  for (auto kind : {proof::GraphKind::g1, proof::GraphKind::g2, proof::GraphKind::g2r, proof::GraphKind::g3}) {
    const auto graph = builder.build(kind);
    std::string name = proof::to_string(kind);
    for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const auto path = fs::path(dir) / (name + ".dot");
    std::ofstream out(path);
    out << proof::graph_dot(rules, graph, around);
    if (!out) throw InputError(fmt::format("--dot: cannot write '{}'", path.string()));
  }
}

void run_prove(const ProveArgs& args, CommandContext& context) {
  const Layout layout = args.rules.build_layout();
  const PatternFile pattern = load_pattern(args.pattern, layout);
  const RuleSet rules = rules_or_import(args.rules, args.import_path, pattern.pattern);
  std::vector<State> around;
  if (!args.around.empty()) {
    if (args.dot_dir.empty()) throw InputError("--around needs --dot DIR");
    around = parse_state_ids(args.around, "--around");
    for (State s : around)
      if (s == 0 || s > layout.full_mask())
        throw InputError(fmt::format("--around: state {} does not exist in layout {} (1..{})", s, layout.name(),
                                     layout.full_mask()));
  }
  if (args.witnesses < 0) throw InputError("--witnesses: must be >= 0");
  proof::ProofOptions options;
  options.max_witnesses = args.witnesses;
  options.max_failures = args.max_failures;
  for (const auto& w : args.weaker) {
    if (w == "lemma1-with-arrivals" || w == "all") options.lemma1_with_arrivals = true;
    if (w == "explore-through-desired" || w == "all") options.explore_through_desired = true;
  }
  const auto report = proof::prove(rules, options);
  if (!args.dot_dir.empty()) write_dot(rules, args.dot_dir, around);
  std::optional<proof::NorthComparisonReport> north;
  if (rules.no_north()) north = proof::compare_with_north(rules, report, options);
  if (args.format == "json") {
    auto j = proof::proof_json(rules, report);
    if (north) j["north_comparison"] = proof::north_comparison_json(*north);
    j["pattern_file"] = pattern.source;
    j["pattern"] = pattern_json(pattern.pattern);
    j["rules"] = rules_config_json(rules);
    j["paper_differences"] = proof_paper_lines(pattern.pattern, rules.behaviour().label(), proof::proof_json(rules, report));
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("pattern    {} ({} robots)\n", pattern.source, pattern.pattern.size());
    fmt::print("layout     {}, actions {}\n", layout.name(), rules.actions().name());
    if (args.import_path.empty())
      fmt::print("behaviour  {}\n", rules.behaviour().describe(layout));
    else
      fmt::print("rules      imported from {}\n", args.import_path);
    fmt::print("{}", proof::proof_text(rules, report));
    if (north) fmt::print("\n{}", proof::north_comparison_text(*north));
    print_paper_lines(proof_paper_lines(pattern.pattern, rules.behaviour().label(), proof::proof_json(rules, report)));
  }
  context.exit_code = report.proven ? 0 : 1;
}

}  // namespace

void register_prove_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<ProveArgs>();
  auto* cmd = app.add_subcommand(
      "prove", "Local proof (paper 4.5): Lemma 1, Lemma 2 (1)(2), Theorem conditions 1-4, with witnesses");
  add_pattern_argument(*cmd, args->pattern);
  args->rules.add_to(*cmd);
  cmd->add_option("--format", args->format, "Output: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_option("--dot", args->dot_dir, "Write g1.dot, g2.dot, g2r.dot, g3.dot (Graphviz) into this directory");
  cmd->add_option("--around", args->around, "With --dot: only the edges into or out of these states (ids, comma-separated)");
  cmd->add_option("--import", args->import_path,
                  "Prove a swarmulator rule table instead of derived rules (PATTERN names the desired states)");
  cmd->add_option("--weaker", args->weaker,
                  "Also report weaker variants (never used in the conclusion): lemma1-with-arrivals, "
                  "explore-through-desired, all")
      ->check(CLI::IsMember({"lemma1-with-arrivals", "explore-through-desired", "all"}))
      ->delimiter(',');
  cmd->add_option("--max-failures", args->max_failures,
                  "Stop each check after K failing states (0: never; layouts over 16 links default to 1000)")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->add_option("--witnesses", args->witnesses, "Witnesses explained per failing condition")
      ->check(whole_number(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->footer("Exit code: 0 proven (all four theorem conditions hold), 1 not proven, 2 bad input.");
  cmd->callback([args, &context] { run_prove(*args, context); });
}

}  // namespace swarmform::cli
