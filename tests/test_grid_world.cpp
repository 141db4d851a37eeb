// The grid world (docs/method.md §8): incremental states against from-scratch recomputation, the
// behaviour rules as the simulator applies them, random starts, and Monte Carlo means
// against the exact expected steps of the small Markov chain.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "rules/movers.hpp"
#include "sim/grid/grid_start.hpp"
#include "sim/grid/grid_trial.hpp"
#include "sim/grid/grid_world.hpp"
#include "sim/grid/local_check.hpp"
#include "support/input_error.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::sim::grid;

namespace {

Pattern bundled(const std::string& name, const Layout& layout) {
  return load_pattern_file(swarmform::testing::source_path("patterns/" + name + ".txt"), layout).pattern;
}

RuleSet rules_for(const Pattern& p, Behaviour b, const Layout& layout = Layout::moore()) {
  return RuleSet(layout, ActionSpace::for_layout(layout), p.desired_states(layout), std::move(b));
}

std::vector<Cell> start_for(const Layout& layout, const Pattern& p, std::uint64_t seed) {
  GridRng rng(seed);
  return random_connected_start(layout, p.size(), &p, rng);
}

// The prior neighbours of a robot: the robots in its layout.
std::vector<Cell> neighbours_in_layout(const Layout& layout, const std::set<Cell>& cells, Cell at) {
  std::vector<Cell> out;
  for (auto o : layout.offsets())
    if (cells.count(at + o)) out.push_back(at + o);
  return out;
}

}  // namespace

TEST(GridMovers, ViewMatchesEligibleMovers) {
  std::mt19937 gen(5);
  for (int round = 0; round < 2000; ++round) {
    std::vector<int> active;
    for (int r = 0; r < 8; ++r)
      if (gen() % 2) active.push_back(r);
    std::shuffle(active.begin(), active.end(), gen);
    const int last = static_cast<int>(gen() % 9) - 1;
    Behaviour b;
    b.no_repeat = gen() % 2;
    const auto it = std::find(active.begin(), active.end(), last);
    const int slot = it == active.end() ? -1 : static_cast<int>(it - active.begin());
    const auto expected = eligible_movers(active, last, b);
    std::vector<int> got;
    for (std::size_t k = 0; k < eligible_mover_count(active.size(), slot, b); ++k)
      got.push_back(eligible_mover_at(active, slot, b, k));
    EXPECT_EQ(got, expected);
  }
}

TEST(GridRng, DeterministicAndBounded) {
  GridRng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.below(10);
    EXPECT_EQ(x, b.below(10));
    EXPECT_LT(x, 10u);
    differs |= x != c.below(10);
  }
  EXPECT_TRUE(differs);
  // Rough uniformity over 6 values.
  std::vector<int> counts(6);
  GridRng r(1);
  for (int i = 0; i < 60000; ++i) ++counts[r.below(6)];
  for (int c6 : counts) EXPECT_NEAR(c6, 10000, 500);
}

TEST(GridStart, TwoRobotShapesAreEquallyLikely) {
  // Growing from one robot under moore: the second robot is at one of 8 cells, which give
  // 4 shapes up to translation, 1/4 each; avoiding the horizontal pair leaves 1/3 each.
  const Layout layout = Layout::moore();
  const Pattern horizontal({{0, 0}, {1, 0}});
  std::map<std::string, int> counts;
  GridRng rng(3);
  for (int i = 0; i < 30000; ++i) ++counts[Pattern(random_connected_start(layout, 2, &horizontal, rng)).ascii()];
  ASSERT_EQ(counts.size(), 3u);
  EXPECT_EQ(counts.count(horizontal.ascii()), 0u);
  for (auto& [shape, n] : counts) EXPECT_NEAR(n, 10000, 400) << shape;
}

TEST(GridStart, ConnectedRightSizeNotThePatternAndReproducible) {
  const Layout layout = Layout::moore();
  const Pattern t4 = bundled("triangle4", layout);
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const auto cells = start_for(layout, t4, seed);
    ASSERT_EQ(cells.size(), 4u);
    const Pattern p(cells);
    EXPECT_TRUE(p.is_connected(layout));
    EXPECT_FALSE(p == t4);
    EXPECT_EQ(cells, start_for(layout, t4, seed));
  }
}

