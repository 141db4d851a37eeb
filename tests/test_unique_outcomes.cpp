// The four outcomes of the uniqueness check on static sets small enough to solve by hand,
// and the match matrices (paper, section 5.1) on hand-checkable states.
#include <algorithm>
#include <limits>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "unique/match_matrices.hpp"
#include "unique/unique_output.hpp"
#include "unique/uniqueness.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;

namespace {

// moore ids: N=128 NE=64 E=32 SE=16 S=8 SW=4 W=2 NW=1.
constexpr State N = 128, E = 32, S = 8, W = 2;

const Pattern kVerticalPair({{0, 0}, {0, 1}});

UniqueSearchResult check(const std::vector<State>& ids, const Pattern& desired, std::size_t robots = 0) {
  const Layout moore = Layout::moore();
  UniqueSearchOptions o;
  o.robots = robots;
  return check_uniqueness(moore, StaticSet::from_ids(moore, ids), &desired, o);
}

}  // namespace

TEST(UniqueOutcome, NoPatternPossible) {
  // Only "a neighbour to the East": the East neighbour would need one too, for ever.
  const auto r = check({E}, kVerticalPair);
  EXPECT_EQ(r.count, 0u);
  EXPECT_EQ(r.outcome, UniqueOutcome::no_pattern);
  EXPECT_STREQ(to_string(r.outcome), "no pattern possible");
}

TEST(UniqueOutcome, OnlyUndesiredPatterns) {
  // East-only and West-only: the horizontal pair is the one arrangement; we wanted vertical.
  const auto r = check({E, W}, kVerticalPair);
  EXPECT_EQ(r.count, 1u);
  EXPECT_FALSE(r.desired_found);
  EXPECT_EQ(r.outcome, UniqueOutcome::only_undesired);
  ASSERT_EQ(r.arrangements.size(), 1u);
  EXPECT_EQ(r.arrangements[0], Pattern({{0, 0}, {1, 0}}));
}

TEST(UniqueOutcome, DesiredWithOthers) {
  const auto r = check({E, W, N, S}, kVerticalPair);
  EXPECT_EQ(r.count, 2u);
  EXPECT_TRUE(r.desired_found);
  EXPECT_EQ(r.outcome, UniqueOutcome::desired_with_others);
  EXPECT_STREQ(to_string(r.outcome), "desired pattern possible (with others)");
}

TEST(UniqueOutcome, DesiredUnique) {
  const auto r = check({N, S}, kVerticalPair);
  EXPECT_EQ(r.count, 1u);
  EXPECT_EQ(r.outcome, UniqueOutcome::desired_unique);
  EXPECT_STREQ(to_string(r.outcome), "desired pattern possible and unique");
}

TEST(UniqueOutcome, LineOfThreeByHand) {
  // {E, W, E+W}: exactly one horizontal line of each length; with 3 robots only ###.
  const Pattern line({{0, 0}, {1, 0}, {2, 0}});
  const auto r = check({E, W, E | W}, line);
  EXPECT_EQ(r.count, 1u);
  EXPECT_EQ(r.outcome, UniqueOutcome::desired_unique);
  // With 4 robots the line of 4 is the only arrangement, and it is not the desired one.
  const auto r4 = check({E, W, E | W}, line, 4);
  EXPECT_EQ(r4.count, 1u);
  EXPECT_EQ(r4.outcome, UniqueOutcome::only_undesired);
}

TEST(UniqueOutcome, RuleSetEntryUsesStaticStatesOfTheRules) {
  const Layout moore = Layout::moore();
  const auto tri = load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/triangle9.txt", moore).pattern;
  const RuleSet rules(moore, ActionSpace::for_layout(moore), tri.desired_states(moore), Behaviour::from_preset("baseline"));
  const auto r = check_uniqueness(rules, tri, {});
  EXPECT_TRUE(r.desired_found);
  EXPECT_EQ(r.count, 1u);
  EXPECT_EQ(r.outcome, UniqueOutcome::desired_unique);
  // The desired pattern itself is always among the arrangements when its states are static.
  ASSERT_FALSE(r.arrangements.empty());
  EXPECT_EQ(r.arrangements[0], tri);
}

TEST(UniqueOutcome, TimeLimitMakesTheResultIncomplete) {
  const Layout moore = Layout::moore();
  UniqueSearchOptions o;
  o.robots = 12;
  o.max_seconds = 0.05;
  o.max_kept = 0;
  const auto r = check_uniqueness(moore, StaticSet::all(moore), nullptr, o);
  EXPECT_FALSE(r.complete);  // there are about 2.5e8 polyplets of 12
  EXPECT_GT(r.count, 0u);
}

