// Counting the all-static arrangements by rows (docs/unique.md, "Counting by rows") against
// fixed-polyplet counts, the brute-force enumerator and the depth-first search, which lists
// every arrangement (and so their widths).
#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "support/input_error.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/row_transfer_count.hpp"
#include "unique_brute_force.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;
using swarmform::testing::all_polyplets;
using swarmform::testing::random_static_subset;

namespace {

std::uint64_t by_rows(const Layout& layout, const StaticSet& statics, std::size_t n, int threads = 1) {
  RowCountOptions o;
  o.threads = threads;
  return count_arrangements_by_rows(layout, statics, n, o).count;
}

Pattern bundled(const std::string& name, const Layout& layout) {
  return load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + name + ".txt", layout).pattern;
}

StaticSet preset_statics(const Layout& layout, const std::string& pattern, const std::string& preset) {
  return StaticSet::from_rules(RuleSet(layout, ActionSpace::for_layout(layout), bundled(pattern, layout).desired_states(layout),
                                       Behaviour::from_preset(preset)));
}

// What the row count reports, tallied from a list of arrangements: by width up to `split`, the
// wider ones by height up to `tall`, and the ones wider and taller; or, by the shorter side,
// by width the ones at least as tall as wide and by height the wider ones.
struct Tally {
  std::vector<std::uint64_t> by_width, wide_by_height;
  std::uint64_t wide_and_tall = 0;
};
Tally tally(const std::vector<Pattern>& arrangements, std::size_t n, int split, int tall) {
  Tally t;
  t.by_width.assign(static_cast<std::size_t>(split) + 1, 0);
  t.wide_by_height.assign(static_cast<std::size_t>(split) < n ? static_cast<std::size_t>(tall) + 1 : 0, 0);
  for (const auto& p : arrangements) {
    const int w = p.width(), h = p.height();
    if (w <= split) ++t.by_width[static_cast<std::size_t>(w)];
    else if (h <= tall) ++t.wide_by_height[static_cast<std::size_t>(h)];
    else ++t.wide_and_tall;
  }
  return t;
}
Tally tally_by_shorter_side(const std::vector<Pattern>& arrangements, std::size_t n) {
  Tally t;
  t.by_width.assign(n + 1, 0);
  t.wide_by_height.assign(n + 1, 0);
  for (const auto& p : arrangements) {
    const auto w = static_cast<std::size_t>(p.width()), h = static_cast<std::size_t>(p.height());
    ++(h >= w ? t.by_width[w] : t.wide_by_height[h]);
  }
  return t;
}

void expect_parts(const RowCountResult& rows, const std::vector<Pattern>& arrangements, std::size_t n,
                  const std::string& what) {
  const Tally t = rows.shorter_side ? tally_by_shorter_side(arrangements, n)
                                    : tally(arrangements, n, rows.split_width, rows.split_height);
  const std::string where = what + " N=" + std::to_string(n) + " split " +
                            (rows.shorter_side ? std::string("by the shorter side")
                                               : std::to_string(rows.split_width) + "/" + std::to_string(rows.split_height));
  EXPECT_EQ(rows.by_width, t.by_width) << where;
  EXPECT_EQ(rows.wide_by_height, t.wide_by_height) << where;
  EXPECT_EQ(rows.wide_and_tall, t.wide_and_tall) << where;
  EXPECT_EQ(rows.count, arrangements.size()) << where;
}

// The row count (with the given split, 0: its own) and the brute force agree width by width,
// beyond the split height by height, and on the ones wide and tall; returns the count.
std::uint64_t expect_agree(const Layout& layout, const StaticSet& statics, std::size_t n,
                           const std::vector<Pattern>& polyplets, int split, int tall, const std::string& what) {
  RowCountOptions o;
  o.split_width = split;
  o.split_height = tall;
  const auto rows = count_arrangements_by_rows(layout, statics, n, o);
  std::vector<Pattern> slow;
  for (const auto& p : polyplets) {
    const auto states = p.states(layout);
    if (std::all_of(states.begin(), states.end(), [&](State s) { return statics.contains(s); })) slow.push_back(p);
  }
  expect_parts(rows, slow, n, what);
  return rows.count;
}

}  // namespace