// After every step: every kept state equals the state recomputed from the positions, the
// active list holds exactly the robots with an allowed action, and the swarm is connected.
void check_incremental(const std::string& pattern, const std::string& variant, const Layout& layout, int steps,
                       std::uint64_t seed, std::uint64_t* recentres = nullptr, int* separations = nullptr) {
  const Pattern p = bundled(pattern, layout);
  const RuleSet rules = rules_for(p, Behaviour::from_preset(variant), layout);
  GridRng rng(seed);
  int done = 0, worlds = 0;
  while (done < steps) {
    ASSERT_LT(++worlds, 10000) << "random starts hardly move: pick another case";
    GridWorld world(rules, random_connected_start(layout, p.size(), &p, rng));
    while (done < steps && world.step(rng)) {
      ++done;
      const std::set<Cell> cells(world.positions().begin(), world.positions().end());
      ASSERT_EQ(cells.size(), world.size());
      std::set<int> active;
      for (std::size_t r = 0; r < world.size(); ++r) {
        const State fresh = state_at(layout, cells, world.position(static_cast<int>(r)));
        ASSERT_EQ(world.state(static_cast<int>(r)), fresh) << "robot " << r << " after step " << world.steps();
        if (rules.actions_of(fresh)) active.insert(static_cast<int>(r));
      }
      ASSERT_EQ(std::set<int>(world.active().begin(), world.active().end()), active);
      ASSERT_EQ(world.active().size(), active.size());
      // A separation is possible only under a layout that is not symmetric; the world then stops.
      if (world.separated()) {
        ASSERT_FALSE(layout.symmetric());
        ASSERT_FALSE(Pattern(world.positions()).is_connected(layout));
        ASSERT_FALSE(world.step(rng));
        ASSERT_NO_THROW(world.verify());
        ASSERT_NE(separations, nullptr) << "unexpected separation after step " << world.steps();
        ++*separations;
        break;
      }
      ASSERT_TRUE(Pattern(world.positions()).is_connected(layout));
      // The kept per-cell words (which robots see each cell) against the grid.
      if (done % 10 == 0) {
        ASSERT_NO_THROW(world.verify());
      }
    }
    if (recentres) *recentres += world.recentres();
  }
}

TEST(GridWorld, IncrementalStatesEqualScratchTriangle9) {
  check_incremental("triangle9", "baseline", Layout::moore(), 20000, 1);
  check_incremental("triangle9", "alt3", Layout::moore(), 20000, 2);
}

TEST(GridWorld, IncrementalStatesEqualScratchHexagonAcrossRecentres) {
  std::uint64_t recentres = 0;
  check_incremental("hexagon", "alt4", Layout::moore(), 150000, 3, &recentres);
  EXPECT_GT(recentres, 0u) << "the run never recentred its window, so recentring went untested";
}

TEST(GridWorld, IncrementalStatesEqualScratchReach2Layout) {
  // Moore plus the four cells two away in N/E/S/W: 12 links, reach 2.
  const Layout wide = Layout::parse("offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1;-1,0;-1,1;0,2;2,0;0,-2;-2,0");
  check_incremental("triangle9", "baseline", wide, 20000, 4);
  check_incremental("t12", "alt2", wide, 20000, 5);
}

TEST(GridWorld, IncrementalStatesEqualScratchOtherSymmetricLayouts) {
  // The robots that see a cell are read off the state of the robot there: by a table up to
  // 12 links (above), by the state's bits for moore:2's 24 links, and on the 8-link path
  // that is not the moore block (reach 2).
  check_incremental("triangle4", "baseline", Layout::parse("moore:2"), 20000, 7);
  const Layout eight = Layout::parse("offsets:1,0;-1,0;0,1;0,-1;1,1;-1,-1;2,0;-2,0");
  ASSERT_TRUE(eight.symmetric());
  ASSERT_EQ(eight.size(), 8);
  check_incremental("square4", "baseline", eight, 20000, 8);
  check_incremental("triangle9", "alt1", eight, 20000, 9);
}

