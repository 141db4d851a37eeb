#include <bit>
#include <deque>

#include <gtest/gtest.h>

#include "core/local_state.hpp"
#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "rules/rule_table_file.hpp"
#include "support/input_error.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;

namespace {

RuleSet no_desired(const std::string& layout = "moore", const std::string& preset = "baseline") {
  Layout l = Layout::parse(layout);
  ActionSpace a = ActionSpace::for_layout(l);
  return RuleSet(l, a, {}, Behaviour::from_preset(preset));
}

std::vector<State> desired_of(const std::string& text) {
  return parse_pattern_text(text, "test", Layout::moore()).pattern.desired_states(Layout::moore());
}

// Connectivity of a set of cells by breadth-first search on the link relation: the
// obviously-correct reference for Q_separation.
bool cells_connected(const Layout& layout, const std::vector<Cell>& cells) {
  if (cells.empty()) return true;
  std::vector<bool> seen(cells.size());
  std::deque<std::size_t> queue{0};
  seen[0] = true;
  std::size_t count = 1;
  while (!queue.empty()) {
    auto i = queue.front();
    queue.pop_front();
    for (std::size_t j = 0; j < cells.size(); ++j)
      if (!seen[j] && layout.linked(cells[i], cells[j])) {
        seen[j] = true;
        ++count;
        queue.push_back(j);
      }
  }
  return count == cells.size();
}

void check_separation_brute_force(const Layout& layout, const ActionSpace& actions, int& blind_pairs,
                                  int& separation_pairs) {
  const SafetyModel safety(layout, actions);
  blind_pairs = separation_pairs = 0;
  for (State s = 1; s <= layout.full_mask(); ++s) {
    const auto neighbours = layout.occupied_offsets(s);
    for (int a = 0; a < actions.size(); ++a) {
      const Offset target = actions.move(a);
      Unsafe expected;
      if (std::find(neighbours.begin(), neighbours.end(), target) != neighbours.end()) {
        expected = Unsafe::collision;
      } else if (!layout.contains(target)) {
        expected = Unsafe::blind;
      } else {
        auto group = neighbours;
        group.push_back(target);
        expected = cells_connected(layout, group) ? Unsafe::none : Unsafe::separation;
      }
      ASSERT_EQ(safety.reason(s, a), expected) << "state " << s << " action " << a;
      const bool safe = (safety.safe_actions(s) >> a) & 1;
      ASSERT_EQ(safe, expected == Unsafe::none) << "state " << s << " action " << a;
      blind_pairs += expected == Unsafe::blind;
      separation_pairs += expected == Unsafe::separation;
    }
  }
}

}  // namespace

TEST(Rules, SpecFactsForMooreWithNoDesiredStates) {
  const RuleSet rules = no_desired();
  int blocked = 0, with_action = 0, pairs = 0, simplicial = 0;
  for (State s = 1; s <= 255; ++s) {
    const auto mask = rules.actions_of(s);
    blocked += mask == 0;
    with_action += mask != 0;
    pairs += std::popcount(mask);
    simplicial += is_simplicial(rules.layout(), s);
  }
  EXPECT_EQ(blocked, 24);
  EXPECT_EQ(with_action, 231);
  EXPECT_EQ(pairs, 556);
  EXPECT_EQ(simplicial, 131);
  EXPECT_EQ(rules.states_of_class(StateClass::blocked).size(), 24u);
}

TEST(Rules, DesiredSetsOfThePaperPatterns) {
  EXPECT_EQ(desired_of(".#.\n###\n"), (std::vector<State>{3, 28, 96, 162}));
  EXPECT_EQ(desired_of("..#..\n.###.\n#####\n"), (std::vector<State>{3, 28, 31, 96, 124, 163, 190, 226, 227}));
  EXPECT_EQ(desired_of(".#.\n#.#\n#.#\n.#.\n"), (std::vector<State>{9, 20, 65, 72, 132, 144}));
}

TEST(Rules, DesiredStatesNeverMoveAndAreNotBlocked) {
  const auto desired = desired_of(".#.\n###\n");
  const RuleSet rules(Layout::moore(), ActionSpace::moore(), desired, Behaviour::from_preset("baseline"));
  for (auto s : desired) {
    EXPECT_EQ(rules.actions_of(s), 0u);
    EXPECT_EQ(rules.state_class(s), StateClass::desired);
  }
  // 162 has safe actions without desired states; with them it is desired, not blocked.
  EXPECT_NE(no_desired().actions_of(162), 0u);
  EXPECT_EQ(rules.states_of_class(StateClass::desired).size(), 4u);
}

TEST(Rules, SeparationMatchesBruteForceMoore) {
  int blind = 0, separation = 0;
  check_separation_brute_force(Layout::moore(), ActionSpace::moore(), blind, separation);
  EXPECT_EQ(blind, 0);  // Q_blind is empty for moore
  EXPECT_GT(separation, 0);
}

