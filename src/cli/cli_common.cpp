#include "cli/cli_common.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "support/input_error.hpp"
#include "support/json_file.hpp"

namespace swarmform::cli {

using core::Layout;
using core::PatternFile;
using core::load_pattern_file;
using support::InputError;

void add_pattern_argument(CLI::App& command, std::string& pattern_path, bool required) {
  auto* opt = command.add_option("pattern", pattern_path,
                                 "Pattern file (ASCII art), or the name of a bundled pattern such as triangle9");
  if (required) opt->required();
}

std::vector<std::filesystem::path> bundled_pattern_directories() {
  if (const char* dir = std::getenv("SWARMFORM_PATTERNS"); dir && *dir) return {dir};
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const auto exe_dir = exe.parent_path();
  // Installed: <prefix>/bin/swarmform and <prefix>/share/swarmform/patterns. Build tree: the
  // build directory holds a link `patterns` to the source tree's.
  return {exe_dir / SWARMFORM_PATTERNS_FROM_BINARY, exe_dir / "patterns"};
}

std::vector<std::string> bundled_pattern_names() {
  namespace fs = std::filesystem;
  std::set<std::string> names;
  for (const auto& dir : bundled_pattern_directories()) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".txt" && it->is_regular_file(ec)) names.insert(it->path().stem().string());
    if (!names.empty()) break;  // the first directory that holds patterns is the one used
  }
  return {names.begin(), names.end()};
}

PatternFile load_pattern(const std::string& path, const Layout& layout) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec) && path.find('/') == std::string::npos) {
    const std::string file = path.ends_with(".txt") ? path : path + ".txt";
    for (const auto& dir : bundled_pattern_directories()) {
      const fs::path bundled = dir / file;
      if (fs::is_regular_file(bundled, ec)) return load_pattern_file(fs::weakly_canonical(bundled, ec).string(), layout);
    }
    const auto names = bundled_pattern_names();
    if (names.empty())
      throw InputError(fmt::format("{}: no such pattern file, and no bundled patterns were found (looked next to the "
                                   "binary; $SWARMFORM_PATTERNS names a directory of them)",
                                   path));
    throw InputError(fmt::format("{}: no such pattern file, nor a bundled pattern of that name (bundled: {})", path,
                                 fmt::join(names, ", ")));
  }
  return load_pattern_file(path, layout);
}

CLI::Option* add_shard_option(CLI::App& command, std::string& shard) {
  return command.add_option("--shard", shard,
                            "Run only shard I of K (I/K, 1 <= I <= K: the tasks i with i mod K = I-1, same seeds) into "
                            "a run directory marked as that shard; `swarmform merge` joins the K shards (docs/cluster.md)");
}

CLI::Option* add_threads_option(CLI::App& command, int& threads, const std::string& description) {
  const CLI::Validator at_least_one(
      [](std::string& value) -> std::string {
        int n = 0;
        const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
        if (ec != std::errc() || end != value.data() + value.size() || n < 1)
          return fmt::format("must be a whole number of at least 1 (got {})", value);
        return {};
      },
      "");
  return command.add_option("--threads", threads, description)->check(at_least_one)->capture_default_str();
}

void reject_with_resume(const CLI::App& command, std::initializer_list<const char*> names, const std::string& reason) {
  for (const char* name : names)
    if (command.count(name) > 0) throw InputError(fmt::format("--resume: {} cannot be given; {}", name, reason));
}

RunDirectoryGuard::RunDirectoryGuard(std::filesystem::path dir) : dir_(std::move(dir)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  existed_ = fs::exists(dir_, ec);
  if (!existed_) return;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) before_.push_back(it->path());
}

RunDirectoryGuard::~RunDirectoryGuard() {
  namespace fs = std::filesystem;
  if (kept_) return;
  std::error_code ec;
  {
    // A trial finished: the batch can be resumed, keep it.
    std::ifstream csv(dir_ / "trials.csv");
    std::string line;
    int lines = 0;
    while (lines < 2 && std::getline(csv, line)) lines += line.empty() ? 0 : 1;
    if (lines >= 2) return;
  }
  if (!existed_) {
    fs::remove_all(dir_, ec);
    return;
  }
  std::vector<fs::path> created;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
    if (std::find(before_.begin(), before_.end(), it->path()) == before_.end()) created.push_back(it->path());
  for (const auto& p : created) fs::remove_all(p, ec);
}

sim::continuous::SimConfig resolved_sim_config(const std::string& profile, const std::string& config_path,
                                               const std::string& variant, double time_limit, const CLI::App& cmd) {
  using sim::continuous::SimConfig;
  SimConfig config = sim::continuous::sim_profile(profile.empty() ? sim::continuous::kDefaultSimProfile : profile);
  if (!config_path.empty())
    config = SimConfig::from_json(support::read_json_file(config_path, "configuration"), config_path, config);
  if (cmd.count("--variant") > 0) {
    config.variant = variant;
    config.validate("--variant");
  }
  if (cmd.count("--time-limit") > 0) {
    config.time_limit = time_limit;
    config.validate("--time-limit");
  }
  return config;
}

}  // namespace swarmform::cli
