#include "sim/grid/grid_output.hpp"

#include <fmt/format.h>

namespace swarmform::sim::grid {

std::string grid_batch_text(const GridBatchConfig& config, const std::filesystem::path& out_dir,
                            std::uint64_t master_seed, const BatchSummary& summary) {
  const rules::RuleSet& rules = *config.rules;
  std::string out = fmt::format("grid       {} ({} robots), {}\n", config.pattern_source, config.desired.size(),
                                rules.behaviour().describe(rules.layout()));
  out += fmt::format("run        {}  ({} trials, {} run now, seed {})\n", out_dir.string(), summary.trials,
                     summary.run_now, master_seed);
  std::string outcomes;
  for (auto& [k, v] : summary.outcomes) outcomes += fmt::format("{}{} {}", outcomes.empty() ? "" : ", ", k, v);
  out += fmt::format("outcomes   {}\n", outcomes);
  const auto& d = summary.formed;
  if (d.count)
    out += fmt::format("formed in  mean {:.1f} (s.e. {:.1f}), median {:.1f}, q1 {:.1f}, q3 {:.1f}, p95 {:.1f}, max {:.0f} "
                       "steps\n",
                       d.mean, d.std_error, d.median, d.q1, d.q3, d.p95, d.max);
  // Every move of the trials run now passed the collision and separation checks (a failed
  // check stops the batch as an internal error); docs/reliability.md.
  // A resumed or merged run holds trials that were checked when they ran: say which ones
  // the count covers.
  out += fmt::format("safety     {} moves checked (target empty, the mover's neighbours connected){}{}\n",
                     summary.checked_moves,
                     summary.globally_checked_moves
                         ? fmt::format(", {} also by a global connectivity BFS", summary.globally_checked_moves)
                         : std::string(),
                     summary.run_now == summary.trials
                         ? std::string()
                         : fmt::format("; in the {} of {} trials run now, the others were checked when they ran",
                                       summary.run_now, summary.trials));
  // Without sensing errors a separation comes from the layout, never from a failed check.
  if (summary.outcomes.count("separated") && !config.noise.any() && !rules.layout().symmetric())
    out += fmt::format("note       layout {} is not symmetric: a robot cannot see a robot that sees it, so a move "
                       "the rules allow can split the swarm (docs/method.md §3.2); those trials ended as separated\n",
                       rules.layout().name());
  return out;
}

}  // namespace swarmform::sim::grid
