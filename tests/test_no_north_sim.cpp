// The continuous world without North (docs/method.md §10): each robot's controller sees its
// reading in its own frame and its command is turned back into the world's.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "rules/rule_set.hpp"
#include "sim/continuous/controller.hpp"
#include "sim/continuous/sim_trial.hpp"
#include "sim/continuous/simulation.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim::continuous;
using swarmform::testing::source_path;

namespace {

Pattern bundled(const std::string& name) {
  return load_pattern_file(source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

std::shared_ptr<const RuleSet> no_north_rules(const Pattern& p, const std::string& variant) {
  Behaviour b = Behaviour::from_preset(variant);
  b.no_north = true;
  return std::make_shared<const RuleSet>(Layout::moore(), ActionSpace::moore(), p.desired_states(Layout::moore()), b);
}

// Records the last reading and always commands the same velocity in its own frame.
struct Spy final : Controller {
  explicit Spy(Vec2 v) : own(v) {}
  void init(std::uint64_t, double) override {}
  void reset() override {}
  ActuatorCommand control_step(const SensorReading& r, ControlEvent* e) override {
    if (e) *e = ControlEvent::none;
    last = r;
    return {own, false};
  }
  Vec2 own;
  SensorReading last;
};

}  // namespace

TEST(NoNorthSim, ControllersSenseAndActInTheirOwnFrame) {
  // Robot 0 at the origin with heading 1 (its North is the world's East); robot 1 due East.
  SimConfig c;
  c.time_limit = 1e9;
  auto rules = no_north_rules(bundled("triangle4"), "alt4");
  std::vector<std::unique_ptr<Controller>> controllers;
  controllers.push_back(std::make_unique<Spy>(Vec2{0, 0.2}));  // "forward" in its own frame
  controllers.push_back(std::make_unique<Spy>(Vec2{0, 0}));
  const Spy* spy = static_cast<const Spy*>(controllers[0].get());
  Simulation sim(c, rules, {{0, 0}, {1, 0}}, 4, std::move(controllers));
  sim.set_headings({1, 0});
  sim.set_stop_at_end(false);
  sim.advance_to(0.5);
  ASSERT_EQ(spy->last.neighbours.size(), 1u);
  // The neighbour ahead of it: own North, state N = 128 (the world state is E = 32).
  EXPECT_NEAR(spy->last.neighbours[0].offset.x, 0, 0.2);
  EXPECT_GT(spy->last.neighbours[0].offset.y, 0.7);
  EXPECT_EQ(spy->last.neighbours[0].sector, 0);
  EXPECT_EQ(spy->last.state, 128u);
  EXPECT_EQ(sim.sensor().state_of(sim.world(), 0, sim.time()), 32u);
  // Its own "North" command moved it East in the world.
  const Vec2 p = sim.world().position_at(0, sim.time());
  EXPECT_GT(p.x, 0.05);
  EXPECT_NEAR(p.y, 0, 1e-9);
  // Headings need rules without North.
  Simulation with_north(c, std::make_shared<const RuleSet>(Layout::moore(), ActionSpace::moore(),
                                                           bundled("triangle4").desired_states(Layout::moore()),
                                                           Behaviour::from_preset("alt4")),
                        {{0, 0}, {1, 0}}, 4);
  EXPECT_THROW(with_north.set_headings({1, 0}), std::invalid_argument);
}

TEST(NoNorthSim, ATurnedPatternIsFormedAtOnce) {
  // Start on the lattice points of triangle4 turned by 90 degrees: without North that is the
  // pattern (in a turn), so the trial is formed after the settle time, with no action.
  SimConfig c;
  c.time_limit = 200;
  c.placement.kind = "pattern";
  c.placement.cells = turned(bundled("triangle4"), 1).cells();
  SimTrialSetup setup;
  setup.config = c;
  setup.pattern = bundled("triangle4");
  setup.rules = no_north_rules(setup.pattern, "alt4");
  const auto r = run_sim_trial(setup, 0, 17);
  EXPECT_EQ(r.stats.outcome, SimOutcome::formed);
  EXPECT_LT(r.stats.end_time, c.t_settle + 1);
  EXPECT_EQ(r.stats.actions_started, 0u);
  EXPECT_TRUE(r.final_is_pattern);
}

TEST(NoNorthSimCli, BatchRecordsTheOptionAndTheHeadings) {
  const auto dir = swarmform::testing::temp_dir("nn-sim");
  const auto r = swarmform::testing::run_cli("sim triangle4 --no-north --trials 4 --seed 2 --time-limit 300 --trace --quiet --out " +
                                             (dir / "r").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream mf(dir / "r" / "manifest.json");
  const auto manifest = nlohmann::json::parse(mf);
  EXPECT_TRUE(manifest["configuration"]["rules"]["no_north"].get<bool>());
  std::ifstream trace(dir / "r" / "traces" / "trial-0.jsonl");
  std::string first;
  std::getline(trace, first);
  const auto header = nlohmann::json::parse(first);
  ASSERT_TRUE(header.contains("headings"));
  EXPECT_EQ(header["headings"].size(), 4u);
  const auto again = swarmform::testing::run_cli("sim --resume " + (dir / "r").string() + " --no-north --quiet");
  EXPECT_EQ(again.exit_code, 2) << again.err;
}
