// Without North (docs/method.md §10): quarter turns of states, actions and patterns, and the
// rule set on rotation classes.
#include <algorithm>
#include <bit>
#include <filesystem>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/pattern_file.hpp"
#include "core/rotation.hpp"
#include "rules/rotation_classes.hpp"
#include "rules/rule_set.hpp"
#include "rules/rule_table_file.hpp"
#include "support/input_error.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using swarmform::support::InputError;
using swarmform::testing::run_cli;
using swarmform::testing::source_path;

namespace {

Behaviour preset(const std::string& name, bool no_north) {
  Behaviour b = Behaviour::from_preset(name);
  b.no_north = no_north;
  return b;
}

RuleSet rules_for(const Pattern& p, const std::string& variant, bool no_north, const std::string& layout = "moore") {
  const Layout l = Layout::parse(layout);
  return RuleSet(l, ActionSpace::for_layout(l), p.desired_states(l), preset(variant, no_north));
}

Pattern bundled(const std::string& name, const Layout& layout = Layout::moore()) {
  return load_pattern_file(source_path("patterns/" + name + ".txt"), layout).pattern;
}

const std::vector<std::string> kPatterns{"triangle4", "triangle9", "hexagon", "t12",  "line5",
                                         "triangle16", "triangle25", "square4", "diagonal3", "ring8"};
const std::vector<std::string> kPresets{"baseline", "alt1", "alt2", "alt3", "alt4"};

// The pattern file's text turned clockwise by a quarter, as a person would redraw it: the
// new row i is the old column i read from the bottom row up. Comment lines are dropped.
std::string turn_text_clockwise(const std::string& text) {
  std::vector<std::string> rows;
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] != ';') rows.push_back(line);
    start = end + 1;
  }
  std::size_t width = 0;
  for (auto& r : rows) width = std::max(width, r.size());
  for (auto& r : rows) r.resize(width, '.');
  std::string out;
  for (std::size_t i = 0; i < width; ++i) {
    for (std::size_t j = 0; j < rows.size(); ++j) out += rows[rows.size() - 1 - j][i] == '.' || rows[rows.size() - 1 - j][i] == ' ' ? '.' : '#';
    out += '\n';
  }
  return out;
}

}  // namespace

TEST(NoNorthTurns, OffsetTurnIsClockwise) {
  EXPECT_EQ(turn(Offset{0, 1}, 1), (Offset{1, 0}));  // N -> E
  EXPECT_EQ(turn(Offset{1, 0}, 1), (Offset{0, -1}));  // E -> S
  EXPECT_EQ(turn(Offset{1, 1}, 2), (Offset{-1, -1}));
  EXPECT_EQ(turn(Offset{2, -1}, 4), (Offset{2, -1}));
  EXPECT_EQ(turn(Offset{2, -1}, -1), turn(Offset{2, -1}, 3));
}

TEST(NoNorthTurns, MooreStateTurnIsARotationOfTheIdByTwoBits) {
  // docs/method.md §10: for moore a quarter turn moves l_i to l_(i+2): the 8-bit id rotated
  // right by 2 bits.
  const StateRotation R(Layout::moore(), ActionSpace::moore());
  for (State s = 1; s <= 255; ++s) {
    const State expected = ((s >> 2) | (s << 6)) & 0xff;
    ASSERT_EQ(R.turn(s, 1), expected) << s;
    ASSERT_EQ(R.turn(s, 2), R.turn(R.turn(s, 1), 1));
    ASSERT_EQ(R.turn(s, 4), s);
  }
  EXPECT_EQ(R.turn(28, 1), 7u);
  EXPECT_EQ(R.turn(7, 1), 193u);
  EXPECT_EQ(R.turn(193, 1), 112u);
  for (int a = 0; a < 8; ++a) EXPECT_EQ(R.turn_action(a, 1), (a + 2) % 8);
}

