// `swarmform grid` through the real binary: run directories, reproducibility across
// --threads, and resume after a real kill.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "run_dir_helpers.hpp"
#include "sim/runner/batch.hpp"

using namespace swarmform::sim;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

extern char** environ;

using swarmform::testing::without_wall;

namespace {


std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

}  // namespace

TEST(GridCli, RunDirectoryHoldsEverything) {
  const auto dir = temp_dir("gridcli-run");
  const auto r = run_cli("grid triangle9 --variant alt1 --trials 6 --seed 5 --trace --quiet --out " + (dir / "r").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("outcomes   formed 6"), std::string::npos) << r.out;
  const auto manifest = nlohmann::json::parse(slurp(dir / "r" / "manifest.json"));
  EXPECT_EQ(manifest["command"], "grid");
  EXPECT_EQ(manifest["master_seed"], 5);
  EXPECT_EQ(manifest["configuration"]["rules"]["behaviour"]["preset"], "alt1");
  EXPECT_EQ(manifest["configuration"]["max_steps"], 10000000);
  EXPECT_FALSE(manifest["end_time"].is_null());
  const auto csv = slurp(dir / "r" / "trials.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "trial,seed,outcome,steps,wall_s,start,final");
  EXPECT_EQ(lines(csv), 7u);
  EXPECT_NE(csv.find(",..#../.###./#####\n"), std::string::npos);  // the formed triangle
  const auto summary = nlohmann::json::parse(slurp(dir / "r" / "summary.json"));
  EXPECT_EQ(summary["outcomes"]["formed"], 6);
  const auto svg = slurp(dir / "r" / "steps.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("steps to form"), std::string::npos);
  EXPECT_NE(svg.find("trials"), std::string::npos);
  for (int i = 0; i < 6; ++i) {
    std::ifstream in(dir / "r" / "traces" / ("trial-" + std::to_string(i) + ".jsonl"));
    std::string first, line, last;
    std::getline(in, first);
    while (std::getline(in, line)) last = line;
    EXPECT_EQ(nlohmann::json::parse(first)["kind"], "grid");
    EXPECT_EQ(nlohmann::json::parse(last)["end"], "formed");
  }
}

TEST(GridCli, SameTrialsForAnyThreadCount) {
  const auto dir = temp_dir("gridcli-threads");
  const std::string common = "grid triangle9 --variant baseline --trials 24 --seed 11 --quiet --out ";
  ASSERT_EQ(run_cli(common + (dir / "t1").string() + " --threads 1").exit_code, 0);
  ASSERT_EQ(run_cli(common + (dir / "t2").string() + " --threads 2").exit_code, 0);
  ASSERT_EQ(run_cli(common + (dir / "t3").string() + " --threads 3").exit_code, 0);
  const auto a = without_wall(slurp(dir / "t1" / "trials.csv"));
  EXPECT_EQ(lines(a), 25u);
  EXPECT_EQ(a, without_wall(slurp(dir / "t2" / "trials.csv")));
  EXPECT_EQ(a, without_wall(slurp(dir / "t3" / "trials.csv")));
  EXPECT_EQ(slurp(dir / "t1" / "summary.json"), slurp(dir / "t2" / "summary.json"));
  // Another seed gives other trials.
  ASSERT_EQ(run_cli("grid triangle9 --trials 24 --seed 12 --quiet --out " + (dir / "s").string()).exit_code, 0);
  EXPECT_NE(a, without_wall(slurp(dir / "s" / "trials.csv")));
}

TEST(GridCli, ResumeAfterKillLosesAndRepeatsNothing) {
  const auto dir = temp_dir("gridcli-resume");
  const std::string out = (dir / "killed").string();
  const std::vector<std::string> argv_s{SWARMFORM_BIN, "grid", "triangle9", "--trials", "300", "--seed", "8",
                                        "--threads", "2", "--quiet", "--out", out};
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, SWARMFORM_BIN, nullptr, nullptr, argv.data(), environ), 0);
  // Kill it once some trials are written, well before the end.
  std::size_t rows_at_kill = 0;
  for (int i = 0; i < 6000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    rows_at_kill = lines(slurp(std::filesystem::path(out) / "trials.csv"));
    if (rows_at_kill >= 11) break;
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be killed";
  const auto partial = slurp(std::filesystem::path(out) / "trials.csv");
  const std::size_t kept = lines(partial) - 1;
  ASSERT_GE(kept, 10u);
  ASSERT_LT(kept, 300u);
  EXPECT_TRUE(slurp(std::filesystem::path(out) / "summary.json").empty());

  const auto resumed = run_cli("grid --resume " + out + " --threads 1 --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(300 - kept) + " run now"), std::string::npos) << resumed.out;

  const auto reference = (dir / "reference").string();
  ASSERT_EQ(run_cli("grid triangle9 --trials 300 --seed 8 --threads 2 --quiet --out " + reference).exit_code, 0);
  EXPECT_EQ(without_wall(slurp(std::filesystem::path(out) / "trials.csv")),
            without_wall(slurp(std::filesystem::path(reference) / "trials.csv")));
  EXPECT_EQ(slurp(std::filesystem::path(out) / "summary.json"), slurp(std::filesystem::path(reference) / "summary.json"));
  // Rows written before the kill are kept as they were (wall times included): not re-run.
  std::size_t start = partial.find('\n') + 1;
  const auto final_csv = slurp(std::filesystem::path(out) / "trials.csv");
  while (start < partial.size()) {
    const auto end = partial.find('\n', start);
    EXPECT_NE(final_csv.find(partial.substr(start, end - start + 1)), std::string::npos);
    start = end + 1;
  }
  // A finished batch resumes to the same result, running nothing.
  const auto again = run_cli("grid --resume " + out + " --quiet");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 run now"), std::string::npos) << again.out;
}

TEST(GridCli, ResumeTakesTheConfigurationFromTheManifest) {
  const auto dir = temp_dir("gridcli-resume-config");
  const std::string out = (dir / "r").string();
  ASSERT_EQ(run_cli("grid triangle4 --variant alt4 --max-steps 5000 --trials 5 --quiet --out " + out).exit_code, 0);
  const auto r = run_cli("grid --resume " + out + " --variant alt1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--variant"), std::string::npos) << r.err;
  EXPECT_EQ(run_cli("grid --resume " + (dir / "nothing").string()).exit_code, 2);
  // Running into a directory that already holds a batch is refused.
  EXPECT_EQ(run_cli("grid triangle4 --trials 5 --quiet --out " + out).exit_code, 2);
}

// A broken manifest is the user's file: exit 2 with the directory named, never an internal error.
TEST(GridCli, ManifestWithTwoRobotsOnOneCellIsBadInput) {
  const auto dir = temp_dir("gridcli-manifest-duplicate");
  const std::string out = (dir / "r").string();
  ASSERT_EQ(run_cli("grid triangle4 --trials 3 --quiet --out " + out).exit_code, 0);
  auto manifest = nlohmann::json::parse(slurp(dir / "r" / "manifest.json"));
  auto& cells = manifest["configuration"]["pattern"]["cells"];
  cells[1] = cells[0];
  std::ofstream(dir / "r" / "manifest.json", std::ios::trunc) << manifest.dump(2);
  const auto r = run_cli("grid --resume " + out + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(GridCli, StartFromFileAndBadInput) {
  const auto dir = temp_dir("gridcli-init");
  {
    std::ofstream f(dir / "line.txt");
    f << "####\n";
  }
  const std::string out = (dir / "r").string();
  auto r = run_cli("grid triangle4 --init " + (dir / "line.txt").string() + " --trials 4 --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto csv = slurp(std::filesystem::path(out) / "trials.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  std::size_t pos = 0, starts = 0;
  while ((pos = csv.find(",formed,", pos)) != std::string::npos) ++pos, ++starts;
  EXPECT_EQ(starts, 4u);
  EXPECT_NE(csv.find(",####,.#./###"), std::string::npos) << csv;
  {
    std::ofstream f(dir / "five.txt");
    f << "#####\n";
  }
  r = run_cli("grid triangle4 --init " + (dir / "five.txt").string() + " --quiet --out " + (dir / "x").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("5 robots"), std::string::npos) << r.err;
  EXPECT_EQ(run_cli("grid no-such-pattern --out " + (dir / "y").string()).exit_code, 2);
  EXPECT_EQ(run_cli("grid triangle4 --variant alt9 --out " + (dir / "z").string()).exit_code, 2);
  EXPECT_EQ(run_cli("grid --quiet").exit_code, 2);  // no pattern
  const auto help = run_cli("grid --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--resume"), std::string::npos);
  EXPECT_NE(help.out.find("--max-neighbours"), std::string::npos);
}

TEST(GridCli, CappedAndCheckedRuns) {
  const auto dir = temp_dir("gridcli-capped");
  const auto r = run_cli("grid hexagon --variant alt3 --trials 3 --max-steps 20000 --checked --quiet --out " +
                         (dir / "r").string());
  // No trial formed the pattern: the batch ran, but its check failed (exit 1).
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("outcomes   capped 3"), std::string::npos) << r.out;
  EXPECT_NE(slurp(dir / "r" / "steps.svg").find("3 capped at 20000 steps"), std::string::npos);
}

// Under a layout that is not symmetric the rules may split the swarm (docs/method.md §3.2):
// every trial ends (no crash, no internal error), each split one as "separated", and the
// text says why. (It used to run on with a split swarm until it left the window.)
TEST(GridCli, AsymmetricLayoutSeparationsAreOutcomes) {
  const auto dir = temp_dir("gridcli-asym");
  for (const std::string checked : {"", " --checked"}) {
    const auto r = run_cli("grid triangle9 --layout 'offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1;-1,1' --trials 12 --seed 6 "
                           "--max-steps 100000 --out " + (dir / (checked.empty() ? "plain" : "checked")).string() + checked);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << r.err;
    EXPECT_NE(r.out.find("separated"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("is not symmetric"), std::string::npos) << r.out;
  }
}
