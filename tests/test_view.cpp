// Trace reading, the state classes of every frame, and the viewer page.
#include <algorithm>
#include <random>
#include <unordered_set>

#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "core/pattern.hpp"
#include "report/trace_classes.hpp"
#include "report/view_page.hpp"
#include "sim/runner/trace_reader.hpp"
#include "support/input_error.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::report;
using nlohmann::json;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::source_path;
using swarmform::testing::temp_dir;

namespace {

const std::string kHeader =
    R"({"kind":"grid","version":1,"trial":0,"seed":1,"pattern":[[1,1],[0,0],[1,0],[2,0]],"layout":"moore",)"
    R"("behaviour":{"preset":"baseline"},"start":[[0,0],[1,0],[2,0],[3,0]]})";

std::string error_of(const std::string& text) {
  try {
    parse_trace(text, "t.jsonl");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<Cell> sorted(std::vector<Cell> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST(ViewTrace, GridFixtureReplaysToItsFinalArrangement) {
  const Trace t = read_trace(source_path("tests/data/traces/grid-triangle4.jsonl"));
  EXPECT_EQ(t.kind, "grid");
  EXPECT_EQ(t.robots, 4u);
  EXPECT_EQ(t.frame_count(), 6u);  // the start and 5 moves
  EXPECT_EQ(t.outcome, "formed");
  EXPECT_EQ(sorted(t.grid_positions(5)), sorted({{0, 0}, {1, 0}, {2, 0}, {1, 1}}));
  EXPECT_EQ(Pattern(t.grid_positions(5)), Pattern({{1, 1}, {0, 0}, {1, 0}, {2, 0}}));
  EXPECT_EQ(t.grid_positions(3)[0], (Cell{0, 1}));
}

TEST(ViewTrace, FrameEntriesMustBeWholeNumbersInRange) {
  const std::string header = R"({"kind":"continuous","version":1,"robots":2})";
  const std::string end = R"({"end":"formed"})";
  const auto frame = [](const std::string& extra) { return R"({"t":0.5,"pos":[[0.0,0.0],[1.0,0.0]],)" + extra + "}"; };
  EXPECT_EQ(error_of(header + "\n" + frame(R"("acting":[0,1],"state":[32,34])") + "\n" + end + "\n"), "");
  EXPECT_NE(error_of(header + "\n" + frame(R"("state":[32,5.5e65])") + "\n" + end).find("t.jsonl:2: \"state\" holds an entry that is not a state id"),
            std::string::npos);
  EXPECT_NE(error_of(header + "\n" + frame(R"("state":[32,-1])") + "\n" + end).find("not a state id"), std::string::npos);
  EXPECT_NE(error_of(header + "\n" + frame(R"("acting":[0,1e300])") + "\n" + end).find("t.jsonl:2: \"acting\" holds an entry that is not a whole number"),
            std::string::npos);
  EXPECT_NE(error_of(header + "\n" + frame(R"("acting":[0.5,1])") + "\n" + end).find("not a whole number"), std::string::npos);
}

TEST(ViewTrace, BadTracesNameTheLine) {
  const std::string end = R"({"end":"formed","steps":1,"final":[[0,0],[1,0],[2,0],[3,1]]})";
  const std::string ok_move = R"({"step":1,"robot":3,"from":[3,0],"to":[3,1],"action":0})";
  EXPECT_EQ(error_of(kHeader + "\n" + ok_move + "\n" + end + "\n"), "");
  EXPECT_NE(error_of(kHeader + "\n" + R"({"step":1,"robot":3,"from":[2,0],"to":[3,1]})" + "\n" + end).find("t.jsonl:2:"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + R"({"step":1,"robot":2,"from":[2,0],"to":[3,0]})" + "\n" + end).find("occupied"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + R"({"step":2,"robot":3,"from":[3,0],"to":[3,1]})" + "\n" + end).find("out of order"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + R"({"step":1,"robot":9,"from":[3,0],"to":[3,1]})" + "\n" + end).find("robot 9"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + ok_move + "\n").find("no end record"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + ok_move + "\n" + R"({"end":"formed","steps":1,"final":[[0,0],[1,0],[2,0],[3,0]]})")
                .find("t.jsonl:3: the final arrangement differs"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + ok_move + "\n" + R"({"end":"formed","steps":4})").find("says 4 steps"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"kind":"movie"})").find("unknown trace kind"), std::string::npos);
  EXPECT_NE(error_of("not json\n").find("t.jsonl:1:"), std::string::npos);
  EXPECT_NE(error_of("").find("empty trace"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n" + R"({"end":"stuck"})" + "\n" + ok_move).find("after the end record"),
            std::string::npos);
  const std::string cont = R"({"kind":"continuous","robots":2,"pattern":[[0,0],[1,0]]})";
  EXPECT_NE(error_of(cont + "\n" + R"({"t":0,"pos":[[0,0]]})" + "\n" + R"({"end":"formed"})").find("1 positions"),
            std::string::npos);
  EXPECT_NE(error_of(cont + "\n" + R"({"end":"formed"})").find("no frame"), std::string::npos);
}

TEST(ViewClasses, TriangleFixtureClassesByHand) {
  const Trace t = read_trace(source_path("tests/data/traces/grid-triangle4.jsonl"));
  const RuleSet rules = rules_for_trace(t);
  EXPECT_EQ(rules.desired(), (std::vector<State>{3, 28, 96, 162}));
  const auto c = classify_trace(t, rules);
  ASSERT_EQ(c.per_frame.size(), t.frame_count());
  // A line of 4: ends see only E (32) or W (2), the middle ones W+E (34): none is desired,
  // and each has a safe move (e.g. a diagonal step that keeps a neighbour).
  EXPECT_EQ(c.per_frame.front(), "aaaa");
  EXPECT_EQ(c.per_frame.back(), "dddd");
}

TEST(ViewClasses, IncrementalClassesEqualRecomputingEveryFrame) {
  // A long random walk of single-robot moves (any moves, not only safe ones), then every
  // frame's classes recomputed from scratch.
  const Layout moore = Layout::moore();
  for (const char* variant : {"baseline", "alt4"}) {
    std::mt19937 rng(7);
    std::vector<Cell> pos{{0, 0}, {1, 0}, {2, 0}, {1, 1}, {0, 1}, {2, 2}};
    std::unordered_set<Cell, CellHash> occ(pos.begin(), pos.end());
    json header = {{"kind", "grid"}, {"layout", "moore"}, {"behaviour", variant},
                   {"pattern", {{0, 0}, {1, 0}, {2, 0}, {1, 1}, {0, 1}, {2, 1}}}, {"start", json::array()}};
    for (auto c : pos) header["start"].push_back({c.x, c.y});
    std::string text = header.dump() + "\n";
    std::vector<std::vector<Cell>> frames{pos};
    for (int step = 1; step <= 400; ++step) {
      const std::size_t r = rng() % pos.size();
      const Cell to = pos[r] + moore.offset(static_cast<int>(rng() % 8));
      if (occ.count(to)) {
        --step;
        continue;
      }
      text += json({{"step", step}, {"robot", r}, {"from", {pos[r].x, pos[r].y}}, {"to", {to.x, to.y}}}).dump() + "\n";
      occ.erase(pos[r]);
      occ.insert(to);
      pos[r] = to;
      frames.push_back(pos);
    }
    text += R"({"end":"capped","steps":400})";
    const Trace t = parse_trace(text, "walk");
    const RuleSet rules = rules_for_trace(t);
    const auto c = classify_trace(t, rules);
    ASSERT_EQ(c.per_frame.size(), 401u);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      std::unordered_set<Cell, CellHash> o(frames[f].begin(), frames[f].end());
      std::string expect;
      for (auto cell : frames[f]) expect += class_code(rules, state_at(moore, o, cell));
      ASSERT_EQ(c.per_frame[f], expect) << variant << " frame " << f;
    }
  }
}

TEST(ViewClasses, ContinuousClassesFromTheFramesStateIds) {
  const Trace t = read_trace(source_path("tests/data/traces/continuous-triangle4.jsonl"));
  EXPECT_EQ(t.frame_count(), 6u);
  const RuleSet rules = rules_for_trace(t);
  EXPECT_EQ(rules.behaviour().preset, "alt4");
  const auto c = classify_trace(t, rules);
  EXPECT_EQ(c.per_frame.back(), "dddd");  // 96, 162, 3, 28: the triangle's own states
  // Frame 0: 32 (E only) and 34 (W+E) and 4 (SW only) are not desired; 3 is.
  EXPECT_EQ(c.per_frame[0][2], 'd');
  EXPECT_NE(c.per_frame[0][0], 'd');
  EXPECT_EQ(c.per_frame[0][0], class_code(rules, 32));
}

TEST(ViewPage, DataFollowsTheTrace) {
  const Trace a = read_trace(source_path("tests/data/traces/grid-triangle4.jsonl"));
  const Trace b = read_trace(source_path("tests/data/traces/grid-line5.jsonl"));
  const auto da = view_data(a, classify_trace(a, rules_for_trace(a)));
  const auto db = view_data(b, classify_trace(b, rules_for_trace(b)));
  EXPECT_EQ(da["frameCount"], 6);
  EXPECT_EQ(db["frameCount"], 3);
  EXPECT_EQ(da["grid"]["moves"].size(), 5u * 5u);
  EXPECT_EQ(db["robots"], 5);
  EXPECT_EQ(db["rules"], "moore, alt1");
  const auto html = view_html(a, classify_trace(a, rules_for_trace(a)));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
  EXPECT_NE(html.find("window.viewer"), std::string::npos);
}

TEST(ViewCli, WritesThePageAndRejectsBadTraces) {
  const auto dir = temp_dir("view-cli");
  const auto out = (dir / "v.html").string();
  auto r = run_cli("view tests/data/traces/grid-triangle4.jsonl --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(out).find("\"frameCount\":6"), std::string::npos);
  std::ofstream(dir / "bad.jsonl") << kHeader << "\n{\"step\":1,\"robot\":0,\"from\":[5,5],\"to\":[6,6]}\n";
  r = run_cli("view " + (dir / "bad.jsonl").string() + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl:2:"), std::string::npos) << r.err;
  EXPECT_EQ(run_cli("view missing.jsonl").exit_code, 2);
  std::filesystem::remove_all(dir);
}
