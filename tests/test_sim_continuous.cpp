// The continuous simulator (docs/method.md §9): alignment law, sensor binning, controller rules,
// determinism, and a small batch of the 4-robot triangle.
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "run_dir_helpers.hpp"
#include "sim/continuous/alignment_law.hpp"
#include "sim/continuous/neighbour_grid.hpp"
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
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Vec2 at_bearing(double degrees, double distance) {
  return {distance * std::sin(degrees * kDeg), distance * std::cos(degrees * kDeg)};
}

Pattern bundled(const std::string& name) {
  return load_pattern_file(swarmform::testing::source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

// A controller that never acts (for alignment-only runs).
struct AlignOnly final : Controller {
  explicit AlignOnly(const SimConfig& c) : law(c) {}
  void init(std::uint64_t, double) override {}
  void reset() override {}
  ActuatorCommand control_step(const SensorReading& r, ControlEvent* e) override {
    if (e) *e = ControlEvent::none;
    return {law.command(r.neighbours), false};
  }
  AlignmentLaw law;
};

// Two robots aligning only, from `offset` apart; returns robot 1 - robot 0 at the end.
Vec2 settle_pair(Vec2 offset, double seconds) {
  SimConfig c;
  c.time_limit = 1e9;
  auto rules = sim_rules(bundled("triangle4"), c);
  std::vector<std::unique_ptr<Controller>> controllers;
  controllers.push_back(std::make_unique<AlignOnly>(c));
  controllers.push_back(std::make_unique<AlignOnly>(c));
  Simulation sim(c, rules, {{0, 0}, offset}, 3, std::move(controllers));
  sim.set_stop_at_end(false);
  sim.advance_to(seconds);
  return sim.world().position_at(1, sim.time()) - sim.world().position_at(0, sim.time());
}

}  // namespace

// --- attraction-repulsion law ---

TEST(SimAlignment, RadialSpeedVanishesAtTheDesiredDistances) {
  RadialLaw cardinal(1, 5, 1), diagonal(1, 5, std::numbers::sqrt2);
  EXPECT_TRUE(cardinal.saturated());  // k_r = rho_des: the limit v_r = 1 - 1/rho
  EXPECT_NEAR(cardinal.speed(1.0), 0, 1e-12);
  EXPECT_NEAR(cardinal.speed(2.0), 0.5, 1e-12);
  EXPECT_FALSE(diagonal.saturated());
  EXPECT_NEAR(diagonal.speed(std::numbers::sqrt2), 0, 1e-12);
  // Hand value: rho_s = sqrt2 - ln(s / (1 - s)) / 5 with s = 1 / sqrt2.
  const double s = 1 / std::numbers::sqrt2;
  EXPECT_NEAR(diagonal.rho_shift(), std::numbers::sqrt2 - std::log(s / (1 - s)) / 5, 1e-12);
  EXPECT_LT(diagonal.speed(1.0), 0);  // repulsion inside, attraction outside
  EXPECT_GT(diagonal.speed(1.55), 0);
}

TEST(SimAlignment, TermIsZeroOnTheLatticeAndCorrectsBearing) {
  const AlignmentLaw law{SimConfig{}};
  for (double b : {0.0, 90.0, 180.0, 270.0}) {
    const Vec2 v = law.term(at_bearing(b, 1.0));
    EXPECT_NEAR(v.x, 0, 1e-9) << b;
    EXPECT_NEAR(v.y, 0, 1e-9) << b;
  }
  for (double b : {45.0, 135.0, 225.0, 315.0}) {
    const Vec2 v = law.term(at_bearing(b, std::numbers::sqrt2));
    EXPECT_NEAR(norm(v), 0, 1e-9) << b;
  }
  // Neighbour North, a little East of it: the robot moves East (so the neighbour is due North).
  const Vec2 v = law.term(at_bearing(10, 1.0));
  EXPECT_GT(v.x, 0);
  // Farther than rho_des due North: attraction, North.
  EXPECT_GT(law.term({0, 1.3}).y, 0);
  EXPECT_LT(law.term({0, 0.7}).y, 0);
}

TEST(SimAlignment, TwoRobotsSettleAtRhoDes) {
  for (Vec2 start : {Vec2{0.2, 1.3}, Vec2{-0.15, 0.75}, Vec2{1.2, 0.1}, Vec2{-0.6, -0.1}}) {
    const Vec2 d = settle_pair(start, 20);
    EXPECT_NEAR(norm(d), 1.0, 0.03) << start.x << "," << start.y;
    // On a cardinal bearing: one coordinate near 0.
    EXPECT_LT(std::min(std::abs(d.x), std::abs(d.y)), 0.04) << start.x << "," << start.y;
  }
}

TEST(SimAlignment, TwoRobotsSettleAtSqrt2OnADiagonal) {
  for (Vec2 start : {Vec2{1.2, 1.0}, Vec2{-0.9, 1.1}, Vec2{0.8, -1.0}, Vec2{-1.0, -1.05}}) {
    const Vec2 d = settle_pair(start, 20);
    EXPECT_NEAR(norm(d), std::numbers::sqrt2, 0.03) << start.x << "," << start.y;
    EXPECT_NEAR(std::abs(d.x), std::abs(d.y), 0.05) << start.x << "," << start.y;
  }
}

TEST(SimAlignment, OnlyTheClosestCountsInsideRhoSafe) {
  const AlignmentLaw law{SimConfig{}};
  std::vector<SensedNeighbour> n(2);
  n[0].offset = {0, 0.2};
  n[0].distance = 0.2;
  n[0].sector = 0;
  n[1].offset = {1.3, 0};
  n[1].distance = 1.3;
  n[1].sector = 2;
  const Vec2 v = law.command(n), alone = law.term({0, 0.2});
  EXPECT_NEAR(v.x, alone.x, 1e-12);
  EXPECT_NEAR(v.y, alone.y, 1e-12);
}

// --- sensor ---

TEST(SimSensor, SectorBordersBelongToTheClockwiseSector) {
  EXPECT_EQ(sector_of_bearing(0), 0);
  EXPECT_EQ(sector_of_bearing(22.4999), 0);
  EXPECT_EQ(sector_of_bearing(22.5), 1);  // the border N|NE is NE's
  EXPECT_EQ(sector_of_bearing(67.5), 2);
  EXPECT_EQ(sector_of_bearing(112.5), 3);
  EXPECT_EQ(sector_of_bearing(157.5), 4);
  EXPECT_EQ(sector_of_bearing(202.5), 5);
  EXPECT_EQ(sector_of_bearing(247.5), 6);
  EXPECT_EQ(sector_of_bearing(292.5), 7);
  EXPECT_EQ(sector_of_bearing(337.5), 0);  // NW|N is N's
  EXPECT_EQ(sector_of_bearing(337.4999), 7);
  EXPECT_EQ(sector_of_bearing(359.999), 0);
  EXPECT_EQ(sector_of_bearing(-10), 0);
  EXPECT_EQ(sector_of_bearing(-30), 7);
  // Offsets: just either side of the 22.5 degree border, and every lattice direction.
  EXPECT_EQ(sector_of(at_bearing(22.49, 1)), 0);
  EXPECT_EQ(sector_of(at_bearing(22.51, 1)), 1);
  EXPECT_EQ(sector_of(at_bearing(-22.49, 1)), 0);
  EXPECT_EQ(sector_of(at_bearing(-22.51, 1)), 7);
  const Offset lattice[8] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};
  for (int k = 0; k < 8; ++k) EXPECT_EQ(sector_of({double(lattice[k].x), double(lattice[k].y)}), k);
}

