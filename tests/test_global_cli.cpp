// `swarmform global` through the real binary.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "global/expected_steps.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::temp_dir;
using swarmform::testing::write_file;

namespace {


nlohmann::json without_timings(nlohmann::json j) {
  j.erase("seconds");
  if (j.contains("expected_steps")) j["expected_steps"].erase("seconds");
  return j;
}

}  // namespace

TEST(GlobalCli, Triangle4JsonSummary) {
  const auto dir = temp_dir("global-cli");
  const auto start = write_file(dir, "line4.txt", "####\n");
  const auto r = run_cli("global triangle4 --format json --start " + start);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["nodes"], 110);
  EXPECT_EQ(j["unsafe_edges"]["count"], 0);
  EXPECT_EQ(j["static"]["count"], 1);
  EXPECT_TRUE(j["reachability"]["all_reach"]);
  const auto& s = j["expected_steps"];
  EXPECT_TRUE(s["converged"]);
  EXPECT_LT(s["relative_residual"].get<double>(), 1e-9);
  EXPECT_GT(s["start"]["steps"].get<double>(), 1.0);
  EXPECT_EQ(s["uniform"]["starts"], 109);
}

TEST(GlobalCli, ThreadsDoNotChangeTheAnswer) {
  const auto a = run_cli("global triangle4 --variant alt1 --format json --threads 1");
  const auto b = run_cli("global triangle4 --variant alt1 --format json --threads 3");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(without_timings(nlohmann::json::parse(a.out)), without_timings(nlohmann::json::parse(b.out)));
}

// Runs `args` (which ask for --format json), expects exit 0 and returns the JSON.
nlohmann::json json_of(const std::string& args) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  return nlohmann::json::parse(r.out);
}

// Two solves of the same chain give the same means to the solver's tolerance.
void expect_same_means(const nlohmann::json& a, const nlohmann::json& b) {
  for (const char* mean : {"uniform", "growth"})
    EXPECT_NEAR(a[mean]["mean"].get<double>(), b[mean]["mean"].get<double>(), 1e-7) << mean;
}

// The solve lumps triangle4's chain by its mirror image and says so; --no-symmetry solves one
// unknown per state, with the same expected steps to the solver's tolerance.
TEST(GlobalCli, SymmetryLumpingIsReportedAndCanBeTurnedOff) {
  const auto ja = json_of("global triangle4 --variant alt1 --format json -q")["expected_steps"];
  const auto jb = json_of("global triangle4 --variant alt1 --format json -q --no-symmetry")["expected_steps"];
  const auto text = run_cli("global triangle4 --variant alt1 -q");
  EXPECT_EQ(ja["symmetries"], (nlohmann::json{"identity", "mirrored East-West (about a North-South axis)"}));
  EXPECT_EQ(jb["symmetries"], (nlohmann::json{"identity"}));
  EXPECT_EQ(jb["solved_states"], jb["transient_states"]);
  EXPECT_LT(ja["solved_states"].get<int>(), jb["solved_states"].get<int>());
  expect_same_means(ja, jb);
  EXPECT_NE(text.out.find("symmetry   the chain is unchanged mirrored East-West"), std::string::npos) << text.out;
}

// --relaxation reaches the solver (JSON and text say which), leaves the answer as it is, and
// a factor outside (0, 2) is bad input. (And the memory per arrangement is reported.)
TEST(GlobalCli, RelaxationIsReportedAndChecked) {
  const auto whole = json_of("global triangle4 --variant alt1 --format json -q");
  const auto jb = json_of("global triangle4 --variant alt1 --format json -q --relaxation 1")["expected_steps"];
  const auto text = run_cli("global triangle4 --variant alt1 -q --relaxation 1.5");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  // The memory per arrangement (node) is the index's and the graph's bytes over the nodes.
  const auto& memory = whole["memory_bytes"];
  EXPECT_GT(memory["per_arrangement"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(memory["per_arrangement"].get<double>(),
                   (memory["index"].get<double>() + memory["graph"].get<double>()) / whole["nodes"].get<double>());
  EXPECT_NE(text.out.find("bytes per arrangement"), std::string::npos) << text.out;
  const auto& ja = whole["expected_steps"];
  EXPECT_EQ(ja["relaxation"].get<double>(), swarmform::global::ExpectedStepsOptions::kDefaultRelaxation);
  EXPECT_EQ(jb["relaxation"].get<double>(), 1.0);
  expect_same_means(ja, jb);
  EXPECT_NE(text.out.find("symmetric SOR (omega 1.5) split preconditioner"), std::string::npos) << text.out;
  for (const char* bad : {"0", "2", "-0.5", "inf", "x"}) {
    const auto r = run_cli(std::string("global triangle4 --relaxation ") + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--relaxation"), std::string::npos) << r.err;
  }
}

TEST(GlobalCli, HexagonUnderAlt3FailsReachabilityWithExit1) {
  const auto r = run_cli("global hexagon --variant alt3");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("reach      FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("infinite"), std::string::npos) << r.out;
}

TEST(GlobalCli, BadStartIsInputError) {
  const auto dir = temp_dir("global-cli-bad");
  const auto three = write_file(dir, "three.txt", "###\n");
  auto r = run_cli("global triangle4 --start " + three);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has 3 robots, the pattern has 4"), std::string::npos) << r.err;
  const auto split = write_file(dir, "split.txt", "##..##\n");
  r = run_cli("global triangle4 --start " + split);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("split.txt"), std::string::npos) << r.err;
  r = run_cli("global triangle4 --format yaml");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(GlobalCli, VonNeumannWorks) {
  const auto r = run_cli("global square4 --layout vonneumann --format json");
  ASSERT_LE(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["nodes"], 19);
  EXPECT_EQ(j["unsafe_edges"]["count"], 0);
}

// A limit of swarmform is ours (exit 3), not the user's (2): a valid action space whose moves
// carry the swarm onto a translate of itself, which the expected-steps solver cannot handle.
TEST(GlobalCli, SolverSelfLoopsAreALimitOfOursExitThree) {
  const auto dir = temp_dir("global-cli-limit");
  const auto pattern = write_file(dir, "l3.txt", "#.\n##\n");
  const std::string actions = "'moves:3,0;-3,0;1,0;-1,0;0,1;0,-1;1,1;-1,-1;1,-1;-1,1'";
  const auto r = run_cli("global " + pattern + " --layout moore:3 --actions " + actions);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("self-loops"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error (please report)"), std::string::npos) << r.err;
  // Without the solve the analysis completes.
  EXPECT_NE(run_cli("global " + pattern + " --layout moore:3 --actions " + actions + " --no-expected").exit_code, 3);
}

// An iteration bound the user set is the user's choice: not converging within it is a check
// that failed (exit 1), with the result printed.
TEST(GlobalCli, SolverBoundFromTheUserIsACheckThatFailed) {
  const auto r = run_cli("global triangle4 --variant alt4 --max-iterations 1");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("NOT CONVERGED"), std::string::npos) << r.out;
}

// Progress on stderr names each stage of the solve; --quiet prints nothing there.
TEST(GlobalCli, ProgressNamesTheSolveStages) {
  const auto loud = run_cli("global triangle4 --variant alt4");
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  for (const char* stage : {"global: enumerating", "global: chain of ", "unknowns in Gauss-Seidel order", "global: solved ("})
    EXPECT_NE(loud.err.find(stage), std::string::npos) << stage << "\n" << loud.err;
  const auto quiet = run_cli("global triangle4 --variant alt4 --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}