TEST(Rules, SeparationMatchesBruteForceVonNeumann) {
  int blind = 0, separation = 0;
  // vonneumann moves only (its own action space): every target is sensed.
  check_separation_brute_force(Layout::von_neumann(), ActionSpace::von_neumann(), blind, separation);
  EXPECT_EQ(blind, 0);
  EXPECT_GT(separation, 0);
  // With the 8 unit moves the diagonal moves are blind: 15 states x 4 diagonals.
  check_separation_brute_force(Layout::von_neumann(), ActionSpace::moore(), blind, separation);
  EXPECT_EQ(blind, 15 * 4);
  EXPECT_GT(separation, 0);
}

TEST(Rules, SeparationMatchesBruteForceAsymmetricCamera) {
  int blind = 0, separation = 0;
  check_separation_brute_force(Layout::parse("offsets:0,1;1,1;-1,1;1,0;-1,0"), ActionSpace::moore(), blind,
                               separation);
  EXPECT_GT(blind, 0);  // the camera cannot see behind it
}

TEST(Rules, VonNeumannHandCase) {
  const RuleSet rules = no_desired("vonneumann");
  const Layout& v = rules.layout();
  // Only N occupied: moving E or W would leave N out of reach (only orthogonal links).
  const State n = v.state_of({{0, 1}});
  EXPECT_EQ(rules.actions_of(n), 0u);
  // N and E occupied: no single move keeps both linked to the mover... except none: blocked.
  // N and S occupied: blocked too (the mover leaves the cell that joined them).
  EXPECT_EQ(rules.actions_of(v.state_of({{0, 1}, {0, -1}})), 0u);
}

TEST(RuleOptions, MaxNeighboursBlocksOnlyLargerStates) {
  const Layout m = Layout::moore();
  const State six = m.state_of({{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}});
  const State five = m.state_of({{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}});
  Behaviour b;
  b.max_neighbours = 5;
  const RuleSet limited(m, ActionSpace::moore(), {}, b);
  const RuleSet base = no_desired();
  ASSERT_NE(base.actions_of(six), 0u);
  ASSERT_NE(base.actions_of(five), 0u);
  EXPECT_EQ(limited.actions_of(six), 0u);
  EXPECT_EQ(limited.actions_of(five), base.actions_of(five));
  for (State s = 1; s <= 255; ++s)
    EXPECT_EQ(limited.actions_of(s), std::popcount(s) > 5 ? 0u : base.actions_of(s)) << s;
}

TEST(RuleOptions, RequireCardinalRemovesDiagonalOnlyGroups) {
  const Layout m = Layout::moore();
  const ActionSpace a = ActionSpace::moore();
  const State north = m.state_of({{0, 1}});
  const ActionMask N = 1u << 0, NE = 1u << 1, E = 1u << 2, W = 1u << 6, NW = 1u << 7;
  EXPECT_EQ(no_desired().actions_of(north), NE | E | W | NW);
  Behaviour b;
  b.require_cardinal = true;
  b.exempt = std::vector<State>{};
  const RuleSet cardinal(m, a, {}, b);
  // After E the group {N, mover at E} is joined only diagonally: removed. NE and NW stay.
  EXPECT_EQ(cardinal.actions_of(north), NE | NW);
  // Exempting the state restores its actions.
  b.exempt = std::vector<State>{north};
  const RuleSet exempted(m, a, {}, b);
  EXPECT_EQ(exempted.actions_of(north), NE | E | W | NW);
  (void)N;
}

TEST(RuleOptions, Alt3ExemptsState162ByDefault) {
  const Layout m = Layout::moore();
  const RuleSet alt2 = no_desired("moore", "alt2");
  const RuleSet alt3 = no_desired("moore", "alt3");
  EXPECT_EQ(alt3.exempt(), std::vector<State>{162});
  EXPECT_EQ(alt3.actions_of(162), alt2.actions_of(162));
  Behaviour none = Behaviour::from_preset("alt3");
  none.exempt = std::vector<State>{};
  const RuleSet alt3_none(m, ActionSpace::moore(), {}, none);
  // Without the exemption the move SE is removed: W keeps only a diagonal link to N.
  const ActionMask SE = 1u << 3;
  EXPECT_TRUE(alt2.actions_of(162) & SE);
  EXPECT_FALSE(alt3_none.actions_of(162) & SE);
  // Every other state is the same with or without the exemption of 162.
  for (State s = 1; s <= 255; ++s)
    if (s != 162) {
      EXPECT_EQ(alt3.actions_of(s), alt3_none.actions_of(s)) << s;
    }
}

