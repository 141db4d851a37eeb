// The continuous simulator's safeguards beyond the paper (docs/sim.md, "The default model") and the
// default profile: the range barrier, keep_links, and the robust profile's rules.
#include <cmath>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "sensed_neighbour.hpp"
#include "sim/continuous/alignment_law.hpp"
#include "sim/continuous/pattern_controller.hpp"
#include "sim/continuous/sensor.hpp"
#include "sim/continuous/sim_batch.hpp"
#include "sim/continuous/sim_config.hpp"
#include "support/input_error.hpp"
#include "support/json_file.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::sim::continuous;
using swarmform::testing::neighbour;
using swarmform::testing::run_cli;
using swarmform::testing::temp_dir;

namespace {

int action_of(const ActionSpace& actions, Offset move) {
  for (int a = 0; a < actions.size(); ++a)
    if (actions.move(a) == move) return a;
  return -1;
}

// A rule table whose only active state is `state`, with the single move East.
std::shared_ptr<const RuleSet> east_only(State state) {
  const ActionSpace actions = ActionSpace::moore();
  const int east = action_of(actions, {1, 0});
  return std::make_shared<const RuleSet>(
      RuleSet::from_table(Layout::moore(), actions, {}, {{state, ActionMask{1} << east}}));
}

// The events of a push East from the origin, with the robots `still` (offsets from the start)
// holding still, while the mover is at x = 0, 0.1, ... up to x_end.
std::vector<ControlEvent> push_east(const SimConfig& c, const std::vector<Vec2>& still, double x_end,
                                    const std::vector<bool>& visible_after = {}) {
  std::vector<SensedNeighbour> start;
  for (auto o : still) start.push_back(neighbour(o));
  const auto first = make_reading(start, 0);
  PatternController ctl(east_only(first.state), c);
  ctl.init(3, 0);
  ControlEvent e = ControlEvent::none;
  double t = 0;
  for (; e != ControlEvent::action_started && t < 10; t += 0.05) ctl.control_step(make_reading(start, t), &e);
  EXPECT_EQ(e, ControlEvent::action_started);
  std::vector<ControlEvent> events;
  for (double x = 0.1; x <= x_end + 1e-9; x += 0.1, t += 0.05) {
    std::vector<SensedNeighbour> seen;
    for (std::size_t k = 0; k < still.size(); ++k) {
      const Vec2 o = still[k] - Vec2{x, 0};
      const bool visible = visible_after.empty() || visible_after[k] || x < 0.45;
      if (visible && norm(o) < c.rho_sensor) seen.push_back(neighbour(o));
    }
    ctl.control_step(make_reading(seen, t, {x, 0}), &e);
    events.push_back(e);
    if (e != ControlEvent::none) break;
  }
  return events;
}

SimConfig pushing(double keep_links) {
  SimConfig c;
  c.action_kind = "push";
  c.push_duration = 100;  // only the safeguard can end it in these scenes
  c.keep_links = keep_links;
  return c;
}

}  // namespace

TEST(SimSafeguards, TheRangeBarrierAddsItsTermOnlyBeyondItsStart) {
  SimConfig off, on;
  on.range_barrier_gain = 0.5;
  on.range_barrier_start = 1.45;
  const AlignmentLaw a(off), b(on);
  for (double rho : {0.5, 1.0, 1.2, 1.449}) {
    const Vec2 o{0.3 * rho, std::sqrt(1 - 0.09) * rho};
    EXPECT_NEAR(norm(a.term(o) - b.term(o)), 0.0, 1e-12) << rho;
  }
  for (double rho : {1.46, 1.5, 1.55, 1.59}) {
    const Vec2 u{0.6, 0.8}, o = rho * u;
    const Vec2 extra = b.term(o) - a.term(o);
    const double expected = 0.5 * (rho - 1.45) / (1.6 - rho);
    EXPECT_NEAR(extra.x, expected * u.x, 1e-9) << rho;  // along the link, towards the neighbour
    EXPECT_NEAR(extra.y, expected * u.y, 1e-9) << rho;
  }
}

TEST(SimSafeguards, KeepLinksEndsAPushWhenAFutureNeighbourIsStretched) {
  // N at (0, 1) will be the NW neighbour of the target (1, 0): kept. Past x = 1.2 it is
  // sqrt(1.44 + 1) = 1.56 m away, beyond keep_links 1.55.
  const auto guarded = push_east(pushing(1.55), {{0, 1}}, 1.5);
  ASSERT_FALSE(guarded.empty());
  EXPECT_EQ(guarded.back(), ControlEvent::action_interrupted);
  EXPECT_EQ(guarded.size(), 12u);  // x = 0.1 .. 1.2: ended at the first tick beyond 1.55 m
  // Off, the same push goes on.
  const auto free = push_east(pushing(0), {{0, 1}}, 1.5);
  for (auto e : free) EXPECT_EQ(e, ControlEvent::none);
}

TEST(SimSafeguards, KeepLinksIgnoresRobotsThatWillNotNeighbourTheTarget) {
  // W at (-1, 0) is two cells from the target: stretching it is not this safeguard's business.
  const auto events = push_east(pushing(1.55), {{-1, 0}, {0, 1}}, 0.6);
  for (auto e : events) EXPECT_EQ(e, ControlEvent::none);
}

TEST(SimSafeguards, KeepLinksEndsAPushWhenAFutureNeighbourIsLost) {
  // N disappears from view at x = 0.5 (hidden or gone): the mover stops.
  const auto events = push_east(pushing(1.55), {{0, 1}}, 1.0, {false});
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back(), ControlEvent::action_interrupted);
  EXPECT_EQ(events.size(), 5u);
}

TEST(SimSafeguards, TheRobustProfileIsTheCommandsDefaultAndRecordsTheResolvedList) {
  const SimConfig r = sim_profile("robust");
  EXPECT_EQ(r.variant, "alt4c");
  EXPECT_EQ(r.exempt, "auto");
  EXPECT_GT(r.keep_links, 0);
  EXPECT_GT(r.range_barrier_gain, 0);
  EXPECT_EQ(r.action_kind, sim_profile("swarmulator-si").action_kind);
  const auto printed = run_cli("sim --print-config");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("\"profile\": \"robust\""), std::string::npos);
  const auto dir = temp_dir("sim-robust");
  // The printed default round-trips through --config.
  const auto file = swarmform::testing::write_file(dir, "robust.json", printed.out);
  const auto again = run_cli("sim --config " + file + " --print-config");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, printed.out);
  const auto run = run_cli("sim triangle9 --trials 1 --time-limit 5 --quiet --out " + (dir / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("--exempt auto: 162,"), std::string::npos) << run.err;
  const auto manifest = swarmform::support::read_json_file((dir / "run" / "manifest.json").string(), "manifest");
  const auto& c = manifest.at("configuration");
  EXPECT_EQ(c.at("sim").at("exempt"), "auto");
  const std::string ids = c.at("rules").at("exempt").get<std::string>();
  EXPECT_EQ(ids.rfind("162,", 0), 0u) << ids;
  // A configuration whose "auto" was never resolved is refused, not run with the default list.
  auto unresolved = c;
  unresolved["rules"]["exempt"] = "";
  EXPECT_THROW(sim_batch_rules(unresolved, Pattern({{0, 0}, {1, 0}}), sim_profile("robust")),
               swarmform::support::InputError);
  const auto bad = run_cli("sim triangle4 --config /dev/null --out " + (dir / "x").string());
  EXPECT_EQ(bad.exit_code, 2);
  std::filesystem::remove_all(dir);
}
