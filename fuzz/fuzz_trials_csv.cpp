// Fuzz target: trials.csv as `--resume` reads it (sim/runner/batch; docs/reliability.md).
// Every row kept is one run_batch could have written, and writing it back reads the same.
#include <cmath>

#include "fuzz/fuzz_common.hpp"
#include "sim/runner/batch.hpp"

using namespace swarmform;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> columns{"start", "final"};
  return fuzz::rejecting_bad_input([&] {
    const auto rows = sim::parse_trials_csv(fuzz::as_text(data, size), "fuzz", columns, "steps");
    for (const auto& r : rows) {
      FUZZ_CHECK(r.result.fields.size() == columns.size());
      FUZZ_CHECK(!r.result.outcome.empty());
      FUZZ_CHECK(std::isfinite(r.result.measure) && std::isfinite(r.wall_seconds));
      std::vector<std::string> cells{std::to_string(r.index), std::to_string(r.seed), r.result.outcome, "1", "0"};
      cells.insert(cells.end(), r.result.fields.begin(), r.result.fields.end());
      FUZZ_CHECK(sim::parse_csv_line(sim::csv_line(cells)) == cells);
    }
  });
}
