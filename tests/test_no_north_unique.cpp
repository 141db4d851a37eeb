// Without North: the uniqueness search counts classes under rotation and translation
// (docs/method.md §7, §10), checked against a plain enumeration and by hand.
#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "global/arrangement_space.hpp"
#include "rules/rule_set.hpp"
#include "unique/uniqueness.hpp"
#include "unique_brute_force.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;
using swarmform::testing::run_cli;
using swarmform::testing::source_path;

namespace {

using Cells = std::vector<std::pair<int, int>>;

// Plain normal form: shift so the smallest x and y are 0, sort.
Cells normal(Cells c) {
  int mx = c[0].first, my = c[0].second;
  for (auto& p : c) mx = std::min(mx, p.first), my = std::min(my, p.second);
  for (auto& p : c) p.first -= mx, p.second -= my;
  std::sort(c.begin(), c.end());
  return c;
}

// A clockwise quarter turn written out: (x, y) -> (y, -x).
Cells quarter(const Cells& c) {
  Cells out;
  for (auto [x, y] : c) out.push_back({y, -x});
  return normal(out);
}

// Every connected set of n cells under king adjacency, up to translation: grow each set of
// n-1 cells by each free king neighbour of each of its cells.
std::set<Cells> all_polyplets(int n) {
  std::set<Cells> level{{{0, 0}}};
  for (int size = 1; size < n; ++size) {
    std::set<Cells> next;
    for (const auto& cells : level)
      for (auto [x, y] : cells)
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy) {
            if (dx == 0 && dy == 0) continue;
            const std::pair<int, int> d{x + dx, y + dy};
            if (std::find(cells.begin(), cells.end(), d) != cells.end()) continue;
            Cells grown = cells;
            grown.push_back(d);
            next.insert(normal(grown));
          }
    level = std::move(next);
  }
  return level;
}

// The smallest of the four turns: one name per class.
Cells class_name(const Cells& c) {
  Cells best = c, t = c;
  for (int k = 1; k < 4; ++k) {
    t = quarter(t);
    best = std::min(best, t);
  }
  return best;
}

