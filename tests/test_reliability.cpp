// Batches that are killed, run out of disk or cannot write (docs/reliability.md): the real
// binary is killed with SIGKILL at random moments and resumed, run with a file size limit and
// on a full tmpfs, and pointed at directories it cannot write.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "rules/rule_spec.hpp"
#include "run_dir_helpers.hpp"
#include "sim/grid/grid_trial.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;
using swarmform::testing::without_wall;

namespace fs = std::filesystem;

namespace {

// Starts the binary with `args`, output to /dev/null.
pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(SWARMFORM_BIN));
  for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(SWARMFORM_BIN, argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

std::vector<std::string> split(const std::string& command) {
  std::vector<std::string> words;
  std::string w;
  for (char c : command) {
    if (c == ' ') {
      if (!w.empty()) words.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) words.push_back(w);
  return words;
}

// The complete rows (ending in a newline) of a trials.csv, header left out.
std::vector<std::string> complete_rows(const std::string& csv) {
  std::vector<std::string> rows;
  std::size_t start = csv.find('\n');
  if (start == std::string::npos) return rows;
  ++start;
  while (true) {
    const auto end = csv.find('\n', start);
    if (end == std::string::npos) break;
    rows.push_back(csv.substr(start, end - start));
    start = end + 1;
  }
  return rows;
}

bool parses(const std::string& json_text) { return !nlohmann::json::parse(json_text, nullptr, false).is_discarded(); }

std::string trial_of(const std::string& row) { return row.substr(0, row.find(',')); }

// Files of a run directory that must not differ from an uninterrupted run: every file but
// the manifest (times, command line, resumes) and trials.csv (compared without wall times).
std::map<std::string, std::string> result_files(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), dir).string();
    if (rel == "manifest.json") continue;
    files[rel] = rel == "trials.csv" ? without_wall(slurp(e.path())) : slurp(e.path());
  }
  return files;
}

struct KillReport {
  int killed = 0;             // runs that SIGKILL stopped
  int finished = 0;           // runs that ended before their kill
  int before_manifest = 0;    // kills that left no manifest yet
  std::size_t most_rows = 0;  // largest trials.csv seen at a kill
};

// Runs `fresh` (a command with --out DIR) killed `kills` times at uniformly random moments
// in [0, window] after its manifest exists (every fourth in [0, 30 ms] after the start, before
// or while the manifest is written), each time resumed with `resume` (or started again when no
// manifest was written yet), then resumed to the end. The wait for the manifest keeps the kills
// among the trials whatever the machine's load makes of the run's start (resolving `--exempt
// auto`, for example). Checks after every kill that the directory is
// consistent (a manifest that parses whenever trials.csv exists; complete rows with distinct
// trials) and at the end that every row seen at a kill is in the final file byte for byte.
KillReport kill_and_resume(const std::string& fresh, const std::string& resume, const fs::path& out, int kills,
                           std::chrono::milliseconds window, std::uint32_t seed) {
  KillReport report;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<long> delay(0, window.count()), early(0, 30);
  std::set<std::string> seen_rows;
  for (int k = 0; k < kills; ++k) {
    const bool started = fs::exists(out / "manifest.json");
    const pid_t pid = spawn(split(started ? resume : fresh));
    if (k % 4 != 0) {
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (!fs::exists(out / "manifest.json") && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(k % 4 == 0 ? early(rng) : delay(rng)));
    ::kill(pid, SIGKILL);
    const int status = wait_for(pid);
    if (WIFSIGNALED(status)) {
      ++report.killed;
    } else {
      ++report.finished;
      EXPECT_EQ(WEXITSTATUS(status), 0) << "run " << k << " ended on its own with an error";
    }
    if (!fs::exists(out / "manifest.json")) {
      ++report.before_manifest;
      EXPECT_FALSE(fs::exists(out / "trials.csv")) << "trials.csv without a manifest after kill " << k;
      continue;
    }
    EXPECT_TRUE(parses(slurp(out / "manifest.json"))) << "kill " << k;
    const auto csv = slurp(out / "trials.csv");
    const auto rows = complete_rows(csv);
    report.most_rows = std::max(report.most_rows, rows.size());
    std::set<std::string> trials;
    for (auto& r : rows) {
      EXPECT_TRUE(trials.insert(trial_of(r)).second) << "trial " << trial_of(r) << " twice after kill " << k;
      seen_rows.insert(r);
    }
  }
  const auto last = run_cli(resume);
  EXPECT_EQ(last.exit_code, 0) << last.err;
  const auto final_rows = complete_rows(slurp(out / "trials.csv"));
  const std::set<std::string> final_set(final_rows.begin(), final_rows.end());
  for (auto& r : seen_rows) EXPECT_TRUE(final_set.count(r)) << "a row written before a kill was lost or re-run: " << r;
  return report;
}

void expect_same_results(const fs::path& a, const fs::path& b, std::size_t trials) {
  const auto fa = result_files(a), fb = result_files(b);
  std::vector<std::string> na, nb;
  for (auto& [k, v] : fa) na.push_back(k);
  for (auto& [k, v] : fb) nb.push_back(k);
  EXPECT_EQ(na, nb);
  for (auto& [name, text] : fa) {
    if (fb.count(name)) {
      EXPECT_TRUE(text == fb.at(name)) << name << " differs from the uninterrupted run";
    }
  }
  const auto rows = complete_rows(slurp(a / "trials.csv"));
  EXPECT_EQ(rows.size(), trials);
  std::set<std::string> distinct;
  for (auto& r : rows) distinct.insert(trial_of(r));
  EXPECT_EQ(distinct.size(), trials) << "a trial is doubled or lost";
}

// "run-000123": run directory names of one length.
std::string fmt_name(long n) {
  std::string digits = std::to_string(n);
  return "run-" + std::string(digits.size() < 6 ? 6 - digits.size() : 0, '0') + digits;
}

std::chrono::milliseconds timed_run(const std::string& command) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_cli(command);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
}

}  // namespace

