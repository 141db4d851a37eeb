// `swarmform unique` through the real binary: outcomes, exit codes, bad input.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::temp_dir;

TEST(CliUnique, Triangle9BaselineIsUnique) {
  const auto r = run_cli("unique patterns/triangle9.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("desired pattern possible and unique"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("arrangements  1 "), std::string::npos) << r.out;
}

TEST(CliUnique, CounterExamplesMakeExitOne) {
  const auto r = run_cli("unique triangle16 --variant alt2");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("desired pattern possible (with others)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("counter-examples 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("#1"), std::string::npos);  // drawn
}

TEST(CliUnique, JsonListsEveryCounterExample) {
  const auto r = run_cli("unique triangle16 --variant alt4 --format json --threads 2 -q");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["outcome_id"], "desired_with_others");
  EXPECT_EQ(j["desired_found"], true);
  EXPECT_EQ(j["complete"], true);
  const auto total = j["counter_examples_total"].get<std::uint64_t>();
  EXPECT_EQ(total + 1, j["count"].get<std::uint64_t>());
  EXPECT_EQ(j["counter_examples"].size(), total);
  EXPECT_EQ(j["counter_examples"][0]["robots"], 16);
}

TEST(CliUnique, StaticStatesFromListAndFile) {
  // moore: E=32, W=2, E+W=34. Three robots in a row is the only arrangement.
  const auto dir = temp_dir("unique");
  const auto pat = (dir / "line3.txt").string();
  std::ofstream(pat) << "###\n";
  const auto ids = (dir / "ids.txt").string();
  std::ofstream(ids) << "# E, W, E+W\n32, 2\n34 ; both\n";
  for (const std::string& spec : std::vector<std::string>{"32,2,34", "@" + ids, ids}) {
    const auto r = run_cli("unique " + pat + " --static-states " + spec);
    EXPECT_EQ(r.exit_code, 0) << spec << ": " << r.err << r.out;
    EXPECT_NE(r.out.find("desired pattern possible and unique"), std::string::npos) << r.out;
  }
  const auto r = run_cli("unique " + pat + " --static-states 32,2 --format json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["outcome_id"], "no_pattern");
}

TEST(CliUnique, AllStaticCountsPolyplets) {
  const auto r = run_cli("unique --all-static -n 6 --format json --max-listed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["count"], 3832);
  EXPECT_EQ(j["counter_examples"].size(), 3u);
  const auto v = run_cli("unique --all-static -n 5 --layout vonneumann");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("arrangements  63"), std::string::npos) << v.out;
}

TEST(CliUnique, MatricesTextAndJson) {
  const auto r = run_cli("unique patterns/triangle4.txt --matrices");
  ASSERT_EQ(r.exit_code == 0 || r.exit_code == 1, true) << r.err;
  EXPECT_NE(r.out.find("M (number of matching links"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("D (links along which the states match"), std::string::npos);
  const auto j = nlohmann::json::parse(run_cli("unique patterns/triangle4.txt --matrices --format json").out);
  const auto n = j["static_states"]["count"].get<std::size_t>();
  EXPECT_EQ(j["matrices"]["M"].size(), n);
  EXPECT_EQ(j["matrices"]["D"].size(), n);
}

TEST(CliUnique, BadInputExitsTwo) {
  auto r = run_cli("unique patterns/triangle9.txt --static-states 3,256");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("256 is not a state"), std::string::npos) << r.err;
  r = run_cli("unique patterns/triangle9.txt --static-states 3,x");
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("unique patterns/triangle9.txt --static-states 0");
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("unique patterns/triangle9.txt -n 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--robots: must be a whole number from 2"), std::string::npos) << r.err;
  r = run_cli("unique --all-static");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("-n"), std::string::npos) << r.err;
  r = run_cli("unique patterns/no-such-file.txt");
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("unique patterns/triangle9.txt --threads 0");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CliUnique, Help) {
  const auto r = run_cli("unique --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--static-states"), std::string::npos);
  EXPECT_NE(r.out.find("--all-static"), std::string::npos);
}

TEST(CliUnique, FirstStopsAtACounterExample) {
  const auto r = run_cli("unique triangle16 --variant alt4 --first --format json -q");
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["not_unique"], true);
  EXPECT_GE(j["counter_examples"].size(), 1u);
  EXPECT_TRUE(j["outcome"].is_null());  // not settled which of the two "not unique" outcomes
  // The text points at the exact count where the layout allows it, not where it does not.
  const auto text = run_cli("unique triangle16 --variant alt4 --first -q");
  EXPECT_NE(text.out.find("--method rows"), std::string::npos) << text.out;
  const auto far = run_cli("unique triangle9 --layout moore:2 --variant alt4 --first -q");
  EXPECT_EQ(far.out.find("--method rows"), std::string::npos) << far.out;
}

