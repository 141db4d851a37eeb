// `swarmform verify` on the bundled patterns under all five presets, through the real
// binary; the proof columns must match the table in docs/proof.md.
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::source_path;

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Rows "| pattern | behaviour | L1 | ... | T4 | proven | unique | verify |" of docs/proof.md.
std::map<std::pair<std::string, std::string>, std::vector<std::string>> docs_table() {
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> rows;
  std::istringstream in(slurp(source_path("docs/proof.md")));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t start = 1;
    while (true) {
      const auto bar = line.find('|', start);
      if (bar == std::string::npos) break;
      cells.push_back(trim(line.substr(start, bar - start)));
      start = bar + 1;
    }
    if (cells.size() == 12 && cells[0] != "pattern") rows[{cells[0], cells[1]}] = cells;
  }
  return rows;
}

std::string short_verdict(const nlohmann::json& c) {
  const std::string v = c["verdict"];
  std::string out = v == "holds" ? "holds" : v == "fails" ? "FAILS" : v == "not needed" ? "n/n" : "n/c";
  const std::string id = c["id"];
  if (v == "fails" && id != "theorem.1" && id != "theorem.2") out += " (" + std::to_string(c["failing_count"].get<std::uint64_t>()) + ")";
  return out;
}

}  // namespace

TEST(CliVerify, BundledPatternsUnderEveryPresetMatchDocs) {
  const auto table = docs_table();
  for (const char* pattern : {"triangle4", "triangle9", "hexagon"}) {
    for (const char* preset : {"baseline", "alt1", "alt2", "alt3", "alt4"}) {
      std::string cmd = "verify patterns/";
      cmd += pattern;
      cmd += ".txt --format json --global-limit 0 -q --variant ";
      cmd += preset;
      const auto r = run_cli(cmd);
      ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << cmd << ": " << r.err;
      const auto j = nlohmann::json::parse(r.out);
      // One verdict: with the global analysis off, 0 exactly when proven and unique.
      const bool verified = j["proof"]["proven"].get<bool>() && j["uniqueness"]["available"].get<bool>() &&
                            j["uniqueness"]["unique"].get<bool>();
      EXPECT_EQ(j["verified"].get<bool>(), verified) << cmd;
      EXPECT_EQ(r.exit_code, verified ? 0 : 1) << cmd;
      const auto row = table.find({pattern, preset});
      ASSERT_NE(row, table.end()) << "docs/proof.md has no row for " << pattern << " " << preset;
      const auto& conditions = j["proof"]["conditions"];
      ASSERT_EQ(conditions.size(), 7u);
      for (std::size_t i = 0; i < 7; ++i)
        EXPECT_EQ(row->second[2 + i], short_verdict(conditions[i])) << pattern << " " << preset << " " << conditions[i]["id"];
      EXPECT_EQ(row->second[9], j["proof"]["proven"].get<bool>() ? "yes" : "no");
      EXPECT_EQ(row->second[11], std::to_string(r.exit_code)) << pattern << " " << preset;
    }
  }
}

TEST(CliVerify, TextHasOneVerdictLine) {
  const auto r = run_cli("verify triangle4 --global-limit 0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("\nproof\n"), std::string::npos);
  EXPECT_NE(r.out.find("\nuniqueness "), std::string::npos);
  EXPECT_NE(r.out.find("\nverdict    NOT VERIFIED"), std::string::npos);
}

TEST(CliVerify, ProvenAndUniqueExitsZero) {
  // The square4 table of test_cli_prove.cpp (every non-desired state may step onto any empty
  // cell): proven, and S_static = the four desired states (+ 255, impossible with 4 robots).
  const auto dir = swarmform::testing::temp_dir("verify-import");
  const auto path = dir / "all_moves.txt";
  {
    std::ofstream out(path);
    for (int s = 1; s < 255; ++s) {
      if (s == 56 || s == 14 || s == 224 || s == 131) continue;
      out << s;
      for (int a = 0; a < 8; ++a)
        if (!(s >> (7 - a) & 1)) out << ' ' << a;
      out << '\n';
    }
  }
  std::string cmd = "verify square4 --format json -q --import ";
  cmd += path.string();
  const auto r = run_cli(cmd + " --global-limit 0");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["verified"].get<bool>());
  EXPECT_EQ(j["verified_by"], "by the local proof");
  EXPECT_TRUE(j["uniqueness"]["unique"].get<bool>());
  EXPECT_EQ(j["uniqueness"]["count"], 1);
  EXPECT_FALSE(j["global"]["ran"].get<bool>());
  // The exact global analysis sees what the local proof assumes away: this table lets robots
  // step off the swarm (unsafe moves), so it verifies nothing.
  const auto g = run_cli(cmd);
  EXPECT_EQ(g.exit_code, 1) << g.err;
  const auto jg = nlohmann::json::parse(g.out);
  EXPECT_FALSE(jg["verified"].get<bool>());
  EXPECT_TRUE(jg["global"]["ran"].get<bool>());
  EXPECT_GT(jg["global"]["unsafe_edges"].get<std::uint64_t>(), 0u);
  EXPECT_NE(jg["verdict"].get<std::string>().find("assumes safe actions"), std::string::npos) << jg["verdict"];
  std::filesystem::remove_all(dir);
}

TEST(CliVerify, AStoppedUniquenessSearchVerifiesNothing) {
  const auto r = run_cli("verify triangle25 --variant alt3 --unique-seconds 0.2 --format json -q");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["uniqueness"]["unique"].get<bool>());
  if (!j["uniqueness"]["complete"].get<bool>()) {
    EXPECT_EQ(j["uniqueness"]["outcome"].get<std::string>().rfind("not ", 0), 0u);
  }
}