TEST(RowCount, AllStaticCountsFixedPolyplets) {
  // OEIS A006770 (fixed polyplets, king-connected) and A001168 (fixed polyominoes). From N = 2:
  // a robot alone has the empty state, which is never static.
  const std::vector<std::uint64_t> king{1, 4, 20, 110, 638, 3832, 23592, 147941, 940982};
  const std::vector<std::uint64_t> rook{1, 2, 6, 19, 63, 216, 760, 2725, 9910, 36446};
  const Layout moore = Layout::moore(), vn = Layout::von_neumann();
  for (std::size_t n = 2; n <= king.size(); ++n) EXPECT_EQ(by_rows(moore, StaticSet::all(moore), n), king[n - 1]) << n;
  for (std::size_t n = 2; n <= rook.size(); ++n) EXPECT_EQ(by_rows(vn, StaticSet::all(vn), n), rook[n - 1]) << n;
}

TEST(RowCount, BruteForceAgreesWidthByWidthOnPresetStaticSets) {
  const Layout moore = Layout::moore();
  std::uint64_t total = 0;
  for (std::size_t n = 2; n <= 7; ++n) {
    const auto polyplets = all_polyplets(moore, n);
    for (const char* name : {"triangle4", "triangle9", "square4"})
      for (const char* preset : {"baseline", "alt1", "alt2", "alt3", "alt4"})
        for (auto [split, tall] : {std::pair{0, 0}, {3, 7}, {3, 2}})
          total += expect_agree(moore, preset_statics(moore, name, preset), n, polyplets, split, tall,
                                std::string(name) + "/" + preset);
  }
  EXPECT_GT(total, 0u);  // the comparison is not vacuous
}

TEST(RowCount, BruteForceAgreesOnRandomSubsetsAndOtherLayouts) {
  std::uint64_t total = 0;
  // Random subsets are not mirror-symmetric (the count without the mirror merge); the last
  // layout is not either.
  for (const char* spec : {"moore", "vonneumann", "offsets:0,1;1,0;0,-1", "offsets:0,1;1,1;1,0;-1,0;-1,-1"}) {
    const Layout layout = Layout::parse(spec);
    ASSERT_EQ(row_count_unsupported(layout, 7), "") << spec;
    for (std::size_t n = 3; n <= 7; ++n) {
      const auto polyplets = all_polyplets(layout, n);
      // Without a split; transposed from the second column on, all of them or the ones at most 2
      // tall (the rest searched); half and half; and both parts small.
      const int h = static_cast<int>(n) / 2;
      for (auto [split, tall] : {std::pair{static_cast<int>(n), 0}, {1, static_cast<int>(n)}, {1, 2}, {h, h}, {2, 3}}) {
        total += expect_agree(layout, StaticSet::all(layout), n, polyplets, split, tall, std::string(spec) + " all");
        for (unsigned seed = 1; seed <= 3; ++seed)
          total += expect_agree(layout, random_static_subset(layout, polyplets, seed == 1 ? 0.6 : 0.85, seed), n, polyplets,
                                split, tall, std::string(spec) + " random " + std::to_string(seed));
      }
    }
  }
  EXPECT_GT(total, 0u);
}

TEST(RowCount, AgreesWithTheSearchWidthByWidthOnTriangle16) {
  // The search lists every arrangement (2,072 under alt3, 2,196 under alt4: docs/unique.md).
  const Layout moore = Layout::moore();
  for (const char* preset : {"alt2", "alt3", "alt4"}) {
    const StaticSet statics = preset_statics(moore, "triangle16", preset);
    const auto search = search_arrangements(moore, statics, 16, nullptr, {});
    // Its own (by the shorter side), none, the ones wider than 5 transposed (all, or those at most 5 tall
    // with the rest searched), and a split that leaves many to the search.
    for (auto [split, tall] : {std::pair{0, 0}, {16, 0}, {5, 16}, {5, 5}, {4, 6}}) {
      RowCountOptions o;
      o.split_width = split;
      o.split_height = tall;
      expect_parts(count_arrangements_by_rows(moore, statics, 16, o), search.arrangements, 16, preset);
    }
  }
}

TEST(RowCount, SameCountForAnyThreadCount) {
  const Layout moore = Layout::moore();
  const StaticSet statics = preset_statics(moore, "triangle16", "alt4");
  const auto one = count_arrangements_by_rows(moore, statics, 14, {1});
  const auto three = count_arrangements_by_rows(moore, statics, 14, {3});
  EXPECT_GT(one.count, 0u);
  EXPECT_EQ(one.count, three.count);
  EXPECT_EQ(one.by_width, three.by_width);
  EXPECT_EQ(one.wide_by_height, three.wide_by_height);
  EXPECT_EQ(one.wide_and_tall, three.wide_and_tall);
  EXPECT_EQ(one.states, three.states);
  EXPECT_TRUE(one.shorter_side);  // the default: by the shorter side, none searched
  EXPECT_GT(one.wide_by_height[6], 0u);
  EXPECT_EQ(one.wide_and_tall, 0u);
  EXPECT_EQ(one.search_nodes, 0u);
}

