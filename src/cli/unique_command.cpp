// swarmform unique: every arrangement of N static robots, and whether the desired pattern
// is the only one (docs/method.md §7).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/imported_rules.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "core/core_json.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"
#include "support/progress.hpp"
#include "support/run_stamp.hpp"
#include "support/shard.hpp"
#include "support/text_file.hpp"
#include "support/work_pool.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/match_matrices.hpp"
#include "unique/row_transfer_count.hpp"
#include "unique/search_progress.hpp"
#include "unique/unique_output.hpp"
#include "unique/uniqueness.hpp"

namespace swarmform::cli {

using support::InputError;
using support::read_text_file;
using support::host_name;
using support::utc_now;
using core::Layout;
using core::Pattern;
using core::PatternFile;
using core::State;
using rules::RuleSet;
using unique::MatchMatrices;
using unique::StaticSet;
using unique::SubtreeResult;
using unique::SubtreeSearch;
using unique::UniqueOutcome;
using unique::UniqueReport;
using unique::UniqueSearchOptions;
using unique::UniqueSearchResult;
using unique::check_uniqueness;
using unique::estimate_arrangements;
using unique::match_matrices;
using unique::parse_state_id_list;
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
  bool by_rows = false;      // --by-rows: --method rows
  std::string method = "auto";  // --method: auto, search or rows
  int split = 0;  // --split (with --method rows)
  std::size_t estimate = 0;
  std::string out;     // a run directory (docs/cluster.md)
  std::string shard;   // I/K
  std::string resume;  // a run directory to finish
};

namespace fs = std::filesystem;
using nlohmann::json;

// The arguments that define a search and its report, as the manifest keeps them for --resume:
// the command line after `unique`, without where and how it runs (--out, --shard, --resume,
// --threads, --quiet).
std::vector<std::string> search_arguments(const std::vector<std::string>& command_line) {
  std::vector<std::string> out;
  auto it = std::find(command_line.begin() + (command_line.empty() ? 0 : 1), command_line.end(), "unique");
  if (it == command_line.end()) return out;
  for (++it; it != command_line.end(); ++it) {
    const std::string& a = *it;
    bool dropped = false;
    for (const char* name : {"--out", "--shard", "--resume", "--threads"}) {
      if (a == name) {
        if (std::next(it) != command_line.end()) ++it;
        dropped = true;
      } else if (a.starts_with(std::string(name) + "=")) {
        dropped = true;
      }
    }
    if (a == "-q" || a == "--quiet") dropped = true;
    if (!dropped) out.push_back(a);
  }
  return out;
}

// Appends lines to a file, one write(2) each (a kill leaves complete lines and perhaps part of one).
class LineAppender {
 public:
  explicit LineAppender(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd_ < 0) throw InputError(fmt::format("{}: cannot append ({})", path.string(), std::strerror(errno)));
  }
  ~LineAppender() {
    if (fd_ >= 0) ::close(fd_);
  }
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  void append(const std::string& line) {
    if (!support::write_all(fd_, line + '\n'))
      throw InputError(fmt::format("{}: cannot write ({}); --resume {} finishes the search", path_.string(),
                                   std::strerror(errno), path_.parent_path().string()));
  }

 private:
  fs::path path_;
  int fd_ = -1;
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

void add_unique_options(CLI::App& cmd, UniqueArgs& args);
void run_unique(const UniqueArgs& args, CommandContext& context, const CLI::App* cmd,
                std::vector<std::string> arguments = {});

// --resume DIR: the search's own arguments from the manifest, parsed as on the first run.
void resume_unique(const UniqueArgs& args, CommandContext& context, const CLI::App& cmd) {
  reject_with_resume(cmd,
                     {"pattern", "--layout", "--actions", "--variant", "--no-repeat", "--allow-repeat",
                      "--max-neighbours", "--require-cardinal", "--allow-non-cardinal", "--cardinal-connected",
                      "--allow-disconnected", "--exempt", "--no-north", "--import", "--robots", "--static-states",
                      "--all-static", "--matrices", "--format", "--show", "--max-listed", "--time-limit", "--first",
                      "--estimate", "--out", "--shard", "--by-rows", "--method"},
                     fmt::format("the search's arguments come from {}/manifest.json", args.resume));
  const json manifest = sim::read_run_manifest(args.resume);
  if (manifest["command"] != "unique")
    throw InputError(fmt::format("--resume: {} holds a run of '{}', not of unique", args.resume,
                                 manifest["command"].get<std::string>()));
  const json& stored = manifest["configuration"];
  if (!stored.contains("arguments") || !stored["arguments"].is_array())
    throw InputError(fmt::format("{}/manifest.json: malformed (no configuration.arguments)", args.resume));
  std::vector<std::string> arguments;
  for (const auto& a : stored["arguments"]) {
    if (!a.is_string()) throw InputError(fmt::format("{}/manifest.json: malformed configuration.arguments", args.resume));
    arguments.push_back(a.get<std::string>());
  }
  UniqueArgs again;
  CLI::App parser{"unique"};
  add_unique_options(parser, again);
  std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());
  try {
    parser.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError(fmt::format("{}/manifest.json: its arguments do not parse ({})", args.resume, e.what()));
  }
  again.resume = args.resume;
  again.out = args.resume;
  again.threads = args.threads;
  again.quiet = args.quiet;
  run_unique(again, context, nullptr, arguments);
}

