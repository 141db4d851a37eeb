// The grid world without North (docs/method.md §10): every robot has its own fixed heading
// and senses and acts in its own frame; the pattern counts as formed in any rotation.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "global/global_analysis.hpp"
#include "rules/rule_set.hpp"
#include "sim/grid/grid_batch.hpp"
#include "sim/grid/grid_rng.hpp"
#include "sim/grid/grid_start.hpp"
#include "sim/grid/grid_trial.hpp"
#include "sim/grid/grid_world.hpp"
#include "sim/runner/headings.hpp"
#include "support/seeds.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::sim::grid;
using swarmform::testing::source_path;

namespace {

Pattern bundled(const std::string& name) {
  return load_pattern_file(source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

RuleSet rules_for(const Pattern& p, const std::string& variant, bool no_north) {
  Behaviour b = Behaviour::from_preset(variant);
  b.no_north = no_north;
  return RuleSet(Layout::moore(), ActionSpace::moore(), p.desired_states(Layout::moore()), b);
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string item; std::getline(in, item, sep);) out.push_back(item);
  return out;
}

}  // namespace

TEST(NoNorthGrid, HeadingsComeFromTheTrialSeedAndCoverEveryTurn) {
  const auto a = robot_headings(40, 12345), b = robot_headings(40, 12345), c = robot_headings(40, 12346);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::set<int> seen(a.begin(), a.end());
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2, 3}));
  // Roughly uniform over many robots.
  const auto many = robot_headings(40000, 7);
  int count[4] = {0, 0, 0, 0};
  for (int h : many) ++count[h];
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(count[k], 10000, 400) << k;
}

TEST(NoNorthGrid, ARobotSensesAndActsInItsOwnFrame) {
  // Two robots side by side (triangle4's rules: 2 and 8 are not desired): robot 0 has its
  // neighbour at world W, so with heading 1 (its North is the world's East) it senses that
  // neighbour at its own S (state 8). Its own actions for 8 are E, SE, SW, W; turned into the
  // world they are S, SW, NW, N: Q_safe(2) of docs/method.md §3.5, as a robot with North has.
  const RuleSet rules = rules_for(bundled("triangle4"), "baseline", true);
  GridWorld world(rules, {{1, 0}, {0, 0}}, true, {1, 0});
  EXPECT_EQ(world.state(0), 2u);  // world frame: neighbour at W
  const ActionSpace& A = rules.actions();
  auto labels = [&](ActionMask m) {
    std::set<std::string> out;
    for (int a = 0; a < 8; ++a)
      if (m >> a & 1) out.insert(A.label(a));
    return out;
  };
  EXPECT_EQ(labels(rules.actions_of(8)), (std::set<std::string>{"E", "SE", "SW", "W"}));
  EXPECT_EQ(labels(world.world_actions(0)), (std::set<std::string>{"N", "S", "SW", "NW"}));
  // Every step of a long run keeps each robot's own-frame view consistent (full checks).
  const Pattern t9 = bundled("triangle9");
  const RuleSet r9 = rules_for(t9, "alt4", true);
  GridRng start_rng(3);
  const auto start = random_connected_start(r9.layout(), 9, &t9, start_rng, true);
  const auto headings = robot_headings(9, 99);
  GridWorld w9(r9, start, true, headings);
  EXPECT_EQ(w9.headings(), headings);
  GridRng rng(5);
  for (int i = 0; i < 3000 && w9.step(rng); ++i) {
  }
  EXPECT_NO_THROW(w9.verify());
}

TEST(NoNorthGrid, FormedInAnyRotation) {
  const Pattern p = bundled("triangle9");
  const Pattern turned_p = turned(p, 1);
  GridTrialOptions options;
  options.max_steps = 100;
  options.headings = robot_headings(9, 1);
  const auto without = run_grid_trial(rules_for(p, "alt4", true), p, turned_p.cells(), 1, options);
  EXPECT_EQ(without.outcome, GridOutcome::formed);
  EXPECT_EQ(without.steps, 0u);
  // With North the turned triangle is not the pattern: robots move.
  options.headings.clear();
  const auto with = run_grid_trial(rules_for(p, "alt4", false), p, turned_p.cells(), 1, options);
  EXPECT_NE(with.outcome, GridOutcome::formed);
  EXPECT_GT(with.steps, 0u);
}

TEST(NoNorthGrid, BatchFormsWheneverTheGlobalAnalysisSaysItAlwaysCan) {
  // For every small bundled pattern and preset: when the exact analysis without North says
  // every arrangement forms the pattern (in some turn) with probability 1, a batch of random
  // starts with per-robot headings forms it in every trial.
  int always = 0, not_always = 0;
  for (const std::string name : {"triangle4", "square4", "diagonal3", "line5", "hexagon"})
    for (const std::string v : {"baseline", "alt1", "alt2", "alt3", "alt4"}) {
      GridBatchConfig config;
      config.pattern_source = name;
      config.desired = bundled(name);
      config.rule_spec.variant = v;
      config.rule_spec.no_north = true;
      config.max_steps = 2'000'000;
      config.finish();
      swarmform::global::GlobalOptions go;
      const auto exact = swarmform::global::run_global_analysis(*config.rules, config.desired, go);
      const bool forms_always = exact.all_reach() && exact.pattern_only_static() && std::isfinite(exact.uniform->mean) &&
                                std::isfinite(exact.growth->mean);
      if (!forms_always) {
        ++not_always;
        continue;
      }
      ++always;
      for (std::size_t i = 0; i < 40; ++i) {
        const std::uint64_t seed = swarmform::support::trial_seed(11, i);
        const auto r = run_grid_batch_trial(config, {}, i, seed);
        ASSERT_EQ(r.outcome, "formed") << name << " " << v << " trial " << i;
      }
    }
  EXPECT_GE(always, 3);
  EXPECT_GE(not_always, 1);  // the check is not vacuous: some cases cannot always form
}

