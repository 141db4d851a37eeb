// The exact expected steps of `swarmform global` against a Monte Carlo batch of
// `swarmform grid` (the grid simulator) from the same start, through the real binary.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

TEST(GlobalGrid, ExactStepsAgreeWithGridMonteCarloWithinThreeStandardErrors) {
  const auto dir = temp_dir("global-grid");
  for (const std::string variant : {"baseline", "alt1", "alt4"}) {
    const auto exact_run = run_cli("global triangle4 --variant " + variant + " --start patterns/square4.txt --format json");
    ASSERT_EQ(exact_run.exit_code, 0) << exact_run.err;
    const double exact = nlohmann::json::parse(exact_run.out)["expected_steps"]["start"]["steps"].get<double>();
    const auto out = dir / variant;
    const auto grid = run_cli("grid triangle4 --variant " + variant +
                              " --init patterns/square4.txt --trials 4000 --seed 2024 --quiet --out " + out.string());
    ASSERT_EQ(grid.exit_code, 0) << grid.err;
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    ASSERT_EQ(summary["outcomes"]["formed"], 4000);
    const double mean = summary["formed"]["mean"].get<double>();
    const double se = summary["formed"]["std_error"].get<double>();
    EXPECT_GT(se, 0);
    EXPECT_NEAR(mean, exact, 3 * se) << variant << ": exact " << exact << ", grid " << mean << " +- " << se;
  }
}