TEST(RowCount, RefusesWhatItCannotCount) {
  const Layout moore = Layout::moore();
  EXPECT_NE(row_count_unsupported(Layout::moore(2), 5), "");
  EXPECT_NE(row_count_unsupported(Layout::parse("offsets:0,1;0,-1"), 5), "");  // no East-West link
  EXPECT_NE(row_count_unsupported(moore, kRowCountMaxRobots + 1), "");
  EXPECT_EQ(row_count_unsupported(moore, kRowCountMaxRobots), "");
  EXPECT_THROW(by_rows(Layout::moore(2), StaticSet::all(Layout::moore(2)), 4), swarmform::support::InputError);
  EXPECT_THROW(by_rows(moore, StaticSet::all(moore), kRowCountMaxRobots + 1), swarmform::support::InputError);
  // Transposed needs a North-South link.
  RowCountOptions split;
  split.split_width = 2;
  const Layout rows_only = Layout::parse("offsets:1,0;-1,0;1,1");
  EXPECT_EQ(row_count_unsupported(rows_only, 5), "");
  EXPECT_THROW(count_arrangements_by_rows(rows_only, StaticSet::all(rows_only), 5, split), swarmform::support::InputError);
  EXPECT_EQ(count_arrangements_by_rows(rows_only, StaticSet::all(rows_only), 5, {}).split_width, 5);
  RowCountOptions negative;
  negative.split_height = -1;
  EXPECT_THROW(count_arrangements_by_rows(moore, StaticSet::all(moore), 5, negative), swarmform::support::InputError);
}

TEST(RowCount, DefaultSplitIsByTheShorterSide) {
  const Layout moore = Layout::moore();
  const auto r = count_arrangements_by_rows(moore, StaticSet::all(moore), 6, {});
  EXPECT_TRUE(r.shorter_side);
  EXPECT_EQ(r.split_width, 0);
  EXPECT_EQ(r.split_height, 0);
  EXPECT_EQ(r.by_width.size(), 7u);
  EXPECT_EQ(r.wide_by_height.size(), 7u);
  EXPECT_EQ(r.wide_and_tall, 0u);
  // By hand: the 4 fixed polyplets of 2 robots are 2 tall (1 x 2; and the two diagonals, 2 x 2)
  // or 1 tall and 2 wide (2 x 1).
  const auto two = count_arrangements_by_rows(moore, StaticSet::all(moore), 2, {});
  EXPECT_EQ(two.by_width, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(two.wide_by_height, (std::vector<std::uint64_t>{0, 1, 0}));
  // One robot, or no North-South link: everything in strips of its width.
  EXPECT_FALSE(count_arrangements_by_rows(moore, StaticSet::all(moore), 1, {}).shorter_side);
  const Layout rows_only = Layout::parse("offsets:1,0;-1,0;1,1");
  const auto flat = count_arrangements_by_rows(rows_only, StaticSet::all(rows_only), 5, {});
  EXPECT_FALSE(flat.shorter_side);
  EXPECT_EQ(flat.split_width, 5);
}

TEST(RowCount, SearchCountsOnlyTheArrangementsAtLeastThatBig) {
  // The search's least width and height against its own full list, filtered by size.
  const Layout moore = Layout::moore();
  for (const char* preset : {"alt3", "alt4"}) {
    const StaticSet statics = preset_statics(moore, "triangle16", preset);
    const auto all = search_arrangements(moore, statics, 16, nullptr, {});
    for (auto [w, h] : {std::pair{5, 5}, {7, 7}, {8, 3}, {2, 9}, {12, 12}})
      for (int threads : {1, 2}) {
        ArrangementSearchOptions o;
        o.least_width = w;
        o.least_height = h;
        o.threads = threads;
        const auto some = search_arrangements(moore, statics, 16, nullptr, o);
        std::vector<Pattern> expected;
        for (const auto& p : all.arrangements)
          if (p.width() >= w && p.height() >= h) expected.push_back(p);
        EXPECT_EQ(some.fixed_count, expected.size()) << preset << " " << w << "x" << h;
        EXPECT_EQ(some.arrangements, expected) << preset << " " << w << "x" << h;  // the same, in the same order
        EXPECT_LE(some.nodes, all.nodes);
      }
  }
  ArrangementSearchOptions turns;
  turns.up_to_turns = true;
  turns.least_width = 3;
  EXPECT_THROW(search_arrangements(moore, StaticSet::all(moore), 6, nullptr, turns), swarmform::support::InputError);
}
