// The survey of docs/no-north.md, pinned: which condition of the local proof fails only
// without North for every bundled pattern and preset (and which turns cause it), and the
// uniqueness answers the page draws (docs/method.md §6, §7, §10).
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "global/global_analysis.hpp"
#include "proof/local_proof.hpp"
#include "proof/north_comparison.hpp"
#include "rules/rule_set.hpp"
#include "unique/uniqueness.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using swarmform::testing::source_path;

namespace {

const std::vector<std::string> kPatterns{"block2x5", "diagonal3",  "hexagon",    "line5",     "ring8",    "square4",
                                         "t12",      "triangle16", "triangle25", "triangle4", "triangle9"};
const std::vector<std::string> kPresets{"baseline", "alt1", "alt2", "alt3", "alt4"};

Pattern bundled(const std::string& name) {
  return load_pattern_file(source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

RuleSet rules_for(const Pattern& p, const std::string& variant, bool no_north) {
  Behaviour b = Behaviour::from_preset(variant);
  b.no_north = no_north;
  return RuleSet(Layout::moore(), ActionSpace::moore(), p.desired_states(Layout::moore()), b);
}

}  // namespace

TEST(NoNorthSurvey, ConditionsThatFailOnlyWithoutNorthAndTheirTurns) {
  // docs/no-north.md: Lemma 2 (2) for hexagon under baseline, alt1, alt2 (turns by 90 and 270
  // degrees), Lemma 2 (1) for t12 under baseline and alt1 (each of the three turns) and for
  // block2x5 under every preset (turns by 90 and 270 degrees); condition 2 with them where it
  // held with North; nothing else anywhere.
  using Expected = std::map<std::string, std::vector<int>>;  // condition -> causing turns
  const Expected hexagon{{"lemma2.2", {1, 3}}, {"theorem.2", {1, 3}}};
  const Expected t12{{"lemma2.1", {1, 2, 3}}, {"theorem.2", {1, 2, 3}}};
  const Expected block{{"lemma2.1", {1, 3}}, {"theorem.2", {1, 3}}};
  const Expected block_l2_2{{"lemma2.1", {1, 3}}};  // alt3/alt4: condition 2 fails with North (Lemma 2 (2))
  const std::map<std::pair<std::string, std::string>, Expected> expected{
      {{"hexagon", "baseline"}, hexagon}, {{"hexagon", "alt1"}, hexagon}, {{"hexagon", "alt2"}, hexagon},
      {{"t12", "baseline"}, t12},         {{"t12", "alt1"}, t12},
      {{"block2x5", "baseline"}, block},  {{"block2x5", "alt1"}, block},  {{"block2x5", "alt2"}, block},
      {{"block2x5", "alt3"}, block_l2_2}, {{"block2x5", "alt4"}, block_l2_2}};
  int cases = 0;
  for (const auto& name : kPatterns)
    for (const auto& v : kPresets) {
      const RuleSet nn = rules_for(bundled(name), v, true);
      const auto without = swarmform::proof::prove(nn);
      const auto cmp = swarmform::proof::compare_with_north(nn, without);
      EXPECT_FALSE(without.proven) << name << " " << v;
      EXPECT_FALSE(cmp.proven_with_north) << name << " " << v;
      Expected found;
      for (const auto& c : cmp.conditions)
        if (c.fails_only_without_north) {
          EXPECT_TRUE(c.turns_checked) << name << " " << v << " " << c.id;
          found[c.id] = c.causing_turns;
        }
      const auto it = expected.find({name, v});
      EXPECT_EQ(found, it == expected.end() ? Expected{} : it->second) << name << " " << v;
      ++cases;
    }
  EXPECT_EQ(cases, 55);
}

TEST(NoNorthSurvey, CausingTurnIsReallyACause) {
  // The cause, checked from outside: hexagon baseline with North plus the pattern's states
  // turned by 90 degrees alone already fails Lemma 2 (2); turned by 180 degrees alone it holds.
  const Pattern p = bundled("hexagon");
  const Layout L = Layout::moore();
  for (int k : {1, 2, 3}) {
    std::vector<State> desired = p.desired_states(L);
    for (State s : p.desired_states(L)) desired.push_back(turn_state(L, s, k));
    const RuleSet one_turn(L, ActionSpace::moore(), desired, Behaviour::from_preset("baseline"));
    const auto report = swarmform::proof::prove(one_turn);
    EXPECT_EQ(report.get("lemma2.2").verdict == swarmform::proof::Verdict::fails, k != 2) << k;
  }
}

TEST(NoNorthSurvey, PatternsThatLoseUniquenessWithoutNorth) {
  // docs/no-north.md: unique with North, not without, with these many classes (the pattern's
  // included) and arrangements up to translation.
  struct Case {
    std::string name, preset;
    std::uint64_t classes, fixed;
  };
  const std::vector<Case> lose{{"hexagon", "alt4", 2, 4},     {"t12", "baseline", 15, 49},
                               {"t12", "alt2", 19, 61},       {"triangle25", "baseline", 2, 5},
                               {"triangle9", "alt3", 12, 40}, {"triangle9", "alt4", 12, 40}};
  for (const auto& c : lose) {
    const Pattern p = bundled(c.name);
    const auto with = swarmform::unique::check_uniqueness(rules_for(p, c.preset, false), p, {});
    const auto without = swarmform::unique::check_uniqueness(rules_for(p, c.preset, true), p, {});
    EXPECT_EQ(with.outcome, swarmform::unique::UniqueOutcome::desired_unique) << c.name << " " << c.preset;
    EXPECT_EQ(without.outcome, swarmform::unique::UniqueOutcome::desired_with_others) << c.name << " " << c.preset;
    EXPECT_EQ(without.count, c.classes) << c.name << " " << c.preset;
    EXPECT_EQ(without.fixed_count, c.fixed) << c.name << " " << c.preset;
  }
  // And some that survive: unique both ways.
  for (const auto& [name, preset] : std::vector<std::pair<std::string, std::string>>{
           {"triangle4", "alt4"}, {"triangle9", "alt2"}, {"square4", "alt3"}, {"triangle16", "alt1"},
           {"block2x5", "alt2"}}) {
    const Pattern p = bundled(name);
    const auto without = swarmform::unique::check_uniqueness(rules_for(p, preset, true), p, {});
    EXPECT_EQ(without.outcome, swarmform::unique::UniqueOutcome::desired_unique) << name << " " << preset;
    EXPECT_EQ(without.count, 1u) << name << " " << preset;
  }
}

TEST(NoNorthSurvey, Triangle4Alt3LivelocksOnlyWithoutNorth) {
  // docs/no-north.md: 14 of the 34 classes cannot reach the triangle under alt3 without North,
  // ending in one livelock class of 8; with North every arrangement reaches it.
  const Pattern p = bundled("triangle4");
  swarmform::global::GlobalOptions o;
  o.expected_steps = false;
  const auto with = swarmform::global::run_global_analysis(rules_for(p, "alt3", false), p, o);
  const auto without = swarmform::global::run_global_analysis(rules_for(p, "alt3", true), p, o);
  EXPECT_TRUE(with.all_reach());
  EXPECT_FALSE(without.all_reach());
  EXPECT_EQ(without.graph->node_count(), 34u);
  EXPECT_EQ(without.reach.unreachable, 14u);
  ASSERT_EQ(without.reach.bottom_classes.size(), 1u);
  EXPECT_EQ(without.reach.bottom_classes[0].size, 8u);
  EXPECT_FALSE(without.reach.bottom_classes[0].deadlock());
  EXPECT_TRUE(without.pattern_only_static());
}
