// `swarmform rules` and the bad-input handling, through the real binary.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::temp_dir;
using swarmform::testing::write_file;

namespace {


}  // namespace

TEST(CliRules, TextSummaryOfTriangle9) {
  const auto r = run_cli("rules patterns/triangle9.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("desired states S_des (9)"), std::string::npos);
  EXPECT_NE(r.out.find("..#..\n.###.\n#####\n"), std::string::npos);
  EXPECT_NE(r.out.find("3      28     31     96     124    163    190    226    227"), std::string::npos);
}

TEST(CliRules, JsonCountsMatchTheLibrary) {
  const auto r = run_cli("rules patterns/triangle4.txt --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["desired"], (std::vector<int>{3, 28, 96, 162}));
  EXPECT_EQ(j["counts"]["desired"], 4);
  EXPECT_EQ(j["counts"]["blocked"], 24);
  EXPECT_EQ(j["counts"]["states"], 255);
  EXPECT_EQ(j["state_actions"].size(), j["counts"]["active"].get<std::size_t>());
  EXPECT_EQ(j["behaviour"]["preset"], "baseline");
}

TEST(CliRules, BundledNameAndOptionsOnTopOfPreset) {
  const auto a = run_cli("rules triangle9 --variant alt3 --format json");
  const auto b = run_cli("rules triangle9 --variant alt3 --exempt none --format json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["behaviour"]["exempt"], std::vector<int>{162});
  EXPECT_TRUE(jb["behaviour"]["exempt"].empty());
  EXPECT_EQ(jb["behaviour"]["label"], "alt3+exempt=none");
  EXPECT_NE(ja["counts"]["state_action_pairs"], jb["counts"]["state_action_pairs"]);
  const auto c = run_cli("rules triangle9 --variant alt1 --allow-repeat --max-neighbours 4 --format json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["behaviour"]["no_repeat"], false);
  EXPECT_EQ(jc["behaviour"]["max_neighbours"], 4);
}

TEST(CliRules, SwarmulatorExportImportRoundTrip) {
  const auto dir = temp_dir("swarmulator");
  for (const std::string variant : {"baseline", "alt4"}) {
    const auto exported = run_cli("rules patterns/triangle9.txt --variant " + variant + " --format swarmulator");
    ASSERT_EQ(exported.exit_code, 0) << exported.err;
    const auto file = write_file(dir, variant + ".txt", exported.out);
    const auto original = run_cli("rules patterns/triangle9.txt --variant " + variant + " --format json");
    const auto imported = run_cli("rules patterns/triangle9.txt --import " + file + " --format json");
    ASSERT_EQ(imported.exit_code, 0) << imported.err;
    auto jo = nlohmann::json::parse(original.out), ji = nlohmann::json::parse(imported.out);
    EXPECT_EQ(jo["state_actions"], ji["state_actions"]);
    EXPECT_EQ(jo["counts"], ji["counts"]);
    EXPECT_EQ(jo["blocked"], ji["blocked"]);
    // And the re-export is byte-identical.
    const auto again = run_cli("rules patterns/triangle9.txt --import " + file + " --format swarmulator");
    EXPECT_EQ(again.out, exported.out);
  }
  std::filesystem::remove_all(dir);
}

TEST(CliRules, HelpExitsZero) {
  const auto r = run_cli("rules --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--variant"), std::string::npos);
  EXPECT_NE(r.out.find("--max-neighbours"), std::string::npos);
}

struct BadInput {
  std::string name;
  std::string file_text;  // written to a temporary file; empty name for the path-only cases
  std::string args;       // "{}" is replaced by the file path
  std::string message;    // must appear in stderr
};

inline void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitCodeTwoWithMessage) {
  const auto& c = GetParam();
  const auto dir = temp_dir("bad-" + c.name);
  const auto file = write_file(dir, "p.txt", c.file_text);
  std::string args = c.args;
  if (auto pos = args.find("{}"); pos != std::string::npos) args.replace(pos, 2, file);
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  std::string expected = c.message;
  if (auto pos = expected.find("{}"); pos != std::string::npos) expected.replace(pos, 2, file);
  EXPECT_NE(r.err.find(expected), std::string::npos) << "stderr: " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos);
  std::filesystem::remove_all(dir);
}

std::string many_robots() {
  std::string s;
  for (int i = 0; i < 40; ++i) s += std::string(30, '#') + "\n";
  return s;
}

INSTANTIATE_TEST_SUITE_P(
    All, CliBadInput,
    ::testing::Values(
        BadInput{"missing", "", "rules /nonexistent/pattern.txt", "/nonexistent/pattern.txt: pattern file not found"},
        BadInput{"empty", "", "rules {}", "{}: empty pattern file"},
        BadInput{"char", "##\n#?\n", "rules {}", "{}:2:2: '?' is not allowed"},
        BadInput{"single", ";c\n..#\n", "rules {}", "{}:2:3: the pattern has a single robot"},
        BadInput{"disconnected", "##..#\n", "rules {}", "{}:1:5: the pattern is not connected under layout moore"},
        BadInput{"toolarge", many_robots(), "rules {}", "more than 1024 robots; the limit is 1024 robots"},
        BadInput{"variant", "##\n", "rules {} --variant alt9", "--variant: alt9 not in {baseline,alt1,alt2,alt3,alt4,alt4c}"},
        BadInput{"layout", "##\n", "rules {} --layout hex", "unknown layout 'hex'"},
        BadInput{"exempt", "##\n", "rules {} --variant alt3 --exempt 999", "state id 999 does not exist"},
        BadInput{"exemptsyntax", "##\n", "rules {} --exempt 1,x", "'x' is not a state id"},
        BadInput{"maxn", "##\n", "rules {} --max-neighbours -3", "--max-neighbours"},
        BadInput{"format", "##\n", "rules {} --format xml", "--format"},
        BadInput{"unknown", "##\n", "rules {} --frobnicate", "frobnicate"},
        BadInput{"importmissing", "##\n", "rules {} --import /nonexistent/t.txt", "/nonexistent/t.txt: rule table not found"},
        BadInput{"importbad", "3 1\n5 12\n", "rules --import {}", "{}:2:3: action 12 does not exist"},
        BadInput{"nosub", "##\n", "", "subcommand"}),
    [](const auto& info) { return info.param.name; });
