// swarmform unique: every arrangement of N static robots, and whether the desired pattern
// is the only one (docs/method.md §7).
#include <algorithm>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/imported_rules.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "support/input_error.hpp"
#include "support/text_file.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/match_matrices.hpp"
#include "unique/unique_output.hpp"
#include "unique/uniqueness.hpp"

namespace swarmform::cli {

using support::InputError;
using support::read_text_file;
using core::Layout;
using core::Pattern;
using core::PatternFile;
using core::State;
using rules::RuleSet;
using unique::MatchMatrices;
using unique::StaticSet;
using unique::UniqueOutcome;
using unique::UniqueReport;
using unique::UniqueSearchOptions;
using unique::UniqueSearchResult;
using unique::check_uniqueness;
using unique::estimate_arrangements;
using unique::match_matrices;
using unique::parse_state_id_list;
using unique::unique_report_json;
using unique::unique_report_text;

namespace {

struct UniqueArgs {
  std::string pattern;
  RuleOptions rules;
  std::string import_path;
  long long robots = 0;
  int threads = 1;
  std::string static_states;
  bool all_static = false;
  bool matrices = false;
  bool quiet = false;
  std::string format = "text";
  std::size_t show = 5;
  std::size_t max_listed = 100000;
  double time_limit = 0;
  bool first = false;
  std::size_t estimate = 0;
};

// "3,28,96", "@FILE", or the path of a file of ids.
std::vector<State> read_static_ids(const std::string& spec) {
  if (spec.starts_with("@")) {
    const std::string path = spec.substr(1);
    return parse_state_id_list(read_text_file(path, "static-state file"), path);
  }
  const bool id_list = !spec.empty() && std::all_of(spec.begin(), spec.end(), [](char c) {
    return (c >= '0' && c <= '9') || c == ',' || c == ' ';
  });
  if (id_list) return parse_state_id_list(spec, "--static-states");
  std::error_code ec;
  if (std::filesystem::is_regular_file(spec, ec)) return parse_state_id_list(read_text_file(spec, "static-state file"), spec);
  throw InputError(fmt::format("--static-states: '{}' is neither a list of state ids (e.g. 3,28,96) nor a file", spec));
}

void run_unique(const UniqueArgs& args, CommandContext& context) {
  if (args.all_static && !args.static_states.empty())
    throw InputError("unique: give --static-states or --all-static, not both");
  const bool own_set = args.all_static || !args.static_states.empty();
  if (own_set && !args.import_path.empty())
    throw InputError("--import: the imported rules give S_static; --static-states and --all-static give their own");
  if (args.pattern.empty() && !args.import_path.empty())
    throw InputError("--import: a PATTERN is needed too (it names the desired states)");
  if (args.pattern.empty() && !own_set)
    throw InputError("unique: a PATTERN is needed (or --static-states / --all-static with -n N)");
  if (args.pattern.empty() && args.robots == 0)
    throw InputError("unique: without a PATTERN, give the number of robots with -n N");
  if (args.robots != 0 && args.robots < 2)
    throw InputError(fmt::format("-n: the number of robots must be at least 2 (got {})", args.robots));

  const Layout layout = args.rules.build_layout();
  std::optional<PatternFile> pattern;
  if (!args.pattern.empty()) pattern = load_pattern(args.pattern, layout);
  std::optional<RuleSet> rules;
  std::optional<StaticSet> statics;
  std::string source;
  if (args.all_static) {
    statics.emplace(StaticSet::all(layout));
    source = "--all-static";
  } else if (!args.static_states.empty()) {
    statics.emplace(StaticSet::from_ids(layout, read_static_ids(args.static_states)));
    source = "--static-states " + args.static_states;
  } else {
    rules.emplace(rules_or_import(args.rules, args.import_path, pattern->pattern));
    statics.emplace(StaticSet::from_rules(*rules));
    source = args.import_path.empty() ? "rules" : "rules imported from " + args.import_path;
  }

  std::optional<MatchMatrices> matrices;
  if (args.matrices) matrices.emplace(match_matrices(layout, *statics));

  if (args.estimate > 0) {
    const std::size_t robots = args.robots ? static_cast<std::size_t>(args.robots) : pattern->pattern.size();
    const auto est = estimate_arrangements(layout, *statics, robots, args.estimate);
    if (args.format == "json") {
      nlohmann::json j = {{"robots", robots},
                          {"static_states", statics->size()},
                          {"probes", est.probes},
                          {"estimated_arrangements", est.arrangements},
                          {"estimated_arrangements_stderr", est.arrangements_stderr},
                          {"estimated_nodes", est.nodes}};
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("estimate of the exact search (Knuth, {} random descents; no exact search run)\n", est.probes);
      fmt::print("robots        {}\nS_static      {} states\n", robots, statics->size());
      fmt::print("arrangements  about {:.3g} (standard error {:.2g})\n", est.arrangements, est.arrangements_stderr);
      fmt::print("nodes         about {:.3g}\n", est.nodes);
    }
    // An estimate proves nothing about uniqueness.
    context.exit_code = pattern ? 1 : 0;
    return;
  }

  UniqueSearchOptions options;
  options.robots = static_cast<std::size_t>(args.robots);
  options.threads = args.threads;
  options.progress = !args.quiet;
  if (args.time_limit < 0) throw InputError("--time-limit: must be >= 0 seconds");
  options.max_seconds = args.time_limit;
  options.stop_at_counter_example = args.first;
  options.up_to_turns = args.rules.no_north;
  // Keep what will be shown (the desired pattern may be among the kept ones).
  const std::size_t listed = args.format == "json" ? (args.max_listed == 0 ? std::numeric_limits<std::size_t>::max()
                                                                            : args.max_listed)
                                                   : args.show;
  options.max_kept = listed == std::numeric_limits<std::size_t>::max() ? listed : listed + 1;
  const Pattern* desired = pattern ? &pattern->pattern : nullptr;
  const UniqueSearchResult result = check_uniqueness(layout, *statics, desired, options);

  UniqueReport report;
  report.layout = &layout;
  report.rules = rules ? &*rules : nullptr;
  report.desired = desired;
  report.pattern_source = pattern ? pattern->source : "";
  report.static_source = source;
  report.statics = &*statics;
  report.robots = options.robots ? options.robots : (desired ? desired->size() : 0);
  report.threads = args.threads;
  report.result = &result;
  report.matrices = matrices ? &*matrices : nullptr;
  report.show = args.show;
  if (args.format == "json") {
    auto j = unique_report_json(report);
    if (j["counter_examples"].size() > listed) {
      j["counter_examples"].erase(j["counter_examples"].begin() + static_cast<std::ptrdiff_t>(listed),
                                  j["counter_examples"].end());
      j["counter_examples_listed"] = listed;
    }
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}", unique_report_text(report));
  }
  // A check was asked for only when there is a desired pattern.
  // (An incomplete search proves nothing: exit 1.)
  context.exit_code = (desired && (!result.complete || result.outcome != UniqueOutcome::desired_unique)) ? 1 : 0;
}

}  // namespace

