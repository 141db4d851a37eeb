// swarmform global: G_P against slower, obviously correct constructions.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "core/pattern.hpp"
#include "global/arrangement_space.hpp"
#include "global/expected_steps.hpp"
#include "global/global_analysis.hpp"
#include "global/pattern_graph.hpp"
#include "global/reachability.hpp"
#include "pattern_rows.hpp"
#include "rules/movers.hpp"
#include "rules/rule_set.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::global;

namespace {

Pattern parse_rows(const std::vector<std::string>& rows) { return swarmform::testing::pattern_rows(rows); }

const Pattern& triangle4() {
  static const Pattern p = parse_rows({".#.", "###"});
  return p;
}

RuleSet rules_for(const Pattern& p, const std::string& preset, const Layout& layout = Layout::moore()) {
  return RuleSet(layout, ActionSpace::for_layout(layout), p.desired_states(layout), Behaviour::from_preset(preset));
}

// The 5-robot alt1 chain of the solver tests: its arrangements, G_P and reachability (the
// graph refers to the space: construct in place, never copy).
struct SolverCase {
  Pattern pattern = parse_rows({".#.", "###", "..#"});
  RuleSet rules = rules_for(pattern, "alt1");
  ArrangementSpace space = ArrangementSpace::enumerate(rules.layout(), 5);
  PatternGraph g{space, rules, 1};
  Reachability reach = analyse_reachability(g, *space.find(*space.encode(pattern.cells())));
};

// Brute force: grow every arrangement of n-1 robots by every free linked cell, normalise
// with Pattern, deduplicate with a std::set.
std::set<std::vector<Cell>> brute_force_arrangements(const Layout& layout, int n) {
  std::set<std::vector<Cell>> level{{Cell{0, 0}}};
  for (int size = 1; size < n; ++size) {
    std::set<std::vector<Cell>> next;
    for (const auto& cells : level)
      for (auto c : cells)
        for (auto o : layout.offsets())
          for (auto d : {c + o, c - o}) {
            if (std::find(cells.begin(), cells.end(), d) != cells.end()) continue;
            auto grown = cells;
            grown.push_back(d);
            next.insert(Pattern(grown).cells());
          }
    level = std::move(next);
  }
  return level;
}

std::set<std::vector<Cell>> space_arrangements(const ArrangementSpace& space) {
  std::set<std::vector<Cell>> out;
  for (std::size_t x = 0; x < space.size(); ++x) out.insert(Pattern(space.cells(x)).cells());
  return out;
}

struct Move {
  std::vector<Cell> from;
  Cell mover;
  int action;
  std::vector<Cell> to;
  Cell arrived;  // the mover's cell in `to`
  auto operator<=>(const Move&) const = default;
};

// Brute-force edges of G_P: every robot's state from the cell list, every action of
// actions_of, the result normalised; also checks safety independently.
std::multiset<Move> brute_force_moves(const RuleSet& rules, int n, int& unsafe, int* collisions = nullptr) {
  std::multiset<Move> moves;
  unsafe = 0;
  if (collisions) *collisions = 0;
  for (const auto& cells : brute_force_arrangements(rules.layout(), n)) {
    const Pattern p(cells);
    const auto states = p.states(rules.layout());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const ActionMask mask = rules.actions_of(states[i]);
      for (int a = 0; a < rules.actions().size(); ++a) {
        if (!(mask >> a & 1)) continue;
        auto moved = cells;
        moved[i] = cells[i] + rules.actions().move(a);
        if (std::find(cells.begin(), cells.end(), moved[i]) != cells.end()) {
          ++unsafe;
          if (collisions) ++*collisions;
          continue;
        }
        const Pattern q(moved);
        if (!q.is_connected(rules.layout())) {
          ++unsafe;
          continue;
        }
        int min_x = moved[0].x, min_y = moved[0].y;
        for (auto c : moved) {
          min_x = std::min(min_x, c.x);
          min_y = std::min(min_y, c.y);
        }
        moves.insert({cells, cells[i], a, q.cells(), Cell{moved[i].x - min_x, moved[i].y - min_y}});
      }
    }
  }
  return moves;
}

