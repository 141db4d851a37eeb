// Without North, by rows (docs/unique.md, "Without North, by rows"): the classes under turns
// from Burnside's lemma, (F0 + F180 + 2 F90) / 4. The two counts of symmetric arrangements
// against the brute force (every arrangement listed, each turned by hand), the classes against
// the search and the one-sided polyominoes of OEIS A000988.
#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "rules/rule_set.hpp"
#include "support/input_error.hpp"
#include "unique/quarter_turn_count.hpp"
#include "unique/row_transfer_count.hpp"
#include "unique/uniqueness.hpp"
#include "unique_brute_force.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;
using swarmform::testing::run_cli;
using swarmform::testing::source_path;

namespace {

// An arrangement's cells turned by a quarter turns, written out here ((x, y) -> (y, -x)), and
// shifted so that the smallest x and y are 0.
std::set<std::pair<int, int>> turned_by_hand(const Pattern& p, int quarters) {
  std::vector<std::pair<int, int>> cells;
  for (Cell c : p.cells()) {
    int x = c.x, y = c.y;
    for (int k = 0; k < quarters; ++k) {
      const int t = x;
      x = y;
      y = -t;
    }
    cells.push_back({x, y});
  }
  int mx = cells[0].first, my = cells[0].second;
  for (auto [x, y] : cells) mx = std::min(mx, x), my = std::min(my, y);
  std::set<std::pair<int, int>> out;
  for (auto [x, y] : cells) out.insert({x - mx, y - my});
  return out;
}

struct Symmetric {
  std::uint64_t fixed = 0, half = 0, quarter = 0;
};

// The brute force: every connected arrangement, kept when all static, each turned by hand.
Symmetric by_hand(const Layout& layout, const StaticSet& statics, std::size_t n) {
  Symmetric s;
  for (const Pattern& p : swarmform::testing::brute_force_arrangements(layout, statics, n)) {
    ++s.fixed;
    const auto own = turned_by_hand(p, 0);
    if (turned_by_hand(p, 2) == own) ++s.half;
    if (turned_by_hand(p, 1) == own) ++s.quarter;
  }
  return s;
}

RowCountResult rows_with_half_turns(const Layout& layout, const StaticSet& statics, std::size_t n, int split = 0,
                                    int threads = 1) {
  RowCountOptions o;
  o.half_turns = true;
  o.split_width = split;
  o.threads = threads;
  return count_arrangements_by_rows(layout, statics, n, o);
}

StaticSet closed(const Layout& layout, const StaticSet& s) {
  return StaticSet::from_ids(layout, closed_under_turns(layout, s.list()));
}

Pattern bundled(const std::string& name) {
  return load_pattern_file(source_path("patterns/" + name + ".txt"), Layout::moore()).pattern;
}

RuleSet no_north_rules(const Pattern& p, const std::string& variant) {
  Behaviour b = Behaviour::from_preset(variant);
  b.no_north = true;
  return RuleSet(Layout::moore(), ActionSpace::moore(), p.desired_states(Layout::moore()), b);
}

void expect_counts(const Layout& layout, const StaticSet& statics, std::size_t n, const std::string& what) {
  const Symmetric want = by_hand(layout, statics, n);
  for (int split : {0, 2, static_cast<int>(n)}) {
    const RowCountResult r = rows_with_half_turns(layout, statics, n, split);
    EXPECT_EQ(r.count, want.fixed) << what << " n=" << n << " split " << split;
    EXPECT_EQ(r.half_turn_symmetric, want.half) << what << " n=" << n << " split " << split;
  }
  EXPECT_EQ(count_quarter_turn_symmetric(layout, statics, n).count, want.quarter) << what << " n=" << n;
}

}  // namespace