// run() makes the steps, and takes the draws, of calling step() that often: on each path
// (the default one, another symmetric layout, one that is not symmetric and may separate),
// stopped by the step budget mid-trial and by the world being done.
TEST(GridWorld, RunEqualsStepByStep) {
  struct Case {
    const char* pattern;
    const char* variant;
    const char* layout;
  };
  int budget_stops = 0, done_stops = 0;
  for (const Case& c : {Case{"triangle9", "baseline", "moore"}, Case{"triangle9", "alt4", "moore"},
                        Case{"triangle4", "baseline", "moore:2"},
                        Case{"triangle9", "baseline", "offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1;-1,1"}}) {
    const Layout layout = Layout::parse(c.layout);
    const Pattern p = bundled(c.pattern, layout);
    const RuleSet rules = rules_for(p, Behaviour::from_preset(c.variant), layout);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      GridRng start_rng(seed);
      const auto start = random_connected_start(layout, p.size(), &p, start_rng);
      GridWorld by_step(rules, start), by_run(rules, start);
      GridRng rng_step(seed + 100), rng_run(seed + 100);
      for (std::uint64_t budget : {37u, 500u, 20000u}) {
        std::uint64_t made = 0;
        while (by_step.steps() < budget && by_step.step(rng_step)) ++made;
        ASSERT_EQ(by_run.run(rng_run, budget), made) << c.layout << " seed " << seed;
        ASSERT_EQ(by_run.positions(), by_step.positions());
        ASSERT_EQ(by_run.steps(), by_step.steps());
        ASSERT_EQ(by_run.separated(), by_step.separated());
        ASSERT_EQ(rng_run.next(), rng_step.next());  // the same draws so far (one more each)
        (by_step.steps() == budget ? budget_stops : done_stops) += 1;
      }
    }
  }
  EXPECT_GT(budget_stops, 0);
  EXPECT_GT(done_stops, 0);
}

TEST(GridWorld, IncrementalStatesEqualScratchAsymmetricLayout) {
  // Moore without West: not closed under negation, so a mover's new state is scanned, not
  // read off the robots that see its cell.
  // Such a robot cannot see a robot that sees it from the West, so the rules may split the
  // swarm (docs/method.md §3.2): the world must report it and stop, not fail or run on.
  const Layout no_west = Layout::parse("offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1;-1,1");
  ASSERT_FALSE(no_west.symmetric());
  int separations = 0;
  check_incremental("triangle9", "baseline", no_west, 20000, 6, nullptr, &separations);
  EXPECT_GT(separations, 0);
}

TEST(GridTrial, AsymmetricLayoutEndsAsSeparatedNotAsABug) {
  const Layout no_west = Layout::parse("offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1;-1,1");
  const Pattern p = bundled("triangle9", no_west);
  const RuleSet rules = rules_for(p, Behaviour::from_preset("baseline"), no_west);
  int separated = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    GridRng start_rng(seed);
    const auto start = random_connected_start(no_west, p.size(), &p, start_rng);
    GridTrialOptions options;
    options.max_steps = 100000;
    const GridTrialResult r = run_grid_trial(rules, p, start, seed, options);
    const bool connected = Pattern(r.final_cells).is_connected(no_west);
    EXPECT_EQ(r.outcome == GridOutcome::separated, !connected) << "seed " << seed;
    separated += r.outcome == GridOutcome::separated;
  }
  EXPECT_GT(separated, 0);
}

TEST(GridWorld, FullChecksPassOnRandomRuns) {
  const Layout layout = Layout::moore();
  const Pattern p = bundled("t12", layout);
  const RuleSet rules = rules_for(p, Behaviour::from_preset("alt2"));
  GridRng rng(9);
  GridWorld world(rules, random_connected_start(layout, p.size(), &p, rng), true);
  for (int i = 0; i < 5000 && world.step(rng); ++i) {
  }
  EXPECT_NO_THROW(world.verify());
}