std::multiset<Move> graph_moves(const PatternGraph& g) {
  std::multiset<Move> moves;
  for (std::size_t x = 0; x < g.node_count(); ++x) {
    const auto from = g.space().cells(x);
    for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e) {
      const auto& edge = g.edge(e);
      const auto to = g.space().cells(edge.target);
      moves.insert({Pattern(from).cells(), from[edge.mover], edge.action, Pattern(to).cells(), to[edge.moved_to]});
    }
  }
  return moves;
}

// Dense chain built from cell lists (no G_P): states (arrangement, last mover's cell or none),
// solved by Gaussian elimination with partial pivoting. Returns h per start arrangement
// (no last mover), keyed by the normalised cells. Assumes every state forms the pattern
// with probability 1 (the cases below).
std::map<std::vector<Cell>, double> dense_expected_steps(const RuleSet& rules, const Pattern& pattern) {
  const int n = static_cast<int>(pattern.size());
  const auto all = brute_force_arrangements(rules.layout(), n);
  const bool no_repeat = rules.behaviour().no_repeat;
  // State: (arrangement, last mover index in Pattern order, -1 = none).
  std::map<std::pair<std::vector<Cell>, int>, int> index;
  std::vector<std::pair<std::vector<Cell>, int>> states;
  for (const auto& cells : all)
    for (int m = -1; m < (no_repeat ? n : 0); ++m) {
      index[{cells, m}] = static_cast<int>(states.size());
      states.push_back({cells, m});
    }
  const int size = static_cast<int>(states.size());
  std::vector<std::vector<double>> a(size, std::vector<double>(size + 1, 0.0));
  for (int s = 0; s < size; ++s) {
    a[s][s] = 1;
    const auto& [cells, last] = states[s];
    if (cells == pattern.cells()) continue;  // h = 0
    a[s][size] = 1;
    const auto st = Pattern(cells).states(rules.layout());
    std::vector<int> active;
    for (int i = 0; i < n; ++i)
      if (rules.is_active(st[i])) active.push_back(i);
    const auto movers = eligible_movers(active, last, rules.behaviour());
    for (int r : movers) {
      const ActionMask mask = rules.actions_of(st[r]);
      const int count = std::popcount(mask);
      for (int act = 0; act < rules.actions().size(); ++act) {
        if (!(mask >> act & 1)) continue;
        auto moved = cells;
        moved[r] = cells[r] + rules.actions().move(act);
        const Pattern q(moved);
        int arrived = -1;
        if (no_repeat) {
          int min_x = moved[0].x, min_y = moved[0].y;
          for (auto c : moved) {
            min_x = std::min(min_x, c.x);
            min_y = std::min(min_y, c.y);
          }
          const Cell at{moved[r].x - min_x, moved[r].y - min_y};
          arrived = static_cast<int>(std::find(q.cells().begin(), q.cells().end(), at) - q.cells().begin());
        }
        a[s][index.at({q.cells(), arrived})] -= 1.0 / static_cast<double>(movers.size()) / count;
      }
    }
  }
  for (int col = 0; col < size; ++col) {
    int pivot = col;
    for (int r = col + 1; r < size; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    std::swap(a[col], a[pivot]);
    for (int r = 0; r < size; ++r) {
      if (r == col || a[r][col] == 0) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c <= size; ++c) a[r][c] -= f * a[col][c];
    }
  }
  std::map<std::vector<Cell>, double> h;
  for (int s = 0; s < size; ++s)
    if (states[s].second == -1) h[states[s].first] = a[s][size] / a[s][s];
  return h;
}

}  // namespace