TEST(NoNorthRows, SymmetricArrangementsAgreeWithTheBruteForce) {
  // Every polyplet and polyomino: the half-turn and quarter-turn counts by hand, n = 2 .. 7 (9).
  for (std::size_t n = 2; n <= 7; ++n) expect_counts(Layout::moore(), StaticSet::all(Layout::moore()), n, "moore");
  for (std::size_t n = 2; n <= 9; ++n)
    expect_counts(Layout::von_neumann(), StaticSet::all(Layout::von_neumann()), n, "vonneumann");
  // Random static sets closed under turns (some arrangements standing, most not).
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (std::size_t n : {5u, 6u, 8u}) {
      const Layout& layout = seed % 2 ? Layout::moore() : Layout::von_neumann();
      if (n == 8 && seed % 2) continue;  // 147,941 polyplets: slow for the brute force
      const auto all = swarmform::testing::all_polyplets(layout, n);
      const StaticSet s = closed(layout, swarmform::testing::random_static_subset(layout, all, 0.5, seed));
      expect_counts(layout, s, n, "random " + std::to_string(seed));
    }
  // The static sets of the bundled small patterns' presets without North.
  for (const std::string name : {"triangle4", "square4", "line5", "hexagon"})
    for (const std::string v : {"baseline", "alt1", "alt2", "alt3", "alt4"}) {
      const Pattern p = bundled(name);
      expect_counts(Layout::moore(), StaticSet::from_rules(no_north_rules(p, v)), p.size(), name + " " + v);
    }
}

TEST(NoNorthRows, QuarterTurnsCountTheWideOnesFromTheTallOnes) {
  // A static set that quarter turns keep: the transposed strips are not run, their parts are
  // the turns of the tall ones. The same count, parts and half-turn count as running them.
  const Layout& m = Layout::moore();
  std::vector<std::pair<StaticSet, std::size_t>> cases{{StaticSet::all(m), 9}, {StaticSet::all(m), 10}};
  for (const std::string v : {"alt2", "alt3", "alt4"}) cases.push_back({StaticSet::from_rules(no_north_rules(bundled("triangle16"), v)), 16});
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto all = swarmform::testing::all_polyplets(m, 7);
    cases.push_back({closed(m, swarmform::testing::random_static_subset(m, all, 0.6, seed)), 7});
  }
  for (const auto& [statics, n] : cases) {
    RowCountOptions on, off;
    on.half_turns = off.half_turns = true;
    off.turn_symmetry = false;
    const RowCountResult a = count_arrangements_by_rows(m, statics, n, on), b = count_arrangements_by_rows(m, statics, n, off);
    EXPECT_EQ(a.count, b.count) << n;
    EXPECT_EQ(a.by_width, b.by_width) << n;
    EXPECT_EQ(a.wide_by_height, b.wide_by_height) << n;
    EXPECT_EQ(a.half_turn_symmetric, b.half_turn_symmetric) << n;
    EXPECT_TRUE(a.shorter_side && b.shorter_side);
    if (a.count > 1000) {
      EXPECT_LT(a.states, b.states) << n;  // the transposed strips' states saved
    }
  }
  // A static set that turns do not keep (triangle9 under alt1, with North) is counted as before.
  const StaticSet north = StaticSet::from_rules(RuleSet(m, ActionSpace::moore(), bundled("triangle9").desired_states(m),
                                                        Behaviour::from_preset("alt1")));
  RowCountOptions on, off;
  off.turn_symmetry = false;
  const RowCountResult a = count_arrangements_by_rows(m, north, 9, on), b = count_arrangements_by_rows(m, north, 9, off);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.wide_by_height, b.wide_by_height);
}