TEST(MatchMatrices, HandCheckedPairs) {
  const Layout moore = Layout::moore();
  // E-only matches W-only along E (l3); W-only matches E-only along W (l7).
  EXPECT_TRUE(states_match(moore, E, W, 2));
  EXPECT_TRUE(states_match(moore, W, E, 6));
  EXPECT_FALSE(states_match(moore, E, E, 2));  // the neighbour would have to see us
  EXPECT_TRUE(states_match(moore, N, S, 0));
  // N+E (160) with an S-only robot at N: the East robot stands at that robot's SE, which
  // it says is empty: no match. With S+SE (24) it matches.
  EXPECT_FALSE(states_match(moore, N | E, S, 0));
  EXPECT_TRUE(states_match(moore, N | E, S | 16, 0));
  EXPECT_FALSE(states_match(moore, N | E, S | 16, 2));  // at E it would have to see us at W

  const auto m = match_matrices(moore, StaticSet::from_ids(moore, {E, W, N, S}));
  ASSERT_EQ(m.states, (std::vector<State>{W, S, E, N}));
  // rows/columns in id order: 2 (W), 8 (S), 32 (E), 128 (N)
  EXPECT_EQ(m.links[0][2], (std::vector<int>{6}));  // W-only sees E-only along l7
  EXPECT_EQ(m.links[2][0], (std::vector<int>{2}));
  EXPECT_EQ(m.links[3][1], (std::vector<int>{0}));  // N-only sees S-only along l1
  EXPECT_EQ(m.count[0][0], 0);
  EXPECT_EQ(m.count[0][1], 0);
  EXPECT_EQ(links_label(m.links[0][2]), "l7");
}

TEST(MatchMatrices, SymmetricLayoutGivesOppositeLinks) {
  // Paper: if s_i matches s_j along l, then s_j matches s_i along the opposite link.
  const Layout moore = Layout::moore();
  const auto tri = load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/triangle9.txt", moore).pattern;
  const RuleSet rules(moore, ActionSpace::for_layout(moore), tri.desired_states(moore), Behaviour::from_preset("baseline"));
  const auto m = match_matrices(moore, StaticSet::from_rules(rules));
  std::size_t entries = 0;
  for (std::size_t i = 0; i < m.states.size(); ++i)
    for (std::size_t j = 0; j < m.states.size(); ++j) {
      EXPECT_EQ(m.count[i][j], m.count[j][i]);
      for (int k : m.links[i][j]) {
        const int back = moore.link_of(-moore.offset(k));
        EXPECT_NE(std::find(m.links[j][i].begin(), m.links[j][i].end(), back), m.links[j][i].end());
        ++entries;
      }
    }
  EXPECT_GT(entries, 0u);
}

// The JSON written one counter-example at a time is the document unique_report_json gives,
// byte for byte: with every counter-example, with some, with none, and up to turns.
TEST(UniqueReportJson, WrittenInPiecesEqualsTheWholeDocument) {
  const Layout moore = Layout::moore();
  const StaticSet all = StaticSet::all(moore);
  const Pattern line({{0, 0}, {1, 0}, {2, 0}, {3, 0}});
  for (bool turns : {false, true}) {
    UniqueSearchOptions o;
    o.robots = 4;
    o.up_to_turns = turns;
    const UniqueSearchResult result = check_uniqueness(moore, all, &line, o);
    ASSERT_GT(result.arrangements.size(), 10u);
    UniqueReport report;
    report.layout = &moore;
    report.desired = &line;
    report.pattern_source = "line";
    report.static_source = "--all-static";
    report.statics = &all;
    report.robots = 4;
    report.result = &result;
    for (std::size_t listed : {std::numeric_limits<std::size_t>::max(), std::size_t{3}, std::size_t{1}, std::size_t{0}}) {
      std::string pieces;
      std::size_t calls = 0;
      write_unique_report_json(report, listed, [&](std::string_view p) {
        pieces += p;
        ++calls;
      });
      const auto whole = unique_report_json(report, listed);
      EXPECT_EQ(pieces, whole.dump(2)) << listed << (turns ? " up to turns" : "");
      EXPECT_EQ(whole["counter_examples"].size(), std::min(listed, result.arrangements.size() - 1)) << listed;
      EXPECT_EQ(whole["counter_examples_listed"], whole["counter_examples"].size()) << listed;
      const std::size_t n = whole["counter_examples"].size();
      if (n > 1) {
        EXPECT_GT(calls, n) << listed;  // not one string: a piece per counter-example
      }
    }
  }
}