TEST(NoNorthTurns, TabulatedTurnAgreesWithTurningEveryOffset) {
  std::mt19937_64 rng(7);
  for (const std::string spec : {"moore", "vonneumann", "moore:2", "moore:3", "offsets:0,2;2,0;0,-2;-2,0;1,1;1,-1;-1,-1;-1,1"}) {
    const Layout l = Layout::parse(spec);
    const StateRotation R(l, ActionSpace::for_layout(l));
    for (int i = 0; i < 2000; ++i) {
      const State s = (rng() & l.full_mask()) | 1;
      for (int k = 0; k < 4; ++k) {
        // The reference: the occupied offsets turned one by one, read back as a state.
        std::vector<Offset> cells;
        for (auto o : l.occupied_offsets(s)) cells.push_back(turn(o, k));
        ASSERT_EQ(R.turn(s, k), l.state_of(cells)) << spec << " " << s << " " << k;
        ASSERT_EQ(R.turn(s, k), turn_state(l, s, k));
      }
    }
  }
}

TEST(NoNorthTurns, BurnsideMooreHas69RotationClasses) {
  const StateRotation R(Layout::moore(), ActionSpace::moore());
  // Burnside: the classes are the average number of states each turn fixes.
  int fixed[4] = {0, 0, 0, 0};
  std::set<State> representatives;
  for (State s = 1; s <= 255; ++s) {
    for (int k = 0; k < 4; ++k) fixed[k] += R.turn(s, k) == s;
    representatives.insert(R.representative(s));
  }
  EXPECT_EQ(fixed[0], 255);
  EXPECT_EQ(fixed[1], 3);
  EXPECT_EQ(fixed[2], 15);
  EXPECT_EQ(fixed[3], 3);
  EXPECT_EQ((fixed[0] + fixed[1] + fixed[2] + fixed[3]) / 4, 69);
  EXPECT_EQ(representatives.size(), 69u);
  // The same count from the rule set's class listing, and every state in exactly one class.
  const auto classes = rotation_classes(rules_for(bundled("triangle4"), "baseline", true));
  EXPECT_EQ(classes.size(), 69u);
  std::set<State> seen;
  for (const auto& c : classes)
    for (State m : c.members) EXPECT_TRUE(seen.insert(m).second) << m;
  EXPECT_EQ(seen.size(), 255u);
  // vonneumann: (15 + 1 + 3 + 1) / 4 = 5 classes.
  const Layout vn = Layout::von_neumann();
  const auto vn_classes =
      rotation_classes(RuleSet(vn, ActionSpace::for_layout(vn), {}, preset("baseline", true)));
  EXPECT_EQ(vn_classes.size(), 5u);
}

TEST(NoNorthRules, Triangle4DesiredStatesAreTheClassesOfThePatternStates) {
  // docs/method.md §10 example: 16 desired states; state 6 (W, SW), active with North, is desired.
  const Pattern p = bundled("triangle4");
  const RuleSet north = rules_for(p, "baseline", false);
  const RuleSet nn = rules_for(p, "baseline", true);
  EXPECT_EQ(north.desired(), (std::vector<State>{3, 28, 96, 162}));
  EXPECT_EQ(nn.desired(), (std::vector<State>{3, 6, 7, 12, 24, 28, 42, 48, 96, 112, 129, 138, 162, 168, 192, 193}));
  EXPECT_EQ(nn.north_desired(), north.desired());
  EXPECT_TRUE(north.is_active(6));
  EXPECT_TRUE(nn.is_desired(6));
}