TEST(SimSensor, ComparisonBinningAgreesWithTheBearingRule) {
  Rng rng(21);
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    const Vec2 v{rng.uniform(-2, 2), rng.uniform(-2, 2)};
    const double b = bearing_degrees(v);
    const double to_border = std::abs(std::remainder(b - 22.5, 45.0));
    if (to_border < 1e-9) continue;  // rounding decides exactly on a border
    ++checked;
    ASSERT_EQ(sector_of(v), sector_of_bearing(b)) << v.x << "," << v.y;
  }
  EXPECT_GT(checked, 199000);
  // Axis directions and the origin.
  EXPECT_EQ(sector_of({0, 1}), 0);
  EXPECT_EQ(sector_of({1, 0}), 2);
  EXPECT_EQ(sector_of({0, -1}), 4);
  EXPECT_EQ(sector_of({-1, 0}), 6);
  EXPECT_EQ(sector_of({0, 0}), 0);
}

TEST(SimSensor, NearestPerSectorAndStateOnHandPlacedRobots) {
  // Robot 0 at the origin. N: two robots, the nearer (index 2) wins. E at 1 m. SW at 1.5 m.
  // One robot at 1.7 m (out of range), one at 22.6 deg (NE), one acting robot at W.
  std::vector<Vec2> pos{{0, 0}, {0.05, 1.4}, {-0.05, 0.9}, {1, 0}, at_bearing(225, 1.5), {0, -1.7},
                        at_bearing(22.6, 1.2), {-1, 0}};
  World w(pos, 15, 1, 1.7);
  w.set_command(7, 0, {0, 0}, true);
  Sensor sensor(1.6);
  const SensorReading r = sensor.read(w, 0, 0);
  EXPECT_EQ(r.neighbours.size(), 6u);  // all but the one at 1.7 m
  ASSERT_GE(r.nearest[0], 0);
  EXPECT_NEAR(r.neighbours[r.nearest[0]].distance, std::hypot(0.05, 0.9), 1e-12);
  ASSERT_GE(r.nearest[1], 0);
  EXPECT_NEAR(r.neighbours[r.nearest[1]].distance, 1.2, 1e-12);
  EXPECT_EQ(r.nearest[4], -1);  // S is out of range
  // N, NE, E, SW, W = l1, l2, l3, l6, l7: 11100110b = 230.
  EXPECT_EQ(r.state, 0b11100110u);
  EXPECT_TRUE(r.any_acting);
  EXPECT_NEAR(r.nearest_distance, std::hypot(0.05, 0.9), 1e-12);
  EXPECT_EQ(sensor.state_of(w, 0, 0), r.state);
  // The moore state ids agree with the lattice definition: triangle4's states.
  const Pattern t4 = bundled("triangle4");
  std::vector<Vec2> lattice;
  for (auto c : t4.cells()) lattice.push_back({double(c.x), double(c.y)});
  World wt(lattice, 15, 1, 1.7);
  const auto expected = t4.states(Layout::moore());
  for (std::size_t i = 0; i < lattice.size(); ++i) EXPECT_EQ(sensor.state_of(wt, i, 0), expected[i]);
}