TEST(CliUnique, ByRowsGivesTheSearchsCountOutcomeAndFirstCounterExamples) {
  for (const std::string& args : {std::string("triangle16 --variant alt4"), std::string("patterns/triangle9.txt"),
                                  std::string("triangle16 --variant alt2"), std::string("--all-static -n 7")}) {
    const auto search = run_cli("unique " + args + " --method search --format json --max-listed 4 -q");
    const auto rows = run_cli("unique " + args + " --by-rows --format json --max-listed 4 -q");
    ASSERT_EQ(rows.exit_code, search.exit_code) << args << ": " << rows.err;
    const auto a = nlohmann::json::parse(search.out), b = nlohmann::json::parse(rows.out);
    EXPECT_EQ(b["count"], a["count"]) << args;
    EXPECT_EQ(b["outcome_id"], a["outcome_id"]) << args;
    EXPECT_EQ(b["desired_found"], a["desired_found"]) << args;
    EXPECT_EQ(b["counter_examples_total"], a["counter_examples_total"]) << args;
    EXPECT_EQ(b["counter_examples"], a["counter_examples"]) << args;  // the search's first ones
    // Found on several threads, the first ones are still the search's first (in its order).
    const auto rows3 = run_cli("unique " + args + " --by-rows --threads 3 --format json --max-listed 40 -q");
    const auto search40 = run_cli("unique " + args + " --method search --format json --max-listed 40 -q");
    EXPECT_EQ(nlohmann::json::parse(rows3.out)["counter_examples"], nlohmann::json::parse(search40.out)["counter_examples"])
        << args;
    EXPECT_EQ(b["search"]["method"], "rows") << args;
    EXPECT_GT(b["search"]["row_states"].get<std::uint64_t>(), 0u) << args;
    std::uint64_t parts = b["search"]["wide_and_tall"].get<std::uint64_t>();
    for (const auto& c : b["search"]["by_width"]) parts += c.get<std::uint64_t>();
    for (const auto& c : b["search"]["wide_by_height"]) parts += c.get<std::uint64_t>();
    EXPECT_EQ(parts, b["count"].get<std::uint64_t>()) << args;
  }
  // The split changes how the count is made, not the count (0: by the shorter side).
  for (const std::string& split : {std::string("0"), std::string("16"), std::string("5")}) {
    const auto r = run_cli("unique triangle16 --variant alt3 --by-rows --format json --max-listed 1 -q --split " + split);
    ASSERT_EQ(r.exit_code, 1) << split << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["count"], 2072) << split;
    EXPECT_EQ(j["search"]["split_width"], std::stoi(split)) << split;
    EXPECT_EQ(j["search"]["shorter_side"], split == "0") << split;
    EXPECT_EQ(j["search"]["by_width"].size(), (split == "0" ? 16u : std::stoul(split)) + 1) << split;
    EXPECT_EQ(j["search"]["wide_and_tall"], 0) << split;  // the wider ones all transposed
  }
  const auto text = run_cli("unique triangle16 --variant alt3 --by-rows --show 1");
  EXPECT_EQ(text.exit_code, 1) << text.err;
  EXPECT_NE(text.out.find("arrangements  2072 "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("count         by rows:"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("wider than tall (transposed)"), std::string::npos) << text.out;
}

// --method auto (the default) counts by rows where they apply and the search is estimated at a
// 100,000 nodes or more (unique::kRowsFromNodes), and searches otherwise; the count is the same either way.
TEST(CliUnique, AutoMethodCountsByRowsOnlyWhereTheSearchIsLarge) {
  const auto parse = [](const std::string& args) {
    const auto r = run_cli("unique " + args + " --format json --max-listed 3 -q");
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    return nlohmann::json::parse(r.out);
  };
  // N = 9: Knuth's estimate (1,000 descents) is 1.3 million nodes, so auto counts by rows.
  const auto automatic = parse("--all-static -n 9");
  const auto search = parse("--all-static -n 9 --method search");
  EXPECT_EQ(automatic["count"], 940982);  // OEIS A006770(9), the fixed polyplets of 9 cells
  EXPECT_EQ(search["count"], automatic["count"]);
  EXPECT_EQ(automatic["search"]["method"], "rows");
  EXPECT_EQ(automatic["search"]["method_asked"], "auto");
  EXPECT_GE(automatic["search"]["estimated_nodes"].get<double>(), 1e5);
  EXPECT_EQ(search["search"]["method"], "search");
  EXPECT_EQ(search["search"]["method_asked"], "search");
  EXPECT_TRUE(search["search"]["estimated_nodes"].is_null());  // no estimate when not asked
  EXPECT_EQ(automatic["counter_examples"], search["counter_examples"]);  // the search's first three
  // The search's own nodes exceed the estimate's threshold too: it was worth skipping.
  EXPECT_GE(search["search"]["nodes"].get<double>(), 1e6);
  // N = 8 (estimated at about 274,000 nodes) by rows too; N = 7 (about 41,000) is searched, and
  // the output says what it estimated.
  const auto eight = parse("--all-static -n 8");
  EXPECT_EQ(eight["count"], 147941);  // A006770(8)
  EXPECT_EQ(eight["search"]["method"], "rows");
  const auto small = parse("--all-static -n 7");
  EXPECT_EQ(small["count"], 23592);  // A006770(7)
  EXPECT_EQ(small["search"]["method"], "search");
  EXPECT_LT(small["search"]["estimated_nodes"].get<double>(), 1e5);
  // Without North the same choice (the classes by rows: tests/test_no_north_rows.cpp).
  const auto no_north_small = parse("--all-static -n 6 --no-north");
  EXPECT_NE(no_north_small["search"]["method"], "rows");
  EXPECT_LT(no_north_small["search"]["estimated_nodes"].get<double>(), 1e5);
  // Where rows do not apply auto searches without estimating: a stop before the end, a layout
  // reaching two cells, a run directory.
  const auto dir = temp_dir("unique-auto");
  for (const std::string& args : {std::string("--all-static -n 9 --first"), std::string("--all-static -n 5 --layout moore:2"),
                                  std::string("--all-static -n 9 --out " + (dir / "run").string())}) {
    const auto j = parse(args);
    EXPECT_NE(j["search"]["method"], "rows") << args;
    EXPECT_TRUE(j["search"]["estimated_nodes"].is_null()) << args;
  }
  // A time limit covers the count by rows too: ample, it is whole; too short, it is stopped
  // (exit 1 with a pattern), its count a lower bound that holds at least the first arrangements found.
  const auto timed = parse("--all-static -n 9 --time-limit 60");
  EXPECT_EQ(timed["search"]["method"], "rows");
  EXPECT_EQ(timed["complete"], true);
  EXPECT_EQ(timed["count"], 940982);
  const auto cut = run_cli("unique triangle25 --variant alt3 --method rows --time-limit 1 --format json --max-listed 3 -q");
  EXPECT_EQ(cut.exit_code, 1) << cut.err;
  const auto c = nlohmann::json::parse(cut.out);
  EXPECT_EQ(c["complete"], false);
  EXPECT_TRUE(c["outcome"].is_null());
  EXPECT_EQ(c["not_unique"], true);  // settled by the first counter-examples all the same
  EXPECT_EQ(c["counter_examples"].size(), 3u);
  EXPECT_GE(c["count"].get<std::uint64_t>(), 3u);
  EXPECT_LT(c["count"].get<std::uint64_t>(), 42025648u);  // not all counted in 1 s (it takes over 10 s on one thread)
  // The text says when auto chose the rows, and how to have the search instead.
  const auto text = run_cli("unique --all-static -n 9 --show 0");
  EXPECT_NE(text.out.find("chosen by --method auto"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("--method search"), std::string::npos) << text.out;
  EXPECT_EQ(run_cli("unique --all-static -n 7 --show 0").out.find("chosen by --method auto"), std::string::npos);
  // Bad choices are input errors naming the option.
  for (const std::string& bad : {std::string("triangle9 --method fast"), std::string("triangle9 --by-rows --method search"),
                                 std::string("triangle9 --method rows --first")}) {
    const auto r = run_cli("unique " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.out;
    EXPECT_TRUE(r.err.find("--method") != std::string::npos || r.err.find("--by-rows") != std::string::npos)
        << bad << ": " << r.err;
  }
}

TEST(CliUnique, ByRowsRefusesWhatItCannotCount) {
  const auto dir = temp_dir("unique-rows");
  for (const std::string& bad :
       {std::string("triangle9 --by-rows --layout moore:2"), std::string("triangle9 --by-rows --no-north --first"),
        std::string("triangle9 --by-rows --first"),
        std::string("triangle9 --by-rows --estimate 100"), std::string("triangle9 --by-rows --out " + (dir / "r").string()),
        std::string("--all-static -n 29 --by-rows")}) {
    const auto r = run_cli("unique " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.err.find("--by-rows"), std::string::npos) << bad << ": " << r.err;
  }
  for (const std::string& bad : {std::string("triangle9 --split 3"), std::string("triangle9 --by-rows --split -1")}) {
    const auto r = run_cli("unique " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.err.find("--split"), std::string::npos) << bad << ": " << r.err;
  }
}