TEST(NoNorthRules, ExemptionListIsClosedUnderTurns) {
  const RuleSet nn = rules_for(bundled("triangle9"), "alt4", true);
  EXPECT_EQ(nn.exempt(), (std::vector<State>{42, 138, 162, 168}));
  EXPECT_EQ(nn.north_exempt(), (std::vector<State>{162}));
  Behaviour b = preset("alt3", true);
  b.exempt = std::vector<State>{2};
  const RuleSet own(Layout::moore(), ActionSpace::moore(), {}, b);
  EXPECT_EQ(own.exempt(), (std::vector<State>{2, 8, 32, 128}));
  // An id outside the layout is still refused (before the closure could hide it).
  b.exempt = std::vector<State>{256};
  EXPECT_THROW(RuleSet(Layout::moore(), ActionSpace::moore(), {}, b), InputError);
}

TEST(NoNorthRules, EveryRuleSetWithoutNorthIsAFunctionOfTheClass) {
  // Actions turn with the state (docs/method.md §10) for every bundled pattern and preset,
  // on moore and vonneumann (with its own and with the moore moves).
  for (const auto& name : kPatterns)
    for (const auto& v : kPresets) {
      const RuleSet nn = rules_for(bundled(name), v, true);
      const auto fail = first_equivariance_failure(nn);
      EXPECT_EQ(fail.state, 0u) << name << " " << v << ": state " << fail.state << " turn " << fail.quarter_turns;
      // With North the same check is not vacuous: the triangles' rules are not closed.
      if (name == "triangle4") {
        const RuleSet north = rules_for(bundled(name), v, false);
        bool equivariant = true;
        const StateRotation R(north.layout(), north.actions());
        for (State s = 1; s <= 255 && equivariant; ++s)
          equivariant = north.actions_of(R.turn(s, 1)) == R.turn_actions(north.actions_of(s), 1);
        EXPECT_FALSE(equivariant) << v;
      }
    }
  const Layout vn = Layout::von_neumann();
  for (const auto& v : kPresets)
    for (const auto& actions : {ActionSpace::von_neumann(), ActionSpace::moore()}) {
      const RuleSet nn(vn, actions, bundled("line5", vn).desired_states(vn), preset(v, true));
      EXPECT_EQ(first_equivariance_failure(nn).state, 0u) << v;
    }
}

TEST(NoNorthRules, TurningThePatternFileChangesNothingWithoutNorth) {
  // A pattern redrawn a quarter turn clockwise: without North the rule set is the same, state
  // by state; with North the desired states are the old ones turned, and the rules differ.
  for (const auto& name : kPatterns) {
    const std::string text = swarmform::testing::slurp(source_path("patterns/" + name + ".txt"));
    const Pattern p = parse_pattern_text(text, name, Layout::moore()).pattern;
    const std::string turned_text = turn_text_clockwise(text);
    const Pattern q = parse_pattern_text(turned_text, name + " turned", Layout::moore()).pattern;
    ASSERT_EQ(q, turned(p, 1)) << name << "\n" << turned_text;
    const StateRotation R(Layout::moore(), ActionSpace::moore());
    std::vector<State> expected;
    for (State s : p.desired_states(Layout::moore())) expected.push_back(R.turn(s, 1));
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(q.desired_states(Layout::moore()), expected) << name;
    for (const auto& v : kPresets) {
      const RuleSet a = rules_for(p, v, true), b = rules_for(q, v, true);
      EXPECT_EQ(a.desired(), b.desired()) << name << " " << v;
      for (State s = 1; s <= 255; ++s) ASSERT_EQ(a.actions_of(s), b.actions_of(s)) << name << " " << v << " " << s;
      const RuleSet c = rules_for(p, v, false), d = rules_for(q, v, false);
      const bool symmetric = p == q;  // a pattern equal to its own turn (square4, ring8)
      EXPECT_EQ(c.desired() == d.desired(), symmetric) << name << " " << v;
    }
  }
}

