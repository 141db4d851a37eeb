// The CLI never misleads: every wrong input is exit 2 with a message naming the option or
// the file (docs/architecture.md, exit codes), through the real binary.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::source_path;
using swarmform::testing::temp_dir;
using swarmform::testing::write_file;

namespace {

struct BadOption {
  std::string args;    // after the binary
  std::string option;  // the name the message must carry
};

}  // namespace

TEST(CliInputs, ImpossibleNumbersAreExit2NamingTheOption) {
  const auto dir = temp_dir("cli-inputs-numbers");
  const std::string out = " --quiet --out " + (dir / "never").string();
  const std::vector<BadOption> cases = {
      {"grid triangle4 --trials -5" + out, "--trials"},
      {"grid triangle4 --trials 0" + out, "--trials"},
      {"grid triangle4 --trials 99999999999999999999999" + out, "--trials"},
      {"grid triangle4 --seed -1" + out, "--seed"},
      {"grid triangle4 --seed 18446744073709551616" + out, "--seed"},
      {"grid triangle4 --max-steps -1" + out, "--max-steps"},
      {"grid triangle4 --max-steps 0" + out, "--max-steps"},
      {"grid triangle4 --threads 0" + out, "--threads"},
      {"sim triangle4 --trials -5" + out, "--trials"},
      {"sim triangle4 --seed -1" + out, "--seed"},
      {"sim triangle4 --time-limit -1" + out, "--time-limit"},
      {"sim triangle4 --time-limit nan" + out, "--time-limit"},
      {"rules triangle4 --table-limit -1", "--table-limit"},
      {"prove triangle4 --witnesses -1", "--witnesses"},
      {"prove triangle4 --max-failures -1", "--max-failures"},
      {"verify triangle4 --examples -1", "--examples"},
      {"verify triangle4 --unique-seconds -1", "--unique-seconds"},
      {"verify triangle4 --global-limit -1", "--global-limit"},
      {"unique triangle4 -n 0", "--robots"},
      {"unique triangle4 -n 1", "--robots"},
      {"unique triangle4 -n -3", "--robots"},
      {"unique triangle4 --time-limit -1", "--time-limit"},
      {"unique triangle4 --time-limit inf", "--time-limit"},
      {"unique triangle4 --show -1", "--show"},
      {"unique triangle4 --max-listed -1", "--max-listed"},
      {"unique triangle4 --estimate 0", "--estimate"},
      {"global triangle4 --show -1", "--show"},
      {"global triangle4 --tolerance inf", "--tolerance"},
      {"global triangle4 --tolerance 0", "--tolerance"},
      {"global triangle4 --max-iterations 0", "--max-iterations"},
      {"global triangle4 --max-iterations 99999999999", "--max-iterations"},
      {"report triangle4 --max-counter-examples -1 --out " + (dir / "r.html").string(), "--max-counter-examples"},
      {"report triangle4 --unique-time-limit -1 --out " + (dir / "r.html").string(), "--unique-time-limit"},
      {"verify triangle4 --variant alt9", "--variant"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << c.args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "never"));
  EXPECT_FALSE(std::filesystem::exists(dir / "r.html"));
  // The edges of the ranges are accepted.
  EXPECT_EQ(run_cli("rules triangle4 --table-limit 0").exit_code, 0);
  EXPECT_EQ(run_cli("unique triangle4 -n 4 -q").exit_code, 0);
}