TEST(GlobalEnumeration, FixedPolypletCountsMoore) {
  const std::vector<std::size_t> expected{4, 20, 110, 638, 3832, 23592, 147941};
  for (int n = 2; n <= 8; ++n)
    EXPECT_EQ(ArrangementSpace::enumerate(Layout::moore(), n).size(), expected[n - 2]) << n << " robots";
}

TEST(GlobalEnumeration, FixedPolyominoCountsVonNeumann) {
  const std::vector<std::size_t> expected{2, 6, 19, 63, 216, 760, 2725};
  for (int n = 2; n <= 8; ++n)
    EXPECT_EQ(ArrangementSpace::enumerate(Layout::von_neumann(), n).size(), expected[n - 2]) << n << " robots";
}

TEST(GlobalEnumeration, SameArrangementsAsBruteForce) {
  for (const auto& layout : {Layout::moore(), Layout::von_neumann(), Layout::parse("offsets:0,1;1,0;1,1")})
    for (int n = 2; n <= 5; ++n) {
      const auto space = ArrangementSpace::enumerate(layout, n);
      const auto brute = brute_force_arrangements(layout, n);
      EXPECT_EQ(space.size(), brute.size()) << layout.name() << " " << n;
      EXPECT_EQ(space_arrangements(space), brute) << layout.name() << " " << n;
    }
}

TEST(GlobalEnumeration, IndexFindsEveryKeyAndRejectsOthers) {
  const auto space = ArrangementSpace::enumerate(Layout::moore(), 6);
  for (std::uint32_t x = 0; x < space.size(); ++x) ASSERT_EQ(space.find(space.key(x)), x);
  // Two robots far apart: fits the box but is not connected.
  const auto key = space.encode(std::vector<Cell>{{0, 0}, {5, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}});
  ASSERT_TRUE(key.has_value());
  EXPECT_FALSE(space.find(*key).has_value());
  EXPECT_FALSE(space.encode(std::vector<Cell>{{0, 0}, {6, 0}}).has_value());
}

TEST(GlobalGraph, EdgesEqualBruteForceConstruction) {
  const Pattern line3 = parse_rows({"###"});
  struct Case {
    Pattern pattern;
    std::string preset;
    Layout layout;
  };
  const std::vector<Case> cases{{triangle4(), "baseline", Layout::moore()},
                                {triangle4(), "alt3", Layout::moore()},
                                {triangle4(), "alt4", Layout::moore()},
                                {line3, "baseline", Layout::moore()},
                                {parse_rows({"##", "##"}), "baseline", Layout::von_neumann()}};
  for (const auto& c : cases) {
    const auto rules = rules_for(c.pattern, c.preset, c.layout);
    const int n = static_cast<int>(c.pattern.size());
    const auto space = ArrangementSpace::enumerate(c.layout, n);
    const PatternGraph g(space, rules, 2);
    int unsafe = 0;
    const auto brute = brute_force_moves(rules, n, unsafe);
    EXPECT_EQ(unsafe, 0);
    EXPECT_EQ(g.violation_count(), 0u);
    EXPECT_EQ(g.edge_count(), brute.size()) << c.preset;
    // Every allowed move was checked (and, in a debug build, checked again by BFS).
    EXPECT_EQ(g.checked_moves(), brute.size()) << c.preset;
#ifdef NDEBUG
    EXPECT_EQ(g.rechecked_moves(), 0u);
#else
    EXPECT_EQ(g.rechecked_moves(), brute.size());
#endif
    EXPECT_TRUE(graph_moves(g) == brute) << c.preset << " " << c.layout.name();
  }
}

