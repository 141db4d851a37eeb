// `report --policy` and `view --policy` through the real binary (docs/optimise.md, "report
// --policy" and "view --policy"): the policy section's exact expected moves are those of
// `global --policy` (an independent code path: G_P edge probabilities, global's own chain),
// the runs are matched against the policy they ran with, the viewer gets each move's
// probability, and a policy that does not fit the rules is exit 2 with the state named.
#include <fstream>
#include <regex>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "run_dir_helpers.hpp"

using nlohmann::json;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

namespace {

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// The page's embedded data block.
json page_data(const std::string& html) {
  const auto a = html.find("id=\"swarmform-data\"");
  const auto b = html.find('>', a) + 1;
  const auto e = html.find("</script>", b);
  return json::parse(html.substr(b, e - b));
}

}  // namespace

TEST(PolicyPages, ReportPolicySectionShowsTheExactMovesOfGlobalAndTheRunsPolicy) {
  const auto dir = temp_dir("policy-report");
  const auto policy = (dir / "t4.json").string();
  ASSERT_EQ(run_cli("optimise triangle4 --max-iterations 4 --quiet --out " + policy).exit_code, 0);
  const auto g = run_cli("global triangle4 --format json --policy " + policy);
  const auto gu = run_cli("global triangle4 --format json");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const json gj = json::parse(g.out)["expected_steps"], guj = json::parse(gu.out)["expected_steps"];
  // Runs: one with the policy, one without.
  const auto with = (dir / "with").string(), without = (dir / "without").string();
  ASSERT_EQ(run_cli("grid triangle4 --trials 3 --seed 2 --quiet --policy " + policy + " --out " + with).exit_code, 0);
  ASSERT_EQ(run_cli("grid triangle4 --trials 3 --seed 2 --quiet --out " + without).exit_code, 0);
  const auto html_file = (dir / "r.html").string();
  const auto r = run_cli("report triangle4 --skip unique --policy " + policy + " --run " + with + " --run " + without +
                         " --out " + html_file);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = slurp(html_file);
  ASSERT_NE(html.find("<section id=\"policy\""), std::string::npos);
  const json d = page_data(html)["policy"];
  ASSERT_TRUE(d["exact"]["measured"].get<bool>()) << d["exact"].dump();
  const double pg = d["exact"]["policy"]["growth"], pu = d["exact"]["policy"]["uniform"], pl = d["exact"]["policy"]["line"];
  EXPECT_NEAR(pg, gj["growth"]["mean"].get<double>(), 1e-7 * pg);
  EXPECT_NEAR(pu, gj["uniform"]["mean"].get<double>(), 1e-7 * pu);
  EXPECT_NEAR(pl, gj["line"]["steps"].get<double>(), 1e-7 * pl);
  const double ug = d["exact"]["uniform_policy"]["growth"];
  EXPECT_NEAR(ug, guj["growth"]["mean"].get<double>(), 1e-7 * ug);
  EXPECT_LT(pg, ug);  // the optimised policy is faster
  // The table on the page shows them.
  EXPECT_NE(html.find(fmt::format("<td class=\"num\">{:.2f}</td>", pg)), std::string::npos);
  EXPECT_NE(html.find(fmt::format("<td class=\"num\">{:.2f}</td>", ug)), std::string::npos);
  // The most changed states, drawn, ranked by total variation times expected uses.
  ASSERT_GE(d["changed"].size(), 3u);
  EXPECT_EQ(d["weight"], "expected_uses");
  for (std::size_t i = 1; i < d["changed"].size(); ++i)
    EXPECT_GE(d["changed"][i - 1]["total_variation"].get<double>() * d["changed"][i - 1]["expected_uses"].get<double>(),
              d["changed"][i]["total_variation"].get<double>() * d["changed"][i]["expected_uses"].get<double>());
  const auto first = d["changed"][0]["state"].get<unsigned>();
  EXPECT_NE(html.find(fmt::format("class=\"figure policy-state\" data-state=\"{}\"><svg", first)), std::string::npos);
  // The runs: one ran with this policy, the other uniformly.
  EXPECT_NE(html.find("1 of 2 ran with this policy"), std::string::npos);
  EXPECT_NE(html.find("uniform, not this policy"), std::string::npos);
  // --skip policy-exact: no exact measurement, and an unweighted ranking.
  const auto r2 = run_cli("report triangle4 --skip unique,proof,policy-exact --policy " + policy + " --out " + html_file);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const json d2 = page_data(slurp(html_file))["policy"];
  EXPECT_FALSE(d2["exact"]["measured"].get<bool>());
  EXPECT_EQ(d2["weight"], "parameters");
  // Without --policy: no section.
  ASSERT_EQ(run_cli("report triangle4 --skip unique,proof --out " + html_file).exit_code, 0);
  EXPECT_EQ(slurp(html_file).find("<section id=\"policy\""), std::string::npos);
}

