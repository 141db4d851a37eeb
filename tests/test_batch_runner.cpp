#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "run_dir_helpers.hpp"
#include "sim/runner/batch.hpp"
#include "support/input_error.hpp"
#include "support/seeds.hpp"

using namespace swarmform::support;
using namespace swarmform::sim;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

using swarmform::testing::without_wall;

namespace {

TrialResult fake_trial(std::size_t index, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto steps = static_cast<double>(rng() % 1000);
  return {steps < 900 ? "formed" : "capped", steps, {std::to_string(index * 2), "a,b"}};
}

BatchSpec spec_for(const std::filesystem::path& dir, int threads) {
  BatchSpec s;
  s.out_dir = dir;
  s.command = "test";
  s.configuration = {{"x", 1}};
  s.master_seed = 42;
  s.trials = 40;
  s.threads = threads;
  s.columns = {"double", "text"};
  s.quiet = true;
  s.run_trial = fake_trial;
  return s;
}


}  // namespace

TEST(BatchRunner, SeedsDependOnlyOnMasterSeedAndIndex) {
  EXPECT_EQ(trial_seed(1, 5), trial_seed(1, 5));
  EXPECT_NE(trial_seed(1, 5), trial_seed(1, 6));
  EXPECT_NE(trial_seed(1, 5), trial_seed(2, 5));
}

TEST(BatchRunner, SameFileForAnyThreadCount) {
  const auto d1 = temp_dir("batch1"), d3 = temp_dir("batch3");
  const auto s1 = run_batch(spec_for(d1, 1));
  const auto s3 = run_batch(spec_for(d3, 3));
  EXPECT_EQ(without_wall(slurp(d1 / "trials.csv")), without_wall(slurp(d3 / "trials.csv")));
  EXPECT_EQ(slurp(d1 / "summary.json"), slurp(d3 / "summary.json"));
  EXPECT_EQ(s1.trials, 40u);
  std::size_t formed = 0;
  for (std::size_t i = 0; i < 40; ++i) formed += fake_trial(i, trial_seed(42, i)).outcome == "formed";
  EXPECT_EQ(s1.outcomes.at("formed"), formed);
  EXPECT_EQ(s1.formed.count, formed);
  // Quoted fields survive the round trip.
  const auto rows = read_trials_csv(d1 / "trials.csv", {"double", "text"}, "steps");
  ASSERT_EQ(rows.size(), 40u);
  EXPECT_EQ(rows[3].result.fields[1], "a,b");
  std::filesystem::remove_all(d1);
  std::filesystem::remove_all(d3);
}

TEST(BatchRunner, ResumeRunsOnlyMissingTrials) {
  const auto dir = temp_dir("resume");
  // First run dies at trial 25 (as if killed); complete rows before that are on disk.
  auto spec = spec_for(dir, 1);
  spec.run_trial = [](std::size_t i, std::uint64_t seed) {
    if (i == 25) throw std::runtime_error("killed");
    return fake_trial(i, seed);
  };
  EXPECT_THROW(run_batch(spec), std::runtime_error);
  // A row cut in half by the kill is dropped, not misread.
  { std::ofstream(dir / "trials.csv", std::ios::app) << "25,123,form"; }
  std::atomic<int> calls{0};
  std::vector<std::size_t> ran;
  std::mutex m;
  auto resume = spec_for(dir, 2);
  resume.resume = true;
  resume.run_trial = [&](std::size_t i, std::uint64_t seed) {
    ++calls;
    std::lock_guard lock(m);
    ran.push_back(i);
    return fake_trial(i, seed);
  };
  const auto summary = run_batch(resume);
  EXPECT_EQ(calls.load(), 15);  // trials 25..39
  for (auto i : ran) EXPECT_GE(i, 25u);
  EXPECT_EQ(summary.trials, 40u);
  EXPECT_EQ(summary.run_now, 15u);
  // Same result as an uninterrupted batch.
  const auto clean = temp_dir("resume-clean");
  run_batch(spec_for(clean, 1));
  EXPECT_EQ(without_wall(slurp(dir / "trials.csv")), without_wall(slurp(clean / "trials.csv")));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(clean);
}

TEST(BatchRunner, RefusesToOverwriteOrResumeAnotherConfiguration) {
  const auto dir = temp_dir("refuse");
  run_batch(spec_for(dir, 1));
  EXPECT_THROW(run_batch(spec_for(dir, 1)), InputError);
  auto other = spec_for(dir, 1);
  other.resume = true;
  other.master_seed = 7;
  EXPECT_THROW(run_batch(other), InputError);
  std::filesystem::remove_all(dir);
}

// The tests' scratch directories go when the test is done, so a test run leaves nothing in the
// temporary directory (SWARMFORM_KEEP_TEST_DIRS keeps them for a look after a failure).
TEST(TestDirs, RemovedWithTheirFilesWhenDone) {
  if (std::getenv("SWARMFORM_KEEP_TEST_DIRS")) GTEST_SKIP() << "SWARMFORM_KEEP_TEST_DIRS is set";
  std::filesystem::path where;
  {
    const auto dir = temp_dir("scratch-check");
    where = dir;
    std::filesystem::create_directories(dir / "sub");
    std::ofstream(dir / "sub" / "f.txt") << "x";
    ASSERT_TRUE(std::filesystem::exists(dir / "sub" / "f.txt"));
  }
  EXPECT_FALSE(std::filesystem::exists(where));
}
