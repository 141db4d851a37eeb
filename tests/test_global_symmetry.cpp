// Lumping the expected-steps chain by the pattern's symmetry (docs/global.md, "Lumping by the
// pattern's symmetry"): the node images against the geometry of their cells, the symmetry
// check against a chain broken on purpose, and the lumped solve against the solve with one
// unknown per chain state, on every state.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/pattern.hpp"
#include "core/pattern_symmetry.hpp"
#include "core/rotation.hpp"
#include "global/arrangement_space.hpp"
#include "global/chain_symmetry.hpp"
#include "global/expected_steps.hpp"
#include "global/pattern_graph.hpp"
#include "global/reachability.hpp"
#include "pattern_rows.hpp"
#include "rules/movers.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::global;

namespace {

Pattern rows(const std::vector<std::string>& r) { return swarmform::testing::pattern_rows(r); }

RuleSet rules_for(const Pattern& p, const std::string& preset, bool no_north = false) {
  Behaviour b = Behaviour::from_preset(preset);
  b.no_north = no_north;
  return RuleSet(Layout::moore(), ActionSpace::moore(), p.desired_states(Layout::moore()), b);
}

// The symmetries of the grid that map the pattern onto itself up to translation (with
// no_north: onto a turn of itself), counted from the cells alone.
int pattern_symmetries(const Pattern& p, bool no_north) {
  if (no_north) {
    for (int k = 0; k < 4; ++k)
      if (turned(transformed(p, grid_symmetries()[4]), k) == p) return 2;
    return 1;
  }
  int order = 0;
  for (const auto& s : grid_symmetries()) order += transformed(p, s) == p;
  return order;
}

struct Solved {
  ArrangementSpace space;
  std::unique_ptr<PatternGraph> graph;
  Reachability reach;
};

Solved build(const RuleSet& rules, const Pattern& p) {
  const bool turns = rules.behaviour().no_north;
  Solved s{ArrangementSpace::enumerate(rules.layout(), static_cast<int>(p.size()), turns), nullptr, {}};
  s.graph = std::make_unique<PatternGraph>(s.space, rules, 1);
  s.reach = analyse_reachability(*s.graph, *s.space.find(*s.space.node_key(p.cells())));
  return s;
}

// The eligible movers of every chain state, as the solver forms them (rules/movers.hpp).
std::vector<std::uint16_t> eligible_masks(const PatternGraph& g, const Behaviour& b, int slots) {
  std::vector<std::uint16_t> out(g.node_count() * slots, 0);
  for (std::size_t x = 0; x < g.node_count(); ++x) {
    std::vector<int> active;
    for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e)
      if (active.empty() || active.back() != g.edge(e).mover) active.push_back(g.edge(e).mover);
    for (int m = 0; m < slots; ++m)
      for (int r : eligible_movers(active, slots == 1 ? -1 : m, b)) out[x * slots + m] |= 1u << r;
  }
  return out;
}

}  // namespace

// Each image node holds the transformed cells, and each robot's number in it is the robot
// whose cell the transform sends it to (relative positions compared, so translation is out).
TEST(ChainSymmetry, NodeImagesAreTheTransformedArrangements) {
  const Layout moore = Layout::moore();
  for (bool turns : {false, true}) {
    const auto space = ArrangementSpace::enumerate(moore, 5, turns);
    for (std::size_t k = 1; k < grid_symmetries().size(); ++k) {
      const auto& s = grid_symmetries()[k];
      const NodeImages images = node_images(space, s, 2);
      ASSERT_EQ(images.node.size(), space.size()) << s.name;
      std::vector<int> hit(space.size(), 0);
      for (std::size_t x = 0; x < space.size(); ++x) {
        ++hit[images.node[x]];
        const auto from = space.cells(x), to = space.cells(images.node[x]);
        // Without North the image node may hold a turn of the transformed cells: find it.
        bool matched = false;
        for (int t = 0; t < (turns ? 4 : 1) && !matched; ++t) {
          bool all = true;
          for (int r = 0; r < space.robots() && all; ++r) {
            const Cell a = turn(s.apply(from[r]) - s.apply(from[0]), t);
            const Cell b = to[images.robot[x * space.robots() + r]] - to[images.robot[x * space.robots()]];
            all = a == b;
          }
          matched = all;
        }
        EXPECT_TRUE(matched) << s.name << " node " << x;
      }
      // A bijection of the nodes.
      for (std::size_t x = 0; x < space.size(); ++x) EXPECT_EQ(hit[x], 1) << s.name << " node " << x;
    }
  }
}