// 20 SIGKILLs at random moments (from before the manifest exists to late in the batch),
// each followed by a resume: nothing lost, nothing doubled, the files of an uninterrupted run.
TEST(KilledBatches, GridSurvivesTwentyKills) {
  const auto dir = temp_dir("reliability-grid-kill");
  const std::string batch = "grid triangle9 --trials 600 --seed 21 --threads 2 --quiet --out ";
  const auto reference = timed_run(batch + (dir / "reference").string());
  const auto window = std::max(std::chrono::milliseconds(60), reference / 10);
  const auto out = dir / "killed";
  const auto report = kill_and_resume(batch + out.string(), "grid --resume " + out.string() + " --quiet", out, 20,
                                      window, 16);
  std::printf("grid: %d killed, %d finished first, %d before the manifest, up to %zu rows at a kill "
              "(reference %lld ms, kill window %lld ms)\n",
              report.killed, report.finished, report.before_manifest, report.most_rows,
              static_cast<long long>(reference.count()), static_cast<long long>(window.count()));
  EXPECT_GE(report.killed, 15) << "most runs must be killed, not finish first";
  EXPECT_GT(report.most_rows, 0u) << "no kill came after a finished trial";
  expect_same_results(out, dir / "reference", 600);
  fs::remove_all(dir);
}

TEST(KilledBatches, SimSurvivesTwentyKills) {
  const auto dir = temp_dir("reliability-sim-kill");
  const std::string batch = "sim triangle4 --trials 160 --seed 5 --time-limit 150 --trace --threads 2 --quiet --out ";
  const auto reference = timed_run(batch + (dir / "reference").string());
  const auto window = std::max(std::chrono::milliseconds(60), reference / 10);
  const auto out = dir / "killed";
  const auto report = kill_and_resume(batch + out.string(), "sim --resume " + out.string() + " --quiet", out, 20,
                                      window, 61);
  std::printf("sim: %d killed, %d finished first, %d before the manifest, up to %zu rows at a kill "
              "(reference %lld ms, kill window %lld ms)\n",
              report.killed, report.finished, report.before_manifest, report.most_rows,
              static_cast<long long>(reference.count()), static_cast<long long>(window.count()));
  EXPECT_GE(report.killed, 15) << "most runs must be killed, not finish first";
  EXPECT_GT(report.most_rows, 0u) << "no kill came after a finished trial";
  expect_same_results(out, dir / "reference", 160);
  fs::remove_all(dir);
}