TEST(GlobalGraph, UnsafeRulesAreCaught) {
  // A rule table that lets every state take every action, collisions and separations included.
  const Layout L = Layout::moore();
  std::vector<std::pair<State, ActionMask>> table;
  for (State s = 1; s <= L.full_mask(); ++s) table.push_back({s, ActionSpace::moore().all()});
  const auto rules = RuleSet::from_table(L, ActionSpace::moore(), {}, table);
  const auto space = ArrangementSpace::enumerate(L, 3);
  const PatternGraph g(space, rules, 1);
  EXPECT_GT(g.collision_count(), 0u);
  EXPECT_GT(g.violation_count() - g.collision_count(), 0u);  // separations
  // Every robot of every arrangement may take all 8 actions: each one is checked.
  EXPECT_EQ(g.checked_moves(), space.size() * 3 * 8);
  EXPECT_EQ(g.checked_moves(), g.edge_count() + g.violation_count());
  ASSERT_FALSE(g.violations().empty());
  // Brute force count of unsafe state-action pairs over all arrangements.
  int unsafe = 0, collisions = 0;
  brute_force_moves(rules, 3, unsafe, &collisions);
  EXPECT_EQ(g.violation_count(), static_cast<std::uint64_t>(unsafe));
  EXPECT_EQ(g.collision_count(), static_cast<std::uint64_t>(collisions));
}

TEST(GlobalReachability, StaticNodesEqualBruteForce) {
  const Pattern hexagon = parse_rows({".#.", "#.#", "#.#", ".#."});
  for (const auto* pattern : {&triangle4(), &hexagon})
    for (const auto& preset : Behaviour::preset_names()) {
      const auto rules = rules_for(*pattern, preset);
      const int n = static_cast<int>(pattern->size());
      const auto space = ArrangementSpace::enumerate(rules.layout(), n);
      const PatternGraph g(space, rules, 1);
      const auto node = space.find(*space.encode(pattern->cells()));
      ASSERT_TRUE(node.has_value());
      const auto reach = analyse_reachability(g, *node);
      std::set<std::vector<Cell>> brute, found;
      for (const auto& cells : brute_force_arrangements(rules.layout(), n)) {
        const auto st = Pattern(cells).states(rules.layout());
        if (std::all_of(st.begin(), st.end(), [&](State s) { return rules.is_static(s); })) brute.insert(cells);
      }
      for (auto x : reach.static_nodes) found.insert(Pattern(space.cells(x)).cells());
      EXPECT_EQ(found, brute) << preset;
      EXPECT_TRUE(found.count(pattern->cells())) << preset;
    }
}

TEST(GlobalReachability, HandCheckedOutcomes) {
  // Triangle of 4 under baseline: every arrangement reaches it (the paper's claim).
  {
    const auto rules = rules_for(triangle4(), "baseline");
    const auto space = ArrangementSpace::enumerate(rules.layout(), 4);
    const PatternGraph g(space, rules, 1);
    const auto reach = analyse_reachability(g, *space.find(*space.encode(triangle4().cells())));
    EXPECT_EQ(reach.unreachable, 0u);
    EXPECT_EQ(reach.static_nodes.size(), 1u);
    EXPECT_TRUE(reach.bottom_classes.empty());
  }
  // Hexagon under alt3 (the paper saw it never form): the nodes that can reach it equal a
  // brute-force fixpoint over the brute-force moves.
  {
    const Pattern hexagon = parse_rows({".#.", "#.#", "#.#", ".#."});
    const auto rules = rules_for(hexagon, "alt3");
    const auto space = ArrangementSpace::enumerate(rules.layout(), 6);
    const PatternGraph g(space, rules, 1);
    const auto reach = analyse_reachability(g, *space.find(*space.encode(hexagon.cells())));
    int unsafe = 0;
    const auto moves = brute_force_moves(rules, 6, unsafe);
    std::set<std::vector<Cell>> good{hexagon.cells()};
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& m : moves)
        if (good.count(m.to) && good.insert(m.from).second) changed = true;
    }
    std::set<std::vector<Cell>> found;
    for (std::uint32_t x = 0; x < space.size(); ++x)
      if (reach.distance[x] != Reachability::kUnreachable) found.insert(Pattern(space.cells(x)).cells());
    EXPECT_EQ(found, good);
    EXPECT_EQ(reach.reaching + reach.unreachable, space.size());
    EXPECT_GT(reach.unreachable, 0u);
    ASSERT_FALSE(reach.bottom_classes.empty());
    std::uint64_t in_classes = 0;
    for (const auto& c : reach.bottom_classes) {
      in_classes += c.size;
      EXPECT_EQ(reach.distance[c.representative], Reachability::kUnreachable);
      if (c.deadlock()) {
        EXPECT_EQ(g.active_robots(c.representative), 0);
      }
    }
    EXPECT_LE(in_classes, reach.unreachable);
  }
}