// The check accepts the pattern's symmetry and rejects it once one state's eligible movers
// or unknown flag no longer match its image's.
TEST(ChainSymmetry, CheckRejectsAChainBrokenOnOneState) {
  const Pattern line3 = rows({"###"});
  const auto rules = rules_for(line3, "baseline");
  const auto s = build(rules, line3);
  auto eligible = eligible_masks(*s.graph, rules.behaviour(), 1);
  std::vector<std::uint8_t> unknown(s.space.size(), 1);
  unknown[s.reach.pattern_node] = 0;
  const NodeImages mirror = node_images(s.space, grid_symmetries()[4], 1);
  const NodeImages turn90 = node_images(s.space, grid_symmetries()[1], 1);
  EXPECT_TRUE(maps_chain_onto_itself(*s.graph, mirror, ChainView{1, &eligible, &unknown, nullptr}, 1));
  EXPECT_EQ(chain_symmetry(*s.graph, s.reach.pattern_node, ChainView{1, &eligible, &unknown, nullptr}, 1).order(), 4);
  // A quarter turn does not fix the line: it is no candidate, but as a map it is still checked.
  EXPECT_FALSE(maps_chain_onto_itself(*s.graph, turn90, ChainView{1, &eligible, &unknown, nullptr}, 1));
  // A node whose mirror image is another node: break its unknown flag, then its movers.
  std::size_t x = 0;
  while (mirror.node[x] == x || x == s.reach.pattern_node || eligible[x] == 0) ++x;
  auto broken_unknown = unknown;
  broken_unknown[x] = 0;
  EXPECT_FALSE(maps_chain_onto_itself(*s.graph, mirror, ChainView{1, &eligible, &broken_unknown, nullptr}, 1));
  auto broken_eligible = eligible;
  broken_eligible[x] &= broken_eligible[x] - 1;  // drop its lowest mover
  EXPECT_FALSE(maps_chain_onto_itself(*s.graph, mirror, ChainView{1, &broken_eligible, &unknown, nullptr}, 1));
  // The same with a policy that favours one action of one state.
  const auto probability =
      std::make_shared<std::vector<double>>(edge_probabilities(*s.graph, rules.layout(), Policy::uniform(rules), 1));
  EXPECT_TRUE(maps_chain_onto_itself(*s.graph, mirror, ChainView{1, &eligible, &unknown, probability.get()}, 1));
  Policy skewed = Policy::uniform(rules);
  std::mt19937_64 rng(3);
  for (State st : skewed.states()) {
    const std::size_t k = skewed.actions(st).size();
    if (k < 2) continue;
    std::vector<double> w(k, 0.5 / static_cast<double>(k - 1));
    w[rng() % k] = 0.5;
    skewed.set(st, w);
  }
  const auto skewed_probability = edge_probabilities(*s.graph, rules.layout(), skewed, 1);
  EXPECT_FALSE(maps_chain_onto_itself(*s.graph, mirror, ChainView{1, &eligible, &unknown, &skewed_probability}, 1));
}

// The lumped solve gives every chain state the expected steps of the solve with one unknown
// per state, with the group the pattern's cells predict, and fewer unknowns.
TEST(ChainSymmetry, LumpedSolveAgreesWithTheFullSolveOnEveryState) {
  struct Case {
    Pattern pattern;
    std::string preset;
    bool no_north;
    int order;  // 0: every symmetry of the pattern's cells (pattern_symmetries)
  };
  const std::vector<Case> cases{
      {rows({"###"}), "baseline", false, 0},
      {rows({"###"}), "alt1", false, 0},
      {rows({".#.", "###"}), "baseline", false, 0},
      {rows({".#.", "###"}), "alt1", false, 0},
      {rows({"##", "##"}), "baseline", false, 0},
      {rows({"##", "##"}), "alt1", false, 0},
      // alt3 keeps the actions of state 162 (neighbours N, E, W), which only the mirror
      // East-West maps onto itself: of the square's 8 symmetries 2 remain.
      {rows({"##", "##"}), "alt3", false, 2},
      {rows({"#..", "###"}), "baseline", false, 0},
      {rows({".#.", "###", "..#"}), "alt1", false, 0},
      {rows({"#..", ".#.", "..#"}), "baseline", false, 0},
      {rows({"#.", "##"}), "baseline", true, 0},
      {rows({".#.", "###"}), "baseline", true, 0},
      {rows({".##", "##."}), "baseline", true, 0},
      // Without North and with no-repeat a class with a turn onto itself numbers its
      // robots by one of its turns, which the mirror image need not preserve: the check
      // refuses the mirror and the solve keeps one unknown per state.
      {rows({".#.", "###"}), "alt1", true, 1},
  };
  for (const auto& c : cases) {
    const auto rules = rules_for(c.pattern, c.preset, c.no_north);
    const auto s = build(rules, c.pattern);
    const std::string what = c.preset + (c.no_north ? " no-north " : " ") + std::to_string(c.pattern.size());
    ExpectedStepsOptions lumped, full;
    full.use_symmetry = false;
    lumped.tolerance = full.tolerance = 1e-12;
    const auto a = solve_expected_steps(*s.graph, s.reach, rules.behaviour(), lumped);
    const auto b = solve_expected_steps(*s.graph, s.reach, rules.behaviour(), full);
    ASSERT_TRUE(a.converged && b.converged) << what;
    EXPECT_LT(a.residual, 1e-12) << what;
    EXPECT_EQ(b.symmetries.size(), 1u) << what;
    EXPECT_EQ(static_cast<int>(a.symmetries.size()), c.order ? c.order : pattern_symmetries(c.pattern, c.no_north))
        << what;
    EXPECT_EQ(b.solved_states, b.transient_states) << what;
    EXPECT_EQ(a.transient_states, b.transient_states) << what;
    if (a.symmetries.size() > 1) {
      EXPECT_LT(a.solved_states, b.solved_states) << what;
      EXPECT_GE(a.solved_states * a.symmetries.size(), b.solved_states) << what;
    }
    ASSERT_EQ(a.h.size(), b.h.size());
    for (std::size_t i = 0; i < a.h.size(); ++i) {
      if (std::isinf(b.h[i])) {
        EXPECT_TRUE(std::isinf(a.h[i])) << what << " state " << i;
        continue;
      }
      EXPECT_NEAR(a.h[i], b.h[i], 1e-9 * std::max(1.0, b.h[i])) << what << " state " << i;
    }
  }
}