namespace {

// A run directory left by a failed write: every JSON file parses, trials.csv ends with a
// complete row, and its rows are rows of the uninterrupted run.
void expect_nothing_half_written(const fs::path& dir, const fs::path& reference) {
  for (const char* name : {"manifest.json", "summary.json"}) {
    if (fs::exists(dir / name)) {
      EXPECT_TRUE(parses(slurp(dir / name))) << name;
    }
  }
  if (!fs::exists(dir / "trials.csv")) return;
  EXPECT_TRUE(fs::exists(dir / "manifest.json"));
  const auto csv = slurp(dir / "trials.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "trials.csv ends in part of a row";
  const auto reference_rows = complete_rows(without_wall(slurp(reference / "trials.csv")));
  const std::set<std::string> known(reference_rows.begin(), reference_rows.end());
  for (auto& r : complete_rows(without_wall(csv))) EXPECT_TRUE(known.count(r)) << "not a row of the batch: " << r;
}

// Runs the binary with RLIMIT_FSIZE `limit` (SIGXFSZ ignored, so a write past it fails with
// EFBIG as on a full disk); returns the exit status and stderr.
std::pair<int, std::string> run_with_file_limit(const std::vector<std::string>& args, long limit) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return {-1, "pipe failed"};
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(SWARMFORM_BIN));
  for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(pipe_fds[1], 2);
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit rl{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    ::execv(SWARMFORM_BIN, argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  std::string err;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) err.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  const int status = wait_for(pid);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

}  // namespace

// Full disk, simulated with a file size limit (works everywhere, root or not). The limit is
// swept so that the failure hits the first manifest, a row in the middle and the last row.
// Every failure is exit 2 naming the file, and nothing is left half written: --resume (or a
// fresh start when no manifest was written) finishes the batch with the uninterrupted result.
TEST(FullDisk, EveryFailedWriteIsExitTwoAndResumable) {
  const auto dir = temp_dir("reliability-fsize");
  // Run directories of one name length, so the manifests of all runs have one size.
  auto run_dir = [&](long n) { return dir / fmt_name(n); };
  const std::string batch = "grid triangle4 --trials 200 --seed 4 --quiet --out ";
  const auto reference = run_dir(0);
  ASSERT_EQ(run_cli(batch + reference.string()).exit_code, 0);
  const auto manifest_size = static_cast<long>(fs::file_size(reference / "manifest.json"));
  const auto csv_size = static_cast<long>(fs::file_size(reference / "trials.csv"));
  ASSERT_GT(csv_size, manifest_size + 100);
  bool manifest_failed = false, rows_failed = false;
  for (long limit : {64L, manifest_size / 2, manifest_size + csv_size / 3, csv_size - 5, csv_size + 1}) {
    const auto out = run_dir(limit);
    const auto [code, err] = run_with_file_limit(split(batch + out.string()), limit);
    if (limit > csv_size) {
      EXPECT_EQ(code, 0) << "limit " << limit << ": " << err;
    } else {
      EXPECT_EQ(code, 2) << "limit " << limit << ": " << err;
      EXPECT_NE(err.find("cannot write"), std::string::npos) << err;
      EXPECT_EQ(err.find("internal error"), std::string::npos) << err;
      const bool manifest = err.find((out / "manifest.json").string() + ": cannot write") != std::string::npos;
      const bool rows = err.find((out / "trials.csv").string() + ": cannot write") != std::string::npos;
      EXPECT_TRUE(manifest || rows) << "limit " << limit << ": the error names neither file: " << err;
      manifest_failed |= manifest;
      rows_failed |= rows;
    }
    expect_nothing_half_written(out, reference);
    const bool started = fs::exists(out / "manifest.json");
    const auto again = run_cli(started ? "grid --resume " + out.string() + " --quiet" : batch + out.string());
    ASSERT_EQ(again.exit_code, 0) << "limit " << limit << ": " << again.err;
    EXPECT_EQ(without_wall(slurp(out / "trials.csv")), without_wall(slurp(reference / "trials.csv"))) << "limit " << limit;
    EXPECT_EQ(slurp(out / "summary.json"), slurp(reference / "summary.json")) << "limit " << limit;
  }
  EXPECT_TRUE(manifest_failed);
  EXPECT_TRUE(rows_failed);
  fs::remove_all(dir);
}

// The same for sim with traces: a trace that cannot be written whole stops the batch with
// exit 2 naming it (no row says that trial ran), and --resume gives the uninterrupted result.
TEST(FullDisk, SimTraceThatCannotBeWrittenIsExitTwoAndResumable) {
  const auto dir = temp_dir("reliability-fsize-sim");
  auto run_dir = [&](long n) { return dir / fmt_name(n); };
  const std::string batch = "sim triangle4 --trials 12 --seed 2 --time-limit 100 --trace --quiet --out ";
  const auto reference = run_dir(0);
  ASSERT_EQ(run_cli(batch + reference.string()).exit_code, 0);
  const long manifest_size = static_cast<long>(fs::file_size(reference / "manifest.json"));
  long largest_trace = 0;
  for (const auto& e : fs::directory_iterator(reference / "traces"))
    largest_trace = std::max(largest_trace, static_cast<long>(fs::file_size(e.path())));
  const long csv_size = static_cast<long>(fs::file_size(reference / "trials.csv"));
  const long limit = std::max(manifest_size, csv_size) + 1;
  ASSERT_GT(largest_trace, limit) << "the traces must be the files that hit the limit";
  const auto out = run_dir(limit);
  const auto [code, err] = run_with_file_limit(split(batch + out.string()), limit);
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find((out / "traces").string()), std::string::npos) << err;
  EXPECT_NE(err.find("cannot write the trace"), std::string::npos) << err;
  expect_nothing_half_written(out, reference);
  // A batch that failed before any trial finished leaves no run directory to resume (the
  // CLI removes it); it is started again.
  const bool started = fs::exists(out / "manifest.json");
  const auto again = run_cli(started ? "sim --resume " + out.string() + " --quiet" : batch + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  expect_same_results(out, reference, 12);
  fs::remove_all(dir);
}

namespace {

// Runs `script` in a new mount namespace (as root, or in a user namespace when allowed), so
// it can mount a small tmpfs; false when this machine allows neither.
bool in_mount_namespace(const std::string& script) {
  for (const char* how : {"unshare -m", "unshare -rm"}) {
    const std::string probe = std::string(how) + " sh -c 'mount -t tmpfs tmpfs /mnt 2>/dev/null' >/dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) continue;
    const std::string command = std::string(how) + " sh -c '" + script + "'";
    return std::system(command.c_str()) == 0;
  }
  return false;
}

}  // namespace

// A real full disk: a 16 KiB tmpfs. The batch fails with exit 2 and the path, leaves no
// half-written file, and the directory copied to a roomy disk resumes to the full result.
TEST(FullDisk, SmallTmpfsGivesExitTwoAndAResumableDirectory) {
  const auto dir = temp_dir("reliability-tmpfs");
  const std::string batch = "grid triangle4 --trials 600 --seed 9 --quiet --out ";
  ASSERT_EQ(run_cli(batch + (dir / "reference").string()).exit_code, 0);
  fs::create_directories(dir / "mnt");
  const std::string script = "mount -t tmpfs -o size=16k tmpfs " + (dir / "mnt").string() + " && " + SWARMFORM_BIN +
                             " " + batch + (dir / "mnt" / "run").string() + " >/dev/null 2>" + (dir / "err").string() +
                             "; echo $? >" + (dir / "rc").string() + "; cp -a " + (dir / "mnt" / "run").string() + " " +
                             (dir / "copy").string();
  if (!in_mount_namespace(script)) GTEST_SKIP() << "no mount namespace here (unshare -m / -rm); FullDisk.EveryFailedWrite... covers the same";
  EXPECT_EQ(slurp(dir / "rc"), "2\n") << slurp(dir / "err");
  const auto err = slurp(dir / "err");
  EXPECT_NE(err.find((dir / "mnt" / "run").string()), std::string::npos) << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  expect_nothing_half_written(dir / "copy", dir / "reference");
  ASSERT_TRUE(fs::exists(dir / "copy" / "manifest.json"));
  const auto resumed = run_cli("grid --resume " + (dir / "copy").string() + " --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(without_wall(slurp(dir / "copy" / "trials.csv")), without_wall(slurp(dir / "reference" / "trials.csv")));
  EXPECT_EQ(slurp(dir / "copy" / "summary.json"), slurp(dir / "reference" / "summary.json"));
  fs::remove_all(dir);
}

// Output that cannot be written: a path under a regular file, a directory without write
// permission (non-root) or on a read-only mount (root): exit 2 with the path, for grid and sim.
TEST(Unwritable, OutputDirectoryGivesExitTwoWithThePath) {
  const auto dir = temp_dir("reliability-unwritable");
  std::ofstream(dir / "file") << "not a directory\n";
  for (const std::string command : {"grid triangle4 --trials 3 --quiet --out ", "sim triangle4 --trials 1 --time-limit 20 --quiet --out "}) {
    const auto out = (dir / "file" / "run").string();
    const auto r = run_cli(command + out);
    EXPECT_EQ(r.exit_code, 2) << command << r.err;
    EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  }
  if (::geteuid() != 0) {
    fs::create_directories(dir / "locked");
    fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
    for (const std::string command : {"grid triangle4 --trials 3 --quiet --out ", "sim triangle4 --trials 1 --time-limit 20 --quiet --out "}) {
      for (const std::string sub : {"", "/run"}) {
        const auto out = (dir / "locked").string() + sub;
        const auto r = run_cli(command + out);
        EXPECT_EQ(r.exit_code, 2) << command << out << r.err;
        EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
      }
    }
    fs::permissions(dir / "locked", fs::perms::owner_all);
  } else {
    fs::create_directories(dir / "ro");
    std::string script = "mount -t tmpfs -o ro,size=64k tmpfs " + (dir / "ro").string();
    int k = 0;
    for (const std::string command : {"grid triangle4 --trials 3 --quiet --out ", "sim triangle4 --trials 1 --time-limit 20 --quiet --out "}) {
      for (const std::string sub : {"", "/run"}) {
        const auto tag = std::to_string(k++);
        script += std::string("; ") + SWARMFORM_BIN + " " + command + (dir / "ro").string() + sub + " >/dev/null 2>" +
                  (dir / ("err" + tag)).string() + "; echo $? >" + (dir / ("rc" + tag)).string();
      }
    }
    if (!in_mount_namespace(script)) GTEST_SKIP() << "running as root without a mount namespace: no read-only directory to try";
    for (int i = 0; i < k; ++i) {
      const auto err = slurp(dir / ("err" + std::to_string(i)));
      EXPECT_EQ(slurp(dir / ("rc" + std::to_string(i))), "2\n") << i << ": " << err;
      EXPECT_NE(err.find((dir / "ro").string()), std::string::npos) << err;
      EXPECT_EQ(err.find("internal error"), std::string::npos) << err;
    }
  }
  fs::remove_all(dir);
}

// trials.csv rows are taken only exactly as run_batch writes them; anything else is run again.
TEST(TrialsCsv, OnlyWellFormedRowsAreTrusted) {
  const std::string header = "trial,seed,outcome,steps,wall_s,start,final\n";
  const std::string good = "3,77,formed,120,0.001000,#,#\n";
  const std::vector<std::string> columns{"start", "final"};
  auto rows = swarmform::sim::parse_trials_csv(header + good, "t", columns, "steps");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].index, 3u);
  EXPECT_EQ(rows[0].seed, 77u);
  EXPECT_EQ(rows[0].result.measure, 120);
  for (const std::string bad : {"3x,77,formed,120,0.1,#,#\n", "-3,77,formed,120,0.1,#,#\n", "3,77,formed,nan,0.1,#,#\n",
                                "3,77,formed,inf,0.1,#,#\n", "3,77,formed,12 0,0.1,#,#\n", "3,77,,120,0.1,#,#\n",
                                "3, 77,formed,120,0.1,#,#\n", "3,77,formed,120,0.1,#\n", "3,77,formed,120,0.1,#,#"})
    EXPECT_TRUE(swarmform::sim::parse_trials_csv(header + bad, "t", columns, "steps").empty()) << bad;
  EXPECT_THROW(swarmform::sim::parse_trials_csv("trial,seed,outcome,time_s,wall_s,start,final\n" + good, "t", columns,
                                                "steps"),
               swarmform::support::InputError);
}