TEST(GlobalExpectedSteps, AgreesWithDenseSolve) {
  const Pattern line3 = parse_rows({"###"});
  for (const auto* pattern : {&triangle4(), &line3})
    for (const std::string preset : {"baseline", "alt1"}) {
      const auto rules = rules_for(*pattern, preset);
      const int n = static_cast<int>(pattern->size());
      const auto space = ArrangementSpace::enumerate(rules.layout(), n);
      const PatternGraph g(space, rules, 1);
      const auto reach = analyse_reachability(g, *space.find(*space.encode(pattern->cells())));
      ASSERT_EQ(reach.may_fail, 0u);
      ExpectedStepsOptions options;
      options.tolerance = 1e-12;
      const auto steps = solve_expected_steps(g, reach, rules.behaviour(), options);
      ASSERT_TRUE(steps.converged);
      EXPECT_LT(steps.residual, 1e-12);
      const auto dense = dense_expected_steps(rules, *pattern);
      ASSERT_EQ(dense.size(), space.size());
      for (std::uint32_t x = 0; x < space.size(); ++x) {
        const double expect = dense.at(Pattern(space.cells(x)).cells());
        EXPECT_NEAR(steps.from_start(g, x), expect, 1e-8 * std::max(1.0, expect)) << preset << " node " << x;
      }
    }
}

// The chain states with infinite expected time, against the chain built state by state from
// G_P's edges and eligible_movers, and both searches done by plain passes to a fixed point:
// a state reaches the pattern if some eligible mover has a move onto one that does; it is
// infinite if it can reach one that does not. Cases with and without such states.
TEST(GlobalExpectedSteps, InfiniteStatesEqualAPlainSearchOfTheChain) {
  const Pattern hexagon = parse_rows({".#.", "#.#", "#.#", ".#."});
  const Pattern diagonal3 = parse_rows({"..#", ".#.", "#.."});
  for (const auto& [pattern, preset] : std::vector<std::pair<Pattern, std::string>>{{hexagon, "alt3"},
                                                                                     {hexagon, "alt4"},
                                                                                     {hexagon, "alt1"},
                                                                                     {diagonal3, "alt3"},
                                                                                     {diagonal3, "baseline"},
                                                                                     {triangle4(), "alt4"}}) {
    const auto rules = rules_for(pattern, preset);
    const int n = static_cast<int>(pattern.size());
    const auto space = ArrangementSpace::enumerate(rules.layout(), n);
    const PatternGraph g(space, rules, 1);
    const auto pattern_node = *space.find(*space.encode(pattern.cells()));
    const auto reach = analyse_reachability(g, pattern_node);
    const auto steps = solve_expected_steps(g, reach, rules.behaviour(), ExpectedStepsOptions{});
    const int slots = rules.behaviour().no_repeat ? n : 1;
    // Successor states of every chain state.
    std::vector<std::vector<std::size_t>> next(g.node_count() * slots);
    for (std::uint32_t x = 0; x < g.node_count(); ++x) {
      std::vector<int> active;
      for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e)
        if (std::find(active.begin(), active.end(), g.edge(e).mover) == active.end()) active.push_back(g.edge(e).mover);
      for (int m = 0; m < slots; ++m) {
        const auto movers = eligible_movers(active, slots == 1 ? -1 : m, rules.behaviour());
        for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e) {
          const GraphEdge& ge = g.edge(e);
          if (std::find(movers.begin(), movers.end(), ge.mover) == movers.end()) continue;
          next[static_cast<std::size_t>(x) * slots + m].push_back(static_cast<std::size_t>(ge.target) * slots +
                                                                    (slots == 1 ? 0 : ge.moved_to));
        }
      }
    }
    auto closure = [&](std::vector<bool> marked) {
      for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t s = 0; s < marked.size(); ++s)
          for (const std::size_t t : next[s])
            if (!marked[s] && marked[t]) marked[s] = true, changed = true;
      }
      return marked;
    };
    std::vector<bool> at_pattern(next.size(), false);
    for (int m = 0; m < slots; ++m) at_pattern[static_cast<std::size_t>(pattern_node) * slots + m] = true;
    const auto reaching = closure(at_pattern);
    std::vector<bool> cut_off(next.size());
    std::uint64_t unreaching = 0, infinite_count = 0;
    for (std::size_t s = 0; s < next.size(); ++s) unreaching += cut_off[s] = !reaching[s];
    const auto infinite = closure(cut_off);
    for (std::size_t s = 0; s < next.size(); ++s) {
      infinite_count += infinite[s];
      EXPECT_EQ(std::isinf(steps.h[s]), infinite[s]) << preset << " state " << s;
    }
    EXPECT_EQ(steps.unreaching_states, unreaching) << preset;
    EXPECT_EQ(steps.infinite_states, infinite_count) << preset;
    if (n == 6 && preset == "alt3") {  // hexagon: states that may form it or not
      EXPECT_GT(infinite_count, unreaching);
    }
  }
}