TEST(NoNorthRows, SymmetricShapesByHand) {
  // Hand-checkable cases: of the 2 x 2 block, the plus and the ring of 8, each the only
  // arrangement of its static set, each kept by every turn.
  const Layout& m = Layout::moore();
  const auto statics_of = [&](const std::vector<Cell>& cells) {
    return StaticSet::from_ids(m, closed_under_turns(m, Pattern(cells).desired_states(m)));
  };
  const StaticSet block = statics_of({{0, 0}, {1, 0}, {0, 1}, {1, 1}});  // turned about a corner
  EXPECT_EQ(count_quarter_turn_symmetric(m, block, 4).count, 1u);
  EXPECT_EQ(rows_with_half_turns(m, block, 4).half_turn_symmetric, 1u);
  const StaticSet plus = statics_of({{1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}});  // about its centre robot
  EXPECT_EQ(count_quarter_turn_symmetric(m, plus, 5).count, 1u);
  EXPECT_EQ(rows_with_half_turns(m, plus, 5).count, 1u);
  const StaticSet ring = statics_of({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}});  // empty centre
  EXPECT_EQ(count_quarter_turn_symmetric(m, ring, 8).count, 1u);
  // The S tetromino's states on vonneumann, turned: one neighbour (its ends) or two at a right
  // angle (its middle). All static are then O (1 arrangement), S and Z (2 each, their quarter
  // turns); I, L, J and T have a robot with two opposite neighbours or three. A half turn keeps
  // all five, a quarter turn only O.
  const Layout& v = Layout::von_neumann();
  const StaticSet s = StaticSet::from_ids(v, closed_under_turns(v, Pattern({{1, 0}, {2, 0}, {0, 1}, {1, 1}}).desired_states(v)));
  const RowCountResult r = rows_with_half_turns(v, s, 4);
  EXPECT_EQ(r.count, 5u);
  EXPECT_EQ(r.half_turn_symmetric, 5u);
  EXPECT_EQ(count_quarter_turn_symmetric(v, s, 4).count, 1u);
  // A time limit stops the sets of orbits (every polyplet of 24: about a second whole).
  const QuarterTurnCount whole = count_quarter_turn_symmetric(m, StaticSet::all(m), 16);
  const QuarterTurnCount cut = count_quarter_turn_symmetric(m, StaticSet::all(m), 24, 1e-6);
  EXPECT_TRUE(whole.complete);
  EXPECT_FALSE(cut.complete);
  EXPECT_LT(cut.candidates, 831169u);  // all of them when whole (docs/unique.md)
  // Robots that no turn keeps together: 3 robots (never 4k or 4k + 1).
  EXPECT_EQ(count_quarter_turn_symmetric(m, StaticSet::all(m), 3).count, 0u);
  EXPECT_EQ(count_quarter_turn_symmetric(m, StaticSet::all(m), 6).count, 0u);
}

TEST(NoNorthRows, OneSidedPolyominoesAreOeisA000988) {
  // The polyominoes up to rotation and translation (one-sided), n = 2 .. 10.
  const std::uint64_t a000988[] = {1, 2, 7, 18, 60, 196, 704, 2500, 9189};
  for (std::size_t n = 2; n <= 10; ++n) {
    UniqueSearchOptions o;
    o.robots = n;
    o.up_to_turns = true;
    o.method = CountMethod::rows;
    o.max_kept = 0;
    const auto r = check_uniqueness(Layout::von_neumann(), StaticSet::all(Layout::von_neumann()), nullptr, o);
    ASSERT_TRUE(r.complete);
    EXPECT_EQ(r.count, a000988[n - 2]) << n;
    EXPECT_TRUE(r.by_rows);
  }
}

TEST(NoNorthRows, ClassesByRowsAgreeWithTheSearch) {
  // The bundled patterns whose static set grows without North, and every polyplet of 9: count,
  // arrangements up to translation, outcome, and the first classes listed (the leaf filter's,
  // stopped once it has them), on 1 and 3 threads.
  struct Case {
    std::string name, variant;
  };
  for (const Case& c : {Case{"triangle16", "alt3"}, Case{"triangle25", "alt2"}, Case{"t12", "alt4"}, Case{"triangle9", "alt1"}}) {
    const Pattern p = bundled(c.name);
    const RuleSet rules = no_north_rules(p, c.variant);
    UniqueSearchOptions search;
    search.turn_method = TurnMethod::leaf_filter;
    search.max_kept = 40;
    UniqueSearchOptions rows = search;
    rows.method = CountMethod::rows;
    const auto want = check_uniqueness(rules, p, search);
    for (int threads : {1, 3}) {
      rows.threads = threads;
      const auto got = check_uniqueness(rules, p, rows);
      const std::string what = c.name + " " + c.variant + " threads " + std::to_string(threads);
      ASSERT_TRUE(got.by_rows && got.complete && got.up_to_turns) << what;
      EXPECT_EQ(got.count, want.count) << what;
      EXPECT_EQ(got.fixed_count, want.fixed_count) << what;
      EXPECT_EQ(got.outcome, want.outcome) << what;
      EXPECT_EQ(got.desired_found, want.desired_found) << what;
      EXPECT_EQ(got.arrangements, want.arrangements) << what;
      EXPECT_EQ(got.orbit_sizes, want.orbit_sizes) << what;
      EXPECT_EQ(got.fixed_count + got.half_turn_symmetric + 2 * got.quarter_turn_symmetric, 4 * got.count) << what;
    }
  }
  UniqueSearchOptions o;
  o.robots = 9;
  o.up_to_turns = true;
  o.max_kept = 0;
  const auto searched = check_uniqueness(Layout::moore(), StaticSet::all(Layout::moore()), nullptr, o);
  o.method = CountMethod::rows;
  const auto counted = check_uniqueness(Layout::moore(), StaticSet::all(Layout::moore()), nullptr, o);
  EXPECT_EQ(searched.count, 235456u);  // the polyplets of 9 cells up to rotation (docs/no-north.md)
  EXPECT_EQ(counted.count, searched.count);
  EXPECT_EQ(counted.fixed_count, 940982u);
}

