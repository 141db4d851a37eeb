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

std::pair<int, int> size_of(const Pattern& p) {
  const auto [xl, xh] = std::minmax_element(p.cells().begin(), p.cells().end(),
                                            [](const Cell& a, const Cell& b) { return a.x < b.x; });
  const auto [yl, yh] = std::minmax_element(p.cells().begin(), p.cells().end(),
                                            [](const Cell& a, const Cell& b) { return a.y < b.y; });
  return {xh->x - xl->x + 1, yh->y - yl->y + 1};
}

// What the row count reports, tallied from a list of arrangements: by width up to `split`,
// by height beyond it.
std::pair<std::vector<std::uint64_t>, std::vector<std::uint64_t>> tally(const std::vector<Pattern>& arrangements,
                                                                        std::size_t n, int split) {
  std::vector<std::uint64_t> by_width(static_cast<std::size_t>(split) + 1, 0);
  std::vector<std::uint64_t> wide(static_cast<std::size_t>(split) < n ? n + 1 : 0, 0);
  for (const auto& p : arrangements) {
    const auto [w, h] = size_of(p);
    if (w <= split) ++by_width[static_cast<std::size_t>(w)];
    else ++wide[static_cast<std::size_t>(h)];
  }
  return {by_width, wide};
}

// The row count (with the given split, 0: its own) and the brute force agree width by width
// and, beyond the split, height by height; returns the count.
std::uint64_t expect_agree(const Layout& layout, const StaticSet& statics, std::size_t n,
                           const std::vector<Pattern>& polyplets, int split, const std::string& what) {
  RowCountOptions o;
  o.split_width = split;
  const auto rows = count_arrangements_by_rows(layout, statics, n, o);
  std::vector<Pattern> slow;
  for (const auto& p : polyplets) {
    const auto states = p.states(layout);
    if (std::all_of(states.begin(), states.end(), [&](State s) { return statics.contains(s); })) slow.push_back(p);
  }
  const auto [by_width, wide] = tally(slow, n, rows.split_width);
  EXPECT_EQ(rows.by_width, by_width) << what << " N=" << n << " split " << rows.split_width;
  EXPECT_EQ(rows.wide_by_height, wide) << what << " N=" << n << " split " << rows.split_width;
  EXPECT_EQ(rows.count, slow.size()) << what;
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
        for (int split : {0, 3})
          total += expect_agree(moore, preset_statics(moore, name, preset), n, polyplets, split,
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
      // Without a split, transposed from the second column on, and half and half.
      for (int split : {static_cast<int>(n), 1, static_cast<int>(n) / 2}) {
        total += expect_agree(layout, StaticSet::all(layout), n, polyplets, split, std::string(spec) + " all");
        for (unsigned seed = 1; seed <= 3; ++seed)
          total += expect_agree(layout, random_static_subset(layout, polyplets, seed == 1 ? 0.6 : 0.85, seed), n, polyplets,
                                split, std::string(spec) + " random " + std::to_string(seed));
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
    for (int split : {0, 5}) {  // none transposed, and the arrangements wider than 5
      RowCountOptions o;
      o.split_width = split;
      const auto rows = count_arrangements_by_rows(moore, statics, 16, o);
      const auto [by_width, wide] = tally(search.arrangements, 16, rows.split_width);
      EXPECT_EQ(rows.count, search.count) << preset;
      EXPECT_EQ(rows.by_width, by_width) << preset << " split " << split;
      EXPECT_EQ(rows.wide_by_height, wide) << preset << " split " << split;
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
  EXPECT_EQ(one.states, three.states);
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
}