// The preconditioner's relaxation factor (SOR sweeps) changes how the solve gets there, not
// where: every factor gives the dense solve's answer, and a factor out of (0, 2) is refused.
TEST(GlobalExpectedSteps, RelaxationChangesTheIterationsNotTheAnswer) {
  const Pattern line3 = parse_rows({"###"});
  for (const auto* pattern : {&triangle4(), &line3})
    for (const std::string preset : {"baseline", "alt1"}) {
      const auto rules = rules_for(*pattern, preset);
      const auto space = ArrangementSpace::enumerate(rules.layout(), static_cast<int>(pattern->size()));
      const PatternGraph g(space, rules, 1);
      const auto reach = analyse_reachability(g, *space.find(*space.encode(pattern->cells())));
      const auto dense = dense_expected_steps(rules, *pattern);
      for (const double omega : {0.5, 1.0, 1.3, 1.9}) {
        ExpectedStepsOptions options;
        options.tolerance = 1e-12;
        options.relaxation = omega;
        const auto steps = solve_expected_steps(g, reach, rules.behaviour(), options);
        ASSERT_TRUE(steps.converged) << preset << " omega " << omega;
        EXPECT_EQ(steps.relaxation, omega);
        for (std::uint32_t x = 0; x < space.size(); ++x) {
          const double expect = dense.at(Pattern(space.cells(x)).cells());
          EXPECT_NEAR(steps.from_start(g, x), expect, 1e-8 * std::max(1.0, expect)) << preset << " omega " << omega;
        }
      }
    }
  // On a larger chain the factor is seen in the iterations, and the answers agree.
  const SolverCase c;
  const auto& [p, rules, space, g, reach] = c;
  ExpectedStepsOptions gauss_seidel, over;
  gauss_seidel.relaxation = 1.0;
  over.relaxation = 1.9;
  const auto a = solve_expected_steps(g, reach, rules.behaviour(), gauss_seidel);
  const auto b = solve_expected_steps(g, reach, rules.behaviour(), over);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_NE(a.iterations, b.iterations);
  ASSERT_EQ(a.h.size(), b.h.size());
  for (std::size_t s = 0; s < a.h.size(); ++s) {
    if (!std::isfinite(a.h[s])) continue;
    EXPECT_NEAR(a.h[s], b.h[s], 1e-6 * std::max(1.0, a.h[s])) << s;
  }
  for (const double bad : {0.0, 2.0, -1.0, std::nan("")}) {
    ExpectedStepsOptions refused;
    refused.relaxation = bad;
    EXPECT_THROW(solve_expected_steps(g, reach, rules.behaviour(), refused), std::invalid_argument) << bad;
  }
}

