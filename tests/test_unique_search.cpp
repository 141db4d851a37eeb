// The uniqueness search against fixed-polyplet counts and a brute-force enumerator.
#include <map>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "support/input_error.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/uniqueness.hpp"
#include "unique_brute_force.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;
using swarmform::testing::all_polyplets;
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

// Polyplets are grown once per layout and size and shared by the tests below.
const std::vector<Pattern>& polyplets(const Layout& layout, std::size_t n) {
  static std::map<std::pair<std::string, std::size_t>, std::vector<Pattern>> cache;
  auto& entry = cache[{layout.name(), n}];
  if (entry.empty()) entry = all_polyplets(layout, n);
  return entry;
}

std::vector<Pattern> brute_force(const Layout& layout, const StaticSet& statics, std::size_t n) {
  std::vector<Pattern> out;
  for (const auto& p : polyplets(layout, n)) {
    const auto states = p.states(layout);
    if (std::all_of(states.begin(), states.end(), [&](State s) { return statics.contains(s); })) out.push_back(p);
  }
  return out;
}

// Fast search and brute force find the same arrangements, each once.
std::uint64_t expect_agree(const Layout& layout, const StaticSet& statics, std::size_t n, const std::string& what) {
  ArrangementSearchOptions o;
  const auto fast = search_arrangements(layout, statics, n, nullptr, o);
  const auto slow = brute_force(layout, statics, n);
  EXPECT_EQ(fast.count, slow.size()) << what << " N=" << n;
  EXPECT_EQ(fast.arrangements.size(), fast.count);
  const auto a = sorted_cells(fast.arrangements);
  EXPECT_TRUE(std::adjacent_find(a.begin(), a.end()) == a.end()) << what << ": an arrangement found twice";
  EXPECT_EQ(a, sorted_cells(slow)) << what << " N=" << n;
  for (const auto& p : fast.arrangements) {
    EXPECT_TRUE(p.is_connected(layout)) << what;
    for (State s : p.states(layout)) EXPECT_TRUE(statics.contains(s)) << what << ": state " << s;
  }
  return fast.count;
}

RuleSet preset_rules(const Layout& layout, const Pattern& pattern, const std::string& preset) {
  return RuleSet(layout, ActionSpace::for_layout(layout), pattern.desired_states(layout), Behaviour::from_preset(preset));
}

