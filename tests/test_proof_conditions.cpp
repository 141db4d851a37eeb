// Each condition of the local proof on hand-made rule tables built to pass it and built to
// fail it, checking the witness reported.
#include <algorithm>
#include <unordered_set>

#include <gtest/gtest.h>

#include "core/local_state.hpp"
#include "core/pattern.hpp"
#include "core/pattern_file.hpp"
#include "proof/local_proof.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::proof;
using namespace swarmform::proof;

namespace {

using Table = std::vector<std::pair<State, ActionMask>>;
const Layout kMoore = Layout::moore();

State st(std::initializer_list<Offset> cells) { return kMoore.state_of(std::vector<Offset>(cells)); }
const Offset N{0, 1}, NE{1, 1}, E{1, 0}, SE{1, -1}, S{0, -1}, SW{-1, -1}, W{-1, 0}, NW{-1, 1};

RuleSet table_rules(std::vector<State> desired, const Table& table) {
  return RuleSet::from_table(kMoore, ActionSpace::moore(), std::move(desired), table);
}

// Every non-desired state gets `mask` except the states in `static_states`.
Table all_but(const std::vector<State>& static_states, const std::vector<State>& desired, ActionMask mask) {
  Table t;
  for (State s = 1; s <= 255; ++s)
    if (std::find(static_states.begin(), static_states.end(), s) == static_states.end() &&
        std::find(desired.begin(), desired.end(), s) == desired.end())
      t.push_back({s, mask});
  return t;
}

// The baseline table (Q_safe) as a hand-made table: must give the same as the RuleSet.
Table safe_table(const std::vector<State>& desired) {
  const SafetyModel safety(kMoore, ActionSpace::moore());
  Table t;
  for (State s = 1; s <= 255; ++s)
    if (std::find(desired.begin(), desired.end(), s) == desired.end()) t.push_back({s, safety.safe_actions(s)});
  return t;
}

bool contains(const std::vector<State>& v, State s) { return std::find(v.begin(), v.end(), s) != v.end(); }

const ProofOptions kOptions{10};

// ------------------------------------------------------------------ Lemma 1

TEST(ProofConditions, Lemma1FailsWhenNoRobotMoves) {
  // No state has an action: G1 and G2 are empty, so no state but d itself reaches d.
  const RuleSet rules = table_rules({3, 28}, {});
  const LocalGraphBuilder builder(rules);
  const auto r = check_lemma1(rules, build_local_graphs(builder), kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  EXPECT_EQ(r.failing_states.size(), 255u);
  ASSERT_EQ(r.witnesses.size(), 2u);
  EXPECT_EQ(r.witnesses[0].detail["desired"], 3);
  EXPECT_EQ(r.witnesses[0].detail["cannot_reach_count"], 254);
  EXPECT_TRUE(r.witnesses[0].detail["predecessors"].empty());
  EXPECT_NE(r.witnesses[0].text.find("No edge of G1 + G2 enters 3"), std::string::npos);
}

TEST(ProofConditions, Lemma1HoldsForTheSafeTableOfTriangle4AndAgreesWithTheRuleSet) {
  const std::vector<State> desired{3, 28, 96, 162};
  const RuleSet table = table_rules(desired, safe_table(desired));
  const RuleSet derived(kMoore, ActionSpace::moore(), desired, Behaviour::from_preset("baseline"));
  for (const RuleSet* rules : {&table, &derived}) {
    const LocalGraphBuilder builder(*rules);
    const auto r = check_lemma1(*rules, build_local_graphs(builder), kOptions);
    EXPECT_EQ(r.verdict, Verdict::holds);
    EXPECT_TRUE(r.failing_states.empty());
  }
}

TEST(ProofConditions, Lemma1FailsWhenOneDesiredStateIsOnlyEnteredFromItsOwnClosedSet) {
  // Only the state N-only (128) can act, and only by stepping E: 128 -> NW (1) plus any
  // subset of the cells newly in view. 1 is static, so nothing but 128 reaches anything.
  const RuleSet rules = table_rules({1}, {{128, ActionMask{1} << 2}});
  const LocalGraphBuilder builder(rules);
  const auto graphs = build_local_graphs(builder);
  const auto r = check_lemma1(rules, graphs, kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  ASSERT_EQ(r.witnesses.size(), 1u);
  const auto preds = r.witnesses[0].detail["predecessors"].get<std::vector<State>>();
  EXPECT_EQ(preds, std::vector<State>{128});  // only 128 -> 1 (no newly visible robot)
  EXPECT_FALSE(contains(r.failing_states, 128));
  EXPECT_FALSE(contains(r.failing_states, 1));
  EXPECT_EQ(r.failing_states.size(), 253u);
}

// ------------------------------------------------------------------ Lemma 2 (1)

// Rebuilds the world a witness describes and reads every assigned robot's state off it.
void expect_consistent_assignment(const Layout& L, const Witness& w) {
  const State blocked = w.detail["blocked"];
  std::unordered_set<Cell, CellHash> world{{0, 0}};
  for (auto o : L.occupied_offsets(blocked)) world.insert(o);
  for (const auto& a : w.detail["assignment"]) {
    const Offset p{a["cell"][0], a["cell"][1]};
    const State t = a["state"];
    for (int l = 0; l < L.size(); ++l)
      if (t & L.bit(l)) world.insert(p + L.offset(l));
  }
  for (const auto& a : w.detail["assignment"]) {
    const Offset p{a["cell"][0], a["cell"][1]};
    EXPECT_EQ(state_at(L, world, p), a["state"].get<State>()) << "robot at (" << p.x << "," << p.y << ")";
  }
  // The blocked robot still sees exactly its state: the assignment adds nothing in its view.
  EXPECT_EQ(state_at(L, world, {0, 0}), blocked);
}

TEST(ProofConditions, Lemma2CliquesFailsWhenALoneDesiredStateFormsAClique) {
  // Desired: W only (2). Blocked: E+W (34). The robot at E can be in state W-only: it sees
  // the centre at its W and nothing else (cells N, NE, S, SE of the centre are empty).
  const RuleSet rules = table_rules({2}, all_but({34}, {2}, 1));
  const auto r = check_lemma2_cliques(rules, kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  EXPECT_EQ(r.failing_states, std::vector<State>{34});
  ASSERT_EQ(r.witnesses.size(), 1u);
  EXPECT_EQ(r.witnesses[0].detail["clique"], nlohmann::json::parse("[[1,0]]"));
  EXPECT_EQ(r.witnesses[0].detail["assignment"][0]["state"], 2);
  expect_consistent_assignment(kMoore, r.witnesses[0]);
}

TEST(ProofConditions, Lemma2CliquesHoldsWhenTheCentreCannotBeSeen) {
  // Blocked N+S (136): the robot at N would need the centre at its S; W-only (2) has none.
  const RuleSet rules = table_rules({2}, all_but({136}, {2}, 1));
  const auto r = check_lemma2_cliques(rules, kOptions);
  EXPECT_EQ(r.verdict, Verdict::holds);
  EXPECT_TRUE(r.failing_states.empty());
}

TEST(ProofConditions, CliqueAssignmentNeedsPairwiseAgreementOnUnseenCells) {
  // Clique {N, NW} of a blocked centre. NW's candidate sees (-1,2) occupied (its N), N's
  // candidate sees it empty (its NW): each is consistent with the centre, not with each other.
  const State blocked = st({N, NW, S});
  const State clique = st({N, NW});
  const State nw_robot = st({SE, E, N});       // from (-1,1): centre, the N robot, and (-1,2)
  const State n_robot = st({S, W});            // from (0,1): centre and the NW robot
  const State n_robot_sees = st({S, W, NW});   // ... and (-1,2)
  EXPECT_FALSE(clique_assignment(kMoore, blocked, clique, {nw_robot, n_robot}).has_value());
  auto a = clique_assignment(kMoore, blocked, clique, {nw_robot, n_robot, n_robot_sees});
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(*a, (std::vector<State>{n_robot_sees, nw_robot}));  // robots in link order: N, NW
}

TEST(ProofConditions, Lemma2CliquesOnTriangle9FindsBlocked83) {
  // Hand-checked: 83 = NE+SE+W+NW is blocked; its clique {W, NW} can be a 163 (N,E,W,NW)
  // under a 31 (SE,S,SW,W,NW): the left edge of a triangle.
  const Pattern p = parse_pattern_text("..#..\n.###.\n#####\n", "t", kMoore).pattern;
  const RuleSet rules(kMoore, ActionSpace::moore(), p.desired_states(kMoore), Behaviour::from_preset("baseline"));
  const auto r = check_lemma2_cliques(rules, kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  EXPECT_TRUE(contains(r.failing_states, 83));
  for (const auto& w : r.witnesses) expect_consistent_assignment(kMoore, w);
}

// ------------------------------------------------------------------ Lemma 2 (2)

TEST(ProofConditions, Lemma2LoopsHoldsWhenANeighbourCanStepAround) {
  // Only N+S (136) is static; its N neighbour (in a one-neighbour state, all moves allowed)
  // steps E to NE: 136 -> NE+S (72), which is active.
  const RuleSet rules = table_rules({}, all_but({136}, {}, 0xff));
  const LocalGraphBuilder builder(rules);
  const auto r = check_lemma2_loops(builder, kOptions);
  EXPECT_EQ(r.verdict, Verdict::holds);
}

TEST(ProofConditions, Lemma2LoopsFailsWhenEveryStepAroundLandsStatic) {
  // The G2r moves out of 136 (a neighbour steps to another cell the observer sees): the N
  // robot to NW (9), NE (72), W (10) or E (40); the S robot to SW (132), SE (144), W (130)
  // or E (160). Make all of them static too.
  const std::vector<State> statics{136, 9, 10, 40, 72, 130, 132, 144, 160};
  const RuleSet rules = table_rules({}, all_but(statics, {}, 0xff));
  const LocalGraphBuilder builder(rules);
  const auto r = check_lemma2_loops(builder, kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  ASSERT_TRUE(contains(r.failing_states, 136));
  const Witness* w = nullptr;
  for (const auto& x : r.witnesses)
    if (x.detail["state"] == 136) w = &x;
  ASSERT_NE(w, nullptr);
  std::vector<State> targets;
  for (const auto& e : w->detail["g2r_edges"]) {
    targets.push_back(e["to"]);
    // The example neighbour state sees the observer at its own opposite side and may act.
    const State t = e["neighbour_state"];
    const Offset o{e["neighbour"][0], e["neighbour"][1]};
    EXPECT_TRUE(t & kMoore.bit(kMoore.link_of(-o)));
    EXPECT_NE(rules.actions_of(t), 0u);
  }
  std::sort(targets.begin(), targets.end());
  EXPECT_EQ(targets, (std::vector<State>{9, 10, 40, 72, 130, 132, 144, 160}));
}

TEST(ProofConditions, Lemma2LoopsFailsWithNoMovesAtAll) {
  const RuleSet rules = table_rules({}, {});
  const LocalGraphBuilder builder(rules);
  const auto r = check_lemma2_loops(builder, kOptions);
  EXPECT_EQ(r.failing_states.size(), 28u);  // every two-neighbour state of moore
  EXPECT_NE(r.witnesses[0].text.find("no G2r edge"), std::string::npos);
}

// ------------------------------------------------------------------ Theorem condition 3

TEST(ProofConditions, ExplorationFailsWhenTheRobotStopsAfterOneStep) {
  // N-only (128) may only step E; there it is NW-only (1), which is static.
  const RuleSet rules = table_rules({}, {{128, ActionMask{1} << 2}});
  const Exploration e = explore(rules, 128);
  EXPECT_EQ(e.targets.size(), 8u);  // the 8 cells around the neighbour at N
  EXPECT_EQ(e.reached, (std::vector<Offset>{{0, 0}, {1, 0}}));
  EXPECT_EQ(e.unreached.size(), 6u);
  const auto r = check_exploration(rules, kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  EXPECT_EQ(r.failing_states, std::vector<State>{128});
  EXPECT_EQ(r.witnesses[0].detail["unreached"].size(), 6u);
}

TEST(ProofConditions, ExplorationHoldsWhenTheRobotCanCircle) {
  // Q_safe with nothing desired: a robot walks around any single neighbour.
  const RuleSet rules = table_rules({}, safe_table({}));
  const Exploration e = explore(rules, 128);
  EXPECT_TRUE(e.unreached.empty());
  EXPECT_EQ(e.reached.size(), 8u);
  // Restricted to the one-neighbour states, the condition holds.
  Table t;
  const SafetyModel safety(kMoore, ActionSpace::moore());
  for (State s = 1; s <= 255; ++s)
    if (neighbour_count(s) == 1) t.push_back({s, safety.safe_actions(s)});
  EXPECT_EQ(check_exploration(table_rules({}, t), kOptions).verdict, Verdict::holds);
}

TEST(ProofConditions, ExplorationStopsAtStaticStates) {
  // Neighbour at N; every first step (E, W, NE, NW) lands in a desired state (the
  // neighbour at NW, NE, W or E), which ends the path: the row above is never reached.
  const std::vector<State> desired{1, 64, 2, 32};
  const RuleSet rules = table_rules(desired, safe_table(desired));
  const Exploration e = explore(rules, 128);
  EXPECT_EQ(e.reached, (std::vector<Offset>{{-1, 1}, {1, 1}, {-1, 0}, {0, 0}, {1, 0}}));
  EXPECT_EQ(e.unreached, (std::vector<Offset>{{-1, 2}, {0, 2}, {1, 2}}));
}

// ------------------------------------------------------------------ Theorem condition 4

TEST(ProofConditions, ArrivalsFailForBlocked17OnTheBaseline) {
  // 17 = SE+NW is blocked; a robot arriving at NE gives NE+SE+NW (81), still blocked:
  // three cliques, and no cell touches all of them.
  const RuleSet rules(kMoore, ActionSpace::moore(), {}, Behaviour::from_preset("baseline"));
  const LocalGraphBuilder builder(rules);
  const auto r = check_arrivals(builder, kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  ASSERT_TRUE(contains(r.failing_states, 17));
  bool found = false;
  for (const auto& w : r.witnesses)
    if (w.detail["state"] == 17)
      for (const auto& a : w.detail["arrivals"]) found = found || (a["to"] == 81 && a["cell"] == nlohmann::json::parse("[1,1]"));
  EXPECT_TRUE(found);
}

TEST(ProofConditions, ArrivalsHoldWhenEveryArrivalActivates) {
  // Only 128 is static; any arrival gives a two-neighbour state, all active.
  EXPECT_EQ(check_arrivals(LocalGraphBuilder(table_rules({}, all_but({128}, {}, 1))), kOptions).verdict, Verdict::holds);
  // Surrounded is the exception: 127 (all but N) static, its only arrival fills every link.
  EXPECT_EQ(check_arrivals(LocalGraphBuilder(table_rules({}, all_but({127, 255}, {}, 1))), kOptions).verdict,
            Verdict::holds);
  // ... but 254 -> 255 is fine and 126 -> 127 (static) is not.
  const auto r = check_arrivals(LocalGraphBuilder(table_rules({}, all_but({126, 127, 255}, {}, 1))), kOptions);
  EXPECT_EQ(r.verdict, Verdict::fails);
  EXPECT_EQ(r.failing_states, std::vector<State>{126});
}

// ------------------------------------------------------------------ the whole proof

TEST(ProofConditions, Lemma2IsNotNeededWhenEveryActiveStateIsSimplicial) {
  // Only simplicial one-neighbour states act.
  Table t;
  const SafetyModel safety(kMoore, ActionSpace::moore());
  for (State s = 1; s <= 255; ++s)
    if (neighbour_count(s) == 1) t.push_back({s, safety.safe_actions(s)});
  const auto report = prove(table_rules({}, t), kOptions);
  EXPECT_FALSE(report.lemma2_needed);
  EXPECT_EQ(report.get("lemma2.1").verdict, Verdict::not_needed);
  EXPECT_EQ(report.get("lemma2.2").verdict, Verdict::not_needed);
  EXPECT_TRUE(report.get("lemma2.2").evaluated.has_value());
  EXPECT_EQ(report.get("theorem.2").verdict, Verdict::holds);
  EXPECT_EQ(report.get("theorem.3").verdict, Verdict::holds);
}

TEST(ProofConditions, TheoremConditionsFollowTheLemmas) {
  const Pattern p = parse_pattern_text("..#..\n.###.\n#####\n", "t", kMoore).pattern;
  const RuleSet rules(kMoore, ActionSpace::moore(), p.desired_states(kMoore), Behaviour::from_preset("baseline"));
  const auto report = prove(rules, kOptions);
  EXPECT_TRUE(report.lemma2_needed);
  EXPECT_EQ(report.get("theorem.1").verdict, report.get("lemma1").verdict);
  EXPECT_EQ(report.get("theorem.2").verdict, Verdict::fails);  // Lemma 2 (1) fails (blocked 83)
  EXPECT_FALSE(report.proven);
  ASSERT_TRUE(report.graph_sizes.has_value());
}

}  // namespace

namespace {

// ------------------------------------------------------------------ weaker variants

TEST(ProofConditions, WeakerExplorationLetsDesiredStatesBePassed) {
  // The case above: every first step lands in a desired state. With desired states passable
  // (acting as Q_safe would without S_des) the robot walks on and reaches the row above.
  const std::vector<State> desired{1, 64, 2, 32};
  const RuleSet rules = RuleSet(kMoore, ActionSpace::moore(), desired, Behaviour::from_preset("baseline"));
  const RuleSet passable(kMoore, ActionSpace::moore(), {}, Behaviour::from_preset("baseline"));
  EXPECT_FALSE(explore(rules, 128).unreached.empty());
  EXPECT_TRUE(explore(rules, 128, &passable).unreached.empty());
  const auto strict = check_exploration(rules, kOptions);
  const auto weak = check_exploration(rules, kOptions, &passable);
  EXPECT_EQ(strict.id, "theorem.3");
  EXPECT_EQ(weak.id, "theorem.3+through-desired");
  EXPECT_TRUE(contains(strict.failing_states, 128));
  EXPECT_FALSE(contains(weak.failing_states, 128));
  EXPECT_LE(weak.failing_count, strict.failing_count);
}

TEST(ProofConditions, Lemma1FailsForAFullySurroundedDesiredStateButNotWithArrivals) {
  // A robot never becomes surrounded (255) through G1 (its old cell is in view and empty) or
  // G2 (a neighbour moving in view leaves its old link empty): only an arrival (G3) can do it.
  const Pattern p = parse_pattern_text("...#...\n..###..\n.#####.\n#######\n", "t", kMoore).pattern;
  const RuleSet rules(kMoore, ActionSpace::moore(), p.desired_states(kMoore), Behaviour::from_preset("baseline"));
  ASSERT_TRUE(rules.is_desired(255));
  const LocalGraphBuilder builder(rules);
  const auto graphs = build_local_graphs(builder);
  const auto strict = check_lemma1(rules, graphs, kOptions);
  EXPECT_EQ(strict.verdict, Verdict::fails);
  ASSERT_EQ(strict.witnesses.size(), 1u);
  EXPECT_EQ(strict.witnesses[0].detail["desired"], 255);
  EXPECT_TRUE(strict.witnesses[0].detail["predecessors"].empty());
  const auto weak = check_lemma1(rules, graphs, kOptions, true);
  EXPECT_EQ(weak.id, "lemma1+arrivals");
  EXPECT_EQ(weak.verdict, Verdict::holds);
  // The weaker variant never changes the conclusion.
  ProofOptions with{10, true, true};
  const auto a = prove(rules, kOptions), b = prove(rules, with);
  EXPECT_EQ(a.proven, b.proven);
  EXPECT_EQ(b.weaker.size(), 2u);
  EXPECT_EQ(b.get("lemma1").verdict, Verdict::fails);
}

TEST(ProofConditions, LargeLayoutLemma1FindsDeadEnds) {
  // moore:2 under alt4: a robot whose only neighbour is at (-2,2) cannot move (no unit move
  // puts it N/E/S/W of that neighbour), and the neighbour cannot move either: a dead end.
  const Layout L = Layout::moore(2);
  const RuleSet rules(L, ActionSpace::for_layout(L), {L.bit(0) | L.bit(2)}, Behaviour::from_preset("alt4"));
  const LocalGraphBuilder builder(rules);
  const State corner = L.bit(L.link_of({-2, 2}));
  EXPECT_FALSE(builder.has_g1_or_g2_edge(corner));
  EXPECT_TRUE(builder.has_g1_or_g2_edge(L.bit(L.link_of({0, 1}))));
}

}  // namespace