Pattern bundled(const std::string& name) {
  return load_pattern_file(source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

RuleSet rules_for(const Pattern& p, const std::string& variant, bool no_north) {
  Behaviour b = Behaviour::from_preset(variant);
  b.no_north = no_north;
  return RuleSet(Layout::moore(), ActionSpace::moore(), p.desired_states(Layout::moore()), b);
}

// The moore state id of a cell among cells, written out: N=128, NE=64, E=32, SE=16, S=8,
// SW=4, W=2, NW=1.
State state_by_hand(const std::set<std::pair<int, int>>& cells, int x, int y) {
  const int bits[3][3] = {{1, 128, 64}, {2, 0, 32}, {4, 8, 16}};  // [row from the top][column]
  State s = 0;
  for (int dy = 1; dy >= -1; --dy)
    for (int dx = -1; dx <= 1; ++dx)
      if ((dx || dy) && cells.count({x + dx, y + dy})) s |= static_cast<State>(bits[1 - dy][dx + 1]);
  return s;
}

// The moore class representative: the id rotated right by 2 bits, four times, smallest.
State representative_by_hand(State s) {
  State best = s;
  for (int k = 0; k < 4; ++k) {
    s = ((s >> 2) | (s << 6)) & 0xff;
    best = std::min(best, s);
  }
  return best;
}

}  // namespace

TEST(NoNorthUnique, ClassesOfPolypletsAgreeWithAPlainEnumeration) {
  for (int n = 2; n <= 7; ++n) {
    const auto fixed = all_polyplets(n);
    std::map<Cells, int> classes;
    for (const auto& c : fixed) ++classes[class_name(c)];
    UniqueSearchOptions o;
    o.robots = static_cast<std::size_t>(n);
    o.up_to_turns = true;
    const auto r = check_uniqueness(Layout::moore(), StaticSet::all(Layout::moore()), nullptr, o);
    EXPECT_EQ(r.fixed_count, fixed.size()) << n;
    EXPECT_EQ(r.count, classes.size()) << n;
    ASSERT_EQ(r.arrangements.size(), classes.size());
    // Each class once, with the number of fixed arrangements it holds.
    std::set<Cells> seen;
    for (std::size_t i = 0; i < r.arrangements.size(); ++i) {
      Cells c;
      for (auto cell : r.arrangements[i].cells()) c.push_back({cell.x, cell.y});
      const Cells name = class_name(normal(c));
      EXPECT_TRUE(seen.insert(name).second) << n;
      EXPECT_EQ(r.orbit_sizes[i], classes.at(name)) << n;
    }
    // The global analysis's node space up to turns has the same classes.
    const auto space = swarmform::global::ArrangementSpace::enumerate(Layout::moore(), n, true);
    EXPECT_EQ(space.size(), classes.size()) << n;
    std::uint64_t total = 0;
    for (std::size_t x = 0; x < space.size(); ++x) total += static_cast<std::uint64_t>(space.orbit_size(x));
    EXPECT_EQ(total, fixed.size()) << n;
  }
  // The counts themselves (fixed 4, 20, 110, 638, 3832, 23592 of docs/method.md §7.3).
  EXPECT_EQ(all_polyplets(4).size(), 110u);
}

TEST(NoNorthUnique, HexagonIsUniqueWithNorthAndHasARivalWithout) {
  const Pattern hexagon = bundled("hexagon");
  const RuleSet north = rules_for(hexagon, "baseline", false);
  const RuleSet nn = rules_for(hexagon, "baseline", true);
  const auto with = check_uniqueness(north, hexagon, {});
  EXPECT_EQ(with.outcome, UniqueOutcome::desired_unique);
  const auto without = check_uniqueness(nn, hexagon, {});
  EXPECT_EQ(without.outcome, UniqueOutcome::desired_with_others);
  ASSERT_EQ(without.count, 2u);
  EXPECT_EQ(without.fixed_count, 4u);
  const Pattern* rival = nullptr;
  for (const auto& p : without.arrangements)
    if (turn_between(p, hexagon) < 0) rival = &p;
  ASSERT_NE(rival, nullptr);
  // The rival, drawn (some turn of it; the search keeps its smallest turn):
  //   .#..
  //   #.#.
  //   .#.#
  //   ..#.
  const std::set<std::pair<int, int>> drawn{{1, 3}, {0, 2}, {2, 2}, {1, 1}, {3, 1}, {2, 0}};
  std::vector<Cell> drawn_cells;
  for (auto [x, y] : drawn) drawn_cells.push_back({x, y});
  ASSERT_GE(turn_between(*rival, Pattern(drawn_cells)), 0) << rival->ascii();
  // By hand: every robot's state, rotated into its class, is static.
  //   (1,3) SW+SE = 20   desired (the hexagon's state 20)
  //   (0,2) NE+SE = 80   desired only without North: 20 turned by 270 degrees
  //   (2,2) NW+SW+SE = 21  blocked (three cliques, docs/method.md §3.5)
  //   (1,1) NW+NE+SE = 81  blocked
  //   (3,1) NW+SW = 5     desired only without North: 20 turned by 90 degrees
  //   (2,0) NW+NE = 65    desired (the hexagon's state 65)
  const std::map<std::pair<int, int>, State> expected{{{1, 3}, 20}, {{0, 2}, 80}, {{2, 2}, 21},
                                                      {{1, 1}, 81}, {{3, 1}, 5},  {{2, 0}, 65}};
  for (auto [cell, s] : expected) {
    ASSERT_EQ(state_by_hand(drawn, cell.first, cell.second), s);
    const State rep = representative_by_hand(s);
    EXPECT_TRUE(nn.is_static(rep)) << s << " -> class " << rep;
    EXPECT_TRUE(nn.is_static(s)) << s;
  }
  EXPECT_EQ(representative_by_hand(80), representative_by_hand(20));
  EXPECT_EQ(representative_by_hand(5), representative_by_hand(20));
  // With North two of its robots could move: that is why it is no rival there.
  EXPECT_TRUE(north.is_active(80));
  EXPECT_TRUE(north.is_active(5));
}

TEST(NoNorthUnique, TurnedPatternGivesTheSameClasses) {
  for (const std::string name : {"triangle9", "hexagon", "t12"}) {
    const Pattern p = bundled(name);
    const Pattern q = turned(p, 1);
    for (const std::string v : {"baseline", "alt2", "alt4"}) {
      const auto a = check_uniqueness(rules_for(p, v, true), p, {});
      const auto b = check_uniqueness(rules_for(q, v, true), q, {});
      EXPECT_EQ(a.count, b.count) << name << " " << v;
      EXPECT_EQ(a.fixed_count, b.fixed_count) << name << " " << v;
      EXPECT_EQ(a.outcome, b.outcome) << name << " " << v;
    }
  }
}

TEST(NoNorthUnique, ThreadsDoNotChangeTheClasses) {
  const Pattern p = bundled("triangle9");
  UniqueSearchOptions one, three;
  three.threads = 3;
  const auto a = check_uniqueness(rules_for(p, "alt3", true), p, one);
  const auto b = check_uniqueness(rules_for(p, "alt3", true), p, three);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.fixed_count, b.fixed_count);
  EXPECT_EQ(a.arrangements, b.arrangements);
  EXPECT_EQ(a.orbit_sizes, b.orbit_sizes);
}

