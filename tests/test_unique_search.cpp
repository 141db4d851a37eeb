// The uniqueness search (issue 3) against fixed-polyplet counts and a brute-force enumerator.
#include <gtest/gtest.h>

#include <random>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/uniqueness.hpp"
#include "unique_brute_force.hpp"

using namespace swarmform;
using swarmform::testing::brute_force_arrangements;
using swarmform::testing::sorted_cells;

namespace {

std::uint64_t count_all(const Layout& layout, std::size_t n, int threads = 1) {
  ArrangementSearchOptions o;
  o.threads = threads;
  o.max_kept = 0;
  return search_arrangements(layout, StaticSet::all(layout), n, nullptr, o).count;
}

Pattern bundled(const std::string& name, const Layout& layout) {
  return load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + name + ".txt", layout).pattern;
}

// Fast search and brute force find the same arrangements, each once.
void expect_agree(const Layout& layout, const StaticSet& statics, std::size_t n, const std::string& what) {
  ArrangementSearchOptions o;
  const auto fast = search_arrangements(layout, statics, n, nullptr, o);
  const auto slow = brute_force_arrangements(layout, statics, n);
  ASSERT_EQ(fast.count, slow.size()) << what << " N=" << n;
  ASSERT_EQ(fast.arrangements.size(), fast.count);
  const auto a = sorted_cells(fast.arrangements);
  EXPECT_TRUE(std::adjacent_find(a.begin(), a.end()) == a.end()) << what << ": an arrangement found twice";
  EXPECT_EQ(a, sorted_cells(slow)) << what << " N=" << n;
  for (const auto& p : fast.arrangements) EXPECT_TRUE(p.is_connected(layout)) << what;
}

}  // namespace

TEST(UniqueSearch, AllStaticCountsFixedPolyplets) {
  const Layout moore = Layout::moore();
  const std::vector<std::uint64_t> expected{4, 20, 110, 638, 3832, 23592, 147941};
  for (std::size_t n = 2; n <= 8; ++n) EXPECT_EQ(count_all(moore, n), expected[n - 2]) << "N=" << n;
}

TEST(UniqueSearch, AllStaticVonNeumannCountsFixedPolyominoes) {
  // Fixed polyominoes: 2, 6, 19, 63, 216, 760, 2725 for n = 2..8.
  const Layout vn = Layout::von_neumann();
  const std::vector<std::uint64_t> expected{2, 6, 19, 63, 216, 760, 2725};
  for (std::size_t n = 2; n <= 8; ++n) EXPECT_EQ(count_all(vn, n), expected[n - 2]) << "N=" << n;
}