TEST(SimSensor, GridFindsTheSameNeighboursAsAScan) {
  Rng rng(5);
  std::vector<Vec2> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({rng.uniform(-12, 12), rng.uniform(-8, 8)});
  pts.push_back({40, 40});  // an outlier stretches the grid
  NeighbourGrid grid;
  grid.build(pts, 1.6, true);
  ASSERT_TRUE(grid.gridded());
  for (std::size_t i = 0; i < pts.size(); i += 7) {
    for (double r : {0.5, 1.6, 3.0}) {
      std::vector<int> by_grid, by_scan;
      grid.for_each_candidate(pts[i], r, [&](std::uint32_t j) {
        if (norm2(pts[j] - pts[i]) <= r * r) by_grid.push_back(int(j));
      });
      for (std::size_t j = 0; j < pts.size(); ++j)
        if (norm2(pts[j] - pts[i]) <= r * r) by_scan.push_back(int(j));
      std::sort(by_grid.begin(), by_grid.end());
      EXPECT_EQ(by_grid, by_scan) << i << " r=" << r;
    }
  }
}

TEST(SimSensor, GridPairsAreExactlyTheScannedPairs) {
  Rng rng(8);
  std::vector<Vec2> pts;
  for (int i = 0; i < 400; ++i) pts.push_back({rng.uniform(-15, 15), rng.uniform(-10, 10)});
  pts.push_back({-60, 30});
  NeighbourGrid grid;
  grid.build(pts, 1.7, true);
  std::set<std::pair<int, int>> by_grid, by_scan;
  grid.for_each_pair(pts, 1.6, [&](std::uint32_t i, std::uint32_t j, double) {
    EXPECT_TRUE(by_grid.insert({std::min(i, j), std::max(i, j)}).second) << "pair seen twice";
  });
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j)
      if (norm2(pts[i] - pts[j]) <= 1.6 * 1.6) by_scan.insert({int(i), int(j)});
  EXPECT_EQ(by_grid, by_scan);
  EXPECT_GT(by_scan.size(), 100u);
}

TEST(SimWorld, ClosedFormMotionMatchesAFineEulerIntegration) {
  World w({{0, 0}}, 15, 2, 2);
  w.set_command(0, 0, {1, -0.5}, false);
  Vec2 p, v;
  const double h = 1e-6;
  for (int k = 0; k < 300000; ++k) {  // 0.3 s
    v += (15 * h) * (Vec2{1, -0.5} - v);
    p += h * v;
  }
  const Vec2 q = w.position_at(0, 0.3);
  EXPECT_NEAR(q.x, p.x, 1e-5);
  EXPECT_NEAR(q.y, p.y, 1e-5);
  // The series used for short intervals agrees with the expm1 form.
  for (double tau : {1e-4, 0.003, 0.02, 0.033, 0.05, 0.2}) {
    World u({{0, 0}}, 15, 2, 2);
    u.set_command(0, 0, {1, 0}, false);
    const double exact = tau + std::expm1(-15 * tau) / 15;  // v0 = 0, c = 1
    EXPECT_NEAR(u.position_at(0, tau).x, exact, 1e-15) << tau;
  }
  // The command is bounded to v_max.
  w.set_command(0, 0.3, {10, 0}, false);
  EXPECT_NEAR(norm(w.command_of(0)), 2, 1e-12);
}

// --- controller ---

namespace {

struct ControllerFixture {
  SimConfig config;
  std::shared_ptr<const RuleSet> rules = sim_rules(bundled("triangle4"), config);
  PatternController controller{rules, config};
  ControllerFixture() { controller.init(11, 0); }
  // Robot at `self` with one neighbour due East at 1 m (state 32: E only, active in triangle4).
  SensorReading reading(double t, Vec2 self, bool neighbour_acting, double distance = 1.0) {
    SensedNeighbour n;
    n.offset = {distance, 0};
    n.distance = distance;
    n.sector = 2;
    n.acting = neighbour_acting;
    return make_reading({n}, t, self);
  }
};

}  // namespace