TEST(PolicyPages, ViewPolicyGivesEachMoveItsProbability) {
  const auto dir = temp_dir("policy-view");
  const auto policy = (dir / "t4.json").string();
  ASSERT_EQ(run_cli("optimise triangle4 --max-iterations 4 --quiet --out " + policy).exit_code, 0);
  const auto run = (dir / "run").string();
  ASSERT_EQ(run_cli("grid triangle4 --trials 1 --seed 4 --trace --quiet --policy " + policy + " --out " + run).exit_code, 0);
  const auto trace = (dir / "run" / "traces" / "trial-0.jsonl").string();
  const auto html_file = (dir / "v.html").string();
  const auto v = run_cli("view " + trace + " --policy " + policy + " --out " + html_file);
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const json d = page_data(slurp(html_file));
  const json p = d["policy"];
  const json file = json::parse(slurp(policy));
  std::map<std::pair<unsigned, int>, double> prob;
  for (const auto& st : file["states"])
    for (const auto& a : st["actions"]) prob[{st["state"].get<unsigned>(), a["action"].get<int>()}] = a["probability"];
  // One entry per move of the trace, each the policy's probability of the recorded action.
  std::ifstream in(trace);
  std::vector<json> moves;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"step\"") != std::string::npos) moves.push_back(json::parse(line));
  ASSERT_EQ(p["moves"].size(), moves.size());
  ASSERT_FALSE(moves.empty());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const auto& m = p["moves"][i];
    EXPECT_EQ(m[1].get<int>(), moves[i]["action"].get<int>()) << "move " << i;
    const auto it = prob.find({m[0].get<unsigned>(), m[1].get<int>()});
    ASSERT_NE(it, prob.end()) << "move " << i;
    EXPECT_NEAR(m[2].get<double>(), it->second, 1e-6) << "move " << i;
    ASSERT_TRUE(p["rows"].contains(std::to_string(m[0].get<unsigned>())));
  }
  EXPECT_NE(slurp(html_file).find("id=\"policy-info\""), std::string::npos);
}

TEST(PolicyPages, APolicyThatDoesNotFitTheRulesIsExitTwoWithTheStateNamed) {
  const auto dir = temp_dir("policy-misfit");
  // State 3 is a desired state of triangle4 (static, not active): the policy reader names it.
  const auto bad = (dir / "bad.txt").string();
  write(bad, "3 0:1\n");
  const auto run = (dir / "run").string();
  ASSERT_EQ(run_cli("grid triangle4 --trials 1 --seed 4 --trace --quiet --out " + run).exit_code, 0);
  const auto trace = (dir / "run" / "traces" / "trial-0.jsonl").string();
  const auto v = run_cli("view " + trace + " --policy " + bad + " --out " + (dir / "v.html").string());
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find("state 3"), std::string::npos) << v.err;
  const auto r = run_cli("report triangle4 --skip unique,proof --policy " + bad + " --out " + (dir / "r.html").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("state 3"), std::string::npos) << r.err;
  // A policy of other rules: the triangle4 baseline policy against the alt4 rules' states.
  const auto policy = (dir / "t4.json").string();
  ASSERT_EQ(run_cli("optimise triangle4 --max-iterations 1 --quiet --out " + policy).exit_code, 0);
  const auto r2 = run_cli("report triangle4 --variant alt4 --skip unique,proof --policy " + policy + " --out " +
                          (dir / "r.html").string());
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("state "), std::string::npos) << r2.err;
  // A run directory's report takes no --policy (it names the policy its batch ran with).
  const auto r3 = run_cli("report " + run + " --policy " + policy + " --out " + (dir / "r.html").string());
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_NE(r3.err.find("--policy"), std::string::npos) << r3.err;
}
