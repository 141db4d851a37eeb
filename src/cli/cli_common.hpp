#pragma once
// What several subcommands share: the PATTERN argument and the bundled-pattern lookup, the
// --threads option, and the guard of --resume against options a batch takes from its manifest.
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/layout.hpp"
#include "core/pattern_file.hpp"
#include "sim/continuous/sim_config.hpp"

namespace swarmform::cli {

// Adds the positional PATTERN argument.
void add_pattern_argument(CLI::App& command, std::string& pattern_path, bool required = true);
// Where bundled patterns are: $SWARMFORM_PATTERNS when set; otherwise next to the
// executable, ../share/swarmform/patterns (installed) and patterns (the build tree's link).
std::vector<std::filesystem::path> bundled_pattern_directories();
// The names of the bundled patterns (file stems, sorted), from the first directory of
// bundled_pattern_directories() that holds any.
std::vector<std::string> bundled_pattern_names();
// Loads a pattern file; a bare name such as "triangle9" that is not a file in the working
// directory is looked up in bundled_pattern_directories(); an unknown name is an InputError
// that lists the bundled patterns.
core::PatternFile load_pattern(const std::string& path, const core::Layout& layout);

// Adds --threads (at least 1; CLI11 rejects anything else, exit code 2).
CLI::Option* add_threads_option(CLI::App& command, int& threads, const std::string& description);
// --shard I/K: run only shard I of K of the work (docs/cluster.md; checked by support::parse_shard).
CLI::Option* add_shard_option(CLI::App& command, std::string& shard);

// With --resume, none of `names` may be given: InputError "--resume: NAME cannot be given;
// REASON" for the first one that was.
void reject_with_resume(const CLI::App& command, std::initializer_list<const char*> names, const std::string& reason);

// A run directory a new batch is about to fill. Unless keep() is called, its destructor
// (also while an exception unwinds) removes what the batch created: the directory when it
// did not exist before, otherwise every entry that was not there before. A batch that
// finished a trial before it failed keeps its directory (trials.csv has rows: --resume can
// finish it). So a failed start (a bad placement, a bad rule table) leaves nothing that
// makes the rerun refuse the directory.
class RunDirectoryGuard {
 public:
  explicit RunDirectoryGuard(std::filesystem::path dir);
  RunDirectoryGuard(const RunDirectoryGuard&) = delete;
  RunDirectoryGuard& operator=(const RunDirectoryGuard&) = delete;
  ~RunDirectoryGuard();
  void keep() { kept_ = true; }
  // Runs the batch: an error that names a file of the run directory (a write that failed,
  // e.g. a full disk) keeps the directory for --resume; any other error (the configuration's,
  // such as a placement that cannot be drawn) leaves it to the destructor.
  template <class Run>
  auto run(Run&& batch) {
    try {
      return batch();
    } catch (const std::exception& e) {
      if (std::string(e.what()).find(dir_.string()) != std::string::npos) keep();
      throw;
    }
  }

 private:
  std::filesystem::path dir_;
  bool existed_ = false;
  bool kept_ = false;
  std::vector<std::filesystem::path> before_;
};

// A sim configuration as `swarmform sim` and `sweep` resolve it: --profile (or the default),
// then --config FILE over it, then --variant and --time-limit when given on `cmd` (each
// validated under its option's name; InputError otherwise).
sim::continuous::SimConfig resolved_sim_config(const std::string& profile, const std::string& config_path,
                                               const std::string& variant, double time_limit, const CLI::App& cmd);

}  // namespace swarmform::cli
