// The local state graphs against brute-force constructions that place robots on explicit
// cells and read states off the grid (state_at), enumerating every occupancy of the cells
// nobody knows.
#include <algorithm>
#include <bit>
#include <set>
#include <unordered_set>

#include <gtest/gtest.h>

#include "core/local_state.hpp"
#include "core/pattern.hpp"
#include "core/pattern_file.hpp"
#include "proof/local_graphs.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::proof;
using namespace swarmform::proof;

namespace {

using CellSet = std::unordered_set<Cell, CellHash>;
using EdgeSet = std::set<std::pair<State, State>>;

RuleSet rules_for(const std::string& layout, const std::string& preset, const std::string& pattern_text) {
  const Layout l = Layout::parse(layout);
  auto desired = parse_pattern_text(pattern_text, "test", l).pattern.desired_states(l);
  return RuleSet(l, ActionSpace::for_layout(l), desired, Behaviour::from_preset(preset));
}

EdgeSet pairs(const StateGraph& g) {
  EdgeSet out;
  for (const auto& e : g.edges()) out.insert({e.from, e.to});
  return out;
}

CellSet neighbours_of(const Layout& L, State s) {
  CellSet cells;
  for (auto o : L.occupied_offsets(s)) cells.insert(o);
  return cells;
}

// G1: the mover steps to m; every cell of its new view that it could not see before (and
// is not its old cell) is tried empty and full.
EdgeSet brute_g1(const RuleSet& rules) {
  const Layout& L = rules.layout();
  EdgeSet out;
  for (State s = 1; s <= L.full_mask(); ++s) {
    const ActionMask acts = rules.actions_of(s);
    for (int a = 0; a < rules.actions().size(); ++a) {
      if (!(acts >> a & 1)) continue;
      const Offset m = rules.actions().move(a);
      std::vector<Cell> unknown;
      for (auto l : L.offsets()) {
        const Cell c = m + l;
        if (c != Cell{0, 0} && !L.contains(c)) unknown.push_back(c);
      }
      if (neighbours_of(L, s).count(m)) continue;  // a collision: not a move
      for (std::uint32_t mask = 0; mask < (1u << unknown.size()); ++mask) {
        CellSet world = neighbours_of(L, s);
        for (std::size_t i = 0; i < unknown.size(); ++i)
          if (mask >> i & 1) world.insert(unknown[i]);
        const State to = state_at(L, world, m);
        if (to) out.insert({s, to});
      }
    }
  }
  return out;
}

// G2: the observer at the origin, neighbour j at o; every occupancy of the cells j sees and
// the observer does not; j acts with any of its actions in that world.
EdgeSet brute_g2(const RuleSet& rules, bool stay_in_view) {
  const Layout& L = rules.layout();
  EdgeSet out;
  for (State s = 1; s <= L.full_mask(); ++s) {
    for (auto o : L.occupied_offsets(s)) {
      std::vector<Cell> unseen;
      for (auto l : L.offsets()) {
        const Cell c = o + l;
        if (c != Cell{0, 0} && !L.contains(c)) unseen.push_back(c);
      }
      for (std::uint32_t mask = 0; mask < (1u << unseen.size()); ++mask) {
        CellSet world = neighbours_of(L, s);
        world.insert({0, 0});
        for (std::size_t i = 0; i < unseen.size(); ++i)
          if (mask >> i & 1) world.insert(unseen[i]);
        const State t = state_at(L, world, o);
        const ActionMask acts = rules.actions_of(t);
        for (int b = 0; b < rules.actions().size(); ++b) {
          if (!(acts >> b & 1)) continue;
          const Cell dest = o + rules.actions().move(b);
          if (world.count(dest)) continue;
          if (stay_in_view && !L.contains(dest)) continue;
          CellSet after = world;
          after.erase(o);
          after.insert(dest);
          const State to = state_at(L, after, {0, 0});
          if (to) out.insert({s, to});
        }
      }
    }
  }
  return out;
}

// G3: a robot on any cell outside the layout (not the observer) steps onto an empty link.
EdgeSet brute_g3(const RuleSet& rules) {
  const Layout& L = rules.layout();
  EdgeSet out;
  const int r = L.reach() + 3;
  for (State s = 1; s <= L.full_mask(); ++s)
    for (int x = -r; x <= r; ++x)
      for (int y = -r; y <= r; ++y) {
        const Cell p{x, y};
        if (p == Cell{0, 0} || L.contains(p)) continue;
        for (auto m : rules.actions().moves()) {
          const int k = L.link_of(p + m);
          if (k >= 0 && !(s & L.bit(k))) out.insert({s, s | L.bit(k)});
        }
      }
  return out;
}

const char* kTriangle9 = "..#..\n.###.\n#####\n";
const char* kHexagon = ".#.\n#.#\n#.#\n.#.\n";

struct Case {
  const char* name;  // the test's name in ctest
  const char* layout;
  const char* preset;
  const char* pattern;
};

// What gtest prints for GetParam(): the name, not the struct's bytes (pointers, different every run).
inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ProofGraphsBruteForce : public ::testing::TestWithParam<Case> {};

TEST_P(ProofGraphsBruteForce, EveryGraphMatches) {
  const auto c = GetParam();
  const RuleSet rules = rules_for(c.layout, c.preset, c.pattern);
  const LocalGraphBuilder builder(rules);
  const auto graphs = build_local_graphs(builder);
  EXPECT_EQ(pairs(graphs.g1), brute_g1(rules));
  EXPECT_EQ(pairs(graphs.g2), brute_g2(rules, false));
  EXPECT_EQ(pairs(graphs.g2r), brute_g2(rules, true));
  EXPECT_EQ(pairs(graphs.g3), brute_g3(rules));
  EXPECT_GT(graphs.g1.edge_count(), 0u);
  EXPECT_GT(graphs.g2.edge_count(), 0u);
}

INSTANTIATE_TEST_SUITE_P(ProofGraphs, ProofGraphsBruteForce,
                         ::testing::Values(Case{"triangle9_baseline", "moore", "baseline", kTriangle9},
                                           Case{"triangle9_alt3", "moore", "alt3", kTriangle9},
                                           Case{"hexagon_alt4", "moore", "alt4", kHexagon},
                                           Case{"hexagon_alt2", "moore", "alt2", kHexagon}),
                         [](const auto& info) { return std::string(info.param.name); });

// Hand-made tables (no separation rule, pseudo-random subsets of the moves onto empty
// sensed cells) so that vonneumann, where Q_safe leaves no robot active, has edges too.
RuleSet random_table(const std::string& layout, std::uint32_t seed, std::vector<State> desired) {
  const Layout L = Layout::parse(layout);
  const ActionSpace A = ActionSpace::for_layout(L);
  const SafetyModel safety(L, A);
  std::vector<std::pair<State, ActionMask>> table;
  std::uint32_t x = seed;
  for (State s = 1; s <= L.full_mask(); ++s) {
    if (std::find(desired.begin(), desired.end(), s) != desired.end()) continue;
    ActionMask mask = 0;
    for (int a = 0; a < A.size(); ++a) {
      x = x * 1664525u + 1013904223u;
      const int k = safety.target_link(a);
      if (k >= 0 && !(s & L.bit(k)) && (x >> 28) < 11) mask |= ActionMask{1} << a;
    }
    if ((x >> 20) % 5) table.push_back({s, mask});  // some states stay static
  }
  return RuleSet::from_table(L, A, desired, table);
}

TEST(ProofGraphs, HandMadeTablesMatchBruteForce) {
  for (const auto& [layout, desired] : std::vector<std::pair<std::string, std::vector<State>>>{
           {"vonneumann", {5, 10}}, {"vonneumann", {}}, {"moore", {3, 28, 96, 162}}, {"moore", {}}}) {
    for (std::uint32_t seed : {1u, 7u}) {
      const RuleSet rules = random_table(layout, seed, desired);
      const LocalGraphBuilder builder(rules);
      const auto graphs = build_local_graphs(builder);
      EXPECT_EQ(pairs(graphs.g1), brute_g1(rules)) << layout << " seed " << seed;
      EXPECT_EQ(pairs(graphs.g2), brute_g2(rules, false)) << layout << " seed " << seed;
      EXPECT_EQ(pairs(graphs.g2r), brute_g2(rules, true)) << layout << " seed " << seed;
      EXPECT_EQ(pairs(graphs.g3), brute_g3(rules)) << layout;
      EXPECT_GT(graphs.g1.edge_count(), 0u);
      EXPECT_GT(graphs.g2.edge_count(), 0u);
    }
  }
}

TEST(ProofGraphs, VonNeumannSafeRulesLeaveNoRobotActive) {
  // Every link cell of vonneumann is at distance 1 from the robot and no two link cells are
  // linked, so any move leaves the mover unlinked to its old neighbours (Q_separation).
  const RuleSet rules = rules_for("vonneumann", "baseline", "###\n#..\n");
  const LocalGraphBuilder builder(rules);
  const auto graphs = build_local_graphs(builder);
  EXPECT_EQ(graphs.g1.edge_count(), 0u);
  EXPECT_EQ(graphs.g2.edge_count(), 0u);
  EXPECT_EQ(pairs(graphs.g3), brute_g3(rules));
  EXPECT_EQ(graphs.g3.edge_count(), 28u);  // every empty link of every state: 4*15 - 32
}

TEST(ProofGraphs, HandCheckedEdges) {
  const RuleSet rules = rules_for("moore", "baseline", kTriangle9);
  const LocalGraphBuilder builder(rules);
  const auto g = build_local_graphs(builder);
  // A lone robot with one neighbour at N (128) stepping E lands with that neighbour at NW
  // (state 1), plus any subset of the five cells east of it that come into view.
  EXPECT_TRUE(g.g1.has_edge(128, 1));
  EXPECT_TRUE(g.g1.has_edge(128, 1 | 64 | 32 | 16));
  EXPECT_FALSE(g.g1.has_edge(128, 128));  // the neighbour cannot stay at N after the robot moves
  // A neighbour at N that walks East around the observer shows up at NE (64): in G2 and G2r.
  EXPECT_TRUE(g.g2.has_edge(128, 64));
  EXPECT_TRUE(g.g2r.has_edge(128, 64));
  // G3: with moore moves every link can be entered from outside, one edge per empty link.
  EXPECT_EQ(g.g3.out_edges(128).size(), 7u);
}

// The existential check, by hand: the observer has neighbours NE and E (state 96). j at NE
// sees the observer at its SW and the E robot at its S: state 12, which cannot move N
// (separation: (1,2) is not linked to (1,0) or (0,0)). But with a robot the observer
// cannot see at (2,1) (j's E; j's state 44) the move N joins j's single clique, so it is
// safe: G2 must contain 96 -> 32 (j walks out of view) through that unseen robot.
TEST(ProofGraphs, UnseenCellsMatter) {
  const RuleSet rules = rules_for("moore", "baseline", kTriangle9);
  const NeighbourActions na(rules);
  const Layout& L = rules.layout();
  const int ne = L.link_of({1, 1});
  EXPECT_EQ(na.unseen_cells(L.link_of({0, 1})).size(), 3u);
  EXPECT_EQ(na.unseen_cells(ne).size(), 5u);
  const ActionMask north = 1;  // action 0 = N
  EXPECT_FALSE(rules.actions_of(12) & north);
  EXPECT_TRUE(rules.actions_of(44) & north);
  EXPECT_TRUE(na.actions(96, ne) & north);
  const LocalGraphBuilder builder(rules);
  std::vector<Edge> edges;
  builder.g2_edges(96, edges);
  bool found = false;
  for (const auto& e : edges) found = found || (e.to == 32 && e.link == ne && e.action == 0);
  EXPECT_TRUE(found);
}

// Hexagon under alt3: the desired state 20 (SE+SW) is entered in G2 from 28 (S, SE, SW)
// only when the S neighbour is in the exempt state 162 (N, E, W) and keeps its alt2 moves.
TEST(ProofGraphs, HexagonAlt3ReachesTwentyOnlyThroughTheExemptState) {
  for (bool exempt_none : {false, true}) {
    const Layout l = Layout::moore();
    Behaviour b = Behaviour::from_preset("alt3");
    if (exempt_none) b.exempt = std::vector<State>{};
    const RuleSet rules(l, ActionSpace::moore(), parse_pattern_text(kHexagon, "t", l).pattern.desired_states(l), b);
    const LocalGraphBuilder builder(rules);
    std::vector<Edge> edges;
    builder.g2_edges(28, edges);
    bool into20 = false;
    for (const auto& e : edges) into20 = into20 || (e.to == 20 && e.link == l.link_of({0, -1}));
    EXPECT_EQ(into20, !exempt_none);
    EXPECT_EQ(rules.actions_of(162) != 0, !exempt_none);
  }
}

TEST(ProofGraphs, Moore2NeighbourActionsAgreeWithBruteForceOnSomeStates) {
  const Layout L = Layout::moore(2);
  const RuleSet rules(L, ActionSpace::for_layout(L), {}, Behaviour::from_preset("alt4"));
  const NeighbourActions na(rules);
  // A few observer states; the neighbour at (1,0) has only 5 cells the observer cannot see.
  const int east = L.link_of({1, 0});
  for (State s : {L.bit(east), L.bit(east) | L.bit(L.link_of({0, 1})), L.bit(east) | L.bit(L.link_of({2, 2}))}) {
    std::vector<Cell> unseen;
    for (auto l : L.offsets())
      if (!L.contains(Cell{1, 0} + l) && Cell{1, 0} + l != Cell{0, 0}) unseen.push_back(Cell{1, 0} + l);
    ASSERT_EQ(unseen.size(), 5u);
    ActionMask expected = 0;
    for (std::uint32_t mask = 0; mask < 32; ++mask) {
      CellSet world = neighbours_of(L, s);
      world.insert({0, 0});
      for (std::size_t i = 0; i < unseen.size(); ++i)
        if (mask >> i & 1) world.insert(unseen[i]);
      expected |= rules.actions_of(state_at(L, world, Cell{1, 0}));
    }
    EXPECT_EQ(na.actions(s, east), expected) << "state " << s;
  }
}

}  // namespace