// Not converging is a limit of ours under the default bounds, a failed check under bounds the
// user chose; a converged solve of a pattern that forms from everywhere holds.
TEST(GlobalExpectedSteps, OutcomeSeparatesSolverLimitsFromFailedChecks) {
  GlobalOptions options;
  const auto solved = run_global_analysis(rules_for(triangle4(), "alt4"), triangle4(), options);
  ASSERT_TRUE(solved.steps && solved.steps->converged);
  EXPECT_EQ(global_outcome(solved, false), GlobalOutcome::holds);
  EXPECT_EQ(global_outcome(solved, true), GlobalOutcome::holds);
  options.solver.max_iterations = 1;
  const auto stopped = run_global_analysis(rules_for(triangle4(), "alt4"), triangle4(), options);
  ASSERT_TRUE(stopped.steps && !stopped.steps->converged);
  EXPECT_EQ(global_outcome(stopped, false), GlobalOutcome::solver_limit);
  EXPECT_EQ(global_outcome(stopped, true), GlobalOutcome::fails);
}

// The progress hooks see every iteration in order and end on the residual the result reports,
// and watching does not change the answer.
TEST(GlobalExpectedSteps, ProgressHooksSeeEveryIterationAndChangeNothing) {
  const SolverCase c;
  const auto& [p, rules, space, g, reach] = c;
  ExpectedStepsOptions quiet, watched;
  std::vector<std::string> stages;
  std::vector<std::pair<int, double>> seen;
  watched.on_stage = [&](const std::string& s) { stages.push_back(s); };
  watched.on_iteration = [&](int it, double residual) { seen.push_back({it, residual}); };
  const auto a = solve_expected_steps(g, reach, rules.behaviour(), quiet);
  const auto b = solve_expected_steps(g, reach, rules.behaviour(), watched);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(stages.size(), 3u);
  EXPECT_NE(stages[0].find(std::to_string(a.chain_states) + " states"), std::string::npos) << stages[0];
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].first, seen[i - 1].first);
  EXPECT_EQ(seen.back().first, b.iterations);
  EXPECT_EQ(seen.back().second, b.residual);  // the last call carries the true residual
}

TEST(GlobalExpectedSteps, ThreadCountDoesNotChangeResults) {
  const Pattern p = parse_rows({".#.", "###", "..#"});
  const auto rules = rules_for(p, "alt1");
  const auto space = ArrangementSpace::enumerate(rules.layout(), 5);
  const PatternGraph g1(space, rules, 1), g3(space, rules, 3);
  ASSERT_EQ(g1.edge_count(), g3.edge_count());
  const auto node = *space.find(*space.encode(p.cells()));
  const auto r1 = analyse_reachability(g1, node), r3 = analyse_reachability(g3, node);
  ExpectedStepsOptions o1, o3;
  o3.threads = 3;
  const auto s1 = solve_expected_steps(g1, r1, rules.behaviour(), o1);
  const auto s3 = solve_expected_steps(g3, r3, rules.behaviour(), o3);
  EXPECT_EQ(s1.iterations, s3.iterations);
  EXPECT_EQ(s1.h, s3.h);
}