TEST(GridWorld, DisallowedMoveIsReportedAsBug) {
  const Layout layout = Layout::moore();
  const Pattern t4 = bundled("triangle4", layout);
  const RuleSet rules = rules_for(t4, Behaviour{});
  // A line of 4: the end robot (0,0) may not move East onto (1,0).
  GridWorld world(rules, {{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  try {
    world.apply(0, 2);
    FAIL() << "no bug reported";
  } catch (const SimulationBug& e) {
    EXPECT_NE(std::string(e.what()).find("arrangement"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("####"), std::string::npos);
  }
}

TEST(GridWorld, RejectsBadStarts) {
  const Layout layout = Layout::moore();
  const RuleSet rules = rules_for(bundled("triangle4", layout), Behaviour{});
  EXPECT_THROW(GridWorld(rules, {{0, 0}, {2, 0}}), InputError);
  EXPECT_THROW(GridWorld(rules, {{0, 0}, {0, 0}}), InputError);
}

// No-repeat (alt1): whenever another robot is active, the last mover does not move again.
// Baseline repeats: the same check counts repeats there, so the test can see the rule.
int repeats_when_others_active(const std::string& variant, int steps) {
  const Layout layout = Layout::moore();
  const Pattern p = bundled("triangle9", layout);
  const RuleSet rules = rules_for(p, Behaviour::from_preset(variant));
  GridRng rng(11);
  int repeats = 0, done = 0, chances = 0;
  while (done < steps) {
    GridWorld world(rules, random_connected_start(layout, p.size(), &p, rng));
    int last = -1;
    while (done < steps) {
      const bool others = world.active().size() > 1 && last >= 0 && world.is_active(last);
      GridMove m;
      if (!world.step(rng, &m)) break;
      ++done;
      chances += others;
      if (others && m.robot == last) ++repeats;
      last = m.robot;
    }
  }
  EXPECT_GT(chances, steps / 4);
  return repeats;
}

TEST(GridRules, NoRepeatTakesEffect) {
  EXPECT_EQ(repeats_when_others_active("alt1", 30000), 0);
  EXPECT_GT(repeats_when_others_active("baseline", 30000), 100);
}

TEST(GridRules, NoRepeatAllowsTheOnlyActiveRobotToMoveAgain) {
  // Under alt1 a robot moves twice in a row only when it is the only active robot, and every
  // trial still forms (a lone last mover is not left stuck).
  const Layout layout = Layout::moore();
  const Pattern t9 = bundled("triangle9", layout);
  const RuleSet rules = rules_for(t9, Behaviour::from_preset("alt1"));
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    GridWorld world(rules, start_for(layout, t9, seed));
    GridRng rng(seed);
    int last = -1;
    GridMove m;
    while (true) {
      const std::size_t active_before = world.active().size();
      if (!world.step(rng, &m)) break;
      if (last >= 0 && m.robot == last) {
        EXPECT_EQ(active_before, 1u);
      }
      last = m.robot;
    }
    EXPECT_TRUE(world.is_formed(t9));
  }
}

// Largest neighbour count of any robot at the moment it moves.
int most_neighbours_of_a_mover(const Behaviour& b, int steps) {
  const Layout layout = Layout::moore();
  const Pattern p = bundled("triangle9", layout);
  const RuleSet rules = rules_for(p, b);
  GridRng rng(13);
  int most = 0, done = 0;
  while (done < steps) {
    GridWorld world(rules, random_connected_start(layout, p.size(), &p, rng));
    while (done < steps) {
      std::vector<State> before = world.states();
      GridMove m;
      if (!world.step(rng, &m)) break;
      ++done;
      most = std::max(most, neighbour_count(before[m.robot]));
    }
  }
  return most;
}

TEST(GridRules, MaxNeighboursTakesEffect) {
  Behaviour limited;
  limited.max_neighbours = 3;
  EXPECT_LE(most_neighbours_of_a_mover(limited, 30000), 3);
  EXPECT_LE(most_neighbours_of_a_mover(Behaviour::from_preset("alt2"), 30000), 5);
  EXPECT_LE(most_neighbours_of_a_mover(Behaviour::from_preset("alt4"), 30000), 4);
  EXPECT_GT(most_neighbours_of_a_mover(Behaviour{}, 30000), 5);
}

// Moves after which some robot of the local group (prior neighbours + the mover at its new
// cell) has no N/E/S/W neighbour in the group, made by a robot in a non-exempt state.
int cardinal_violations(const std::string& variant, int steps) {
  const Layout layout = Layout::moore();
  const Pattern p = bundled("triangle9", layout);
  const RuleSet rules = rules_for(p, Behaviour::from_preset(variant));
  const auto exempt = rules.exempt();
  GridRng rng(17);
  int violations = 0, done = 0;
  while (done < steps) {
    GridWorld world(rules, random_connected_start(layout, p.size(), &p, rng));
    while (done < steps) {
      const std::set<Cell> before(world.positions().begin(), world.positions().end());
      const std::vector<State> states = world.states();
      GridMove m;
      if (!world.step(rng, &m)) break;
      ++done;
      if (std::binary_search(exempt.begin(), exempt.end(), states[m.robot])) continue;
      std::vector<Cell> group = neighbours_in_layout(layout, before, m.from);
      group.push_back(m.to);
      const std::set<Cell> g(group.begin(), group.end());
      for (Cell c : group) {
        bool has = false;
        for (Offset o : {Offset{0, 1}, Offset{1, 0}, Offset{0, -1}, Offset{-1, 0}}) has |= g.count(c + o) > 0;
        if (!has) {
          ++violations;
          break;
        }
      }
    }
  }
  return violations;
}

TEST(GridRules, RequireCardinalTakesEffect) {
  EXPECT_EQ(cardinal_violations("alt3", 30000), 0);
  EXPECT_GT(cardinal_violations("alt2", 30000), 100);
}

TEST(GridTrial, OutcomesFormedStuckCapped) {
  const Layout layout = Layout::moore();
  const Pattern t4 = bundled("triangle4", layout);
  // Already the pattern (translated): formed after 0 steps.
  std::vector<Cell> shifted;
  for (auto c : t4.cells()) shifted.push_back(c + Cell{5, -3});
  auto r = run_grid_trial(rules_for(t4, Behaviour{}), t4, shifted, 1);
  EXPECT_EQ(r.outcome, GridOutcome::formed);
  EXPECT_EQ(r.steps, 0u);
  // Every state blocked (max-neighbours 0): stuck at once.
  Behaviour blocked;
  blocked.max_neighbours = 0;
  r = run_grid_trial(rules_for(t4, blocked), t4, {{0, 0}, {1, 0}, {2, 0}, {3, 0}}, 1);
  EXPECT_EQ(r.outcome, GridOutcome::stuck);
  EXPECT_EQ(r.steps, 0u);
  // Hexagon under alt3 never forms: capped at the cap.
  const Pattern hex = bundled("hexagon", layout);
  GridTrialOptions o;
  o.max_steps = 5000;
  r = run_grid_trial(rules_for(hex, Behaviour::from_preset("alt3")), hex, start_for(layout, hex, 1), 1, o);
  EXPECT_EQ(r.outcome, GridOutcome::capped);
  EXPECT_EQ(r.steps, 5000u);
}

TEST(GridTrial, TraceReplaysToTheFinalArrangement) {
  const Layout layout = Layout::moore();
  const Pattern t9 = bundled("triangle9", layout);
  const RuleSet rules = rules_for(t9, Behaviour::from_preset("alt1"));
  const auto start = start_for(layout, t9, 21);
  const auto dir = swarmform::testing::temp_dir("gridtrace");
  const auto path = (dir / "t.jsonl").string();
  GridTrialResult r;
  {
    GridTraceWriter writer(path, 4, 21, rules, t9, start);
    GridTrialOptions o;
    o.trace = &writer;
    r = run_grid_trial(rules, t9, start, 21, o);
  }
  ASSERT_EQ(r.outcome, GridOutcome::formed);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const auto header = nlohmann::json::parse(line);
  EXPECT_EQ(header["kind"], "grid");
  EXPECT_EQ(header["trial"], 4);
  EXPECT_EQ(header["layout"], "moore");
  ASSERT_EQ(header["start"].size(), start.size());
  std::vector<Cell> cells;
  for (auto& c : header["start"]) cells.push_back({c[0].get<int>(), c[1].get<int>()});
  std::uint64_t steps = 0;
  nlohmann::json end;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    if (j.contains("end")) {
      end = j;
      break;
    }
    ASSERT_EQ(j["step"].get<std::uint64_t>(), ++steps);
    const int robot = j["robot"];
    ASSERT_EQ(cells[robot], (Cell{j["from"][0].get<int>(), j["from"][1].get<int>()}));
    const Cell to{j["to"][0].get<int>(), j["to"][1].get<int>()};
    ASSERT_EQ(to - cells[robot], ActionSpace::moore().move(j["action"]));
    cells[robot] = to;
  }
  EXPECT_EQ(end["end"], "formed");
  EXPECT_EQ(end["steps"].get<std::uint64_t>(), r.steps);
  EXPECT_EQ(steps, r.steps);
  EXPECT_EQ(cells, r.final_cells);
  EXPECT_TRUE(Pattern(cells) == t9);
}

TEST(GridTrial, SameSeedSameTrial) {
  const Layout layout = Layout::moore();
  const Pattern t9 = bundled("triangle9", layout);
  const RuleSet rules = rules_for(t9, Behaviour{});
  const auto start = start_for(layout, t9, 2);
  const auto a = run_grid_trial(rules, t9, start, 99), b = run_grid_trial(rules, t9, start, 99),
             c = run_grid_trial(rules, t9, start, 100);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.final_cells, b.final_cells);
  EXPECT_NE(a.steps, c.steps);
}

// ---- Exact expected steps by solving the Markov chain, against the Monte Carlo mean ----

namespace {

// A chain state: the normalised arrangement and the last mover's index in it (-1: none).
using ChainState = std::pair<std::vector<Cell>, int>;

ChainState normalised(std::vector<Cell> cells, Cell last) {
  int min_x = cells[0].x, min_y = cells[0].y;
  for (auto c : cells) min_x = std::min(min_x, c.x), min_y = std::min(min_y, c.y);
  for (auto& c : cells) c = c - Cell{min_x, min_y};
  last = last - Cell{min_x, min_y};
  std::sort(cells.begin(), cells.end());
  return {cells, static_cast<int>(std::find(cells.begin(), cells.end(), last) - cells.begin())};
}

// E[steps to formed] from `start` (every reachable end must be the pattern), by Gaussian
// elimination on (I - Q) t = 1 over every state reachable from the start.
double exact_expected_steps(const RuleSet& rules, const Pattern& desired, const std::vector<Cell>& start) {
  const Layout& layout = rules.layout();
  std::map<ChainState, int> index;
  std::vector<ChainState> states;
  std::vector<std::vector<std::pair<int, double>>> moves;  // transitions of transient states
  std::vector<bool> absorbing;
  auto id_of = [&](const ChainState& s) {
    auto [it, fresh] = index.emplace(s, static_cast<int>(states.size()));
    if (fresh) states.push_back(s);
    return it->second;
  };
  auto start_state = normalised(start, start[0]);
  start_state.second = -1;
  id_of(start_state);
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto [cells, last] = states[i];
    const std::set<Cell> occupied(cells.begin(), cells.end());
    std::vector<int> active;
    for (int r = 0; r < static_cast<int>(cells.size()); ++r)
      if (rules.actions_of(state_at(layout, occupied, cells[r]))) active.push_back(r);
    moves.emplace_back();
    absorbing.push_back(active.empty());
    if (active.empty()) {
      EXPECT_TRUE(Pattern(cells) == desired) << "a reachable stuck arrangement:\n" << Pattern(cells).ascii();
      continue;
    }
    const auto movers = eligible_movers(active, last, rules.behaviour());
    for (int r : movers) {
      const ActionMask mask = rules.actions_of(state_at(layout, occupied, cells[r]));
      const double p = 1.0 / static_cast<double>(movers.size()) / std::popcount(mask);
      for (int a = 0; a < rules.actions().size(); ++a) {
        if (!(mask >> a & 1)) continue;
        auto next = cells;
        next[r] = cells[r] + rules.actions().move(a);
        const int j = id_of(normalised(next, next[r]));
        moves[i].push_back({j, p});
      }
    }
  }
  const std::size_t n = states.size();
  std::vector<std::vector<double>> m(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    m[i][i] = 1;
    if (absorbing[i]) continue;
    m[i][n] = 1;
    for (auto [j, p] : moves[i]) m[i][j] -= p;
  }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(m[r][c]) > std::fabs(m[pivot][c])) pivot = r;
    std::swap(m[c], m[pivot]);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c || m[r][c] == 0) continue;
      const double f = m[r][c] / m[c][c];
      for (std::size_t k = c; k <= n; ++k) m[r][k] -= f * m[c][k];
    }
  }
  return m[0][n] / m[0][0];
}

