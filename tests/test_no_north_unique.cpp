// Without North: the uniqueness search counts classes under rotation and translation
// (docs/method.md §7, §10), checked against a plain enumeration and by hand.
#include <algorithm>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "global/arrangement_space.hpp"
#include "rules/rule_set.hpp"
#include "unique/arrangement_search.hpp"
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

// Both ways of counting each class once (docs/unique.md "Without North"), and the choice.
const TurnMethod kMethods[] = {TurnMethod::root_class, TurnMethod::leaf_filter, TurnMethod::automatic};
const char* method_name(TurnMethod m) {
  return m == TurnMethod::root_class ? "root class" : m == TurnMethod::leaf_filter ? "leaf filter" : "automatic";
}

Cells cells_of(const Pattern& p) {
  Cells c;
  for (auto cell : p.cells()) c.push_back({cell.x, cell.y});
  return c;
}

// The classes a search found, by name, with the fixed arrangements each holds; fails on a
// class found twice.
std::map<Cells, int> classes_found(const UniqueSearchResult& r) {
  std::map<Cells, int> out;
  EXPECT_EQ(r.arrangements.size(), r.count);
  for (std::size_t i = 0; i < r.arrangements.size(); ++i)
    EXPECT_TRUE(out.emplace(class_name(normal(cells_of(r.arrangements[i]))), r.orbit_sizes[i]).second)
        << r.arrangements[i].ascii();
  return out;
}

TEST(NoNorthUnique, ClassesOfPolypletsAgreeWithAPlainEnumeration) {
  for (int n = 2; n <= 7; ++n) {
    const auto fixed = all_polyplets(n);
    std::map<Cells, int> classes;
    for (const auto& c : fixed) ++classes[class_name(c)];
    for (TurnMethod m : kMethods) {
      UniqueSearchOptions o;
      o.robots = static_cast<std::size_t>(n);
      o.up_to_turns = true;
      o.turn_method = m;
      const auto r = check_uniqueness(Layout::moore(), StaticSet::all(Layout::moore()), nullptr, o);
      EXPECT_EQ(r.fixed_count, fixed.size()) << n << " " << method_name(m);
      EXPECT_EQ(r.count, classes.size()) << n << " " << method_name(m);
      ASSERT_EQ(r.arrangements.size(), classes.size());
      if (m != TurnMethod::automatic) {
        EXPECT_EQ(r.by_root_class, m == TurnMethod::root_class);
      }
      // Each class once, with the number of fixed arrangements it holds.
      EXPECT_EQ(classes_found(r), classes) << n << " " << method_name(m);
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
      for (TurnMethod m : kMethods) {
        UniqueSearchOptions o;
        o.turn_method = m;
        const auto r = check_uniqueness(nn, p, o);
        ASSERT_TRUE(r.complete) << name << " " << v;
        EXPECT_EQ(r.fixed_count, fixed.size()) << name << " " << v << " " << method_name(m);
        EXPECT_EQ(r.count, classes.size()) << name << " " << v << " " << method_name(m);
        EXPECT_EQ(r.desired_found, classes.count(desired_name) == 1) << name << " " << v << " " << method_name(m);
        ASSERT_EQ(r.arrangements.size(), classes.size()) << name << " " << v;
        EXPECT_EQ(classes_found(r), classes) << name << " " << v << " " << method_name(m);
      }
    }
  }
}

