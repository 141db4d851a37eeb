// The alt4c behaviour (docs/rules.md, "alt4c: cardinal-connected") and --exempt auto
// (docs/rules.md, "Exempt until unique"): the rule against an independent flood fill over
// cells, and the exemption search against the uniqueness search it composes.
#include <algorithm>
#include <bit>
#include <set>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "support/input_error.hpp"
#include "unique/auto_exempt.hpp"
#include "unique/uniqueness.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;
using swarmform::testing::run_cli;

namespace {

Pattern bundled(const std::string& name) {
  return load_pattern_file(swarmform::testing::source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

// Pieces of a set of cells under N/E/S/W adjacency, by a plain flood fill.
int pieces_of(const std::vector<Cell>& cells) {
  std::set<Cell> left(cells.begin(), cells.end());
  int pieces = 0;
  while (!left.empty()) {
    std::vector<Cell> stack{*left.begin()};
    left.erase(left.begin());
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (Offset d : {Offset{1, 0}, Offset{-1, 0}, Offset{0, 1}, Offset{0, -1}}) {
        auto it = left.find(c + d);
        if (it == left.end()) continue;
        stack.push_back(*it);
        left.erase(it);
      }
    }
    ++pieces;
  }
  return pieces;
}

// The local group after action a of a robot in state s: the neighbours and the mover's target.
std::vector<Cell> group_after(const RuleSet& r, State s, int a) {
  std::vector<Cell> cells;
  for (int k = 0; k < r.layout().size(); ++k)
    if (s & r.layout().bit(k)) cells.push_back(Cell{0, 0} + r.layout().offset(k));
  cells.push_back(Cell{0, 0} + r.actions().move(a));
  return cells;
}

}  // namespace

TEST(Alt4c, EveryRowKeepsExactlyTheMovesThatLeaveTheGroupInOnePiece) {
  const Pattern p = bundled("triangle9");
  const Layout L = Layout::moore();
  const RuleSet c(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt4c"));
  Behaviour loose = Behaviour::from_preset("alt4c");
  loose.cardinal_connected = false;
  loose.require_cardinal = false;
  const RuleSet safe(L, ActionSpace::moore(), p.desired_states(L), loose);  // Q_safe and the neighbour limit
  const RuleSet alt4(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt4"));
  const auto exempt = c.exempt();
  int checked_exempt = 0;
  for (State s = 1; s <= L.full_mask(); ++s) {
    ActionMask expected = 0;
    const bool is_exempt = std::binary_search(exempt.begin(), exempt.end(), s);
    int fewest = 1 << 20;
    for (ActionMask m = safe.actions_of(s); m; m &= m - 1) fewest = std::min(fewest, pieces_of(group_after(c, s, std::countr_zero(m))));
    for (ActionMask m = safe.actions_of(s); m; m &= m - 1) {
      const int a = std::countr_zero(m);
      const int pieces = pieces_of(group_after(c, s, a));
      if (is_exempt ? pieces == fewest : pieces == 1) expected |= ActionMask{1} << a;
    }
    EXPECT_EQ(c.actions_of(s), expected) << "state " << s;
    // A stricter reading of alt4: never an action alt4 does not have.
    EXPECT_EQ(c.actions_of(s) & ~alt4.actions_of(s), 0u) << "state " << s;
    checked_exempt += is_exempt && safe.actions_of(s) != 0;
  }
  EXPECT_EQ(checked_exempt, 1);  // 162 (N, E, W) is the default exemption and has safe moves
  // 162 = N, E, W keeps only NE and NW: each leaves two pieces, every other move more.
  std::set<std::string> labels;
  for (ActionMask m = c.actions_of(162); m; m &= m - 1) labels.insert(c.actions().label(std::countr_zero(m)));
  EXPECT_EQ(labels, (std::set<std::string>{"NE", "NW"}));
}

TEST(Alt4c, TheTriangleTableHas76ActiveStatesAsTheAuthorsShippedTable) {
  // The authors' shipped triangle9 table lists 76 states (docs/rules.md compares it row by row).
  const Pattern p = bundled("triangle9");
  const Layout L = Layout::moore();
  const RuleSet c(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt4c"));
  const RuleSet a(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt4"));
  EXPECT_EQ(c.states_of_class(StateClass::active).size(), 76u);
  EXPECT_EQ(a.states_of_class(StateClass::active).size(), 100u);
}

TEST(AutoExempt, GrowsTheListUntilTheTriangleIsUnique) {
  const Pattern p = bundled("triangle9");
  const Layout L = Layout::moore();
  const RuleSet c(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt4c"));
  const auto before = check_uniqueness(c, p, {});
  ASSERT_EQ(before.outcome, UniqueOutcome::desired_with_others);  // alt4c alone is not unique
  const AutoExemptResult found = auto_exempt(c, p);
  ASSERT_TRUE(found.unique);
  EXPECT_EQ(found.exempt.front(), 162u);  // the behaviour's own list comes first
  EXPECT_GT(found.exempt.size(), 1u);
  EXPECT_EQ(found.rounds, static_cast<int>(found.exempt.size()));  // one search per added state, plus the last
  Behaviour b = Behaviour::from_preset("alt4c");
  b.exempt = found.exempt;
  const RuleSet after(L, ActionSpace::moore(), p.desired_states(L), b);
  EXPECT_EQ(check_uniqueness(after, p, {}).outcome, UniqueOutcome::desired_unique);
  // Each added state is one that was blocked and occurs in an arrangement the search had found.
  for (std::size_t k = 1; k < found.exempt.size(); ++k) {
    EXPECT_FALSE(c.is_active(found.exempt[k]));
    EXPECT_TRUE(after.is_active(found.exempt[k]));
  }
  // Without the last added state the pattern is not unique (nothing was added needlessly at the end).
  Behaviour shorter = b;
  shorter.exempt->pop_back();
  EXPECT_NE(check_uniqueness(RuleSet(L, ActionSpace::moore(), p.desired_states(L), shorter), p, {}).outcome,
            UniqueOutcome::desired_unique);
}

TEST(AutoExempt, AlreadyUniqueRulesAreLeftAloneAndRulesWithoutAnExemptionListAreRejected) {
  const Pattern p = bundled("triangle4");
  const Layout L = Layout::moore();
  const RuleSet a(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt4"));
  ASSERT_EQ(check_uniqueness(a, p, {}).outcome, UniqueOutcome::desired_unique);
  const auto found = auto_exempt(a, p);
  EXPECT_TRUE(found.unique);
  EXPECT_EQ(found.rounds, 1);
  EXPECT_EQ(found.exempt, a.exempt());
  const RuleSet base(L, ActionSpace::moore(), p.desired_states(L), Behaviour::from_preset("alt2"));
  EXPECT_THROW(auto_exempt(base, p), swarmform::support::InputError);
}

TEST(AutoExempt, TheCliResolvesAutoAndRecordsTheList) {
  const auto r = run_cli("unique triangle9 --variant alt4c --exempt auto");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--exempt auto: 162,"), std::string::npos) << r.err;
  const auto plain = run_cli("unique triangle9 --variant alt4c");
  EXPECT_EQ(plain.exit_code, 1) << plain.err;  // other all-static arrangements exist
  const auto bad = run_cli("unique triangle9 --variant alt4c --exempt 9999");
  EXPECT_EQ(bad.exit_code, 2);
}
