#include "sim/continuous/sim_output.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace swarmform::sim::continuous {

std::string sim_batch_text(const std::string& pattern_source, std::uint64_t master_seed, double time_limit,
                           const std::filesystem::path& out_dir, const BatchSummary& summary,
                           const SimBatchTotals& t) {
  std::string out = fmt::format("sim {}: {} trials, seed {}, time limit {} s -> {}\n", pattern_source, summary.trials,
                                master_seed, time_limit, out_dir.string());
  for (auto& [outcome, count] : summary.outcomes) out += fmt::format("  {:12} {}\n", outcome, count);
  if (!t.formed_times.empty()) {
    const auto& d = summary.formed;
    out += fmt::format(
        "  time to form (s): mean {:.1f}  median {:.1f}  q1 {:.1f}  q3 {:.1f}  p95 {:.1f}  min {:.1f}  max {:.1f}\n",
        d.mean, d.median, d.q1, d.q3, d.p95, d.min, d.max);
  }
  if (!t.separation_times.empty()) {
    std::vector<double> v = t.separation_times;
    std::sort(v.begin(), v.end());
    out += fmt::format("  time to separation (s): median {:.1f}  min {:.1f}  max {:.1f}\n", v[v.size() / 2], v.front(),
                       v.back());
  }
  if (t.states_only > 0)
    out += fmt::format("  sensed states formed but positions not the pattern: {} trials\n", t.states_only);
  // (No trial, as in a shard that holds none: no smallest distance.)
  const std::string smallest = summary.rows.empty() ? "-" : fmt::format("{:.3f} m", t.min_distance);
  out += fmt::format(
      "  actions started {}, interrupted {}, started while another robot acted {}; smallest distance {};\n"
      "  end positions are the pattern in {} of {}\n",
      t.started, t.interrupted, t.concurrent, smallest, t.pattern_ok, summary.trials);
  return out;
}

}  // namespace swarmform::sim::continuous
