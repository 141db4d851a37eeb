// swarmform sweep (docs/noise.md, "Sweeps"): the Wilson interval against a slow direct
// solution, the table and figure, independence of --threads, resume, and bad values.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "sim/runner/batch.hpp"
#include "sim/runner/sweep.hpp"
#include "support/input_error.hpp"

using swarmform::sim::parse_sweep_values;
using swarmform::sim::wilson_interval;
using swarmform::testing::run_cli;
using swarmform::testing::slurp;
using swarmform::testing::temp_dir;

namespace fs = std::filesystem;

namespace {

// The Wilson bounds by definition: the p with (phat - p)^2 = z^2 p (1 - p) / n, by bisection
// on each side of phat.
double wilson_bound(std::size_t k, std::size_t n, bool upper, double z = 1.959963984540054) {
  const double phat = double(k) / double(n);
  auto f = [&](double p) { return (phat - p) * (phat - p) - z * z * p * (1 - p) / double(n); };
  double lo = upper ? phat : 0.0, hi = upper ? 1.0 : phat;
  if (!upper && k == 0) return 0.0;
  if (upper && k == n) return 1.0;
  // f > 0 at the far end, f < 0 at phat.
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const bool outside = f(mid) > 0;
    if (upper == outside) hi = mid;
    else lo = mid;
  }
  return 0.5 * (lo + hi);
}

std::string file_lines_without_wall(const fs::path& csv) {
  std::string out, text = slurp(csv);
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find('\n', start);
    auto cells = swarmform::sim::parse_csv_line(text.substr(start, end - start));
    if (cells.size() > 4) cells.erase(cells.begin() + 4);
    out += swarmform::sim::csv_line(cells) + "\n";
    start = end + 1;
  }
  return out;
}

}  // namespace

TEST(Sweep, WilsonIntervalMatchesItsDefinition) {
  for (std::size_t n : {1u, 7u, 10u, 50u, 100u})
    for (std::size_t k = 0; k <= n; ++k) {
      const auto [lo, hi] = wilson_interval(k, n);
      EXPECT_NEAR(lo, wilson_bound(k, n, false), 1e-9) << k << "/" << n;
      EXPECT_NEAR(hi, wilson_bound(k, n, true), 1e-9) << k << "/" << n;
      EXPECT_LE(lo, double(k) / n);
      EXPECT_GE(hi, double(k) / n);
    }
  // A textbook value: 8 of 10, 95 %: [0.490, 0.943].
  const auto [lo, hi] = wilson_interval(8, 10);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
}

TEST(Sweep, ValuesAreFiniteAndDistinct) {
  EXPECT_EQ(parse_sweep_values("0,0.05,1e-1", "--values"), (std::vector<double>{0, 0.05, 0.1}));
  for (const char* bad : {"", "0,,1", "0,nan", "inf", "1,1", "0.1x"})
    EXPECT_THROW(parse_sweep_values(bad, "--values"), swarmform::support::InputError) << bad;
}

TEST(Sweep, GridSweepWritesItsTableAndResumes) {
  const auto dir = temp_dir("sweep-grid");
  const std::string args = "sweep triangle4 --simulator grid --variant alt4c --param misread --values 0,0.03 "
                           "--trials 12 --seed 4 --quiet ";
  const auto full = run_cli(args + "--out " + (dir / "full").string());
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const std::string table = slurp(dir / "full" / "sweep.csv");
  EXPECT_NE(table.find("misread,trials,formed,success_rate,ci95_low,ci95_high"), std::string::npos) << table;
  EXPECT_NE(table.find("total_would_collide"), std::string::npos);
  EXPECT_NE(slurp(dir / "full" / "sweep.svg").find("<svg"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "full" / "sweep.json"));
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["points"][0]["trials"], 12);
  // The same sweep on two threads: the same table.
  const auto two = run_cli(args + "--threads 2 --out " + (dir / "two").string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(slurp(dir / "two" / "sweep.csv"), table);

  // Interrupted: the second point has 3 of its trials, then nothing of it at all.
  for (int variant = 0; variant < 2; ++variant) {
    const fs::path cut = dir / ("cut" + std::to_string(variant));
    fs::copy(dir / "full", cut, fs::copy_options::recursive);
    fs::remove(cut / "sweep.csv");
    fs::remove(cut / "sweep.json");
    if (variant == 0) {
      const std::string rows = slurp(cut / "point-1" / "trials.csv");
      std::size_t end = 0;
      for (int line = 0; line < 4; ++line) end = rows.find('\n', end) + 1;
      std::ofstream(cut / "point-1" / "trials.csv", std::ios::binary | std::ios::trunc) << rows.substr(0, end) << "12,9";
      fs::remove(cut / "point-1" / "summary.json");
    } else {
      fs::remove_all(cut / "point-1");
    }
    const auto resumed = run_cli("sweep --resume " + cut.string() + " --quiet");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_EQ(slurp(cut / "sweep.csv"), table) << variant;
    EXPECT_EQ(file_lines_without_wall(cut / "point-1" / "trials.csv"),
              file_lines_without_wall(dir / "full" / "point-1" / "trials.csv"));
  }
  // Settings come from the manifest; a fresh sweep does not overwrite one.
  EXPECT_EQ(run_cli("sweep --resume " + (dir / "full").string() + " --trials 3").exit_code, 2);
  EXPECT_EQ(run_cli(args + "--out " + (dir / "full").string()).exit_code, 2);
  EXPECT_EQ(run_cli("sweep --resume " + (dir / "full" / "point-0").string()).exit_code, 2);
  fs::remove_all(dir);
}

