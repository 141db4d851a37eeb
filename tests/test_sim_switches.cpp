// The continuous simulator's mechanism switches and profiles (docs/sim.md, "Profiles and
// switches"): each switch changes what it says and nothing else, on small hand-built scenes;
// the separation forensics and the positional formed check.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "sensed_neighbour.hpp"
#include "sim/continuous/alignment_law.hpp"
#include "sim/continuous/formed_check.hpp"
#include "sim/continuous/pattern_controller.hpp"
#include "sim/continuous/placement.hpp"
#include "sim/continuous/sensor.hpp"
#include "sim/continuous/sim_trial.hpp"
#include "sim/continuous/simulation.hpp"
#include "sim/continuous/world.hpp"
#include "support/input_error.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::sim::continuous;
using swarmform::testing::neighbour;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

namespace {

Pattern bundled(const std::string& name) {
  return load_pattern_file(swarmform::testing::source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

bool near(Vec2 a, Vec2 b, double tol = 1e-12) { return std::abs(a.x - b.x) <= tol && std::abs(a.y - b.y) <= tol; }

}  // namespace

// --- alignment: averaging, the state's robots only, the nearest-only radius ---

TEST(SimSwitches, AlignmentMeanDividesTheSumByTheNumberOfTerms) {
  SimConfig sum, mean;
  mean.alignment_mean = true;
  const AlignmentLaw a(sum), b(mean);
  // Two robots off their lattice relations (so both terms are non-zero and different).
  const auto r = make_reading({neighbour({1.2, 0.1}), neighbour({0.1, -0.8})});
  const Vec2 total = a.term({1.2, 0.1}) + a.term({0.1, -0.8});
  EXPECT_TRUE(near(a.command(r), total, 1e-12));
  EXPECT_TRUE(near(b.command(r), 0.5 * total, 1e-12));
  // One neighbour: the mean is the sum.
  const auto one = make_reading({neighbour({1.2, 0.1})});
  EXPECT_TRUE(near(a.command(one), b.command(one), 1e-15));
}

TEST(SimSwitches, AlignmentStateSetUsesOnlyTheNearestRobotOfEachSector) {
  SimConfig all, state;
  state.alignment_set = "state";
  const AlignmentLaw a(all), b(state);
  // Two robots due East (one sector) and one due North: "state" ignores the farther East one.
  const auto r = make_reading({neighbour({1.0, 0.05}), neighbour({1.5, 0.1}), neighbour({0.05, 1.1})});
  EXPECT_TRUE(near(a.command(r), a.term({1.0, 0.05}) + a.term({1.5, 0.1}) + a.term({0.05, 1.1}), 1e-12));
  EXPECT_TRUE(near(b.command(r), a.term({1.0, 0.05}) + a.term({0.05, 1.1}), 1e-12));
}

TEST(SimSwitches, NearestOnlyRadiusDecidesWhenOnlyTheClosestRobotCounts) {
  SimConfig paper, wide;
  wide.rho_align_nearest = 0.9;
  const AlignmentLaw a(paper), b(wide);
  const auto r = make_reading({neighbour({0.8, 0.0}), neighbour({0.1, 1.2})});
  // 0.8 m is beyond the paper's 0.3 m: both count there; within 0.9 m only the closest does.
  EXPECT_TRUE(near(a.command(r), a.term({0.8, 0.0}) + a.term({0.1, 1.2}), 1e-12));
  EXPECT_TRUE(near(b.command(r), a.term({0.8, 0.0}), 1e-12));
  // Nearer than both radii: only the closest, either way.
  const auto close = make_reading({neighbour({0.2, 0.0}), neighbour({0.1, 1.2})});
  EXPECT_TRUE(near(a.command(close), b.command(close), 1e-15));
}

// --- motion check: all robots in range, or the state's robots only ---

TEST(SimSwitches, MotionCheckStateIgnoresAnActingRobotHiddenBehindANearerOne) {
  SimConfig all_cfg, state_cfg;
  state_cfg.motion_check = "state";
  auto rules = sim_rules(bundled("triangle4"), all_cfg);
  // A quiet robot 1 m East, an acting one 1.5 m East (same sector, behind it).
  const auto r = make_reading({neighbour({1.0, 0.0}), neighbour({1.5, 0.0}, true)}, 0);
  EXPECT_TRUE(r.any_acting);
  EXPECT_FALSE(r.state_acting);
  PatternController a(rules, all_cfg), b(rules, state_cfg);
  a.init(1, 0);
  b.init(1, 0);
  ControlEvent e;
  // "all": holds still (zero command); "state": aligns to the quiet robot as if nobody moved.
  EXPECT_EQ(norm(a.control_step(r, &e).velocity), 0.0);
  const AlignmentLaw law(state_cfg);
  const auto quiet = make_reading({neighbour({1.0, 0.0}), neighbour({1.5, 0.0})}, 0);
  EXPECT_TRUE(near(b.control_step(r, &e).velocity, law.command(quiet), 1e-15));
}

// --- the North-sector overflow of the authors' template fill ---

TEST(SimSwitches, NorthOverflowAddsTheNorthSectorsRobotsWestOfNorthOnly) {
  SimConfig plain, quirk;
  plain.alignment_set = quirk.alignment_set = "state";
  plain.alignment_mean = quirk.alignment_mean = true;
  quirk.state_north_overflow = true;
  const AlignmentLaw a(plain), b(quirk);
  // N sector: the nearest just east of North, a farther one west of it (bearing 351.9 deg) and
  // a farther one east of it (8 deg); one robot East.
  const Vec2 n_near{0.05, 1.0}, n_west{-0.2, 1.4}, n_east{0.2, 1.45}, east{1.0, 0.0};
  const auto r = make_reading({neighbour(n_near), neighbour(n_west), neighbour(n_east), neighbour(east)});
  ASSERT_EQ(r.nearest[0], 0);
  EXPECT_TRUE(near(a.command(r), 0.5 * (a.term(n_near) + a.term(east)), 1e-12));
  EXPECT_TRUE(near(b.command(r), (1.0 / 3) * (a.term(n_near) + a.term(east) + a.term(n_west)), 1e-12));
  // The nearest of the sector west of North: it counts once; a farther one east of North not.
  const auto w = make_reading({neighbour({-0.1, 1.0}), neighbour({0.1, 1.3}), neighbour({-0.3, 1.5})});
  EXPECT_TRUE(near(b.command(w), 0.5 * (a.term({-0.1, 1.0}) + a.term({-0.3, 1.5})), 1e-12));
  // Other sectors are untouched: two robots West, the farther one ignored either way.
  const auto west = make_reading({neighbour({-1.0, 0.1}), neighbour({-1.4, 0.2})});
  EXPECT_TRUE(near(a.command(west), b.command(west), 1e-15));
  // Still only the closest when it is nearer than rho_align_nearest.
  const auto close = make_reading({neighbour({0.05, 0.25}), neighbour({-0.2, 1.4})});
  EXPECT_TRUE(near(a.command(close), b.command(close), 1e-15));
}

TEST(SimSwitches, NorthOverflowRobotsHoldARobotStillUnderTheStateMotionCheck) {
  SimConfig plain, quirk;
  plain.motion_check = quirk.motion_check = "state";
  quirk.state_north_overflow = true;
  auto rules = sim_rules(bundled("triangle4"), plain);
  PatternController a(rules, plain), b(rules, quirk);
  a.init(1, 0);
  b.init(1, 0);
  ControlEvent e;
  // Behind the quiet nearest robot of the N sector: an acting one west of North.
  const auto west_acts = make_reading({neighbour({0.05, 1.0}), neighbour({-0.2, 1.4}, true)}, 0);
  ASSERT_FALSE(west_acts.state_acting);
  EXPECT_GT(norm(a.control_step(west_acts, &e).velocity), 0.0);
  EXPECT_EQ(norm(b.control_step(west_acts, &e).velocity), 0.0);
  // East of North it is hidden either way.
  PatternController c(rules, quirk);
  c.init(1, 0);
  const auto east_acts = make_reading({neighbour({0.05, 1.0}), neighbour({0.2, 1.4}, true)}, 0);
  EXPECT_GT(norm(c.control_step(east_acts, &e).velocity), 0.0);
}

// --- saturation and the stepped dynamics ---

TEST(SimSwitches, PerAxisSaturationClampsEachAxisAndLengthKeepsTheDirection) {
  MotionModel length, per_axis;
  per_axis.per_axis = true;
  World a({{0, 0}}, length, 2.0), b({{0, 0}}, per_axis, 2.0);
  a.set_command(0, 0, {10, 10}, false);
  b.set_command(0, 0, {10, 10}, false);
  EXPECT_TRUE(near(a.command_of(0), {std::sqrt(0.5), std::sqrt(0.5)}, 1e-12));
  EXPECT_TRUE(near(b.command_of(0), {1, 1}));
  b.set_command(0, 0, {0.3, -4}, false);
  EXPECT_TRUE(near(b.command_of(0), {0.3, -1}));
}

TEST(SimSwitches, SteppedDynamicsFollowsTheAuthorsParticleUpdate) {
  // h = 1/30 s, k_v = 15: v <- 0.5 (c - v), p <- p + v h + a h^2 / 2 = p + 1.5 v h.
  MotionModel m;
  m.stepped = true;
  m.per_axis = true;
  m.step = 1.0 / 30;
  m.tick_min = 1.0 / 30;
  World w({{0, 0}}, m, 2.0);
  double v = 0, p = 0;
  const double h = 1.0 / 30;
  for (int k = 0; k < 6; ++k) {
    const double t = k * h;
    w.set_command(0, t, {1, 0}, true);
    const double a = 15 * (1 - v);
    v = a * h;
    p += v * h + 0.5 * a * h * h;
    EXPECT_NEAR(w.velocity_at(0, t).x, v, 1e-15) << k;
    // The robot jumps at its tick and stays there until the next one.
    EXPECT_NEAR(w.position_at(0, t).x, p, 1e-15) << k;
    EXPECT_NEAR(w.position_at(0, t + 0.9 * h).x, p, 1e-15) << k;
    EXPECT_EQ(w.position_at(0, t).y, 0.0);
  }
  // The velocity oscillates towards a third of the command: 0.5, 0.25, 0.375, 0.3125, ...
  EXPECT_NEAR(w.velocity_at(0, 5 * h).x, 0.328125, 1e-12);
  EXPECT_TRUE(w.acting(0));
}

// --- slot timers and timed pushes ---

namespace {

// A robot with one quiet neighbour 1 m East (state E only: active for triangle4).
SensorReading east_reading(double t, Vec2 self = {}, bool acting = false) {
  return make_reading({neighbour({1.0, 0.0}, acting)}, t, self);
}

}  // namespace

namespace {

// Drives 20 slot-timed controllers (seeds 1-20) for 60 s at 30 Hz with motion seen for 0.5 s
// every 17 s; checks that no robot starts outside its window and calls on_motion(seed, t,
// counter, stretch_start) at every tick that sees motion. Returns the number of starts.
template <class F>
int drive_slots(const SimConfig& c, const std::shared_ptr<const RuleSet>& rules, F&& on_motion) {
  int starts = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    PatternController ctl(rules, c);
    ctl.init(seed, 0);
    ControlEvent e;
    bool before = false;
    for (double t = 0; t < 60; t += 1.0 / 30) {
      const bool motion = std::fmod(t, 17.0) < 0.5;
      ctl.control_step(east_reading(t, {}, motion), &e);
      if (e == ControlEvent::action_started) {
        ++starts;
        EXPECT_LT(ctl.slot_counter(t), c.slot_window) << "seed " << seed << " t " << t;
      }
      if (motion) on_motion(seed, t, ctl.slot_counter(t), !before);
      before = motion;
    }
  }
  return starts;
}

}  // namespace

TEST(SimSwitches, SlotTimersNeverLetARobotStartOutsideItsWindow) {
  SimConfig c;
  c.action_timing = "slots";
  auto rules = sim_rules(bundled("triangle4"), c);
  // Motion seen now and then resets the counter.
  const int starts = drive_slots(c, rules, [&](std::uint64_t, double, double counter, bool) {
    EXPECT_NEAR(counter, c.slot_reset, 1e-9);
  });
  EXPECT_GT(starts, 20);  // the check is not vacuous
}

TEST(SimSwitches, SlotBackoffHoldsTheCounterAtARandomValueBelowTheReset) {
  // Each stretch of seen motion freezes the counter at one value in (reset - backoff, reset],
  // drawn when the stretch starts; the values differ between stretches and robots, and a
  // robot still never starts outside its window (without it: the test above).
  SimConfig c;
  c.action_timing = "slots";
  c.slot_backoff = 1.5;
  auto rules = sim_rules(bundled("triangle4"), c);
  std::vector<double> frozen;
  double stretch_value = -1;
  const int starts = drive_slots(c, rules, [&](std::uint64_t, double, double v, bool stretch_start) {
    EXPECT_GT(v, c.slot_reset - c.slot_backoff - 1e-9);
    EXPECT_LE(v, c.slot_reset + 1e-9);
    if (stretch_start) {
      stretch_value = v;
      frozen.push_back(v);
    }
    EXPECT_NEAR(v, stretch_value, 1e-9) << "the counter stays frozen while motion is seen";
  });
  EXPECT_GT(starts, 20);
  ASSERT_GE(frozen.size(), 60u);  // 20 robots, 4 stretches each
  std::sort(frozen.begin(), frozen.end());
  EXPECT_LT(frozen.front(), c.slot_reset - 0.5 * c.slot_backoff);  // spread over the range
  EXPECT_GT(frozen.back(), c.slot_reset - 0.5 * c.slot_backoff);
  EXPECT_EQ(std::adjacent_find(frozen.begin(), frozen.end()), frozen.end());  // all distinct

  // A back-off that could land in the window is refused.
  SimConfig bad = c;
  bad.slot_backoff = c.slot_reset - c.slot_window + 0.1;
  EXPECT_THROW(bad.validate("test"), InputError);
}

TEST(SimSwitches, APushIsATimedCommandWithoutATarget) {
  SimConfig c;
  c.action_kind = "push";
  auto rules = sim_rules(bundled("triangle4"), c);
  PatternController ctl(rules, c);
  ctl.init(5, 0);
  ControlEvent e = ControlEvent::none;
  double t = 0;
  ActuatorCommand cmd;
  for (; e != ControlEvent::action_started; t += 0.05) cmd = ctl.control_step(east_reading(t), &e);
  const double start = t - 0.05;
  const Offset m = rules->actions().move(ctl.action());
  EXPECT_TRUE(cmd.acting);
  EXPECT_TRUE(near(cmd.velocity, {c.push_gain * m.x, c.push_gain * m.y}));
  // It goes on wherever the robot is (no target, no arrival) until push_duration.
  for (; t < start + c.push_duration - 1e-9; t += 0.05) {
    cmd = ctl.control_step(east_reading(t, {100.0, 100.0}), &e);
    EXPECT_TRUE(cmd.acting) << t;
    EXPECT_EQ(e, ControlEvent::none);
  }
  cmd = ctl.control_step(east_reading(start + c.push_duration + 0.01, {100.0, 100.0}), &e);
  EXPECT_EQ(e, ControlEvent::action_completed);
  EXPECT_FALSE(cmd.acting);
}

TEST(SimSwitches, ClearanceOffLetsARobotStartBesideANearNeighbour) {
  SimConfig on, off;
  off.action_clearance = false;
  auto rules = sim_rules(bundled("triangle4"), on);
  PatternController a(rules, on), b(rules, off);
  a.init(2, 0);
  b.init(2, 0);
  ControlEvent ea = ControlEvent::none, eb = ControlEvent::none;
  bool a_started = false, b_started = false;
  for (double t = 0; t < 5; t += 0.05) {
    const auto r = make_reading({neighbour({0.25, 0.0})}, t);  // E at 0.25 m: nearer than rho_safe
    a.control_step(r, &ea);
    b.control_step(r, &eb);
    a_started |= ea == ControlEvent::action_started;
    b_started |= eb == ControlEvent::action_started;
  }
  EXPECT_FALSE(a_started);
  EXPECT_TRUE(b_started);
}

TEST(SimSwitches, GaussianPlacementHasTheConfiguredSpreadAndIsConnected) {
  SimConfig c;
  c.placement.kind = "gaussian";
  c.placement.sigma = 0.5;
  c.placement.min_spacing = 0.1;
  c.placement.connect_range = 0;
  Rng rng(42);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (int k = 0; k < 400; ++k) {
    const auto p = place_robots(c, 9, rng);
    EXPECT_TRUE(connected_within(p.positions, c.rho_sensor));
    for (auto q : p.positions)
      for (double x : {q.x, q.y}) {
        sum += x;
        sum2 += x * x;
        ++n;
      }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // 7,200 coordinates: the mean's standard error is 0.006 m. The connectivity redraw and
  // the spacing shrink the spread a little, so the deviation is checked loosely.
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_GT(sd, 0.40);
  EXPECT_LT(sd, 0.52);
}

// --- profiles ---

TEST(SimSwitches, ThePaperProfileIsTheDefaultAndTheAuthorsProfileSetsEverySwitch) {
  EXPECT_EQ(sim_profile("paper").to_json(), SimConfig{}.to_json());
  const SimConfig s = sim_profile("swarmulator-si");
  EXPECT_EQ(s.profile, "swarmulator-si");
  EXPECT_EQ(s.dynamics, "stepped");
  EXPECT_EQ(s.saturation, "per_axis");
  EXPECT_EQ(s.alignment_set, "state");
  EXPECT_TRUE(s.alignment_mean);
  EXPECT_EQ(s.rho_align_nearest, 0.9);
  EXPECT_EQ(s.motion_check, "state");
  EXPECT_TRUE(s.state_north_overflow);
  EXPECT_FALSE(sim_profile("robust").state_north_overflow);
  EXPECT_EQ(s.action_timing, "slots");
  EXPECT_EQ(s.action_kind, "push");
  EXPECT_FALSE(s.action_clearance);
  EXPECT_EQ(s.placement.kind, "gaussian");
  EXPECT_EQ(s.controller_rate_hz, 30);
  // A profile in a file is the base the other keys override, wherever it stands.
  const auto j = nlohmann::json::parse(R"({"saturation": "length", "profile": "swarmulator-si"})");
  const SimConfig o = SimConfig::from_json(j, "test");
  EXPECT_EQ(o.saturation, "length");
  EXPECT_EQ(o.action_kind, "push");
  EXPECT_THROW(sim_profile("swarmulator"), InputError);
}

TEST(SimSwitches, AProfileRoundTripsThroughPrintConfigAndUnknownNamesExitTwo) {
  const auto dir = temp_dir("sim-profile");
  const auto printed = run_cli("sim --profile swarmulator-si --print-config");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("\"action_kind\": \"push\""), std::string::npos);
  const auto file = swarmform::testing::write_file(dir, "si.json", printed.out);
  const auto again = run_cli("sim --config " + file + " --print-config");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, printed.out);
  const auto bad = run_cli("sim triangle4 --profile nonsense --out " + (dir / "x").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("nonsense"), std::string::npos);
  EXPECT_NE(bad.err.find("swarmulator-si"), std::string::npos);  // the known names are listed
  const auto bad_file = swarmform::testing::write_file(dir, "bad.json", R"({"profile": "x"})");
  EXPECT_EQ(run_cli("sim triangle4 --config " + bad_file + " --out " + (dir / "y").string()).exit_code, 2);
  const auto bad_switch = swarmform::testing::write_file(dir, "bad2.json", R"({"dynamics": "euler"})");
  const auto r = run_cli("sim triangle4 --config " + bad_switch + " --out " + (dir / "z").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dynamics"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// --- forensics and the formed check ---

namespace {

// Robot 1 walks away East at 1 m/s, showing that it acts; robot 0 stays.
struct WalkAway final : Controller {
  void init(std::uint64_t, double) override {}
  void reset() override {}
  ActuatorCommand control_step(const SensorReading&, ControlEvent* e) override {
    if (e) *e = ControlEvent::none;
    return {{1, 0}, true};
  }
};
struct Stay final : Controller {
  void init(std::uint64_t, double) override {}
  void reset() override {}
  ActuatorCommand control_step(const SensorReading&, ControlEvent* e) override {
    if (e) *e = ControlEvent::none;
    return {};
  }
};

}  // namespace

TEST(SimForensics, ASeparationNamesTheBrokenLinkItsHistoryAndWhoActed) {
  SimConfig c;
  c.time_limit = 100;
  auto rules = sim_rules(bundled("triangle4"), c);
  std::vector<std::unique_ptr<Controller>> controllers;
  controllers.push_back(std::make_unique<Stay>());
  controllers.push_back(std::make_unique<WalkAway>());
  controllers.push_back(std::make_unique<Stay>());
  // 2 is West of 0; 1 starts 1 m East of 0 and leaves.
  Simulation sim(c, rules, {{0, 0}, {1, 0}, {-1, 0}}, 1, std::move(controllers));
  EXPECT_EQ(sim.run(), SimOutcome::separated);
  ASSERT_TRUE(sim.stats().separation.has_value());
  const auto& s = *sim.stats().separation;
  EXPECT_EQ(s.robot_a, 0u);
  EXPECT_EQ(s.robot_b, 1u);
  EXPECT_NEAR(s.time, sim.stats().end_time, 1e-12);
  // 1 m apart at the start, 1.6 m at about 0.6 s (the velocity lags the command a little).
  EXPECT_GT(s.time, 0.6);
  EXPECT_LT(s.time, 0.8);
  ASSERT_GE(s.history_length.size(), 20u);
  EXPECT_GT(s.history_length.back(), c.rho_sensor);
  EXPECT_LE(s.history_length[s.history_length.size() - 2], c.rho_sensor);
  for (std::size_t k = 1; k < s.history_length.size(); ++k) EXPECT_GE(s.history_length[k], s.history_length[k - 1]);
  EXPECT_EQ(s.acting_at_break, std::vector<std::uint32_t>{1});
  EXPECT_EQ(s.acted_in_window, std::vector<std::uint32_t>{1});
  EXPECT_EQ(s.part_of_a, (std::vector<std::uint32_t>{0, 2}));
}

namespace {
// East at 1 m/s for 0.9 s, back West as long, then still.
struct OutAndBack final : Controller {
  void init(std::uint64_t, double) override {}
  void reset() override {}
  ActuatorCommand control_step(const SensorReading& r, ControlEvent* e) override {
    if (e) *e = ControlEvent::none;
    if (r.time < 0.9) return {{1, 0}, true};
    if (r.time < 1.8) return {{-1, 0}, true};
    return {};
  }
};
}  // namespace

TEST(SimSwitches, SeparationCheckIntervalMissesASplitThatHealsBetweenChecks) {
  // Robot 1 leaves robot 0's range for a few tenths of a second and comes back.
  auto run = [](double interval, double* end) {
    SimConfig c;
    c.time_limit = 5;
    c.separation_check_interval = interval;
    auto rules = sim_rules(bundled("triangle4"), c);
    std::vector<std::unique_ptr<Controller>> controllers;
    controllers.push_back(std::make_unique<Stay>());
    controllers.push_back(std::make_unique<OutAndBack>());
    Simulation sim(c, rules, {{0, 0}, {1, 0}}, 1, std::move(controllers));
    const auto outcome = sim.run();
    *end = sim.stats().end_time;
    return outcome;
  };
  double end = 0;
  EXPECT_EQ(run(0, &end), SimOutcome::separated);  // every world step: seen at once
  EXPECT_GT(end, 0.6);
  EXPECT_LT(end, 0.8);
  EXPECT_EQ(run(1, &end), SimOutcome::separated);  // still apart at the check at 1 s
  EXPECT_NEAR(end, 1.0, 0.021);
  EXPECT_EQ(run(2, &end), SimOutcome::time_limit);  // back in range before the first check
  EXPECT_NEAR(end, 5.0, 1e-9);
  // The authors' profile checks once a second; the default every step.
  EXPECT_EQ(sim_profile("swarmulator-si").separation_check_interval, 1.0);
  EXPECT_EQ(sim_profile("robust").separation_check_interval, 0.0);
}

TEST(SimFormed, PositionsMustBeThePatternWithinTheTolerance) {
  const Pattern t4 = bundled("triangle4");  // .#. / ###
  std::vector<Vec2> pos;
  for (auto cell : t4.cells()) pos.push_back({cell.x + 3.0, cell.y - 2.0});
  EXPECT_NEAR(largest_link_error(pos, 1.0, t4), 0.0, 1e-12);
  EXPECT_TRUE(positions_are_pattern(pos, 1.0, t4, 0.1));
  // Squeezed by 30 %: still rounds to the pattern, but the links are 0.3 m short.
  std::vector<Vec2> squeezed;
  for (auto cell : t4.cells()) squeezed.push_back({0.7 * cell.x, 0.7 * cell.y});
  EXPECT_TRUE(positions_form_pattern(squeezed, 1.0, t4));
  EXPECT_NEAR(largest_link_error(squeezed, 1.0, t4), 0.3 * std::numbers::sqrt2, 1e-12);
  EXPECT_FALSE(positions_are_pattern(squeezed, 1.0, t4, 0.1));
  // Not the pattern at all: negative.
  pos[0].x += 2;
  EXPECT_LT(largest_link_error(pos, 1.0, t4), 0);
}

TEST(SimFormed, ASqueezedShapeFormsByStatesButNotByPositions) {
  const Pattern t4 = bundled("triangle4");
  SimConfig c;
  c.time_limit = 30;
  auto rules = sim_rules(t4, c);
  // Squeezed to 0.8: every sensed state is desired; nobody may act (desired states are static),
  // and robots that hold still (Stay) keep the squeeze.
  std::vector<Vec2> start;
  for (auto cell : t4.cells()) start.push_back({0.8 * cell.x, 0.8 * cell.y});
  for (const std::string criterion : {"states", "positions"}) {
    SimConfig k = c;
    k.formed_criterion = criterion;
    std::vector<std::unique_ptr<Controller>> controllers;
    for (std::size_t i = 0; i < start.size(); ++i) controllers.push_back(std::make_unique<Stay>());
    Simulation sim(k, rules, start, 1, std::move(controllers));
    sim.set_pattern(t4);
    const SimOutcome o = sim.run();
    EXPECT_NEAR(sim.stats().states_formed_time, 0.0, 1e-9) << criterion;
    EXPECT_EQ(o, criterion == "states" ? SimOutcome::formed : SimOutcome::time_limit) << criterion;
  }
}

// --- safeguards beyond the paper ---

TEST(SimSwitches, LinkGuardNeverMovesAwayFromAStretchedLink) {
  SimConfig off, on;
  on.link_guard = 1.5;
  auto rules = sim_rules(bundled("triangle4"), off);
  PatternController a(rules, off), b(rules, on);
  a.init(3, 0);
  b.init(3, 0);
  // A stretched link 1.55 m East, and a robot 0.7 m West-North-West pushing us East... and one
  // 1 m North slightly off its bearing: the unguarded command moves away from the East robot.
  const auto r = make_reading({neighbour({1.55, 0.0}), neighbour({-0.2, 1.0}), neighbour({-1.0, -0.6})}, 0);
  ControlEvent e;
  // A quiet robot that may not act yet (t = 0 < t_adj1): it aligns.
  const Vec2 free = a.control_step(r, &e).velocity, guarded = b.control_step(r, &e).velocity;
  const Vec2 east{1, 0};
  ASSERT_LT(dot(free, east), 0) << "the scene must pull away from the East robot";
  EXPECT_GE(dot(guarded, east), -1e-12);
  // The component along the link is removed, the rest kept.
  EXPECT_NEAR(guarded.y, free.y, 1e-12);
  // Below the guard distance nothing changes.
  const auto relaxed = make_reading({neighbour({1.2, 0.0}), neighbour({-0.2, 1.0}), neighbour({-1.0, -0.6})}, 0);
  EXPECT_TRUE(near(a.control_step(relaxed, &e).velocity, b.control_step(relaxed, &e).velocity, 1e-15));
}

TEST(SimSwitches, FarRadiusAlignsOnlyToAStretchedNeighbour) {
  SimConfig off, on;
  on.rho_align_far = 1.5;
  const AlignmentLaw a(off), b(on);
  const auto r = make_reading({neighbour({1.55, 0.1}), neighbour({0.1, 1.1})});
  EXPECT_TRUE(near(b.command(r), a.term({1.55, 0.1}), 1e-12));
  EXPECT_TRUE(near(a.command(r), a.term({1.55, 0.1}) + a.term({0.1, 1.1}), 1e-12));
  const auto relaxed = make_reading({neighbour({1.2, 0.1}), neighbour({0.1, 1.1})});
  EXPECT_TRUE(near(a.command(relaxed), b.command(relaxed), 1e-15));
}
