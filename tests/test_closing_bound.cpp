// The closing bound of the uniqueness search (docs/unique.md, "The closing bound"): the
// smallest cap by hand, and the search with the bound against the same search without it
// (the slower method whose exactness the brute-force tests establish), where it cuts much.
#include <string>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/cap_bound.hpp"
#include "unique/static_set.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;

namespace {

StaticSet preset_statics(const std::string& pattern, const std::string& preset) {
  const Layout moore = Layout::moore();
  const auto file = load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + pattern + ".txt", moore);
  const RuleSet rules(moore, ActionSpace::moore(), file.pattern.desired_states(moore), Behaviour::from_preset(preset));
  return StaticSet::from_rules(rules);
}

// Moore state of the given links (0 = N ... 7 = NW).
State links(std::initializer_list<int> ks) {
  State s = 0;
  for (int k : ks) s |= Layout::moore().bit(k);
  return s;
}

}  // namespace

TEST(ClosingBound, SmallestCapByHand) {
  const Layout moore = Layout::moore();
  // Every state static: one robot next to f is a cap.
  EXPECT_EQ(smallest_cap(moore, StaticSet::all(moore), 5), 1);
  // Only the full state: no finite cap (the cap's outermost robot misses neighbours).
  EXPECT_EQ(smallest_cap(moore, StaticSet::from_ids(moore, {links({0, 1, 2, 3, 4, 5, 6, 7})}), 4), 5);
  // Only the corners of a 2 x 2 block (three links each): f and three robots make the block.
  const State corners[] = {links({2, 3, 4}), links({4, 5, 6}), links({6, 7, 0}), links({0, 1, 2})};
  EXPECT_EQ(smallest_cap(moore, StaticSet::from_ids(moore, {corners[0], corners[1], corners[2], corners[3]}), 5), 3);
  // Two of the corners only (the block's west or east half): no 2 x 2 block closes, nor
  // anything else of at most 5.
  EXPECT_EQ(smallest_cap(moore, StaticSet::from_ids(moore, {corners[0], corners[1]}), 5), 6);
  // A single link pointing back at f (E: the robot west of ... has f to its east).
  EXPECT_EQ(smallest_cap(moore, StaticSet::from_ids(moore, {links({2})}), 5), 1);
}

TEST(ClosingBound, SameArrangementsInTheSameOrderWithFewerNodes) {
  const Layout moore = Layout::moore();
  for (const char* preset : {"alt3", "alt4"}) {
    const StaticSet statics = preset_statics("triangle16", preset);
    ArrangementSearchOptions with, without;
    without.closing_bound = false;
    const auto a = search_arrangements(moore, statics, 16, nullptr, with);
    const auto b = search_arrangements(moore, statics, 16, nullptr, without);
    EXPECT_EQ(a.count, b.count) << preset;
    EXPECT_GT(a.count, 1000u) << preset;  // 2072 and 2196 (docs/unique.md)
    ASSERT_EQ(a.arrangements.size(), b.arrangements.size()) << preset;
    for (std::size_t i = 0; i < a.arrangements.size(); ++i)
      ASSERT_EQ(a.arrangements[i].cells(), b.arrangements[i].cells()) << preset << " #" << i;
    // It cuts: about a quarter of the nodes remain.
    EXPECT_LT(a.nodes * 2, b.nodes) << preset << ": " << a.nodes << " against " << b.nodes;
  }
}

TEST(ClosingBound, SameCountsOnAllStaticAndThinSets) {
  const Layout moore = Layout::moore();
  // All static (cap 1): polyplets of 9; and the corners-only set above (no cap up to 5) at 12.
  struct Case {
    StaticSet statics;
    std::size_t robots;
  };
  const State corners[] = {links({2, 3, 4}), links({4, 5, 6}), links({6, 7, 0}), links({0, 1, 2})};
  const Case cases[] = {{StaticSet::all(moore), 9},
                        {StaticSet::from_ids(moore, {corners[0], corners[1], corners[2], corners[3]}), 12},
                        {preset_statics("triangle9", "alt3"), 12},
                        {preset_statics("hexagon", "alt4"), 11}};
  for (const auto& c : cases) {
    ArrangementSearchOptions with, without;
    without.closing_bound = false;
    const auto a = search_arrangements(moore, c.statics, c.robots, nullptr, with);
    const auto b = search_arrangements(moore, c.statics, c.robots, nullptr, without);
    EXPECT_EQ(a.count, b.count) << c.robots;
    EXPECT_LE(a.nodes, b.nodes) << c.robots;
  }
}