TEST(NoNorthUniqueCli, ExitCodesAndOwnStaticSets) {
  const auto h = run_cli("unique hexagon --no-north");
  EXPECT_EQ(h.exit_code, 1) << h.err;
  EXPECT_NE(h.out.find("2 up to rotation and translation"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("#1 (x2)"), std::string::npos) << h.out;
  EXPECT_EQ(run_cli("unique hexagon").exit_code, 0);
  const auto all = run_cli("unique --all-static --no-north -n 4 -q --format json");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const auto j = nlohmann::json::parse(all.out);
  std::set<Cells> classes;
  for (const auto& c : all_polyplets(4)) classes.insert(class_name(c));
  EXPECT_EQ(j["count"].get<std::size_t>(), classes.size());
  EXPECT_EQ(j["arrangements_up_to_translation"].get<std::size_t>(), 110u);
  // A static set that a turn does not map onto itself means nothing without North.
  const auto bad = run_cli("unique --static-states 8,128 --no-north -n 2");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("closed under quarter turns"), std::string::npos) << bad.err;
  EXPECT_EQ(run_cli("unique --static-states 2,8,32,128 --no-north -n 2 -q").exit_code, 0);
}

TEST(NoNorthUnique, SearchAgreesWithBruteForceOnEveryPresetOfTheSmallPatterns) {
  // The exact search up to turns against the slow reference: every connected arrangement of
  // N robots (tests/unique_brute_force.hpp), kept when each robot's state is static under the
  // rules without North, then grouped by hand into classes under quarter turns.
  for (const std::string name : {"diagonal3", "triangle4", "square4", "line5", "hexagon"}) {
    const Pattern p = bundled(name);
    Cells desired_cells;
    for (auto c : p.cells()) desired_cells.push_back({c.x, c.y});
    const Cells desired_name = class_name(normal(desired_cells));
    for (const std::string v : {"baseline", "alt1", "alt2", "alt3", "alt4"}) {
      const RuleSet nn = rules_for(p, v, true);
      const auto statics = StaticSet::from_rules(nn);
      const auto fixed = swarmform::testing::brute_force_arrangements(Layout::moore(), statics, p.size());
      std::map<Cells, int> classes;
      for (const auto& a : fixed) {
        Cells c;
        for (auto cell : a.cells()) c.push_back({cell.x, cell.y});
        ++classes[class_name(normal(c))];
      }
      const auto r = check_uniqueness(nn, p, {});
      ASSERT_TRUE(r.complete) << name << " " << v;
      EXPECT_EQ(r.fixed_count, fixed.size()) << name << " " << v;
      EXPECT_EQ(r.count, classes.size()) << name << " " << v;
      EXPECT_EQ(r.desired_found, classes.count(desired_name) == 1) << name << " " << v;
      ASSERT_EQ(r.arrangements.size(), classes.size()) << name << " " << v;
      for (std::size_t i = 0; i < r.arrangements.size(); ++i) {
        Cells c;
        for (auto cell : r.arrangements[i].cells()) c.push_back({cell.x, cell.y});
        const auto it = classes.find(class_name(normal(c)));
        ASSERT_NE(it, classes.end()) << name << " " << v << "\n" << r.arrangements[i].ascii();
        EXPECT_EQ(r.orbit_sizes[i], it->second) << name << " " << v;
      }
    }
  }
}