TEST(SimController, DoesNotStartWhileANeighbourActsAndWaitsTAdj1) {
  ControllerFixture f;
  ASSERT_NE(f.rules->actions_of(0b00100000), 0u);  // E only is active
  ControlEvent e;
  // A neighbour acts for the first 10 s: no action, and the robot holds still.
  double last_seen = 0;
  for (double t = 0; t < 10; t += 0.05) {
    last_seen = t;
    const auto cmd = f.controller.control_step(f.reading(t, {0, 0}, true), &e);
    EXPECT_EQ(e, ControlEvent::none) << t;
    EXPECT_FALSE(cmd.acting);
    EXPECT_EQ(norm(cmd.velocity), 0.0);
  }
  // Quiet from 10 s on: nothing before 10 + t_adj1, an action at the first tick after it.
  double started = -1;
  for (double t = 10; t < 14 && started < 0; t += 0.05) {
    f.controller.control_step(f.reading(t, {0, 0}, false), &e);
    if (e == ControlEvent::action_started) started = t;
  }
  EXPECT_GE(started, last_seen + f.config.t_adj1 - 1e-9);
  EXPECT_LT(started, last_seen + f.config.t_adj1 + 0.1);
  EXPECT_EQ(f.controller.phase(), PatternController::Phase::acting);
  // The target is the lattice point of the action, rho_des (or sqrt2 rho_des) away.
  const Offset m = f.rules->actions().move(f.controller.action());
  EXPECT_NEAR(norm(f.controller.target()), std::hypot(m.x, m.y), 1e-12);
  EXPECT_TRUE(f.rules->actions_of(0b00100000) & (1u << f.controller.action()));
}

TEST(SimController, AnActionStopsWhenANeighbourStartsActing) {
  ControllerFixture f;
  ControlEvent e = ControlEvent::none;
  double t = 0;
  for (; e != ControlEvent::action_started; t += 0.05) f.controller.control_step(f.reading(t, {0, 0}, false), &e);
  // One step along the way, then a neighbour starts acting: interrupted, no longer acting.
  auto cmd = f.controller.control_step(f.reading(t, 0.2 * f.controller.target(), false), &e);
  EXPECT_TRUE(cmd.acting);
  EXPECT_NEAR(norm(cmd.velocity), f.config.v_action, 1e-12);
  cmd = f.controller.control_step(f.reading(t + 0.05, 0.25 * f.controller.target(), true), &e);
  EXPECT_EQ(e, ControlEvent::action_interrupted);
  EXPECT_FALSE(cmd.acting);
  EXPECT_EQ(f.controller.phase(), PatternController::Phase::settling);
  // It does not act again during t_adj2 (+ t_adj1), even with everyone quiet.
  for (double s = t + 0.1; s < t + f.config.t_adj2 + f.config.t_adj1 - 0.1; s += 0.05) {
    f.controller.control_step(f.reading(s, {0, 0}, false), &e);
    EXPECT_NE(e, ControlEvent::action_started) << s;
  }
}

TEST(SimController, AnActionStopsWhenANeighbourComesTooNearAndCompletesAtTheTarget) {
  ControllerFixture f;
  ControlEvent e = ControlEvent::none;
  double t = 0;
  for (; e != ControlEvent::action_started; t += 0.05) f.controller.control_step(f.reading(t, {0, 0}, false), &e);
  f.controller.control_step(f.reading(t, {0, 0}, false, 0.25), &e);
  EXPECT_EQ(e, ControlEvent::action_interrupted);

  ControllerFixture g;
  e = ControlEvent::none;
  for (t = 0; e != ControlEvent::action_started; t += 0.05) g.controller.control_step(g.reading(t, {0, 0}, false), &e);
  g.controller.control_step(g.reading(t, g.controller.target() - Vec2{0.01, 0.01}, false), &e);
  EXPECT_EQ(e, ControlEvent::action_completed);
}

TEST(SimController, InASimulationNoRobotStartsBesideAnActingOne) {
  // Every action start, checked against the ground truth: no robot within rho_sensor was acting.
  SimConfig c;
  c.time_limit = 300;
  const Pattern p = bundled("triangle9");
  auto rules = sim_rules(p, c);
  Rng rng(3);
  auto start = place_robots(c, p.size(), rng).positions;
  std::vector<unsigned char> was_acting(p.size(), 0);
  Simulation sim(c, rules, start, 9);
  sim.set_stop_at_end(false);
  int starts = 0, violations = 0;
  for (double t = 0.01; t < 300; t += 0.01) {
    sim.advance_to(t);
    const World& w = sim.world();
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w.acting(i) && !was_acting[i]) {
        ++starts;
        // Ticks are about 0.05 s apart; check the other robots that were acting before.
        for (std::size_t j = 0; j < w.size(); ++j)
          if (j != i && was_acting[j] && w.acting(j) &&
              norm(w.position_at(j, sim.time()) - w.position_at(i, sim.time())) < c.rho_sensor - 0.2)
            ++violations;
      }
      was_acting[i] = w.acting(i) ? 1 : 0;
    }
  }
  EXPECT_GT(starts, 5);
  EXPECT_EQ(violations, 0);
}