TEST(CliInputs, ImportOfSomethingElseIsExit2NamingTheFile) {
  const auto dir = temp_dir("cli-inputs-import");
  const auto empty = write_file(dir, "empty.txt", "");
  const auto comments = write_file(dir, "square.txt", "##\n##\n");  // a pattern whose lines read as comments
  const std::string pattern = source_path("patterns/triangle9.txt");
  for (const std::string command : {"rules", "prove", "verify", "global", "unique", "sim"}) {
    const std::string tail = command == "sim" ? " --quiet --out " + (dir / "sim").string() : "";
    auto r = run_cli(command + " triangle9 --import " + empty + tail);
    EXPECT_EQ(r.exit_code, 2) << command << r.out << r.err;
    EXPECT_NE(r.err.find(empty + ": no rule lines"), std::string::npos) << command << r.err;
    r = run_cli(command + " triangle9 --import " + comments + tail);
    EXPECT_EQ(r.exit_code, 2) << command << r.out << r.err;
    EXPECT_NE(r.err.find(comments + ": no rule lines"), std::string::npos) << command << r.err;
    r = run_cli(command + " triangle9 --import " + pattern + tail);
    EXPECT_EQ(r.exit_code, 2) << command << r.out << r.err;
    EXPECT_NE(r.err.find(pattern + ":1:1: expected a whole number"), std::string::npos) << command << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "sim")) << command;
  }
  // Behaviour options do not apply to a table, on every command that imports.
  const auto table = write_file(dir, "t.txt", run_cli("rules triangle4 --format swarmulator").out);
  for (const std::string command : {"prove", "verify", "global", "unique"}) {
    const auto r = run_cli(command + " triangle4 --import " + table + " --variant alt1");
    EXPECT_EQ(r.exit_code, 2) << command << r.err;
    EXPECT_NE(r.err.find("--import: behaviour options do not apply"), std::string::npos) << command << r.err;
  }
}

TEST(CliInputs, GlobalAndUniqueTakeAnImportedTable) {
  const auto dir = temp_dir("cli-inputs-import-global");
  const auto table = write_file(dir, "t.txt", run_cli("rules triangle4 --variant alt4 --format swarmulator").out);
  // The table of alt4 imported: the same graph and reachability as the derived alt4 rules
  // without their no-repeat rule (an imported table has none).
  const auto imported = run_cli("global triangle4 --import " + table + " --format json -q");
  const auto derived = run_cli("global triangle4 --variant alt4 --allow-repeat --format json -q");
  ASSERT_EQ(derived.exit_code, imported.exit_code) << imported.err;
  const auto a = nlohmann::json::parse(imported.out), b = nlohmann::json::parse(derived.out);
  EXPECT_EQ(a["nodes"], b["nodes"]);
  EXPECT_EQ(a["edges"], b["edges"]);
  EXPECT_EQ(a["reachability"], b["reachability"]);
  EXPECT_EQ(a["static"], b["static"]);
  EXPECT_EQ(a["behaviour"]["preset"], "imported");
  // And the baseline rules give another graph: the table is used.
  const auto base = run_cli("global triangle4 --format json -q");
  EXPECT_NE(nlohmann::json::parse(base.out)["edges"], a["edges"]);

  const auto u_imported = run_cli("unique triangle4 --import " + table + " --format json -q");
  const auto u_derived = run_cli("unique triangle4 --variant alt4 --format json -q");
  ASSERT_EQ(u_imported.exit_code, u_derived.exit_code) << u_imported.err;
  const auto ui = nlohmann::json::parse(u_imported.out), ud = nlohmann::json::parse(u_derived.out);
  EXPECT_EQ(ui["outcome"], ud["outcome"]);
  EXPECT_EQ(ui["count"], ud["count"]);
  EXPECT_NE(u_imported.out.find("imported from " + table), std::string::npos);
}

TEST(CliInputs, UnknownBundledNameListsTheBundledPatterns) {
  const auto r = run_cli("rules triangle99");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("triangle99: no such pattern file, nor a bundled pattern of that name (bundled: "),
            std::string::npos)
      << r.err;
  for (const char* name : {"diagonal3", "hexagon", "triangle4", "triangle9", "triangle16"})
    EXPECT_NE(r.err.find(name), std::string::npos) << name << " " << r.err;
}

TEST(CliInputs, ByteOrderMarkIsAccepted) {
  const auto dir = temp_dir("cli-inputs-bom");
  const std::string text = slurp(source_path("patterns/triangle4.txt"));
  const auto plain = write_file(dir, "plain.txt", text);
  const auto bom = write_file(dir, "bom.txt", "\xEF\xBB\xBF" + text);
  const auto a = run_cli("rules " + plain + " --format json"), b = run_cli("rules " + bom + " --format json");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("pattern_file");
  jb.erase("pattern_file");
  EXPECT_EQ(ja, jb);
  // A rule table with a byte-order mark too.
  const auto table = run_cli("rules triangle4 --format swarmulator").out;
  const auto t = write_file(dir, "t.txt", "\xEF\xBB\xBF" + table);
  const auto r = run_cli("rules triangle4 --import " + t + " --format swarmulator");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, table);
}

