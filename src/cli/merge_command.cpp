// swarmform merge: the K shards of a grid, sim or unique run (`--shard I/K`) joined into one run
// directory, the same as a run on one machine apart from timings and host fields
// (docs/cluster.md). The shards' results are put together and the command's own --resume
// writes the outputs (summary, figures) from them, so nothing is computed twice or differently.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"
#include "support/shard.hpp"
#include "support/text_file.hpp"

namespace swarmform::cli {

using sim::manifest_shard;
using sim::parse_csv_line;
using sim::read_manifest;
using sim::read_run_manifest;
using support::InputError;
using support::Shard;
using support::write_file_atomic;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool quiet = false;
};

// The file that holds a run's results, one task per line after an optional header.
struct ResultFile {
  std::string name;
  bool header;
};

ResultFile result_file(const std::string& command) {
  if (command == "unique") return {"subtrees.jsonl", false};
  return {"trials.csv", true};
}

std::size_t task_count(const json& manifest) {
  if (manifest["command"] == "unique") return manifest.value("tasks", std::size_t{0});
  return manifest["trials"].get<std::size_t>();
}

// The task index of one complete line of a result file, or npos when the line is not one.
std::size_t line_task(const std::string& command, const std::string& line, std::size_t columns) {
  constexpr auto none = std::string::npos;
  if (command == "unique") {
    const json j = json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("task") || !j["task"].is_number_unsigned()) return none;
    return j["task"].get<std::size_t>();
  }
  const auto cells = parse_csv_line(line);
  if (cells.size() != columns || cells[0].empty() || cells[0].find_first_not_of("0123456789") != std::string::npos)
    return none;
  return std::stoul(cells[0]);
}

struct ShardDir {
  fs::path dir;
  json manifest;
  Shard shard;
  std::string header;
  std::map<std::size_t, std::string> lines;  // task -> its line
};

ShardDir read_shard(const fs::path& dir) {
  ShardDir s;
  s.dir = dir;
  s.manifest = read_run_manifest(dir);
  const std::string command = s.manifest["command"].get<std::string>();
  if (command != "unique") s.manifest = read_manifest(dir);
  if (command != "grid" && command != "sim" && command != "unique")
    throw InputError(fmt::format("merge: {} is a run of '{}'; only grid, sim and unique runs are merged", dir.string(),
                                 command));
  const auto shard = manifest_shard(s.manifest, dir);
  if (!shard)
    throw InputError(fmt::format("merge: {} is not a shard (its manifest has no \"shard\"; run with --shard I/K)",
                                 dir.string()));
  s.shard = *shard;
  const ResultFile file = result_file(command);
  std::ifstream in(dir / file.name, std::ios::binary);
  std::string line;
  bool first = file.header;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: a line cut short
    if (first) {
      s.header = line;
      columns = parse_csv_line(line).size();
      first = false;
      continue;
    }
    const std::size_t task = line_task(command, line, columns);
    if (task == std::string::npos) continue;
    s.lines.emplace(task, line);
  }
  return s;
}

// The fields that make two shards parts of one run; `what` names the first that differs.
bool same_run(const json& a, const json& b, std::string& what) {
  for (const char* key : {"command", "version", "configuration", "master_seed", "trials", "tasks"}) {
    const json none;
    const json& x = a.contains(key) ? a[key] : none;
    const json& y = b.contains(key) ? b[key] : none;
    if (x != y) {
      what = key;
      return false;
    }
  }
  if (a["shard"]["count"] != b["shard"]["count"]) {
    what = "shard count";
    return false;
  }
  return true;
}

void copy_extras(const fs::path& from, const fs::path& to) {
  // Per-trial files (traces/, forensics/): each shard has those of its own trials.
  for (const auto& entry : fs::directory_iterator(from)) {
    if (!entry.is_directory()) continue;
    const fs::path target = to / entry.path().filename();
    fs::create_directories(target);
    fs::copy(entry.path(), target, fs::copy_options::recursive | fs::copy_options::skip_existing);
  }
}