// Where the uniqueness search would be long (and no --unique-seconds stops it) verify counts by
// rows, as `unique --method auto` does: the same count as the search.
TEST(CliVerify, CountsByRowsWhereTheSearchIsLarge) {
  const auto dir = swarmform::testing::temp_dir("verify-rows");
  // Only the robot with all eight neighbours may act, so every other state is static: every
  // arrangement of 9 robots but the 3x3 block (the only one holding that state) is all-static.
  const std::string table = swarmform::testing::write_file(dir, "one-rule.txt", "255 0\n");
  const auto r = run_cli("verify triangle9 --import " + table + " --format json -q --examples 2 --global-limit 0");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto u = nlohmann::json::parse(r.out)["uniqueness"];
  EXPECT_EQ(u["method"], "rows");
  EXPECT_EQ(u["count"], 940982 - 1);  // OEIS A006770(9) fixed polyplets, less the 3x3 block
  EXPECT_EQ(u["complete"], true);
  EXPECT_EQ(u["counter_examples"].size(), 2u);
  const auto search = run_cli("unique triangle9 --import " + table + " --method search --format json -q --max-listed 1");
  EXPECT_EQ(nlohmann::json::parse(search.out)["count"], u["count"]);
  // A small search stays a search.
  const auto small = run_cli("verify triangle9 --format json -q --global-limit 0");
  EXPECT_EQ(nlohmann::json::parse(small.out)["uniqueness"]["method"], "search");
}

TEST(CliVerify, GlobalVerdictSideBySide) {
  // triangle4 baseline: the local conditions fail, the exact analysis proves it (110 arrangements).
  auto r = run_cli("verify triangle4 --format json -q");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["local_verified"].get<bool>());
  EXPECT_TRUE(j["global"]["ran"].get<bool>());
  EXPECT_TRUE(j["global"]["holds"].get<bool>());
  EXPECT_EQ(j["global"]["arrangements"], 110);
  EXPECT_TRUE(j["verified"].get<bool>());
  EXPECT_EQ(j["verified_by"].get<std::string>().rfind("by the exact global analysis", 0), 0u);
  // The same numbers as `swarmform global`.
  const auto global = nlohmann::json::parse(run_cli("global triangle4 --format json -q --no-expected").out);
  EXPECT_EQ(j["global"]["arrangements"], global["nodes"]);
  EXPECT_EQ(j["global"]["edges"], global["edges"]);
  // A no-repeat preset: the chain decides, and the line start's expected steps are exact.
  r = run_cli("verify triangle4 --variant alt1 --format json -q");
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["global"]["chain"].get<bool>());
  const auto g1 = nlohmann::json::parse(run_cli("global triangle4 --variant alt1 --format json -q").out);
  EXPECT_EQ(j["global"]["holds"].get<bool>(), g1["expected_steps"]["uniform"]["infinite_starts"] == 0 &&
                                                   g1["reachability"]["all_reach"].get<bool>());
  EXPECT_NEAR(j["global"]["expected_steps_line"].get<double>(), g1["expected_steps"]["line"]["steps"].get<double>(), 1e-9);
  // hexagon alt3: some arrangements never reach it (docs/global.md): NOT VERIFIED, exit 1.
  r = run_cli("verify hexagon --variant alt3 -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("\nglobal     does not form from every start: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cannot reach the pattern"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nverdict    NOT VERIFIED"), std::string::npos) << r.out;
  // Beyond --global-limit it says so, and why.
  r = run_cli("verify triangle4 --global-limit 3 -q");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("\nglobal     skipped: 4 robots, more than --global-limit 3"), std::string::npos) << r.out;
  r = run_cli("verify triangle16 -q --unique-seconds 5");
  EXPECT_NE(r.out.find("\nglobal     skipped: 16 robots, more than --global-limit 9"), std::string::npos) << r.out;
}

TEST(CliVerify, BadInputExitsTwo) {
  EXPECT_EQ(run_cli("verify no/such/pattern.txt").exit_code, 2);
  EXPECT_EQ(run_cli("verify triangle4 --variant nope").exit_code, 2);
  EXPECT_EQ(run_cli("verify triangle4 --import /x --variant alt1").exit_code, 2);
  EXPECT_EQ(run_cli("verify triangle4 --threads 0").exit_code, 2);
}

// --json writes the JSON form of the same run: equal to what --format json prints, while the
// text still goes to stdout.
TEST(CliVerify, JsonFileEqualsJsonFormat) {
  const auto dir = swarmform::testing::temp_dir("verify-json-file");
  const auto file = dir / "verify.json";
  const auto text = run_cli("verify triangle4 --variant alt4 -q --json " + file.string());
  const auto json = run_cli("verify triangle4 --variant alt4 -q --format json");
  ASSERT_EQ(text.exit_code, json.exit_code) << text.err;
  EXPECT_NE(text.out.find("\nverdict    "), std::string::npos);
  // Equal but for the timings ("seconds" of each proof condition).
  const std::function<void(nlohmann::json&)> untimed = [&](nlohmann::json& j) {
    if (j.is_object()) j.erase("seconds");
    if (j.is_structured())
      for (auto& child : j) untimed(child);
  };
  auto written = nlohmann::json::parse(slurp(file.string())), printed = nlohmann::json::parse(json.out);
  EXPECT_TRUE(written.contains("verdict"));
  untimed(written);
  untimed(printed);
  EXPECT_EQ(written, printed);
  std::filesystem::remove_all(dir);
}

TEST(CliVerify, JsonFileInAMissingFolderIsInputErrorBeforeTheWork) {
  const auto r = run_cli("verify triangle4 -q --json /nonexistent-swarmform-folder/v.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/nonexistent-swarmform-folder"), std::string::npos) << r.err;
}