TEST(CliInputs, FailedStartLeavesNoRunDirectory) {
  const auto dir = temp_dir("cli-inputs-failed-start");
  // Robots at least 0.5 m apart but linked only within 0.3 m: no connected placement exists.
  const auto config = write_file(dir, "c.json",
                                 R"({"placement": {"kind": "random", "min_spacing": 0.5, "connect_range": 0.3,
                                     "max_redraws": 2}})");
  const std::string cmd = "sim triangle4 --config " + config + " --trials 2 --trace --quiet --out ";
  auto r = run_cli(cmd + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("placement: no connected arrangement"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  // The same again: the same error, not "already holds a batch".
  r = run_cli(cmd + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("placement: no connected arrangement"), std::string::npos) << r.err;
  // A directory that existed keeps what it held, and only that.
  std::filesystem::create_directories(dir / "mine");
  write_file(dir / "mine", "notes.txt", "keep me");
  r = run_cli(cmd + (dir / "mine").string());
  EXPECT_EQ(r.exit_code, 2);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir / "mine")) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
}

TEST(CliInputs, GridExitsOneWhenNoTrialFormed) {
  const auto dir = temp_dir("cli-inputs-grid-exit");
  // One step cannot form triangle9 from a random start: every trial is capped.
  auto r = run_cli("grid triangle9 --trials 3 --max-steps 1 --quiet --out " + (dir / "capped").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("capped 3"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "capped" / "summary.json"));  // a finished batch is kept
  r = run_cli("grid triangle4 --trials 3 --quiet --out " + (dir / "formed").string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliInputs, ReportRefusesARunOfAnotherPatternOrBehaviour) {
  const auto dir = temp_dir("cli-inputs-report-run");
  const auto run = (dir / "run").string();
  ASSERT_EQ(run_cli("grid triangle4 --trials 2 --quiet --out " + run).exit_code, 0);
  auto r = run_cli("report triangle9 --skip proof,unique --run " + run + " --out " + (dir / "a.html").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(run + ": is about another pattern"), std::string::npos) << r.err;
  r = run_cli("report triangle4 --variant alt3 --skip proof,unique --run " + run + " --out " + (dir / "b.html").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("under baseline; this report shows alt3 (--variant baseline or --presets ...,baseline shows it)"),
            std::string::npos)
      << r.err;
  // A behaviour that is no preset gets no --variant hint (there is no such value).
  const auto custom = (dir / "custom").string();
  ASSERT_EQ(run_cli("grid triangle4 --no-repeat --trials 2 --quiet --out " + custom).exit_code, 0);
  r = run_cli("report triangle4 --skip proof,unique --run " + custom + " --out " + (dir / "c.html").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("under baseline+no-repeat; this report shows baseline\n"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.html"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b.html"));
}

TEST(CliInputs, ProgressOnStderrUnlessQuiet) {
  auto r = run_cli("global triangle4 --no-expected");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("global: enumerating the connected arrangements of 4 robots"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("building G_P"), std::string::npos) << r.err;
  r = run_cli("global triangle4 --no-expected --quiet");
  EXPECT_EQ(r.err, "");
  r = run_cli("verify triangle4");
  EXPECT_NE(r.err.find("global: enumerating"), std::string::npos) << r.err;
  r = run_cli("verify triangle4 -q");
  EXPECT_EQ(r.err, "");
}

// The same switch for silence on every command that prints progress.
TEST(CliInputs, EveryCommandWithProgressTakesDashQ) {
  for (const char* command : {"grid", "sim", "unique", "global", "verify", "optimise", "sweep", "merge"}) {
    const auto r = run_cli(std::string(command) + " --help");
    ASSERT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find("-q,--quiet"), std::string::npos) << command << " --help lacks -q,--quiet";
  }
  const auto dir = swarmform::testing::temp_dir("dash-q");
  const auto r = run_cli("grid triangle4 --trials 2 --seed 1 -q --out " + (dir / "g").string());
  EXPECT_EQ(r.err, "");
}