void run_merge(const MergeArgs& args, CommandContext& context) {
  if (args.dirs.empty()) throw InputError("merge: give the shards' run directories");
  std::vector<ShardDir> shards;
  for (const auto& d : args.dirs) shards.push_back(read_shard(d));
  const ShardDir& first = shards.front();
  const std::string command = first.manifest["command"].get<std::string>();
  const std::size_t count = first.shard.count;
  for (const auto& s : shards) {
    std::string what;
    if (!same_run(first.manifest, s.manifest, what))
      throw InputError(fmt::format("merge: {} and {} are shards of different runs (their {} differs)",
                                   first.dir.string(), s.dir.string(), what));
  }
  std::map<std::size_t, const ShardDir*> by_index;
  for (const auto& s : shards) {
    const auto [it, fresh] = by_index.emplace(s.shard.index, &s);
    if (!fresh)
      throw InputError(fmt::format("merge: shard {} is given twice ({} and {})", s.shard.text(), it->second->dir.string(),
                                   s.dir.string()));
  }
  std::vector<std::string> missing;
  for (std::size_t i = 1; i <= count; ++i)
    if (!by_index.count(i)) missing.push_back(Shard{i, count}.text());
  if (!missing.empty())
    throw InputError(fmt::format("merge: shard{} {} of this run {} missing", missing.size() > 1 ? "s" : "",
                                 fmt::join(missing, ", "), missing.size() > 1 ? "are" : "is"));
  const std::size_t tasks = task_count(first.manifest);
  for (const auto& s : shards) {
    std::size_t expected = 0, have = 0;
    for (std::size_t t = 0; t < tasks; ++t) {
      if (!s.shard.contains(t)) continue;
      ++expected;
      have += s.lines.count(t);
    }
    const bool finished = s.manifest.contains("end_time") && s.manifest["end_time"].is_string();
    if (!finished || have != expected || s.lines.size() != have)
      throw InputError(fmt::format("merge: shard {} in {} is unfinished ({}; --resume {} finishes it)", s.shard.text(),
                                   s.dir.string(),
                                   finished ? fmt::format("{} of its {} {} done", have, expected,
                                                          command == "unique" ? "subtrees" : "trials")
                                            : std::string("its manifest has no end time"),
                                   s.dir.string()));
  }

  const fs::path out = args.out;
  std::error_code ec;
  if (fs::exists(out / "manifest.json", ec))
    throw InputError(fmt::format("merge: {} already holds a run (give another --out)", out.string()));
  fs::create_directories(out, ec);
  if (ec) throw InputError(fmt::format("{}: cannot create ({})", out.string(), ec.message()));

  // The whole run's manifest: the first shard's without the mark, where the parts ran, then
  // every result in task order. The command's --resume finds nothing left to run.
  json manifest = first.manifest;
  manifest.erase("shard");
  manifest.erase("resumed_at");
  manifest["end_time"] = nullptr;
  json parts = json::array();
  for (const auto& [index, s] : by_index) {
    parts.push_back({{"shard", s->shard.text()}, {"dir", s->dir.string()}, {"host", s->manifest.value("host", "")},
                     {"start_time", s->manifest.value("start_time", json())},
                     {"end_time", s->manifest.value("end_time", json())}});
    if (s->manifest.value("start_time", std::string()) < manifest.value("start_time", std::string()))
      manifest["start_time"] = s->manifest["start_time"];
  }
  manifest["merged_from"] = parts;
  write_file_atomic(out / "manifest.json", manifest.dump(2) + '\n');
  std::string text = first.header.empty() ? "" : first.header + '\n';
  for (std::size_t t = 0; t < tasks; ++t) text += by_index.at(t % count + 1)->lines.at(t) + '\n';
  write_file_atomic(out / result_file(command).name, text);
  for (const auto& s : shards) copy_extras(s.dir, out);

  // The outputs, written as the command writes them.
  CLI::App inner;
  CommandContext inner_context;
  inner_context.command_line = context.command_line;
  register_grid_command(inner, inner_context);
  register_sim_command(inner, inner_context);
  register_unique_command(inner, inner_context);
  std::vector<std::string> argv{command, "--resume", out.string()};
  if (args.quiet) argv.push_back(command == "unique" ? "-q" : "--quiet");
  std::reverse(argv.begin(), argv.end());
  inner.parse(argv);
  context.exit_code = inner_context.exit_code;
}

}  // namespace

void register_merge_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd = app.add_subcommand(
      "merge",
      "Join the K shards of a grid, sim or unique run (--shard I/K) into one run directory, the same as one machine's "
      "run; refuses (exit 2) shards of different runs, a missing or doubled shard, or an unfinished one");
  cmd->add_option("dirs", args->dirs, "The shards' run directories")->required();
  cmd->add_option("--out", args->out, "The merged run directory (new)")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &context] { run_merge(*args, context); });
}

}  // namespace swarmform::cli
