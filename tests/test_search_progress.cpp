// The uniqueness search's progress in nodes (unique/search_progress.hpp) and the plain
// progress line without its count-based eta (support/progress.hpp).
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "support/progress.hpp"
#include "unique/arrangement_search.hpp"
#include "unique/search_progress.hpp"
#include "unique/static_set.hpp"

using namespace swarmform;

TEST(SearchProgress, ShortCountsAndDurations) {
  EXPECT_EQ(unique::short_count(0), "0");
  EXPECT_EQ(unique::short_count(999), "999");
  EXPECT_EQ(unique::short_count(1234), "1.2 k");
  EXPECT_EQ(unique::short_count(72891686), "72.9 M");
  EXPECT_EQ(unique::short_count(3.9e10), "39.0 G");
  EXPECT_EQ(unique::short_count(2.5e15), "2500.0 T");  // no unit beyond T
  EXPECT_EQ(unique::short_duration(42), "42 s");
  EXPECT_EQ(unique::short_duration(600), "10 min");
  EXPECT_EQ(unique::short_duration(7200), "2.0 h");
}

TEST(SearchProgress, EtaFromNodesAgainstTheEstimate) {
  auto note = [](std::uint64_t a, std::uint64_t done, std::uint64_t here, double elapsed) {
    return unique::SearchProgressNote::format(1000, a, done, here, elapsed);
  };
  // A quarter of the estimate in 10 s: three quarters left at the same rate.
  EXPECT_EQ(note(5, 250, 250, 10), "5 arrangements; 250 of ~1.0 k nodes (estimate), eta ~30 s");
  // After a resume: 500 done, 250 of them in this run's 10 s: 500 left at 25 nodes/s.
  EXPECT_EQ(note(5, 500, 250, 10), "5 arrangements; 500 of ~1.0 k nodes (estimate), eta ~20 s");
  // Past the estimate there is no eta.
  EXPECT_EQ(note(7, 1000, 1000, 10), "7 arrangements; 1.0 k of ~1.0 k nodes (estimate), beyond the estimate");
  // Nothing searched here yet: no rate, no eta.
  EXPECT_EQ(note(0, 100, 0, 3), "0 arrangements; 100 of ~1.0 k nodes (estimate)");
  // No estimate: counts only.
  EXPECT_EQ(unique::SearchProgressNote::format(0, 12, 500, 500, 10), "12 arrangements");
  // Without an estimate the note gives counts only, and none is asked for.
  unique::SearchProgressNote none(nullptr);
  EXPECT_EQ(none.note(3, 40, 40), "3 arrangements");
}

namespace {
std::string progress_line(bool hide_eta) {
  std::FILE* f = std::tmpfile();
  {
    support::Progress p("work", 4, false, f, 0.0);
    if (hide_eta) p.hide_count_eta();
    p.advance(1, "note");
  }
  std::rewind(f);
  char buffer[512] = {};
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, f);
  std::fclose(f);
  return std::string(buffer, n);
}
}  // namespace

TEST(SearchProgress, ProgressLineWithoutTheCountEta) {
  const std::string with = progress_line(false), without = progress_line(true);
  EXPECT_NE(with.find("1/4"), std::string::npos) << with;
  EXPECT_NE(with.find("eta"), std::string::npos) << with;
  EXPECT_NE(without.find("1/4"), std::string::npos) << without;
  EXPECT_EQ(without.find("eta"), std::string::npos) << without;
  EXPECT_NE(without.find("note"), std::string::npos) << without;
}

// The tick that `unique --out` shows progress with inside a long subtree: once per 65,536
// nodes of the subtree, with the arrangements found so far, and nothing else changes.
// triangle16 under alt3 without North: 3 of its 9,710 subtrees pass 65,536 nodes.
TEST(SearchProgress, SubtreeTickCountsNodesAndArrangementsWithoutChangingTheSearch) {
  const core::Layout moore = core::Layout::moore();
  const auto file = core::load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/triangle16.txt", moore);
  rules::Behaviour behaviour = rules::Behaviour::from_preset("alt3");
  behaviour.no_north = true;
  const rules::RuleSet rules(moore, core::ActionSpace::moore(), file.pattern.desired_states(moore), behaviour);
  const auto statics = unique::StaticSet::from_rules(rules);
  const unique::SubtreeSearch search(moore, statics, file.pattern.size(), &file.pattern, true);
  std::size_t ticked = 0;
  for (std::size_t t = 0; t < search.subtrees(); ++t) {
    std::uint64_t ticks = 0, last_found = 0;
    bool monotone = true;
    const auto with = search.run(t, 10, [&](std::uint64_t found) {
      ++ticks;
      monotone = monotone && found >= last_found;
      last_found = found;
    });
    ASSERT_EQ(ticks, with.nodes / unique::SubtreeSearch::kTickNodes) << "subtree " << t;
    EXPECT_TRUE(monotone);
    EXPECT_LE(last_found, with.count);
    if (ticks == 0 && t % 1000 != 0) continue;
    // The same subtree without the tick: the same search.
    const auto without = search.run(t, 10);
    EXPECT_EQ(with.nodes, without.nodes) << "subtree " << t;
    EXPECT_EQ(with.count, without.count) << "subtree " << t;
    EXPECT_EQ(with.arrangements, without.arrangements) << "subtree " << t;
    if (ticks > 0) {
      ++ticked;
      EXPECT_GT(last_found, 0u) << "a long subtree of this search finds arrangements before its end";
    }
  }
  EXPECT_GE(ticked, 1u);
}