TEST(RuleOptions, PresetsComposeAsTheSpecSays) {
  const auto alt4 = Behaviour::from_preset("alt4");
  EXPECT_TRUE(alt4.no_repeat);
  EXPECT_TRUE(alt4.require_cardinal);
  EXPECT_EQ(alt4.max_neighbours, 4);
  EXPECT_FALSE(Behaviour::from_preset("baseline").no_repeat);
  EXPECT_TRUE(Behaviour::from_preset("alt1").no_repeat);
  EXPECT_EQ(Behaviour::from_preset("alt2").max_neighbours, 5);
  EXPECT_FALSE(Behaviour::from_preset("alt2").require_cardinal);
  EXPECT_THROW(Behaviour::from_preset("alt5"), InputError);
  // A rule given on top of a preset shows in its label.
  auto b = Behaviour::from_preset("alt3");
  b.max_neighbours = 4;
  EXPECT_EQ(b.label(), "alt3+max-neighbours=4");
  // alt3 with max-neighbours 4 is alt4 but for the preset name.
  const RuleSet r1(Layout::moore(), ActionSpace::moore(), {3, 28}, b);
  const RuleSet r2(Layout::moore(), ActionSpace::moore(), {3, 28}, alt4);
  for (State s = 1; s <= 255; ++s) EXPECT_EQ(r1.actions_of(s), r2.actions_of(s));
}

TEST(RuleOptions, ExemptIdsAreChecked) {
  Behaviour b = Behaviour::from_preset("alt3");
  b.exempt = std::vector<State>{300};
  EXPECT_THROW(RuleSet(Layout::moore(), ActionSpace::moore(), {}, b), InputError);
  // The default exemption follows the layout: N, E, W is 1101b = 13 for vonneumann.
  EXPECT_EQ(default_exempt_states(Layout::von_neumann()), std::vector<State>{13});
}

TEST(RuleTable, SwarmulatorRoundTripIsExact) {
  const auto desired = desired_of("..#..\n.###.\n#####\n");
  for (const auto& preset : Behaviour::preset_names()) {
    const RuleSet rules(Layout::moore(), ActionSpace::moore(), desired, Behaviour::from_preset(preset));
    const std::string text = write_swarmulator_table(rules);
    const auto table = parse_swarmulator_table(text, "t", rules.layout(), rules.actions());
    const RuleSet back = RuleSet::from_table(rules.layout(), rules.actions(), desired, table);
    for (State s = 1; s <= 255; ++s) ASSERT_EQ(back.actions_of(s), rules.actions_of(s)) << preset << " " << s;
    EXPECT_EQ(write_swarmulator_table(back), text);
  }
}

TEST(RuleTable, SwarmulatorLinesAreIdThenActions) {
  const RuleSet rules = no_desired();
  const std::string text = write_swarmulator_table(rules);
  // State 128 (only N): actions NE=1, E=2, W=6, NW=7.
  EXPECT_NE(text.find("\n128 1 2 6 7\n"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 231);
}

TEST(RuleTable, BadTablesNameLineAndColumn) {
  const Layout m = Layout::moore();
  const ActionSpace a = ActionSpace::moore();
  auto message = [&](const std::string& text) {
    try {
      parse_swarmulator_table(text, "f.txt", m, a);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("3 1\n256 0\n"), "f.txt:2:1: state id 256 does not exist in layout moore (1 to 255)");
  EXPECT_EQ(message("3 9\n"), "f.txt:1:3: action 9 does not exist (0 to 7)");
  EXPECT_EQ(message("3 1\n3 2\n"), "f.txt:2:1: state 3 is listed twice");
  EXPECT_EQ(message("3 x\n"), "f.txt:1:3: expected a whole number");
  EXPECT_EQ(message("7\n"), "f.txt:1:1: state 7 has no actions (leave such states out)");
  // No rule line at all: an empty file, or a pattern whose rows read as comments.
  EXPECT_EQ(message("").rfind("f.txt: no rule lines: not a swarmulator rule table", 0), 0u) << message("");
  EXPECT_EQ(message("##\n##\n").rfind("f.txt: no rule lines", 0), 0u);
  EXPECT_EQ(message("..#..\n.###.\n"), "f.txt:1:1: expected a whole number");
  // A byte-order mark at the start is skipped.
  EXPECT_EQ(parse_swarmulator_table("\xEF\xBB\xBF" "3 1\n", "f.txt", m, a).size(), 1u);
}

TEST(Rules, LargeLayoutComputedOnDemandMatchesTable) {
  // moore:3 (48 links) is not tabulated; its ring-1-only states must behave like moore's
  // as far as separation within ring 1 is concerned: check the API works and is consistent.
  const RuleSet r3 = no_desired("moore:3");
  EXPECT_FALSE(r3.tabulated());
  const Layout& l = r3.layout();
  const State north_only = l.bit(0);
  // N only: the mover must stay linked to N; in moore:3 every cell within distance 3 of N is linked.
  EXPECT_EQ(std::popcount(r3.actions_of(north_only)), 7);
}