TEST(NoNorthRows, RefusesSetsThatTurnsDoNotKeep) {
  const Layout& m = Layout::moore();
  const StaticSet lopsided = StaticSet::from_ids(m, {128, 129});  // N and N + NW, no turns
  RowCountOptions o;
  o.half_turns = true;
  EXPECT_THROW(count_arrangements_by_rows(m, lopsided, 4, o), swarmform::support::InputError);
  EXPECT_THROW(count_quarter_turn_symmetric(m, lopsided, 4), swarmform::support::InputError);
  const Layout east_west_north = Layout::from_offsets({{1, 0}, {-1, 0}, {0, 1}}, "offsets");
  EXPECT_THROW(count_arrangements_by_rows(east_west_north, StaticSet::all(east_west_north), 4, o),
               swarmform::support::InputError);
  o.split_width = 3;
  o.split_height = 2;  // leaves the wide and tall ones to the search, which counts no half turns
  EXPECT_THROW(count_arrangements_by_rows(m, StaticSet::all(m), 6, o), swarmform::support::InputError);
}

TEST(NoNorthRowsCli, CountsClassesByRowsAndSaysHow) {
  const auto parse = [](const std::string& args, int code) {
    const auto r = run_cli("unique " + args + " --format json --max-listed 3 -q");
    EXPECT_EQ(r.exit_code, code) << args << ": " << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto rows = parse("triangle16 --variant alt3 --no-north --by-rows", 1);
  const auto search = parse("triangle16 --variant alt3 --no-north --method search", 1);
  EXPECT_EQ(rows["search"]["method"], "rows");
  EXPECT_EQ(rows["count"], search["count"]);
  EXPECT_EQ(rows["arrangements_up_to_translation"], search["arrangements_up_to_translation"]);
  EXPECT_EQ(rows["outcome_id"], search["outcome_id"]);
  EXPECT_EQ(rows["up_to_turns"], true);
  const std::uint64_t f0 = rows["arrangements_up_to_translation"], f180 = rows["search"]["half_turn_symmetric"],
                      f90 = rows["search"]["quarter_turn_symmetric"];
  EXPECT_EQ((f0 + f180 + 2 * f90) / 4, rows["count"].get<std::uint64_t>());
  EXPECT_GT(f180, 0u);
  // auto counts the large ones by rows without North too.
  const auto automatic = parse("--all-static -n 9 --no-north", 0);
  EXPECT_EQ(automatic["search"]["method"], "rows");
  EXPECT_EQ(automatic["count"], 235456);
  EXPECT_FALSE(automatic["search"]["estimated_nodes"].is_null());
  const auto text = run_cli("unique triangle16 --variant alt3 --no-north --by-rows --show 0 -q");
  EXPECT_NE(text.out.find("classes by Burnside's lemma"), std::string::npos) << text.out;
  // Stopped by a time limit: incomplete, a lower bound, and the counter-examples settle it.
  const auto cut = parse("triangle25 --variant alt3 --no-north --method rows --time-limit 1", 1);
  EXPECT_EQ(cut["complete"], false);
  EXPECT_EQ(cut["not_unique"], true);
  EXPECT_GE(cut["count"].get<std::uint64_t>(), 3u);
}