// --- configuration ---

TEST(SimConfigJson, RoundTripsAndRejectsBadInput) {
  SimConfig c;
  c.rho_safe = 0.25;
  c.placement.kind = "pattern";
  c.placement.cells = {{0, 0}, {1, 0}};
  const SimConfig d = SimConfig::from_json(c.to_json(), "test");
  EXPECT_EQ(d.to_json(), c.to_json());
  EXPECT_THROW(SimConfig::from_json({{"rho_sensr", 1.6}}, "x"), InputError);
  EXPECT_THROW(SimConfig::from_json({{"rho_safe", "big"}}, "x"), InputError);
  EXPECT_THROW(SimConfig::from_json({{"dt", -1}}, "x"), InputError);
  EXPECT_THROW(SimConfig::from_json({{"beta_des_deg", {10}}}, "x"), InputError);
  EXPECT_THROW(SimConfig::from_json({{"variant", "alt9"}}, "x"), InputError);
  EXPECT_THROW(SimConfig::from_json({{"placement", {{"colour", 1}}}}, "x"), InputError);
  EXPECT_THROW(SimConfig::from_json({{"k_r", 2}}, "x"), InputError);  // no equilibrium at rho_des
}

TEST(SimPlacement, RandomStartsAreConnectedAndSpaced) {
  SimConfig c;
  Rng rng(1);
  for (int k = 0; k < 20; ++k) {
    const auto p = place_robots(c, 9, rng).positions;
    ASSERT_EQ(p.size(), 9u);
    EXPECT_TRUE(connected_within(p, c.placement.connect_range));
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) EXPECT_GE(norm(p[i] - p[j]), c.placement.min_spacing);
  }
  EXPECT_FALSE(connected_within({{0, 0}, {1, 0}, {3, 0}}, 1.6));
  EXPECT_TRUE(connected_within({{0, 0}, {1.5, 0}, {3, 0}}, 1.6));
}

TEST(SimTrial, FormedPatternIsRecognisedOnTheLattice) {
  const Pattern t4 = bundled("triangle4");
  std::vector<Vec2> pos;
  for (auto c : t4.cells()) pos.push_back({c.x + 5.02, c.y - 3.01});
  EXPECT_TRUE(positions_form_pattern(pos, 1.0, t4));
  pos[0].x += 1.0;
  EXPECT_FALSE(positions_form_pattern(pos, 1.0, t4));
  // Started on the pattern itself, the swarm holds still and forms after t_settle.
  SimConfig c;
  c.placement.kind = "pattern";
  c.placement.cells = t4.cells();
  c.time_limit = 60;
  auto rules = sim_rules(t4, c);
  std::vector<Vec2> start;
  for (auto cell : t4.cells()) start.push_back({double(cell.x), double(cell.y)});
  Simulation sim(c, rules, start, 4);
  EXPECT_EQ(sim.run(), SimOutcome::formed);
  EXPECT_NEAR(sim.stats().formed_time, 0.0, 1e-9);
  EXPECT_EQ(sim.stats().actions_started, 0u);
}

// --- batches through the CLI ---