void expect_monte_carlo_matches_chain(const std::string& variant, const std::vector<Cell>& start, int trials) {
  const Layout layout = Layout::moore();
  const Pattern t4 = bundled("triangle4", layout);
  const RuleSet rules = rules_for(t4, Behaviour::from_preset(variant));
  const double exact = exact_expected_steps(rules, t4, start);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < trials; ++i) {
    const auto r = run_grid_trial(rules, t4, start, trial_seed(77, i));
    ASSERT_EQ(r.outcome, GridOutcome::formed);
    sum += static_cast<double>(r.steps);
    sum2 += static_cast<double>(r.steps) * static_cast<double>(r.steps);
  }
  const double mean = sum / trials;
  const double se = std::sqrt((sum2 / trials - mean * mean) / (trials - 1));
  std::printf("%s: exact %.3f, Monte Carlo %.3f +- %.3f\n", variant.c_str(), exact, mean, se);
  EXPECT_LT(std::fabs(mean - exact), 3 * se) << variant << ": exact " << exact << ", Monte Carlo " << mean << " +- " << se;
  EXPECT_GT(exact, 1.0);
}

}  // namespace

TEST(GridMarkovChain, TinyChainByHand) {
  // Two robots (moore, baseline) must form the vertical pair. From the horizontal pair
  // {(0,0),(1,0)} the robot at (0,0) has 4 safe moves (those that stay linked to (1,0)):
  // N and S give a diagonal pair, NE and SE the vertical pair; the other robot likewise.
  // From a diagonal pair {(0,0),(1,1)} the robot at (0,0) has 2 safe moves: N gives the
  // horizontal pair, E the vertical one; the other robot likewise. With h, d the expected
  // steps from horizontal and diagonal: h = 1 + d/2, d = 1 + h/2, so h = d = 2, and the
  // steps are geometric with p = 1/2.
  const Layout layout = Layout::moore();
  const Pattern vertical({{0, 0}, {0, 1}});
  const RuleSet rules = rules_for(vertical, Behaviour{});
  const double exact = exact_expected_steps(rules, vertical, {{0, 0}, {1, 0}});
  EXPECT_NEAR(exact, 2.0, 1e-9);
  double sum = 0;
  const int trials = 4000;
  for (int i = 0; i < trials; ++i) sum += static_cast<double>(run_grid_trial(rules, vertical, {{0, 0}, {1, 0}}, i).steps);
  // Steps are geometric with p = 1/2 (mean 2, s.d. sqrt(2)): 3 standard errors = 0.067.
  EXPECT_NEAR(sum / trials, 2.0, 3 * std::sqrt(2.0 / trials));
}

