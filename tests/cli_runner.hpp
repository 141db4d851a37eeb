#pragma once
// Runs the real swarmform binary for CLI tests and captures its output and exit code.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace swarmform::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh directory for one test, removed with everything in it when the test is done (so
// that a test run leaves nothing behind in the temporary directory). SWARMFORM_KEEP_TEST_DIRS
// set in the environment keeps them, to look at a failing test's files. It is a path, so
// `dir / "name"` and `dir.string()` work; hold it in a named variable for as long as the
// files are used.
class TempDir : public std::filesystem::path {
 public:
  explicit TempDir(const std::string& name)
      : std::filesystem::path(std::filesystem::temp_directory_path() /
                              ("swarmform-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(*this);
    std::filesystem::create_directories(*this);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    if (std::getenv("SWARMFORM_KEEP_TEST_DIRS")) return;
    std::error_code ignored;
    std::filesystem::remove_all(*this, ignored);
  }
};

inline TempDir temp_dir(const std::string& name) { return TempDir(name); }

// `args` is appended to the binary path as-is (shell syntax).
inline CliResult run_cli(const std::string& args) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
  const auto out = dir / ("swarmform-cli-" + tag + ".out");
  const auto err = dir / ("swarmform-cli-" + tag + ".err");
  const std::string cmd = std::string("cd ") + SWARMFORM_SOURCE_DIR + " && " + SWARMFORM_BIN + " " + args + " >" +
                          out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Writes `text` to dir/name and returns the path.
inline std::string write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

inline std::string source_path(const std::string& rel) { return std::string(SWARMFORM_SOURCE_DIR) + "/" + rel; }

}  // namespace swarmform::testing
