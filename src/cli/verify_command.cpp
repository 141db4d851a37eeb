// swarmform verify: rules + local proof + uniqueness of the all-static pattern and, for
// swarms small enough, the exact global analysis: one verdict (docs/proof.md, "verify").
// Exit 0 when the local proof holds and the desired pattern is the unique all-static
// arrangement of its size, or when the global analysis shows that the pattern forms from
// every start; 1 otherwise; 2 bad input.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/imported_rules.hpp"
#include "cli/option_checks.hpp"
#include "cli/paper_notes.hpp"
#include "core/core_json.hpp"
#include "core/rotation.hpp"
#include "global/global_analysis.hpp"
#include "proof/local_proof.hpp"
#include "proof/north_comparison.hpp"
#include "proof/proof_output.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"
#include "support/limit_error.hpp"
#include "support/text_file.hpp"

#if __has_include("unique/uniqueness.hpp")
#include "unique/uniqueness.hpp"
#define SWARMFORM_HAVE_UNIQUE 1
#else
#define SWARMFORM_HAVE_UNIQUE 0
#endif

namespace swarmform::cli {

using support::InputError;
using core::Layout;
using core::Pattern;
using core::PatternFile;
using core::State;
using core::pattern_json;
using rules::RuleSet;
using rules::StateClass;
using rules::rules_config_json;
using unique::UniqueOutcome;
using unique::UniqueSearchOptions;
using unique::UniqueSearchResult;
using unique::check_uniqueness;

namespace {

struct VerifyArgs {
  std::string pattern;
  RuleOptions rules;
  std::string import_path;
  std::string format = "text";
  std::string json_path;  // also write the JSON form here
  bool details = false;
  int examples = 5;
  int threads = 1;
  double unique_seconds = 0;
  std::size_t global_limit = 9;  // the exact global analysis up to this many robots
  bool quiet = false;
};

// The exact global analysis as a verdict: does the pattern form, with probability 1, from
// every connected start? Baseline: every arrangement has a path to the pattern in G_P (every
// edge has a positive probability). No-repeat behaviours: the chain of (arrangement, last
// mover) decides, so the expected-steps solve runs and no start may have an infinite time.
struct GlobalVerdict {
  bool ran = false;
  std::string skipped;  // why it did not run
  bool holds = false;
  std::uint64_t arrangements = 0, edges = 0;
  std::uint64_t unsafe_edges = 0;
  std::uint64_t other_static = 0;   // arrangements with no active robot besides the pattern
  std::uint64_t unreachable = 0;    // arrangements with no path to the pattern
  bool chain = false;               // the chain (no-repeat) was solved
  std::uint64_t failing_starts = 0; // starts that may never form it (chain), or cannot (G_P)
  std::optional<double> line_steps; // exact expected steps from the West-East line
  std::string summary;
};

GlobalVerdict global_verdict(const RuleSet& rules, const Pattern& pattern, const VerifyArgs& args) {
  GlobalVerdict g;
  const std::size_t robots = pattern.size();
  if (robots > args.global_limit) {
    g.skipped = fmt::format("skipped: {} robots, more than --global-limit {} (it enumerates every connected "
                            "arrangement: about 1 million for 9 robots, 6 million for 10, 39 million for 11)",
                            robots, args.global_limit);
    return g;
  }
  global::GlobalOptions options;
  options.threads = args.threads;
  options.expected_steps = rules.behaviour().no_repeat;
  options.progress = !args.quiet;
  options.show = 0;
  global::GlobalResult r;
  try {
    r = global::run_global_analysis(rules, pattern, options);
  } catch (const support::LimitError& e) {
    g.skipped = fmt::format("skipped: {}", e.what());
    return g;
  }
  g.ran = true;
  g.arrangements = r.graph->node_count();
  g.edges = r.graph->edge_count();
  g.unsafe_edges = r.graph->violation_count();
  g.other_static = r.reach.static_nodes.size() - 1;
  g.unreachable = r.reach.unreachable;
  g.failing_starts = r.reach.unreachable;
  if (r.steps) {
    g.chain = true;
    g.failing_starts = r.uniform ? r.uniform->infinite_starts : 0;
    if (r.line_node) {
      const double h = r.steps->from_start(*r.graph, *r.line_node);
      if (std::isfinite(h) && r.steps->converged) g.line_steps = h;
    }
  }
  g.holds = g.unsafe_edges == 0 && g.other_static == 0 && g.unreachable == 0 && g.failing_starts == 0;
  const std::string what = rules.no_north() ? "rotation classes of connected arrangements" : "connected arrangements";
  if (g.holds) {
    g.summary = fmt::format("forms from every start: all {} {} of {} robots checked (exact{})", g.arrangements, what,
                            robots, g.chain ? ", over the chain of (arrangement, last mover)" : "");
    if (g.line_steps) g.summary += fmt::format("; expected steps from the line start {:.1f}", *g.line_steps);
  } else {
    std::vector<std::string> why;
    if (g.unsafe_edges) why.push_back(fmt::format("{} unsafe moves", g.unsafe_edges));
    if (g.other_static) why.push_back(fmt::format("{} other arrangements with no active robot", g.other_static));
    if (g.unreachable) why.push_back(fmt::format("{} arrangements cannot reach the pattern", g.unreachable));
    if (g.chain && g.failing_starts)
      why.push_back(fmt::format("{} starts may never form it (no-repeat chain)", g.failing_starts));
    g.summary = fmt::format("does not form from every start: {} (exact, {} {} of {} robots checked; `swarmform global` "
                            "draws them)",
                            fmt::join(why, ", "), g.arrangements, what, robots);
  }
  return g;
}

struct Uniqueness {
  bool available = false;
  bool complete = true;
  bool unique = false;
  std::string outcome;
  std::uint64_t count = 0;
  bool desired_found = false;
  bool up_to_turns = false;       // without North: count is of classes under rotation
  std::uint64_t fixed_count = 0;  // arrangements up to translation
  std::vector<std::string> counter_examples;  // ASCII art of the other all-static arrangements
  std::string method;  // how they were counted: "search" or "rows" (docs/unique.md)
};

Uniqueness uniqueness_of(const RuleSet& rules, const Pattern& desired, const VerifyArgs& args) {
  Uniqueness u;
  const int examples = args.examples;
#if SWARMFORM_HAVE_UNIQUE
  UniqueSearchOptions options{};
  options.threads = args.threads;
  options.progress = !args.quiet;
  options.max_seconds = args.unique_seconds;
  // By rows where the search would be long (--unique-seconds covers that too); only the
  // counter-examples drawn are kept (the desired pattern may be among the first ones found).
  options.method = unique::CountMethod::automatic;
  options.max_kept = static_cast<std::size_t>(std::max(0, examples)) + 1;
  const UniqueSearchResult r = check_uniqueness(rules, desired, options);
  u.available = true;
  u.complete = r.complete;
  // A search stopped early proves nothing unique; a counter-example found is still certain.
  u.unique = r.complete && r.outcome == UniqueOutcome::desired_unique;
  u.outcome = to_string(r.outcome);
  const std::uint64_t others = r.count - (r.desired_found ? 1 : 0);
  if (!r.complete && others > 0)
    u.outcome = fmt::format("not unique: the search stopped after {:.1f} s, but {} other all-static arrangements were "
                            "already found",
                            r.seconds, others);
  else if (!r.complete)
    u.outcome = fmt::format("not decided: the search stopped after {:.1f} s with no other arrangement found", r.seconds);
  u.count = r.count;
  u.method = r.by_rows ? "rows" : "search";
  u.desired_found = r.desired_found;
  u.up_to_turns = r.up_to_turns;
  u.fixed_count = r.fixed_count;
  for (const auto& p : r.arrangements) {
    const bool is_desired = r.up_to_turns ? core::turn_between(p, desired) >= 0 : p == desired;
    if (!is_desired && static_cast<int>(u.counter_examples.size()) < examples) u.counter_examples.push_back(p.ascii());
  }
#else
  (void)rules, (void)desired, (void)examples, (void)args;
  u.outcome = "not checked: the uniqueness search (src/unique) is not part of this build";
#endif
  return u;
}

std::string indent(const std::string& text, const std::string& pad) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    out += pad + text.substr(start, end - start) + "\n";
    start = end + 1;
  }
  return out;
}