// Every executed grid move is counted as checked (collision, local separation); with full
// checks, or in a debug build, every one is also checked by a global BFS.
TEST(Invariants, GridCountsEveryCheckedMove) {
  using namespace swarmform;
  const auto pattern = core::parse_pattern_text(".#.\n###\n", "triangle4").pattern;
  const rules::RuleSpec spec;
  const auto rules = spec.build_rules(pattern);
  const std::vector<core::Cell> start{{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  for (bool full : {false, true}) {
    sim::grid::GridTrialOptions options;
    options.full_checks = full;
    const auto r = sim::grid::run_grid_trial(rules, pattern, start, 7, options);
    EXPECT_GT(r.steps, 0u);
    EXPECT_EQ(r.checked_moves, r.steps);
#ifdef NDEBUG
    EXPECT_EQ(r.globally_checked_moves, full ? r.steps : 0u);
#else
    EXPECT_EQ(r.globally_checked_moves, r.steps);
#endif
  }
}

// The batch output counts the moves checked: the sum of the steps of the trials run now.
TEST(Invariants, GridBatchReportsTheMovesChecked) {
  const auto dir = temp_dir("reliability-invariants");
  const auto r = run_cli("grid triangle4 --trials 20 --seed 3 --quiet --out " + (dir / "r").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::uint64_t steps = 0;
  for (const auto& row : complete_rows(slurp(dir / "r" / "trials.csv")))
    steps += std::stoull(swarmform::sim::parse_csv_line(row).at(3));
  EXPECT_GT(steps, 0u);
  EXPECT_NE(r.out.find("safety     " + std::to_string(steps) + " moves checked"), std::string::npos) << r.out;
  const auto again = run_cli("grid --resume " + (dir / "r").string() + " --quiet");
  EXPECT_NE(again.out.find("safety     0 moves checked"), std::string::npos) << again.out;
  fs::remove_all(dir);
}