TEST(NoNorthRules, LayoutsNotClosedUnderAQuarterTurnAreRefused) {
  // A camera looking N and NE only: (0,1) turns into (1,0), which it does not sense.
  const Layout camera = Layout::parse("offsets:0,1;1,1");
  try {
    RuleSet(camera, ActionSpace::for_layout(camera), {}, preset("baseline", true));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--layout"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(0,1) turns into (1,0)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0 degrees only"), std::string::npos) << msg;
  }
  // Closed under half turns only: says so.
  const Layout axis = Layout::parse("offsets:0,1;0,-1");
  EXPECT_EQ(closing_turns(axis.offsets()), (std::vector<int>{0, 2}));
  try {
    RuleSet(axis, ActionSpace::for_layout(axis), {}, preset("baseline", true));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0 and 180 degrees"), std::string::npos) << e.what();
  }
  // A closed user layout is accepted; an action space that is not closed is refused by name.
  const Layout plus = Layout::parse("offsets:0,1;1,0;0,-1;-1,0");
  EXPECT_NO_THROW(RuleSet(plus, ActionSpace::for_layout(plus), {}, preset("baseline", true)));
  try {
    RuleSet(plus, ActionSpace::parse("moves:0,1;1,0"), {}, preset("baseline", true));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--actions"), std::string::npos) << e.what();
  }
  // With North nothing is asked of the layout.
  EXPECT_NO_THROW(RuleSet(camera, ActionSpace::for_layout(camera), {}, preset("baseline", false)));
}

TEST(NoNorthRules, ImportedTablesMustBeFunctionsOfTheClass) {
  const Pattern p = bundled("triangle9");
  for (const auto& v : kPresets) {
    const RuleSet nn = rules_for(p, v, true);
    const auto table = parse_swarmulator_table(write_swarmulator_table(nn), "t", nn.layout(), nn.actions());
    const RuleSet back = RuleSet::from_table(nn.layout(), nn.actions(), p.desired_states(nn.layout()), table, true);
    for (State s = 1; s <= 255; ++s) ASSERT_EQ(back.actions_of(s), nn.actions_of(s)) << v << " " << s;
    EXPECT_EQ(back.desired(), nn.desired());
  }
  // A table derived with North is not a function of the class.
  const RuleSet north = rules_for(p, "alt4", false);
  const auto table = parse_swarmulator_table(write_swarmulator_table(north), "t", north.layout(), north.actions());
  EXPECT_THROW(RuleSet::from_table(north.layout(), north.actions(), {}, table, true), InputError);
}

TEST(NoNorthCli, RulesListsTheClassesAndRecordsTheOption) {
  const auto r = run_cli("rules triangle4 --no-north --table-limit 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("desired states S_des (16: the pattern's 4 and their quarter turns)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rotation classes (69: 4 desired,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no North"), std::string::npos);
  const auto j = run_cli("rules triangle4 --no-north --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_TRUE(doc["behaviour"]["no_north"].get<bool>());
  EXPECT_EQ(doc["rotation_classes"].size(), 69u);
  EXPECT_EQ(doc["desired"].size(), 16u);
  EXPECT_EQ(doc["desired_with_north"], nlohmann::json::parse("[3,28,96,162]"));
  // With North the JSON says so and has no classes.
  const auto n = nlohmann::json::parse(run_cli("rules triangle4 --format json").out);
  EXPECT_FALSE(n["behaviour"]["no_north"].get<bool>());
  EXPECT_FALSE(n.contains("rotation_classes"));
}

TEST(NoNorthCli, NotClosedLayoutIsExit2NamingTheOption) {
  const auto r = run_cli("rules line5 --no-north --layout 'offsets:1,0;-1,0;0,1'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--layout"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("quarter turn"), std::string::npos) << r.err;
  for (const std::string cmd : {"prove", "verify", "unique", "global"}) {
    const auto c = run_cli(cmd + " line5 --no-north --layout 'offsets:1,0;-1,0;0,1'");
    EXPECT_EQ(c.exit_code, 2) << cmd << ": " << c.err;
    EXPECT_NE(c.err.find("--layout"), std::string::npos) << cmd << ": " << c.err;
  }
}