void run_verify(const VerifyArgs& args, CommandContext& context) {
  const Layout layout = args.rules.build_layout();
  const PatternFile pattern = load_pattern(args.pattern, layout);
  const RuleSet rules = rules_or_import(args.rules, args.import_path, pattern.pattern);
  if (args.examples < 0) throw InputError("--examples: must be >= 0");
  if (args.unique_seconds < 0) throw InputError("--unique-seconds: must be >= 0");
  if (!args.json_path.empty()) {
    // Before the long work: a folder that is not there is the user's error now, not in minutes.
    const auto folder = std::filesystem::path(args.json_path).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder))
      throw InputError(fmt::format("--json: {}: no such folder", folder.string()));
  }
  const proof::ProofReport report = proof::prove(rules);
  std::optional<proof::NorthComparisonReport> north;
  if (rules.no_north()) north = proof::compare_with_north(rules, report);
  const Uniqueness u = uniqueness_of(rules, pattern.pattern, args);
  const bool local_holds = report.proven && u.available && u.unique;
  const GlobalVerdict g = global_verdict(rules, pattern.pattern, args);
  // The local proof assumes safe actions (method §3). Derived rules always are; an imported
  // table may not be, and then the global analysis's unsafe moves void the local proof.
  const bool unsafe = g.ran && g.unsafe_edges > 0;
  const bool local_verified = local_holds && !unsafe;
  // The local conditions are sufficient: when they hold for safe rules, the exact analysis
  // must agree.
  if (local_verified && g.ran && !g.holds)
    throw std::logic_error("verify: the local proof holds but the exact global analysis finds starts that do not form "
                           "the pattern: " + g.summary);
  const bool verified = local_verified || (g.ran && g.holds);

  std::size_t active = 0, blocked = 0;
  for (State s = 1; s <= layout.full_mask(); ++s) {
    const auto c = rules.state_class(s);
    active += c == StateClass::active;
    blocked += c == StateClass::blocked;
  }
  std::string why;
  if (!report.proven) why += "the local proof does not hold";
  if (local_holds && unsafe)
    why += fmt::format("the local proof holds, but it assumes safe actions and these rules allow {} unsafe moves",
                       g.unsafe_edges);
  if (!u.available)
    why += std::string(why.empty() ? "" : "; ") + "uniqueness not checked";
  else if (!u.unique)
    why += std::string(why.empty() ? "" : "; ") + "uniqueness: " + u.outcome;
  if (g.ran)
    why += "; the exact global analysis finds starts that do not form it (see global)";
  else
    why += fmt::format("; the exact global analysis did not run ({} robots; --global-limit {})", pattern.pattern.size(),
                       args.global_limit);
  std::string verified_by;
  if (local_verified && g.ran && g.holds)
    verified_by = "by the local proof and by the exact global analysis";
  else if (local_verified)
    verified_by = "by the local proof";
  else if (verified)
    verified_by = "by the exact global analysis (the local conditions, which are only sufficient, do not prove it)";
  const std::string verdict =
      verified ? fmt::format("VERIFIED {}: the pattern forms from every connected start of {} robots, and it is the "
                             "only arrangement in which every robot is static",
                             verified_by, pattern.pattern.size())
               : "NOT VERIFIED: " + why;

  if (args.format == "json" || !args.json_path.empty()) {
    nlohmann::json uj = {{"available", u.available},
                         {"complete", u.complete},
                         {"outcome", u.outcome},
                         {"unique", u.unique},
                         {"count", u.count},
                         {"method", u.method},
                         {"desired_found", u.desired_found},
                         {"up_to_turns", u.up_to_turns},
                         {"arrangements_up_to_translation", u.fixed_count},
                         {"counter_examples", u.counter_examples}};
    nlohmann::json j = {{"pattern_file", pattern.source},
                        {"pattern", pattern_json(pattern.pattern)},
                        {"rules", rules_config_json(rules)},
                        {"counts", {{"states", layout.state_count()},
                                    {"desired", rules.desired().size()},
                                    {"blocked", blocked},
                                    {"active", active}}},
                        {"proof", proof::proof_json(rules, report)},
                        {"uniqueness", uj},
                        {"north_comparison", north ? proof::north_comparison_json(*north) : nlohmann::json(nullptr)},
                        {"global",
                         {{"ran", g.ran},
                          {"limit", args.global_limit},
                          {"skipped", g.ran ? nlohmann::json(nullptr) : nlohmann::json(g.skipped)},
                          {"holds", g.holds},
                          {"arrangements", g.arrangements},
                          {"edges", g.edges},
                          {"unsafe_edges", g.unsafe_edges},
                          {"other_static", g.other_static},
                          {"unreachable", g.unreachable},
                          {"chain", g.chain},
                          {"failing_starts", g.failing_starts},
                          {"expected_steps_line", g.line_steps ? nlohmann::json(*g.line_steps) : nlohmann::json(nullptr)},
                          {"summary", g.ran ? g.summary : g.skipped}}},
                        {"local_verified", local_verified},
                        {"verified", verified},
                        {"verified_by", verified ? nlohmann::json(verified_by) : nlohmann::json(nullptr)},
                        {"verdict", verdict},
                        {"paper_differences", proof_paper_lines(pattern.pattern, rules.behaviour().label(),
                                                                proof::proof_json(rules, report))}};
    if (!args.json_path.empty()) support::write_text_file(args.json_path, j.dump(2) + "\n");
    if (args.format == "json") fmt::print("{}\n", j.dump(2));
  }
  if (args.format == "text") {
    fmt::print("pattern    {} ({} robots)\n", pattern.source, pattern.pattern.size());
    fmt::print("{}", indent(pattern.pattern.ascii(), "           "));
    fmt::print("rules      {}; {} states: {} desired, {} blocked, {} active\n",
               args.import_path.empty() ? rules.behaviour().describe(layout) : "imported from " + args.import_path,
               layout.state_count(), rules.desired().size(), blocked, active);
    if (args.details) {
      fmt::print("\n{}\n", proof::proof_text(rules, report));
    } else {
      fmt::print("proof\n");
      for (const auto& c : report.conditions)
        fmt::print("  {:<10} {:<12} {}\n", c.id, proof::to_string(c.verdict), c.summary);
      fmt::print("  {}\n", report.conclusion);
    }
    if (north) fmt::print("{}", indent(proof::north_comparison_text(*north), "  "));
    fmt::print("uniqueness {}", u.outcome);
    if (u.available && u.up_to_turns)
      fmt::print(" ({} all-static arrangements of {} robots up to rotation and translation, {} up to translation)",
                 u.count, pattern.pattern.size(), u.fixed_count);
    else if (u.available)
      fmt::print(" ({} all-static arrangements of {} robots{})", u.count, pattern.pattern.size(),
                 u.method == "rows" ? ", counted by rows" : "");
    fmt::print("\n");
    for (std::size_t i = 0; i < u.counter_examples.size(); ++i)
      fmt::print("  counter-example {}:\n{}", i + 1, indent(u.counter_examples[i], "    "));
    fmt::print("global     {}\n", g.ran ? g.summary : g.skipped);
    fmt::print("verdict    {}\n", verdict);
    print_paper_lines(proof_paper_lines(pattern.pattern, rules.behaviour().label(), proof::proof_json(rules, report)));
  }
  context.exit_code = verified ? 0 : 1;
}

}  // namespace