void run_unique(const UniqueArgs& args, CommandContext& context, const CLI::App* cmd, std::vector<std::string> arguments) {
  if (cmd && !args.resume.empty()) return resume_unique(args, context, *cmd);
  if (args.by_rows && args.method == "search") throw InputError("--by-rows: not with --method search");
  // The count by rows asked for (--by-rows is --method rows); auto chooses below.
  const bool rows = args.by_rows || args.method == "rows";
  const std::string rows_flag = args.by_rows ? "--by-rows" : "--method rows";  // as the user gave it
  const bool run_dir = !args.out.empty() || !args.shard.empty();
  if (!args.shard.empty() && args.out.empty())
    throw InputError("--shard: give the shard's run directory with --out DIR");
  if (run_dir || support::rank_count() > 1) {
    const char* where = run_dir ? "a run directory (--out, --shard)" : "an MPI job";
    if (args.first) throw InputError(fmt::format("--first: not with {}: it always runs the whole search", where));
    if (args.time_limit > 0)
      throw InputError(fmt::format("--time-limit: not with {} (stop it any time; --resume finishes it)", where));
    if (args.estimate > 0) throw InputError(fmt::format("--estimate: not with {}", where));
    if (rows) throw InputError(fmt::format("{}: not with {} (the count by rows is one piece)", rows_flag, where));
  }
  if (rows) {
    if (args.first) throw InputError(rows_flag + ": not with --first (the count by rows does not stop at a counter-example)");
    if (args.estimate > 0) throw InputError(rows_flag + ": not with --estimate");
  } else if (args.split != 0) {
    throw InputError("--split: only with --by-rows or --method rows (it splits the count by rows)");
  }
  if (arguments.empty() && cmd) arguments = search_arguments(context.command_line);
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
  // auto: by rows where they apply and the search is estimated large (never in a run directory
  // or an MPI job, which split the search itself).
  options.method = rows                                         ? unique::CountMethod::rows
                   : args.method == "search" || run_dir || support::rank_count() > 1 ? unique::CountMethod::search
                                                                                    : unique::CountMethod::automatic;
  options.row_split = args.split;
  options.up_to_turns = args.rules.no_north;
  // Keep what will be shown (the desired pattern may be among the kept ones).
  const std::size_t listed = args.format == "json" ? (args.max_listed == 0 ? std::numeric_limits<std::size_t>::max()
                                                                            : args.max_listed)
                                                   : args.show;
  options.max_kept = listed == std::numeric_limits<std::size_t>::max() ? listed : listed + 1;
  const Pattern* desired = pattern ? &pattern->pattern : nullptr;
  if (rows) {
    const std::size_t robots = options.robots ? options.robots : (desired ? desired->size() : 0);
    if (const std::string why = unique::row_count_unsupported(layout, robots); !why.empty())
      throw InputError(fmt::format("{}: {} (--method search counts it)", rows_flag, why));
  }
  std::optional<support::Shard> shard;
  const fs::path out_dir = args.out;
  json manifest;
  UniqueSearchResult result;
  if (!run_dir && support::rank_count() == 1) {
    result = check_uniqueness(layout, *statics, desired, options);
  } else {
    // The fixed subtrees over shards and ranks (docs/cluster.md); the run directory keeps each
    // subtree's result as it arrives, so --resume runs only the rest.
    const auto start = std::chrono::steady_clock::now();
    const std::size_t robots = options.robots ? options.robots : (desired ? desired->size() : 0);
    const SubtreeSearch search(layout, *statics, robots, desired, options.up_to_turns);
    const std::size_t tasks = search.subtrees();
    const std::size_t kept_per_subtree = options.max_kept;
    // Progress inside long subtrees: the nodes of the subtrees being searched, and what the
    // root shows with them (set below; empty on other ranks and with --quiet).
    struct LiveCounts {
      std::atomic<std::uint64_t> nodes{0}, found{0};
      std::function<void()> show;
    };
    LiveCounts live;
    support::TaskPool pool;
    pool.threads = args.threads;
    pool.run = [&search, kept_per_subtree, &live](std::size_t t) {
      std::uint64_t nodes = 0, found = 0;
      auto r = search.run(t, kept_per_subtree, [&](std::uint64_t found_now) {
        nodes += SubtreeSearch::kTickNodes;
        live.nodes += SubtreeSearch::kTickNodes;
        live.found += found_now - found;
        found = found_now;
        if (live.show) live.show();
      });
      // Counted in full when the result arrives.
      live.nodes -= nodes;
      live.found -= found;
      return unique::subtree_result_json(t, r).dump();
    };
    if (!support::is_root()) {
      support::run_tasks({}, pool);
      return;
    }
    json configuration = {{"arguments", arguments},
                          {"robots", robots},
                          {"layout", layout.name()},
                          {"desired", desired ? core::cells_json(desired->cells()) : json()},
                          {"static_states", {{"source", source}, {"count", statics->size()}}},
                          {"up_to_turns", options.up_to_turns},
                          {"max_kept", options.max_kept == std::numeric_limits<std::size_t>::max() ? json() : json(options.max_kept)},
                          {"subtrees", tasks}};
    if (statics->size() <= 100000) configuration["static_states"]["ids"] = statics->list();
    std::map<std::size_t, SubtreeResult> done;
    std::optional<LineAppender> appender;
    if (run_dir) {
      const fs::path manifest_path = out_dir / "manifest.json";
      const fs::path lines_path = out_dir / "subtrees.jsonl";
      std::error_code ec;
      if (!args.resume.empty()) {
        manifest = sim::read_run_manifest(out_dir);
        if (manifest["configuration"] != configuration)
          throw InputError(fmt::format("{}: the search in this directory has another configuration (its pattern or "
                                       "static-state files changed?)",
                                       out_dir.string()));
        shard = sim::manifest_shard(manifest, out_dir);
        std::ifstream in(lines_path, std::ios::binary);
        std::string line;
        while (std::getline(in, line)) {
          if (in.eof()) break;  // a line cut short
          std::size_t t = 0;
          const json j = json::parse(line, nullptr, false);
          auto r = unique::subtree_result_from_json(j, t);
          if (r && t < tasks && (!shard || shard->contains(t))) done.emplace(t, std::move(*r));
        }
      } else {
        if (fs::exists(manifest_path, ec))
          throw InputError(fmt::format("{}: already holds a run (use --resume {} to finish it, or another --out)",
                                       out_dir.string(), out_dir.string()));
        if (!args.shard.empty()) shard = support::parse_shard(args.shard);
        fs::create_directories(out_dir, ec);
        if (ec) throw InputError(fmt::format("{}: cannot create ({})", out_dir.string(), ec.message()));
        manifest = {{"tool", "swarmform"},
                    {"version", SWARMFORM_VERSION},
                    {"command", "unique"},
                    {"configuration", configuration},
                    {"tasks", tasks},
                    {"host", host_name()},
                    {"start_time", utc_now()},
                    {"end_time", nullptr}};
        if (shard)
          manifest["shard"] = {{"index", shard->index},
                               {"count", shard->count},
                               {"rule", "the subtrees i with i mod count = index - 1"}};
      }
    }
    std::vector<std::size_t> pending;
    std::size_t share = 0;
    for (std::size_t t = 0; t < tasks; ++t) {
      if (shard && !shard->contains(t)) continue;
      ++share;
      if (!done.count(t)) pending.push_back(t);
    }
    if (run_dir) {
      manifest["threads"] = args.threads;
      manifest["command_line"] = context.command_line;
      if (support::rank_count() > 1) manifest["ranks"] = support::rank_count();
      // A resume that runs nothing (a finished search, or `swarmform merge`) only rewrites the outputs.
      if (!args.resume.empty() && !pending.empty()) manifest["resumed_at"].push_back(utc_now());
      support::write_file_atomic(out_dir / "manifest.json", manifest.dump(2) + '\n');
      std::string text;
      for (const auto& [t, r] : done) text += unique::subtree_result_json(t, r).dump() + '\n';
      support::write_file_atomic(out_dir / "subtrees.jsonl", text);
      appender.emplace(out_dir / "subtrees.jsonl");
    }
    support::Progress progress("unique: subtrees", share, args.quiet);
    // Progress in nodes against Knuth's estimate (unique/search_progress.hpp): this run's
    // share of it (a shard's subtrees are about share / tasks of the tree), made once the
    // run has taken a second. Counts of a resumed run include the subtrees done before it.
    progress.hide_count_eta();
    // Atomic: read by the workers' progress (live.show) while the root adds to them.
    std::atomic<std::uint64_t> arrangements_done = 0, nodes_done = search.split_nodes(), nodes_here = 0;
    for (const auto& [t, r] : done) {
      arrangements_done += r.count;
      nodes_done += r.nodes;
    }
    unique::SearchProgressNote progress_note(
        args.quiet ? std::function<double()>()
                   : std::function<double()>([&] {
                       return search.estimated_nodes(unique::kProgressEstimateProbes) * static_cast<double>(share) /
                              static_cast<double>(std::max<std::size_t>(1, tasks));
                     }));
    progress.advance(done.size());
    if (!args.quiet)
      live.show = [&] {
        const std::uint64_t nodes = live.nodes.load();
        progress.advance(0, progress_note.note(arrangements_done + live.found.load(), nodes_done + nodes, nodes_here + nodes));
      };
    pool.done = [&](std::size_t t, std::string&& text) {
      std::size_t index = 0;
      auto r = unique::subtree_result_from_json(json::parse(text), index);
      if (!r || index != t) throw std::runtime_error("unique: a subtree's result did not travel intact");
      if (appender) appender->append(text);
      arrangements_done += r->count;
      nodes_done += r->nodes;
      nodes_here += r->nodes;
      done.emplace(t, std::move(*r));
      progress.advance(1, progress_note.note(arrangements_done, nodes_done, nodes_here));
    };
    const support::TaskLoad load = support::run_tasks(pending, pool);
    progress.finish();
    if (support::rank_count() > 1 && !args.quiet && !pending.empty())
      fmt::print(stderr, "unique: {} ranks; subtrees per rank {}; busiest rank's work / mean {:.3f}\n",
                 support::rank_count(), fmt::join(load.tasks, " "), load.imbalance());
    std::vector<SubtreeResult> in_order;
    for (auto& [t, r] : done) in_order.push_back(std::move(r));
    result = unique::unique_result_of(search.join(std::move(in_order), options.max_kept), options.up_to_turns);
    // A shard of several holds part of the search: its counts are lower bounds.
    result.complete = !shard || shard->count == 1;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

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
  // JSON one counter-example at a time (write_unique_report_json): 100,000 of them as one
  // document took a gigabyte.
  if (args.format == "json") {
    unique::write_unique_report_json(report, listed, [](std::string_view piece) { std::fwrite(piece.data(), 1, piece.size(), stdout); });
    std::fputc('\n', stdout);
  } else {
    fmt::print("{}", unique_report_text(report));
  }
  if (run_dir) {
    std::string text;
    unique::write_unique_report_json(report, listed, [&text](std::string_view piece) { text += piece; });
    support::write_file_atomic(out_dir / "unique.json", text + '\n');
    support::write_file_atomic(out_dir / "unique.txt", unique_report_text(report));
    manifest["end_time"] = utc_now();
    support::write_file_atomic(out_dir / "manifest.json", manifest.dump(2) + '\n');
    // A shard of several settles nothing on its own: `swarmform merge` gives the verdict.
    if (shard && shard->count > 1) {
      context.exit_code = 0;
      return;
    }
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
  add_unique_options(*cmd, *args);
  cmd->callback([args, cmd, &context] { run_unique(*args, context, cmd); });
}

namespace {

void add_unique_options(CLI::App& command, UniqueArgs& a) {
  auto* cmd = &command;
  auto* args = &a;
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
  cmd->add_option("--method", args->method,
                  "How to count: search (visit every arrangement), rows (count row by row, a transfer-matrix "
                  "count, docs/unique.md: the same exact count, faster when there are many arrangements, 30 x on "
                  "the 39 million of --all-static -n 11; with --no-north the classes by Burnside's lemma; the "
                  "counter-examples shown are the search's first), or "
                  "auto (rows where they apply and Knuth's estimate of the search is at least 100,000 nodes)")
      ->check(CLI::IsMember({"auto", "search", "rows"}))
      ->capture_default_str();
  cmd->add_flag("--by-rows", args->by_rows, "The same as --method rows");
  cmd->add_option("--split", args->split,
                  "With --method rows (--by-rows): count the arrangements at most this wide in strips of their width and the "
                  "wider ones transposed, in strips of their height (0: each in the orientation of its shorter "
                  "side; N: no split)")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->add_flag("--first", args->first,
                "Stop at the first counter-example: settles 'not unique' quickly (counts are then lower bounds)");
  cmd->add_option("--estimate", args->estimate,
                  "Do not search: estimate the number of arrangements and search nodes from this many random "
                  "descents (Knuth's estimator)")
      ->check(whole_number(1));
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--out", args->out,
                  "Write a run directory (manifest.json, subtrees.jsonl as subtrees finish, unique.json, unique.txt) "
                  "that --resume can finish (docs/cluster.md)");
  add_shard_option(*cmd, args->shard);
  cmd->add_option("--resume", args->resume, "Finish the search in this run directory (its manifest gives the arguments)");
}

}  // namespace

}  // namespace swarmform::cli