TEST(GridMarkovChain, Triangle4BaselineMeanMatchesExact) {
  expect_monte_carlo_matches_chain("baseline", {{0, 0}, {1, 0}, {2, 0}, {3, 0}}, 3000);
}

TEST(GridMarkovChain, Triangle4Alt1MeanMatchesExact) {
  expect_monte_carlo_matches_chain("alt1", {{0, 0}, {1, 0}, {2, 0}, {3, 0}}, 3000);
}

TEST(GridMarkovChain, Triangle4Alt4MeanMatchesExact) {
  expect_monte_carlo_matches_chain("alt4", {{0, 0}, {1, 1}, {2, 2}, {3, 3}}, 3000);
}

// The bit-parallel local separation check against the search over cells, on every state of
// moore and von Neumann and on random states of moore:2 and a reach-2 layout, for every
// action whose target is not an occupied link.
TEST(GridLocalCheck, FloodFillEqualsSearch) {
  std::mt19937_64 gen(11);
  std::uint64_t connected_anywhere = 0;
  for (const char* spec : {"moore", "vonneumann", "moore:2", "offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1;-1,0;-1,1;0,2;2,0;0,-2;-2,0"}) {
    const Layout layout = Layout::parse(spec);
    const ActionSpace actions = ActionSpace::for_layout(layout);
    const LocalSeparationCheck check(layout, actions);
    const bool all = layout.size() <= 12;
    const std::uint64_t count = all ? layout.full_mask() : 200000;
    std::uint64_t agreed = 0, connected = 0;
    for (std::uint64_t i = 1; i <= count; ++i) {
      const State s = all ? i : (gen() & layout.full_mask());
      for (int a = 0; a < actions.size(); ++a) {
        const int target = layout.link_of(actions.move(a));
        if (target >= 0 && (s & layout.bit(target))) continue;
        const bool expected = local_check_by_search(layout, actions, s, a);
        ASSERT_EQ(check.connected(s, a), expected) << spec << " state " << s << " action " << a;
        ++agreed;
        connected += expected;
      }
    }
    EXPECT_GT(agreed, 0u) << spec;
    EXPECT_LT(connected, agreed) << spec;  // von Neumann moves with a neighbour always disconnect
    connected_anywhere += connected;
  }
  EXPECT_GT(connected_anywhere, 0u);
}