TEST(GlobalExpectedSteps, GrowthDistributionMatchesExactSequences) {
  // Independent: follow every growth sequence on real cells with its exact probability.
  const Layout L = Layout::moore();
  for (int n = 2; n <= 4; ++n) {
    std::map<std::vector<Cell>, double> brute;
    std::function<void(std::vector<Cell>, double)> grow = [&](std::vector<Cell> cells, double p) {
      if (static_cast<int>(cells.size()) == n) {
        brute[Pattern(cells).cells()] += p;
        return;
      }
      std::set<Cell> free;
      for (auto c : cells)
        for (auto o : L.offsets())
          if (std::find(cells.begin(), cells.end(), c + o) == cells.end()) free.insert(c + o);
      for (auto d : free) {
        auto grown = cells;
        grown.push_back(d);
        grow(grown, p / static_cast<double>(free.size()));
      }
    };
    grow({Cell{0, 0}}, 1.0);
    const auto space = ArrangementSpace::enumerate(L, n);
    const auto p = growth_distribution(L, space);
    ASSERT_EQ(p.size(), brute.size());
    for (std::uint32_t x = 0; x < space.size(); ++x)
      EXPECT_NEAR(p[x], brute.at(Pattern(space.cells(x)).cells()), 1e-14);
  }
}

namespace {

// Independent Monte Carlo of docs/method.md §8 on cell lists: uniform eligible mover, uniform action.
std::pair<double, double> monte_carlo_steps(const RuleSet& rules, const Pattern& pattern, const Pattern& start,
                                            int trials, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double sum = 0, sum2 = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<Cell> cells = start.cells();
    int last = -1;
    long steps = 0;
    while (Pattern(cells) != pattern) {
      const auto st = Pattern(cells).states(rules.layout());
      // Pattern(cells).states follows Pattern's sorted order; keep cells in that order.
      cells = Pattern(cells).cells();
      std::vector<int> active;
      for (int i = 0; i < static_cast<int>(cells.size()); ++i)
        if (rules.is_active(st[i])) active.push_back(i);
      if (active.empty()) ADD_FAILURE() << "stuck";
      const auto movers = eligible_movers(active, last, rules.behaviour());
      const int r = movers[std::uniform_int_distribution<std::size_t>(0, movers.size() - 1)(rng)];
      std::vector<int> acts;
      const ActionMask mask = rules.actions_of(st[r]);
      for (int a = 0; a < rules.actions().size(); ++a)
        if (mask >> a & 1) acts.push_back(a);
      const int a = acts[std::uniform_int_distribution<std::size_t>(0, acts.size() - 1)(rng)];
      const Cell moved = cells[r] + rules.actions().move(a);
      cells[r] = moved;
      // Renumber: the mover's index in the sorted, normalised order.
      const Pattern q(cells);
      int min_x = cells[0].x, min_y = cells[0].y;
      for (auto c : cells) {
        min_x = std::min(min_x, c.x);
        min_y = std::min(min_y, c.y);
      }
      const Cell at{moved.x - min_x, moved.y - min_y};
      cells = q.cells();
      last = static_cast<int>(std::find(cells.begin(), cells.end(), at) - cells.begin());
      ++steps;
    }
    sum += static_cast<double>(steps);
    sum2 += static_cast<double>(steps) * static_cast<double>(steps);
  }
  const double mean = sum / trials;
  const double var = (sum2 - trials * mean * mean) / (trials - 1);
  return {mean, std::sqrt(var / trials)};
}

}  // namespace

TEST(GlobalExpectedSteps, AgreesWithMonteCarloWithinThreeStandardErrors) {
  const Pattern start = parse_rows({"####"});
  for (const std::string preset : {"baseline", "alt1", "alt4"}) {
    const auto rules = rules_for(triangle4(), preset);
    const auto space = ArrangementSpace::enumerate(rules.layout(), 4);
    const PatternGraph g(space, rules, 1);
    const auto reach = analyse_reachability(g, *space.find(*space.encode(triangle4().cells())));
    const auto steps = solve_expected_steps(g, reach, rules.behaviour(), {});
    ASSERT_TRUE(steps.converged);
    const double exact = steps.from_start(g, *space.find(*space.encode(start.cells())));
    const auto [mean, se] = monte_carlo_steps(rules, triangle4(), start, 4000, 12345);
    EXPECT_NEAR(mean, exact, 3 * se) << preset << ": exact " << exact << ", Monte Carlo " << mean << " +- " << se;
  }
}