TEST(NoNorthUnique, RootClassAgreesWithTheLeafFilterOnLargerStaticSets) {
  // The two methods on the same static sets, class by class: the bundled patterns of 9 to 16
  // robots under the presets whose searches are quick, and random sets closed under turns.
  struct Case {
    std::string name, variant;
  };
  for (const Case& c : {Case{"triangle9", "alt2"}, Case{"triangle9", "alt3"}, Case{"t12", "baseline"},
                        Case{"t12", "alt4"}, Case{"ring8", "alt3"}, Case{"triangle16", "alt2"}}) {
    const Pattern p = bundled(c.name);
    const RuleSet nn = rules_for(p, c.variant, true);
    UniqueSearchOptions by_class, at_leaves;
    by_class.turn_method = TurnMethod::root_class;
    at_leaves.turn_method = TurnMethod::leaf_filter;
    const auto a = check_uniqueness(nn, p, by_class);
    const auto b = check_uniqueness(nn, p, at_leaves);
    EXPECT_TRUE(a.by_root_class);
    EXPECT_FALSE(b.by_root_class);
    EXPECT_EQ(a.count, b.count) << c.name << " " << c.variant;
    EXPECT_EQ(a.fixed_count, b.fixed_count) << c.name << " " << c.variant;
    EXPECT_EQ(a.desired_found, b.desired_found) << c.name << " " << c.variant;
    EXPECT_EQ(classes_found(a), classes_found(b)) << c.name << " " << c.variant;
    // Keeping no arrangement (the leaves then skip the drawing) changes no count.
    for (auto o : {by_class, at_leaves}) {
      o.max_kept = 0;
      const auto z = check_uniqueness(nn, p, o);
      EXPECT_EQ(z.count, a.count) << c.name << " " << c.variant;
      EXPECT_EQ(z.fixed_count, a.fixed_count) << c.name << " " << c.variant;
      EXPECT_EQ(z.desired_found, a.desired_found) << c.name << " " << c.variant;
    }
    // Both show each class in its turn with the smallest cell list.
    std::set<std::vector<Cell>> shown_a, shown_b;
    for (const auto& x : a.arrangements) shown_a.insert(x.cells());
    for (const auto& x : b.arrangements) shown_b.insert(x.cells());
    EXPECT_TRUE(shown_a == shown_b) << c.name << " " << c.variant;
    for (const auto& x : a.arrangements)
      EXPECT_TRUE(shown_b.count(x.cells())) << c.name << " " << c.variant << " shown only by root class:\n" << x.ascii();
  }
  const StateRotation rotation(Layout::moore(), ActionSpace::moore());
  std::mt19937 rng(12);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<State> ids;
    for (State s = 1; s < 256; ++s)
      if (rotation.representative(s) == s && rng() % 3 == 0)
        for (State m : rotation.members(s)) ids.push_back(m);
    const auto statics = StaticSet::from_ids(Layout::moore(), ids);
    for (std::size_t n = 3; n <= 8; ++n) {
      UniqueSearchOptions by_class, at_leaves;
      by_class.robots = at_leaves.robots = n;
      by_class.up_to_turns = at_leaves.up_to_turns = true;
      by_class.turn_method = TurnMethod::root_class;
      at_leaves.turn_method = TurnMethod::leaf_filter;
      const auto a = check_uniqueness(Layout::moore(), statics, nullptr, by_class);
      const auto b = check_uniqueness(Layout::moore(), statics, nullptr, at_leaves);
      EXPECT_EQ(a.count, b.count) << trial << " " << n;
      EXPECT_EQ(a.fixed_count, b.fixed_count) << trial << " " << n;
      EXPECT_EQ(classes_found(a), classes_found(b)) << trial << " " << n;
      for (auto o : {by_class, at_leaves}) {
        o.max_kept = 0;
        const auto z = check_uniqueness(Layout::moore(), statics, nullptr, o);
        EXPECT_EQ(z.count, a.count) << trial << " " << n;
        EXPECT_EQ(z.fixed_count, a.fixed_count) << trial << " " << n;
      }
      // And against the brute force: every arrangement, grouped into classes by hand.
      if (n <= 6) {
        std::map<Cells, int> classes;
        for (const auto& f : swarmform::testing::brute_force_arrangements(Layout::moore(), statics, n))
          ++classes[class_name(normal(cells_of(f)))];
        EXPECT_EQ(classes_found(a), classes) << trial << " " << n;
      }
    }
  }
}

TEST(NoNorthUnique, RootClassOrderDoesNotDependOnThreadsOrSubtrees) {
  // The counter-examples come in a fixed order: the same for any --threads, and the subtrees
  // run one by one (as shards and MPI ranks do) and joined give the same search.
  const Pattern p = bundled("t12");
  const RuleSet nn = rules_for(p, "alt4", true);
  const auto statics = StaticSet::from_rules(nn);
  ArrangementSearchOptions one, three;
  one.up_to_turns = three.up_to_turns = true;
  one.turn_method = three.turn_method = TurnMethod::root_class;
  three.threads = 3;
  const auto a = search_arrangements(Layout::moore(), statics, p.size(), &p, one);
  const auto b = search_arrangements(Layout::moore(), statics, p.size(), &p, three);
  ASSERT_TRUE(a.by_root_class);
  EXPECT_GT(a.tasks, 1u);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.arrangements, b.arrangements);
  EXPECT_EQ(a.orbit_sizes, b.orbit_sizes);
  const SubtreeSearch split(Layout::moore(), statics, p.size(), &p, true, TurnMethod::root_class);
  std::vector<SubtreeResult> parts;
  for (std::size_t t = split.subtrees(); t-- > 0;) parts.push_back(split.run(t, 1000));
  std::reverse(parts.begin(), parts.end());
  const auto joined = split.join(std::move(parts), 1000);
  EXPECT_EQ(joined.count, a.count);
  EXPECT_EQ(joined.fixed_count, a.fixed_count);
  EXPECT_EQ(joined.nodes, a.nodes);
  EXPECT_EQ(joined.arrangements, a.arrangements);
  EXPECT_EQ(joined.orbit_sizes, a.orbit_sizes);
  // The automatic choice is the same every time.
  ArrangementSearchOptions automatic;
  automatic.up_to_turns = true;
  const auto c = search_arrangements(Layout::moore(), statics, p.size(), &p, automatic);
  const auto d = search_arrangements(Layout::moore(), statics, p.size(), &p, automatic);
  EXPECT_EQ(c.by_root_class, d.by_root_class);
  EXPECT_EQ(c.arrangements, d.arrangements);
  EXPECT_EQ(c.count, a.count);
}