// A random subset of the states that occur in the polyplets of n robots (so that the
// subsets leave some arrangements standing).
StaticSet random_subset(const Layout& layout, std::size_t n, double keep, unsigned seed) {
  return swarmform::testing::random_static_subset(layout, polyplets(layout, n), keep, seed);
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

TEST(UniqueSearch, BruteForceAgreesOnAllStatic) {
  for (const char* spec : {"moore", "vonneumann"}) {
    const Layout layout = Layout::parse(spec);
    for (std::size_t n = 2; n <= 6; ++n) expect_agree(layout, StaticSet::all(layout), n, spec);
  }
}

TEST(UniqueSearch, BruteForceAgreesOnPresetStaticSets) {
  const Layout moore = Layout::moore();
  std::uint64_t total = 0;
  for (const char* name : {"triangle4", "triangle9", "square4"})
    for (const char* preset : {"baseline", "alt1", "alt2", "alt3", "alt4"}) {
      const auto rules = preset_rules(moore, bundled(name, moore), preset);
      const auto statics = StaticSet::from_rules(rules);
      for (std::size_t n = 2; n <= 7; ++n)
        total += expect_agree(moore, statics, n, std::string(name) + "/" + preset);
    }
  EXPECT_GT(total, 0u);  // the comparison is not vacuous
}

TEST(UniqueSearch, BruteForceAgreesOnRandomSubsets) {
  const Layout moore = Layout::moore();
  std::uint64_t total = 0;
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (std::size_t n = 3; n <= 7; ++n)
      total += expect_agree(moore, random_subset(moore, n, seed % 2 ? 0.6 : 0.85, seed), n,
                            "random seed " + std::to_string(seed));
  EXPECT_GT(total, 0u);
}

TEST(UniqueSearch, BruteForceAgreesOnVonNeumann) {
  const Layout vn = Layout::von_neumann();
  std::uint64_t total = 0;
  for (const char* preset : {"baseline", "alt2", "alt4"}) {
    const auto statics = StaticSet::from_rules(preset_rules(vn, bundled("triangle4", vn), preset));
    for (std::size_t n = 2; n <= 7; ++n) total += expect_agree(vn, statics, n, std::string("vonneumann/") + preset);
  }
  for (unsigned seed = 1; seed <= 4; ++seed)
    for (std::size_t n = 3; n <= 7; ++n) total += expect_agree(vn, random_subset(vn, n, 0.7, seed), n, "vn random");
  EXPECT_GT(total, 0u);
}

TEST(UniqueSearch, BruteForceAgreesOnMoore2) {
  // 24 links: the generic candidate generator (no table), with a static set from the rules.
  const Layout m2 = Layout::moore(2);
  std::uint64_t total = 0;
  for (std::size_t n = 2; n <= 4; ++n) {
    total += expect_agree(m2, StaticSet::all(m2), n, "moore:2 all");
    total += expect_agree(m2, random_subset(m2, n, 0.5, 7), n, "moore:2 random");
  }
  // alt2 blocks every state with more than 5 of 24 neighbours: millions of static states.
  const auto statics = StaticSet::from_rules(preset_rules(m2, bundled("triangle4", m2), "alt2"));
  EXPECT_GT(statics.size(), 1000000u);
  for (std::size_t n = 2; n <= 4; ++n) total += expect_agree(m2, statics, n, "moore:2 triangle4 alt2");
  EXPECT_GT(total, 0u);
}

TEST(UniqueSearch, BruteForceAgreesOnAsymmetricLayouts) {
  // Robots that do not look West (or not West and NW): a robot is linked to robots it does
  // not see. A robot that sees nobody has the empty state, which is not in S and so is
  // never static.
  std::uint64_t total = 0;
  for (const char* spec : {"offsets:0,1;1,0;0,-1", "offsets:0,1;1,1;1,0;1,-1;0,-1;-1,-1"}) {
    const Layout camera = Layout::parse(spec);
    ASSERT_FALSE(camera.symmetric());
    for (std::size_t n = 2; n <= 6; ++n) {
      total += expect_agree(camera, StaticSet::all(camera), n, std::string(spec) + " all");
      total += expect_agree(camera, random_subset(camera, n, 0.7, 3), n, std::string(spec) + " random");
    }
  }
  EXPECT_GT(total, 0u);
}

TEST(UniqueSearch, SameResultForAnyThreadCount) {
  const Layout moore = Layout::moore();
  const auto rules = preset_rules(moore, bundled("triangle16", moore), "alt4");
  const auto statics = StaticSet::from_rules(rules);
  std::vector<ArrangementSearchResult> runs;
  for (int t : {1, 2, 3}) {
    ArrangementSearchOptions o;
    o.threads = t;
    runs.push_back(search_arrangements(moore, statics, 12, nullptr, o));
    EXPECT_EQ(count_all(moore, 7, t), 23592u) << t << " threads";
  }
  EXPECT_GT(runs[0].count, 10u);
  for (const auto& r : runs) {
    EXPECT_EQ(r.count, runs[0].count);
    EXPECT_EQ(r.nodes, runs[0].nodes);
    EXPECT_EQ(r.arrangements, runs[0].arrangements);  // same order too
  }
}

TEST(UniqueSearch, MaxKeptKeepsTheFirstButCountsAll) {
  const Layout moore = Layout::moore();
  ArrangementSearchOptions all, few;
  few.max_kept = 7;
  const auto a = search_arrangements(moore, StaticSet::all(moore), 5, nullptr, all);
  const auto b = search_arrangements(moore, StaticSet::all(moore), 5, nullptr, few);
  EXPECT_EQ(b.count, 638u);
  ASSERT_EQ(b.arrangements.size(), 7u);
  EXPECT_TRUE(std::equal(b.arrangements.begin(), b.arrangements.end(), a.arrangements.begin()));
}

// The workers stop keeping once the finished tasks before them hold max_kept (the memory
// bound): the kept list must still be the first max_kept of the whole search's, for any
// thread count and any budget (none, within the first task, across many tasks, all).
TEST(UniqueSearch, MaxKeptIsTheFirstOfTheWholeListForAnyThreads) {
  const Layout moore = Layout::moore();
  const auto all = search_arrangements(moore, StaticSet::all(moore), 7, nullptr, {});
  ASSERT_EQ(all.arrangements.size(), 23592u);
  ASSERT_GT(all.tasks, 10u);
  for (std::size_t kept : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{3000}, std::size_t{23591},
                           std::size_t{30000}}) {
    for (int t : {1, 2, 3}) {
      ArrangementSearchOptions o;
      o.threads = t;
      o.max_kept = kept;
      const auto r = search_arrangements(moore, StaticSet::all(moore), 7, nullptr, o);
      EXPECT_EQ(r.count, 23592u);
      const std::size_t expected = std::min(kept, all.arrangements.size());
      ASSERT_EQ(r.arrangements.size(), expected) << kept << " kept, " << t << " threads";
      EXPECT_TRUE(std::equal(r.arrangements.begin(), r.arrangements.end(), all.arrangements.begin()))
          << kept << " kept, " << t << " threads";
    }
  }
}