TEST(NoNorthGrid, MonteCarloAgreesWithTheExactExpectedSteps) {
  // triangle4 from a straight line of 4, per-robot headings drawn per trial.
  const Pattern p = bundled("triangle4");
  const Pattern line({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  for (const std::string v : {"baseline", "alt1"}) {
    const RuleSet rules = rules_for(p, v, true);
    swarmform::global::GlobalOptions go;
    go.start = line;
    go.start_source = "line";
    const auto exact = swarmform::global::run_global_analysis(rules, p, go);
    const double h = exact.steps->from_start(*exact.graph, *exact.start_node);
    ASSERT_TRUE(std::isfinite(h));
    const int trials = 4000;
    double sum = 0, sum_sq = 0;
    for (int i = 0; i < trials; ++i) {
      const std::uint64_t seed = swarmform::support::trial_seed(21, static_cast<std::uint64_t>(i));
      GridTrialOptions options;
      options.headings = robot_headings(4, seed);
      const auto r = run_grid_trial(rules, p, line.cells(), seed, options);
      ASSERT_EQ(r.outcome, GridOutcome::formed);
      sum += static_cast<double>(r.steps);
      sum_sq += static_cast<double>(r.steps) * static_cast<double>(r.steps);
    }
    const double mean = sum / trials;
    const double se = std::sqrt((sum_sq / trials - mean * mean) / (trials - 1));
    EXPECT_LT(std::abs(mean - h), 3 * se) << v << ": exact " << h << ", Monte Carlo " << mean << " +- " << se;
    RecordProperty(v + "_exact", std::to_string(h));
    RecordProperty(v + "_monte_carlo", std::to_string(mean) + " +- " + std::to_string(se));
  }
}

TEST(NoNorthGrid, BatchesWithNorthAreUnchangedBitForBit) {
  // The recorded runs of docs/grid/runs (made before robots could lose North; their manifests
  // have no no_north field) re-run trial by trial to the same outcome, steps, start and end.
  for (const std::string name : {"triangle4-baseline", "triangle4-alt1", "triangle4-alt3", "hexagon-baseline",
                                 "hexagon-alt2"}) {
    const auto dir = source_path("docs/grid/runs/" + name);
    std::ifstream mf(dir + "/manifest.json");
    const auto manifest = nlohmann::json::parse(mf);
    const auto config = GridBatchConfig::from_manifest(manifest, dir);
    ASSERT_FALSE(config.rules->no_north());
    std::ifstream csv(dir + "/trials.csv");
    std::string line;
    std::getline(csv, line);
    const auto header = split(line, ',');
    ASSERT_EQ(header[0], "trial");
    int checked = 0;
    while (checked < 15 && std::getline(csv, line)) {
      const auto f = split(line, ',');
      const auto r = run_grid_batch_trial(config, {}, std::stoul(f[0]), std::stoull(f[1]));
      EXPECT_EQ(r.outcome, f[2]) << name << " " << f[0];
      EXPECT_EQ(r.measure, std::stod(f[3])) << name << " " << f[0];
      ASSERT_EQ(r.fields.size(), 2u);
      EXPECT_EQ(r.fields[0], f[5]) << name << " " << f[0];
      EXPECT_EQ(r.fields[1], f[6]) << name << " " << f[0];
      ++checked;
    }
    EXPECT_EQ(checked, 15) << name;
  }
}

TEST(NoNorthGridCli, ManifestRecordsTheOptionAndResumeKeepsIt) {
  const auto dir = swarmform::testing::temp_dir("nn-grid");
  const auto r = swarmform::testing::run_cli("grid triangle4 --no-north --trials 5 --seed 3 --trace --quiet --out " +
                                             (dir / "r").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream mf(dir / "r" / "manifest.json");
  const auto manifest = nlohmann::json::parse(mf);
  EXPECT_TRUE(manifest["configuration"]["rule_options"]["no_north"].get<bool>());
  EXPECT_TRUE(manifest["configuration"].contains("headings"));
  std::ifstream trace(dir / "r" / "traces" / "trial-0.jsonl");
  std::string first;
  std::getline(trace, first);
  const auto header = nlohmann::json::parse(first);
  EXPECT_EQ(header["headings"].size(), 4u);
  EXPECT_TRUE(header["behaviour"]["no_north"].get<bool>());
  const auto again = swarmform::testing::run_cli("grid --resume " + (dir / "r").string() + " --quiet");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 run now"), std::string::npos) << again.out;
}
