// The pagerank and grid objectives of swarmform optimise (docs/optimise.md): the grid
// objective's common random numbers and standard error, its trials against `swarmform
// grid`, and both searches through the real binary (seeded, independent of --threads,
// a progress line per generation).
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern.hpp"
#include "optimise/evolution.hpp"
#include "optimise/exact_objective.hpp"
#include "optimise/grid_objective.hpp"
#include "optimise/grid_search.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"

using nlohmann::json;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::optimise;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

namespace {

Pattern triangle4() {
  return Pattern(std::vector<Cell>{{1, 1}, {0, 0}, {1, 0}, {2, 0}});
}

RuleSet rules_for(const Pattern& p, const std::string& preset) {
  const Layout layout = Layout::moore();
  return RuleSet(layout, ActionSpace::for_layout(layout), p.desired_states(layout), Behaviour::from_preset(preset));
}

void strip_seconds(json& j) {
  if (j.is_object()) {
    for (const char* k : {"seconds", "setup_seconds", "pattern_file"}) j.erase(k);
    for (auto& [k, v] : j.items()) strip_seconds(v);
  } else if (j.is_array()) {
    for (auto& v : j) strip_seconds(v);
  }
}

}  // namespace

TEST(GridObjective, StandardErrorOfAKnownSample) {
  // 1, 2, 3, 4: mean 2.5, sample variance 5/3, standard error sqrt(5/3 / 4).
  const auto e = estimate_of({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  EXPECT_NEAR(e.standard_error, std::sqrt(5.0 / 3 / 4), 1e-15);
  EXPECT_EQ(estimate_of({7}).standard_error, 0.0);
}

// The generation-at-once search (every (candidate, trial) a task, docs/cluster.md) against
// the plain one: one candidate at a time, each evaluated on its own; also through a step
// directory of 3 shards stepped one share at a time.
TEST(GridSearch, GenerationsAtOnceAndInShardsEqualOneCandidateAtATime) {
  const Pattern p = triangle4();
  const RuleSet rules = rules_for(p, "baseline");
  GridObjectiveOptions go;
  go.trials = 10;
  go.seed = 5;
  go.threads = 2;
  const GridObjective grid(rules, p, go);
  const Policy base = Policy::uniform(rules);
  const PolicyLayout pl = PolicyLayout::of(base);
  const std::vector<std::uint8_t> all(pl.states.size(), 1);
  EvolutionOptions eo;
  eo.population = 5;
  eo.generations = 3;
  eo.seed = 9;
  auto policy_of = [&](const std::vector<double>& x) { return pl.policy(base, x); };
  const auto plain = evolve(pl, pl.flatten(base), 1e-3, all, [&](const std::vector<double>& x) {
    const Policy pol = policy_of(x);
    const auto e = grid.evaluate(&pol);
    return e.mean > 0 ? 1.0 / e.mean : 1.0;
  }, eo, {});
  const auto batched = evolve_generations(pl, pl.flatten(base), 1e-3, all,
                                          grid_generation_fitness(grid, policy_of, 3, nullptr), eo, {});
  ASSERT_TRUE(batched.finished);
  EXPECT_EQ(batched.probabilities, plain.probabilities);
  EXPECT_EQ(batched.best_fitness, plain.best_fitness);
  ASSERT_EQ(batched.log.size(), plain.log.size());
  for (std::size_t g = 0; g < plain.log.size(); ++g) EXPECT_EQ(batched.log[g].mean, plain.log[g].mean);

  const auto dir = temp_dir("grid-search-steps");
  std::optional<EvolutionResult> stepped;
  for (int round = 0; round < 8 && !stepped; ++round)
    for (std::size_t i = 1; i <= 3 && !stepped; ++i) {
      GridStepOptions so;
      so.dir = dir / "steps";
      so.shard = swarmform::support::Shard{i, 3};
      so.configuration = {{"case", "test"}};
      so.quiet = true;
      const GridStepDirectory steps(so);
      auto r = evolve_generations(pl, pl.flatten(base), 1e-3, all, grid_generation_fitness(grid, policy_of, 1, &steps),
                                  eo, {});
      if (r.finished) stepped = std::move(r);
      else EXPECT_GE(r.stopped_at, round);
    }
  ASSERT_TRUE(stepped);
  EXPECT_EQ(stepped->probabilities, plain.probabilities);
  EXPECT_EQ(stepped->best_fitness, plain.best_fitness);
}

TEST(GridObjective, CommonRandomNumbersSameTrialsAsGridAndIndependentOfThreads) {
  const Pattern p = triangle4();
  const RuleSet rules = rules_for(p, "baseline");
  GridObjectiveOptions o;
  o.trials = 60;
  o.seed = 11;
  const GridObjective a(rules, p, o);
  o.threads = 3;
  const GridObjective b(rules, p, o);
  const auto ma = a.trial_moves(nullptr), mb = b.trial_moves(nullptr);
  EXPECT_EQ(ma, mb);  // same seed: identical trials, whatever the threads
  EXPECT_EQ(a.evaluate(nullptr).mean, b.evaluate(nullptr).mean);
  // A uniform policy object gives the same trials as no policy (the uniform draw).
  const Policy uniform = Policy::uniform(rules);
  EXPECT_EQ(a.trial_moves(&uniform), ma);
  // A different policy on the same trials: the same starts, different moves.
  Policy skew = uniform;
  for (State s : skew.states()) {
    auto w = skew.probabilities(s);
    if (w.size() < 2) continue;
    for (auto& x : w) x = 0.5 / static_cast<double>(w.size() - 1);
    w[0] = 0.5;
    skew.set(s, w);
  }
  EXPECT_NE(a.trial_moves(&skew), ma);
  o.seed = 12;
  EXPECT_NE(GridObjective(rules, p, o).trial_moves(nullptr), ma);

  // Trial i is trial i of `swarmform grid --seed 11` (same seed, same start, same moves).
  const auto dir = temp_dir("grid-objective");
  const auto r = run_cli("grid triangle4 --trials 60 --seed 11 --quiet --out " + (dir / "g").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream csv(slurp(dir / "g" / "trials.csv"));
  std::string line;
  std::getline(csv, line);
  std::size_t i = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 4u);
    const std::size_t index = std::stoul(f[0]);
    EXPECT_EQ(std::stod(f[3]), ma.at(index)) << "trial " << index;
    ++i;
  }
  EXPECT_EQ(i, 60u);
}

TEST(OptimiseObjectivesCli, PageRankIsSeededThreadIndependentAndMeasuredExactly) {
  const std::string cmd = "optimise triangle4 --objective pagerank --generations 25 --format json";
  const auto a = run_cli(cmd + " --quiet --seed 5");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = run_cli(cmd + " --quiet --seed 5 --threads 3");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  json ja = json::parse(a.out), jb = json::parse(b.out);
  strip_seconds(ja);
  strip_seconds(jb);
  EXPECT_EQ(ja, jb);
  EXPECT_GE(ja["objective_after"].get<double>(), ja["objective_before"].get<double>());
  EXPECT_TRUE(ja["floor"]["holds"].get<bool>());
  ASSERT_TRUE(ja["exact"]["measured"].get<bool>());
  EXPECT_NEAR(ja["exact"]["uniform_policy"]["growth"].get<double>(), 67.12, 0.01);
  EXPECT_EQ(ja["iterations"].size(), 26u);
  // A progress line per generation on stderr, none with --quiet.
  EXPECT_TRUE(a.err.empty());
  const auto c = run_cli("optimise triangle4 --objective pagerank --generations 3 --no-exact");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  for (int g = 0; g <= 3; ++g) EXPECT_NE(c.err.find("generation    " + std::to_string(g)), std::string::npos) << c.err;
  EXPECT_NE(c.out.find("not measured"), std::string::npos);
  const auto d = run_cli(cmd + " --quiet --seed 6");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(json::parse(d.out)["policy"], json::parse(a.out)["policy"]);
}

TEST(OptimiseObjectivesCli, GridObjectiveImprovesOnItsTrialsAndReportsStandardErrors) {
  const std::string cmd = "optimise triangle4 --objective grid --generations 6 --trials 60 --seed 2 --format json --quiet";
  const auto a = run_cli(cmd);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = run_cli(cmd + " --threads 2");
  json ja = json::parse(a.out), jb = json::parse(b.out);
  strip_seconds(ja);
  strip_seconds(jb);
  EXPECT_EQ(ja, jb);
  const auto& g = ja["grid"];
  EXPECT_LE(g["after"]["mean"].get<double>(), g["before"]["mean"].get<double>());
  EXPECT_GT(g["after"]["standard_error"].get<double>(), 0);
  EXPECT_EQ(g["fresh_seed"], 3);
  EXPECT_TRUE(ja["exact"]["measured"].get<bool>());
  const auto bad = run_cli("optimise triangle4 --objective nonsense");
  EXPECT_EQ(bad.exit_code, 2);
}