TEST(SimCli, SameSeedSameTrialsForAnyThreadCount) {
  const auto dir = temp_dir("sim-det");
  const std::string base = "sim triangle4 --trials 6 --seed 9 --time-limit 300 --quiet ";
  ASSERT_EQ(run_cli(base + "--threads 1 --out " + (dir / "a").string()).exit_code, 0);
  ASSERT_EQ(run_cli(base + "--threads 3 --out " + (dir / "b").string()).exit_code, 0);
  auto strip_wall = [](const std::string& csv) {
    std::string out;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      auto cells = parse_csv_line(line);
      cells.erase(cells.begin() + 4);  // wall_s
      out += csv_line(cells) + "\n";
    }
    return out;
  };
  const auto a = strip_wall(slurp(dir / "a" / "trials.csv")), b = strip_wall(slurp(dir / "b" / "trials.csv"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("trial,seed,outcome,time_s"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(SimCli, TriangleOfFourFormsInMostOfASmallBatch) {
  const auto dir = temp_dir("sim-t4");
  const auto r = run_cli("sim triangle4 --trials 10 --seed 3 --time-limit 1500 --quiet --trace --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_GE(summary["outcomes"].value("formed", 0), 8) << summary.dump();
  EXPECT_EQ(summary["final_is_pattern_trials"].get<int>(), summary["outcomes"].value("formed", 0));
  EXPECT_TRUE(std::filesystem::exists(dir / "times.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectories.svg"));
  const std::string trace = slurp(dir / "traces" / "trial-0.jsonl");
  EXPECT_EQ(trace.rfind("{", 0), 0u);
  const auto header = nlohmann::json::parse(trace.substr(0, trace.find('\n')));
  EXPECT_EQ(header["kind"], "continuous");
  EXPECT_EQ(header["robots"], 4);
  EXPECT_NE(slurp(dir / "trajectories.svg").find("x (m, East)"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A shard's rows start at its first trial, not at 0: the trajectories figure shows one of
// them (it used to index the rows by trial number, read past their end and crash).
TEST(SimCli, TracedShardDrawsItsOwnTrial) {
  const auto dir = temp_dir("sim-shard-trace");
  const auto r = run_cli("sim triangle4 --trials 3 --seed 3 --time-limit 300 --shard 3/3 --quiet --trace --out " +
                         dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(dir / "traces" / "trial-2.jsonl"));
  EXPECT_FALSE(std::filesystem::exists(dir / "traces" / "trial-0.jsonl"));
  EXPECT_NE(slurp(dir / "trajectories.svg").find("trial 2 trajectories"), std::string::npos);
  // A shard that holds no trial (3 of 3 for 2 trials): no figure, and no made-up distance.
  const auto empty = run_cli("sim triangle4 --trials 2 --seed 3 --time-limit 300 --shard 3/3 --trace --out " +
                             (dir / "empty").string());
  ASSERT_EQ(empty.exit_code, 0) << empty.err;
  EXPECT_NE(empty.out.find("0 trials"), std::string::npos) << empty.out;
  EXPECT_NE(empty.out.find("smallest distance -;"), std::string::npos) << empty.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "empty" / "trajectories.svg"));
  std::filesystem::remove_all(dir);
}

TEST(SimCli, ResumeFinishesABatchAndBadInputIsExitTwo) {
  const auto dir = temp_dir("sim-resume");
  ASSERT_EQ(run_cli("sim triangle4 --trials 4 --time-limit 200 --quiet --out " + dir.string()).exit_code, 0);
  const auto full = slurp(dir / "trials.csv");
  // Drop the last two rows and resume.
  {
    std::istringstream in(full);
    std::string line, kept;
    for (int k = 0; k < 3 && std::getline(in, line); ++k) kept += line + "\n";
    std::ofstream(dir / "trials.csv", std::ios::trunc) << kept;
  }
  ASSERT_EQ(run_cli("sim --resume " + dir.string() + " --quiet").exit_code, 0);
  EXPECT_EQ(swarmform::testing::without_wall(slurp(dir / "trials.csv")), swarmform::testing::without_wall(full));
  const auto cfg = dir / "bad.json";
  std::ofstream(cfg) << R"({"rho_sensor": 1.6, "speed": 3})";
  const auto bad = run_cli("sim triangle4 --config " + cfg.string() + " --out " + (dir / "x").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("speed"), std::string::npos);
  EXPECT_EQ(run_cli("sim triangle4 --time-limit -5 --out " + (dir / "y").string()).exit_code, 2);
  const auto printed = run_cli("sim --print-config");
  EXPECT_EQ(printed.exit_code, 0);
  EXPECT_NE(printed.out.find("\"rho_sensor\": 1.6"), std::string::npos);
  EXPECT_NE(printed.err.find("placement.connect_range"), std::string::npos);
  // The printed defaults are a valid configuration file.
  std::ofstream(dir / "defaults.json") << printed.out;
  EXPECT_EQ(run_cli("sim triangle4 --trials 1 --time-limit 20 --quiet --config " + (dir / "defaults.json").string() +
                    " --out " + (dir / "z").string())
                .exit_code,
            0);
  std::filesystem::remove_all(dir);
}

// A broken manifest is the user's file: exit 2, never an internal error.
TEST(SimCli, ManifestWithTwoRobotsOnOneCellIsBadInput) {
  const auto dir = temp_dir("sim-manifest-duplicate");
  ASSERT_EQ(run_cli("sim triangle4 --trials 1 --time-limit 20 --quiet --out " + dir.string()).exit_code, 0);
  auto manifest = nlohmann::json::parse(slurp(dir / "manifest.json"));
  auto& cells = manifest["configuration"]["pattern"]["cells"];
  cells[1] = cells[0];
  std::ofstream(dir / "manifest.json", std::ios::trunc) << manifest.dump(2);
  const auto r = run_cli("sim --resume " + dir.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

namespace {

// What the lists report for robot q at time t against a plain scan over every robot: the same
// robots in index order, bit-equal offsets. Returns how many neighbours were compared.
std::size_t expect_query_matches_scan(const World& w, std::size_t q, double t, double r) {
  std::vector<std::pair<std::size_t, Vec2>> by_list, by_scan;
  w.for_each_within(q, t, r, [&](std::size_t j, Vec2 d) { by_list.push_back({j, d}); });
  const Vec2 pq = w.position_at(q, t);
  for (std::size_t j = 0; j < w.size(); ++j) {
    if (j == q) continue;
    const Vec2 d = w.position_at(j, t) - pq;
    if (norm2(d) <= r * r) by_scan.push_back({j, d});
  }
  EXPECT_EQ(by_list, by_scan) << "robot " << q << " at t = " << t;
  return by_scan.size();
}

// The pairs within r at the last rebase, from the lists, against a scan (each pair once).
void expect_pairs_match_scan(const World& w, double r) {
  std::set<std::pair<std::size_t, std::size_t>> listed, scanned;
  w.for_each_pair_within_squared(r, [&](std::size_t i, std::size_t j, double d2) {
    EXPECT_TRUE(listed.insert({std::min(i, j), std::max(i, j)}).second) << "pair seen twice";
    EXPECT_EQ(d2, norm2(w.indexed_positions()[j] - w.indexed_positions()[i]));
  });
  const auto& p = w.indexed_positions();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (norm2(p[j] - p[i]) <= r * r) scanned.insert({i, j});
  EXPECT_EQ(listed, scanned) << "at t = " << w.index_time();
}

}  // namespace

// The neighbour (Verlet) lists must report exactly what a plain scan over all robots finds,
// in the same (index) order and with the same offsets, while robots move at full speed.
TEST(SimWorld, NeighbourListsAgreeWithAScanWhileRobotsMove) {
  Rng rng(11);
  std::vector<Vec2> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({rng.uniform(-9, 9), rng.uniform(-8, 8)});
  const double dt = 0.02, r = 1.6;
  World w(pts, 15, 1, r + 2 * dt);
  w.track_pairs(r, 0.3, dt * (1 + 1e-9));
  const auto first_version = w.pairs_version();
  std::size_t compared = 0;
  for (int step = 0; step < 150; ++step) {
    const double t0 = step * dt;
    for (int e = 0; e < 40; ++e) {
      const double t = t0 + dt * (e + 1) / 41.0;
      const auto i = static_cast<std::size_t>(rng.below(pts.size()));
      // Full speed in a random direction (every command is bounded to v_max = 1).
      w.set_command(i, t, {rng.uniform(-3, 3), rng.uniform(-3, 3)}, false);
      const auto q = static_cast<std::size_t>(rng.below(pts.size()));
      compared += expect_query_matches_scan(w, q, t, r);
      if (::testing::Test::HasFailure()) return;  // one mismatch is enough to read
    }
    w.rebase(t0 + dt);
    expect_pairs_match_scan(w, r);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(compared, 3000u);
  EXPECT_GT(w.pairs_version(), first_version + 3);  // the lists were rebuilt along the way
}

// The same for the stepped model (the authors' particle, the default profile's): the lists
// rely on a tick's largest jump times the ticks that fit in a world step, a tighter bound
// than the speed bound; 40 robots are ticked as often as their clock allows with saturated
// commands: 20 turn round at every tick (v <- alpha (c - v) then approaches |c|, the largest
// speed the model allows, while they stay in place), 20 keep theirs (they travel, a third as
// fast, so the lists must be rebuilt).
TEST(SimWorld, NeighbourListsAgreeWithAScanUnderTheSteppedModel) {
  Rng rng(12);
  std::vector<Vec2> pts;
  for (int i = 0; i < 300; ++i) pts.push_back({rng.uniform(-9, 9), rng.uniform(-8, 8)});
  MotionModel m;
  m.k_v = 15;
  m.v_max = 1;
  m.per_axis = true;
  m.stepped = true;
  m.step = 1.0 / 30;
  m.tick_min = 0.9 / (30 * 1.02);
  const double dt = 0.02, r = 1.6;
  m.world_step = dt;
  // The bound: one tick at most, 1.5 h |v| with |v| <= sqrt(2) (alpha = 0.5), per world step.
  EXPECT_NEAR(m.displacement_bound(dt), 1.5 * std::sqrt(2.0) / 30, 1e-12);
  EXPECT_NEAR(m.displacement_bound(2 * m.tick_min + 1e-6), 3 * 1.5 * std::sqrt(2.0) / 30, 1e-12);
  World w(pts, m, r + 2 * m.speed_bound() * dt);
  w.track_pairs(r, 0.3, dt * (1 + 1e-9));
  const auto first_version = w.pairs_version();
  std::vector<Vec2> command(40);
  for (auto& c : command) c = {rng.uniform(0, 1) < 0.5 ? -3.0 : 3.0, rng.uniform(0, 1) < 0.5 ? -3.0 : 3.0};
  std::vector<double> last(40, -1.0);
  std::size_t compared = 0;
  double fastest = 0;
  for (int step = 0; step < 150; ++step) {
    const double t0 = step * dt;
    for (int e = 0; e < 40; ++e) {
      const double t = t0 + dt * (e + 1) / 41.0;
      for (std::size_t i = 0; i < command.size(); ++i)
        if (t - last[i] >= m.tick_min) {
          const Vec2 before = w.position_at(i, t);
          if (i < 20) command[i] = -1.0 * command[i];
          w.set_command(i, t, command[i], false);
          fastest = std::max(fastest, norm(w.position_at(i, t) - before));
          last[i] = t;
        }
      for (int k = 0; k < 2; ++k) {
        // Half the queries next to the movers, where the lists are stressed.
        const auto q = static_cast<std::size_t>(k == 0 ? rng.below(40) : rng.below(pts.size()));
        compared += expect_query_matches_scan(w, q, t, r);
        if (::testing::Test::HasFailure()) return;  // one mismatch is enough to read
      }
    }
    w.rebase(t0 + dt);
    expect_pairs_match_scan(w, r);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(compared, 3000u);
  EXPECT_GT(w.pairs_version(), first_version + 3);
  // The movers reached nearly the largest jump the bound allows (so the bound is what is tested).
  EXPECT_GT(fastest, 0.9 * m.displacement_bound(dt));
  EXPECT_LE(fastest, m.displacement_bound(dt) * (1 + 1e-9));  // reached up to rounding
}

namespace {

// sector_of as first written, one branch per quadrant: the reference for the table version.
int sector_by_quadrants(Vec2 o) {
  constexpr double t = 0.41421356237309504880;
  const double ax = std::abs(o.x), ay = std::abs(o.y);
  if (o.x >= 0 && o.y > 0) return ax < t * ay ? 0 : (ay <= t * ax ? 2 : 1);
  if (o.x > 0 && o.y <= 0) return ay < t * ax ? 2 : (ax <= t * ay ? 4 : 3);
  if (o.x <= 0 && o.y < 0) return ax < t * ay ? 4 : (ay <= t * ax ? 6 : 5);
  if (o.x < 0 && o.y >= 0) return ay < t * ax ? 6 : (ax <= t * ay ? 0 : 7);
  return 0;
}

}  // namespace

TEST(SimSensor, SectorTableEqualsQuadrantBranches) {
  Rng rng(23);
  constexpr double t = 0.41421356237309504880;
  std::vector<Vec2> cases{{0, 0}, {-0.0, 0}, {0, -0.0}, {-0.0, -0.0}};
  for (double a : {0.0, -0.0, 1.0, -1.0, 0.5, -2.0})
    for (double b : {0.0, -0.0, 1.0, -1.0, 0.5, -2.0}) cases.push_back({a, b});
  for (int k = 0; k < 200000; ++k) {
    const double u = rng.uniform(-2, 2), w = rng.uniform(-2, 2);
    cases.push_back({u, w});
    // Exactly on the borders (as far as t * |y| rounds) and one ulp either side.
    for (double s : {1.0, -1.0})
      for (double x : {t * w, std::nextafter(t * w, 3.0), std::nextafter(t * w, -3.0)}) {
        cases.push_back({s * x, w});
        cases.push_back({w, s * x});
      }
  }
  for (auto v : cases) ASSERT_EQ(sector_of(v), sector_by_quadrants(v)) << v.x << "," << v.y;
}

// The sensor's reading (its neighbours binned as it finds them) equals finish_reading's
// binning of the same neighbours, on random scenes with ties.
TEST(SimSensor, FusedReadingEqualsFinishReading) {
  Rng rng(29);
  for (int scene = 0; scene < 300; ++scene) {
    std::vector<Vec2> points;
    const int n = 2 + static_cast<int>(rng.below(30));
    for (int k = 0; k < n; ++k) {
      // Half on a lattice (exact ties in distance), half anywhere.
      if (rng.below(2)) points.push_back({std::round(rng.uniform(-2, 2)), std::round(rng.uniform(-2, 2))});
      else points.push_back({rng.uniform(-2, 2), rng.uniform(-2, 2)});
    }
    World world(points, 15, 1, 1.6);
    for (std::size_t i = 0; i < points.size(); ++i) world.set_command(i, 0, {0, 0}, rng.below(3) == 0);
    const Sensor sensor(1.6);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const SensorReading r = sensor.read(world, i, 0);
      const SensorReading ref = make_reading(r.neighbours, r.time, r.odometry);
      ASSERT_EQ(r.nearest, ref.nearest);
      ASSERT_EQ(r.state, ref.state);
      ASSERT_EQ(r.any_acting, ref.any_acting);
      ASSERT_EQ(r.state_acting, ref.state_acting);
      ASSERT_EQ(r.nearest_distance, ref.nearest_distance);
    }
  }
}