// The text table names the parameter in full however long it is, and counts right.
TEST(Sweep, TextTableNamesTheParameterInFull) {
  const auto dir = temp_dir("sweep-text");
  const auto one = run_cli("sweep triangle4 --simulator grid --param misread_occupied --values 0.01 --trials 3 --quiet --out " +
                           (dir / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.out.find("misread_occupied = 1 value, 3 trials"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("  misread_occupied    formed"), std::string::npos) << one.out;
  const auto two = run_cli("sweep triangle4 --simulator grid --param misread --values 0,0.5 --trials 2 --quiet --out " +
                           (dir / "two").string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("misread = 2 values"), std::string::npos) << two.out;
  EXPECT_NE(two.out.find("\n  misread    formed"), std::string::npos) << two.out;
  EXPECT_NE(two.out.find("\n      0.5 "), std::string::npos) << two.out;
}

TEST(Sweep, SimSweepAndBadValuesNameTheKey) {
  const auto dir = temp_dir("sweep-sim");
  const auto r = run_cli("sweep triangle4 --param noise_bearing_sd_deg --values 0,10 --trials 2 --seed 5 "
                         "--time-limit 300 --quiet --out " + (dir / "sim").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "sim" / "sweep.json"));
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["parameter"], "noise_bearing_sd_deg");
  const auto point = nlohmann::json::parse(slurp(dir / "sim" / "point-1" / "manifest.json"));
  EXPECT_EQ(point["configuration"]["sim"]["noise_bearing_sd_deg"], 10.0);
  // The options of the key not swept reach every point (here --unsafe-moves end).
  const auto end = run_cli("sweep triangle4 --simulator grid --param misread --values 0.1 --unsafe-moves end --trials 3 "
                           "--quiet --out " + (dir / "end").string());
  ASSERT_EQ(end.exit_code, 0) << end.err;
  const auto end_point = nlohmann::json::parse(slurp(dir / "end" / "point-0" / "manifest.json"));
  EXPECT_EQ(end_point["configuration"]["sensing_noise"]["unsafe_moves"], "end");
  const std::vector<std::pair<std::string, std::string>> bad{
      {"--param noise_range_sd --values 0,-0.1", "noise_range_sd"},
      {"--param noise_miss_probability --values 0,1.5", "noise_miss_probability"},
      {"--param noise_bearing_sd_deg --values 0,nan", "--values"},
      {"--param no_such_key --values 0,1", "no_such_key"},
      {"--param variant --values 1", "variant"},
      {"--simulator grid --param misread_empty --values 0,2", "misread_empty"},
      {"--simulator grid --param misread_sometimes --values 0", "misread_sometimes"}};
  for (const auto& [options, key] : bad) {
    const auto b = run_cli("sweep triangle4 --trials 1 --quiet " + options + " --out " + (dir / "bad").string());
    EXPECT_EQ(b.exit_code, 2) << options;
    EXPECT_NE(b.err.find(key), std::string::npos) << options << ": " << b.err;
    EXPECT_FALSE(fs::exists(dir / "bad" / "manifest.json")) << options;
  }
  fs::remove_all(dir);
}
