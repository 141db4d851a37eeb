// `swarmform prove` through the real binary: exit codes, text, JSON fields, Graphviz files.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

namespace {

// Every move onto an empty sensed cell, for every state but the 2x2 square's desired ones
// (E+S+SE 56, W+S+SW 14, N+E+NE 224, N+W+NW 131): a hand-made table that meets all four
// theorem conditions.
std::string square4_all_moves_table(const std::filesystem::path& dir) {
  const auto path = dir / "all_moves.txt";
  std::ofstream out(path);
  for (int s = 1; s < 256; ++s) {
    if (s == 56 || s == 14 || s == 224 || s == 131) continue;
    std::string line = std::to_string(s);
    for (int a = 0; a < 8; ++a)
      if (!(s >> (7 - a) & 1)) {
        line += ' ';
        line += std::to_string(a);
      }
    if (s != 255) out << line << "\n";
  }
  return path.string();
}

}  // namespace

TEST(CliProve, Triangle9BaselineIsNotProvenAndSaysWhy) {
  const auto r = run_cli("prove patterns/triangle9.txt");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("Lemma 1 (achievable)"), std::string::npos);
  EXPECT_NE(r.out.find("blocked state 83"), std::string::npos);  // Lemma 2 (1) witness
  EXPECT_NE(r.out.find("NOT PROVEN"), std::string::npos);
}

TEST(CliProve, JsonCarriesEveryConditionAndEveryFailingState) {
  const auto r = run_cli("prove triangle9 --format json --witnesses 1");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["proven"]);
  std::vector<std::string> ids;
  for (const auto& c : j["conditions"]) ids.push_back(c["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"lemma1", "lemma2.1", "lemma2.2", "theorem.1", "theorem.2", "theorem.3",
                                           "theorem.4"}));
  const auto& l21 = j["conditions"][1];
  EXPECT_EQ(l21["verdict"], "fails");
  EXPECT_EQ(l21["failing_states"], (std::vector<int>{83, 93, 101}));
  EXPECT_EQ(l21["witnesses"].size(), 1u);
  EXPECT_EQ(l21["witnesses"][0]["pictures"]["83"], (std::vector<std::string>{"#.#", "#@.", "..#"}));
  EXPECT_EQ(j["conditions"][5]["failing_count"], j["conditions"][5]["failing_states"].size());
  EXPECT_EQ(j["rules"]["behaviour"]["preset"], "baseline");
  EXPECT_TRUE(j["graph_edges"]["G1"].get<int>() > 0);
}

TEST(CliProve, AHandMadeTableThatMeetsEveryConditionExitsZero) {
  const auto dir = temp_dir("prove-import");
  std::string cmd = "prove square4 --import ";
  cmd += square4_all_moves_table(dir);
  const auto r = run_cli(cmd);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PROVEN: the pattern forms"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(CliProve, LemmaTwoNotNeededIsReported) {
  // alt4 on the hexagon: reported per condition; at least the JSON says whether Lemma 2 is needed.
  const auto r = run_cli("prove hexagon --variant alt4 --format json");
  ASSERT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["lemma2_needed"].is_boolean());
  EXPECT_EQ(j["lemma2_needed"].get<bool>(), !j["active_not_simplicial"].empty());
}

TEST(CliProve, DotFilesWholeAndAround) {
  const auto dir = temp_dir("prove-dot");
  std::string cmd = "prove triangle4 --dot ";
  cmd += (dir / "all").string();
  auto r = run_cli(cmd);
  ASSERT_EQ(r.exit_code, 1) << r.err;
  for (const char* name : {"g1.dot", "g2.dot", "g2r.dot", "g3.dot"}) {
    const auto text = slurp(dir / "all" / name);
    EXPECT_EQ(text.rfind("digraph", 0), 0u) << name;
    EXPECT_NE(text.find("s255 ["), std::string::npos) << name;  // whole graph: every state
  }
  cmd = "prove triangle4 --around 162 --dot ";
  cmd += (dir / "near").string();
  r = run_cli(cmd);
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto g1 = slurp(dir / "near" / "g1.dot");
  EXPECT_NE(g1.find("s162 ["), std::string::npos);
  EXPECT_NE(g1.find("penwidth=3"), std::string::npos);
  std::size_t edges = 0;
  for (std::size_t at = 0; (at = g1.find(" -> ", at)) != std::string::npos; ++at) ++edges;
  EXPECT_GT(edges, 0u);
  EXPECT_LT(edges, 200u);  // only edges touching 162
  std::filesystem::remove_all(dir);
}

TEST(CliProve, BadInputExitsTwo) {
  EXPECT_EQ(run_cli("prove no/such/file.txt").exit_code, 2);
  EXPECT_EQ(run_cli("prove triangle4 --around 3").exit_code, 2);            // needs --dot
  EXPECT_EQ(run_cli("prove triangle4 --dot /tmp/x --around 256").exit_code, 2);  // no such state
  EXPECT_EQ(run_cli("prove triangle4 --format xml").exit_code, 2);
  EXPECT_EQ(run_cli("prove triangle4 --variant alt9").exit_code, 2);
  const auto r = run_cli("prove triangle4 --import /no/such/table.txt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(r.err.empty());
}

TEST(CliProve, VonNeumannWorks) {
  const auto r = run_cli("prove patterns/line5.txt --layout vonneumann --format json");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Under vonneumann Q_safe no robot can move (every move separates it), so Lemma 1 fails.
  EXPECT_EQ(j["conditions"][0]["verdict"], "fails");
  EXPECT_EQ(j["graph_edges"]["G1"], 0);
}
