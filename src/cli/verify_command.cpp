// swarmform verify: rules + local proof + uniqueness of the all-static pattern, one verdict.
// Exit 0 when the local proof holds and the desired pattern is the unique all-static
// arrangement of its size; 1 otherwise; 2 bad input.
#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/imported_rules.hpp"
#include "cli/paper_notes.hpp"
#include "core/core_json.hpp"
#include "core/rotation.hpp"
#include "proof/local_proof.hpp"
#include "proof/north_comparison.hpp"
#include "proof/proof_output.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"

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
  bool details = false;
  int examples = 5;
  int threads = 1;
  double unique_seconds = 0;
};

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
};

Uniqueness uniqueness_of(const RuleSet& rules, const Pattern& desired, const VerifyArgs& args) {
  Uniqueness u;
  const int examples = args.examples;
#if SWARMFORM_HAVE_UNIQUE
  UniqueSearchOptions options{};
  options.threads = args.threads;
  options.max_seconds = args.unique_seconds;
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
  const proof::ProofReport report = proof::prove(rules);
  std::optional<proof::NorthComparisonReport> north;
  if (rules.no_north()) north = proof::compare_with_north(rules, report);
  const Uniqueness u = uniqueness_of(rules, pattern.pattern, args);
  const bool verified = report.proven && u.available && u.unique;

  std::size_t active = 0, blocked = 0;
  for (State s = 1; s <= layout.full_mask(); ++s) {
    const auto c = rules.state_class(s);
    active += c == StateClass::active;
    blocked += c == StateClass::blocked;
  }
  std::string why;
  if (!report.proven) why += "the local proof does not hold";
  if (!u.available)
    why += std::string(why.empty() ? "" : "; ") + "uniqueness not checked";
  else if (!u.unique)
    why += std::string(why.empty() ? "" : "; ") + "uniqueness: " + u.outcome;
  const std::string verdict =
      verified ? "VERIFIED: the pattern forms from every connected start of " + std::to_string(pattern.pattern.size()) +
                     " robots, and it is the only arrangement in which every robot is static"
               : "NOT VERIFIED: " + why;

  if (args.format == "json") {
    nlohmann::json uj = {{"available", u.available},
                         {"complete", u.complete},
                         {"outcome", u.outcome},
                         {"unique", u.unique},
                         {"count", u.count},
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
                        {"verified", verified},
                        {"verdict", verdict},
                        {"paper_differences", proof_paper_lines(pattern.pattern, rules.behaviour().label(),
                                                                proof::proof_json(rules, report))}};
    fmt::print("{}\n", j.dump(2));
  } else {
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
      fmt::print(" ({} all-static arrangements of {} robots)", u.count, pattern.pattern.size());
    fmt::print("\n");
    for (std::size_t i = 0; i < u.counter_examples.size(); ++i)
      fmt::print("  counter-example {}:\n{}", i + 1, indent(u.counter_examples[i], "    "));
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
  cmd->add_flag("--details", args->details, "Print the whole proof with its witnesses (as `swarmform prove`)");
  cmd->add_option("--examples", args->examples, "Counter-example arrangements shown")->capture_default_str();
  add_threads_option(*cmd, args->threads, "Threads for the uniqueness search");
  cmd->add_option("--unique-seconds", args->unique_seconds,
                  "Stop the uniqueness search after this long (0: never); a stopped search verifies nothing")
      ->capture_default_str();
  cmd->footer("Exit code: 0 proven and unique, 1 not, 2 bad input.");
  cmd->callback([args, &context] { run_verify(*args, context); });
}

}  // namespace swarmform::cli