void register_unique_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<UniqueArgs>();
  auto* cmd = app.add_subcommand(
      "unique",
      "Find every connected arrangement of N robots whose states are all static, and say whether the desired "
      "pattern is the only one (exit 0) or not (exit 1)");
  add_pattern_argument(*cmd, args->pattern, false);
  args->rules.add_to(*cmd);
  cmd->add_option("--import", args->import_path,
                  "Use a swarmulator rule table instead of derived rules (PATTERN names the desired states)");
  cmd->add_option("-n,--robots", args->robots, "Number of robots N, at least 2 (default: the pattern's size)")
      ->check(whole_number(2, core::PatternLimits::kMaxRobots));
  add_threads_option(*cmd, args->threads, "Worker threads (the counts and the order do not depend on it)");
  cmd->add_option("--static-states", args->static_states,
                  "Use this S_static instead of the rules': ids separated by commas, @FILE, or a file of ids");
  cmd->add_flag("--all-static", args->all_static, "Every state is static: count the fixed polyplets of N robots");
  cmd->add_flag("--matrices", args->matrices, "Also print the link-direction matrix D and match matrix M of S_static");
  cmd->add_option("--format", args->format, "Output: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_option("--show", args->show, "Counter-examples drawn in the text output")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->add_option("--max-listed", args->max_listed, "Most counter-examples listed in JSON (0: no limit)")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit,
                  "Stop after this many seconds (0: no limit); a stopped search is reported as incomplete (exit 1)")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->add_flag("--first", args->first,
                "Stop at the first counter-example: settles 'not unique' quickly (counts are then lower bounds)");
  cmd->add_option("--estimate", args->estimate,
                  "Do not search: estimate the number of arrangements and search nodes from this many random "
                  "descents (Knuth's estimator)")
      ->check(whole_number(1));
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &context] { run_unique(*args, context); });
}

}  // namespace swarmform::cli