// stop_once_kept (the first arrangements for the count by rows): a subtree stops once it and
// the ones before it hold max_kept, later subtrees are abandoned; the kept ones are the whole
// search's first, on any number of threads, and for a small budget it visits fewer nodes than
// the whole search.
TEST(UniqueSearch, StopOnceKeptGivesTheFirstOfTheWholeListForAnyThreads) {
  const Layout moore = Layout::moore();
  const auto all = search_arrangements(moore, StaticSet::all(moore), 7, nullptr, {});
  for (std::size_t kept : {std::size_t{1}, std::size_t{7}, std::size_t{3000}, std::size_t{23592}, std::size_t{30000}}) {
    for (int t : {1, 2, 3}) {
      ArrangementSearchOptions o;
      o.threads = t;
      o.max_kept = kept;
      o.stop_once_kept = true;
      const auto r = search_arrangements(moore, StaticSet::all(moore), 7, nullptr, o);
      ASSERT_EQ(r.arrangements.size(), std::min<std::size_t>(kept, 23592)) << kept << " kept, " << t << " threads";
      EXPECT_TRUE(std::equal(r.arrangements.begin(), r.arrangements.end(), all.arrangements.begin()))
          << kept << " kept, " << t << " threads";
      // Asked for more than there are, it searched everything.
      if (kept > 23592) {
        EXPECT_TRUE(r.complete) << kept << " kept, " << t << " threads";
        EXPECT_EQ(r.count, 23592u);
      }
      if (kept < 23592) {
        EXPECT_LT(r.nodes, all.nodes) << kept << " kept, " << t << " threads";
      }
    }
  }
}

TEST(UniqueSearch, RejectsTooFewRobots) {
  const Layout moore = Layout::moore();
  EXPECT_THROW(search_arrangements(moore, StaticSet::all(moore), 1, nullptr, {}), InputError);
}

TEST(UniqueSearch, EstimatorIsNearTheExactPolypletCount) {
  // Knuth's estimator is unbiased; on the regular polyplet tree 20000 descents land close.
  const Layout moore = Layout::moore();
  const auto est = estimate_arrangements(moore, StaticSet::all(moore), 8, 20000, 5);
  EXPECT_NEAR(est.arrangements, 147941.0, 0.15 * 147941.0);
  EXPECT_GT(est.nodes, est.arrangements);
}