void register_verify_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<VerifyArgs>();
  auto* cmd = app.add_subcommand("verify", "Rules + local proof + uniqueness of the pattern, in one verdict");
  add_pattern_argument(*cmd, args->pattern);
  args->rules.add_to(*cmd);
  cmd->add_option("--import", args->import_path,
                  "Verify a swarmulator rule table instead of derived rules (PATTERN names the desired states)");
  cmd->add_option("--format", args->format, "Output: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_option("--json", args->json_path,
                  "Also write the JSON form (as --format json prints it) to this file, so one run gives both");
  cmd->add_flag("--details", args->details, "Print the whole proof with its witnesses (as `swarmform prove`)");
  cmd->add_option("--examples", args->examples, "Counter-example arrangements shown")
      ->check(whole_number(0, std::numeric_limits<int>::max()))
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Threads for the uniqueness search and the global analysis");
  cmd->add_option("--global-limit", args->global_limit,
                  "Run the exact global analysis (swarmform global) for swarms of up to this many robots (0: never)")
      ->check(whole_number(0, 64))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--unique-seconds", args->unique_seconds,
                  "Stop the uniqueness search after this long (0: never); a stopped search verifies nothing")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->footer(
      "Exit code: 0 verified (the local proof holds and the pattern is unique, or the exact global analysis shows that "
      "it forms from every start), 1 not, 2 bad input.");
  cmd->callback([args, &context] { run_verify(*args, context); });
}

}  // namespace swarmform::cli
