#pragma once
// The grid Monte Carlo objective of docs/optimise.md ("Objective grid"): the mean number of
// moves to form the pattern over a fixed set of grid trials (docs/method.md §8), trial i
// with the seed and the random connected start that `swarmform grid --seed S` gives trial i.
// Every candidate policy is run on the same trials (common random numbers: the same starts
// and the same random stream for the moves), so differences between candidates are not
// masked by the noise of different starts. A trial that is capped counts with its capped
// number of moves (reported). Trials run on several threads; sums are taken in trial order,
// so the estimate does not depend on the number of threads.
#include <cstdint>
#include <vector>

#include "core/pattern.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::optimise {

struct GridEstimate {
  double mean = 0;            // moves to form (capped trials at max_steps)
  double standard_error = 0;  // sample standard deviation / sqrt(trials)
  std::size_t trials = 0, formed = 0, capped = 0, stuck = 0;
};

// Mean and standard error of a sample (the standard error with the n - 1 sample variance).
GridEstimate estimate_of(const std::vector<double>& moves);

// One trial's moves and how it ended (sim::grid::GridOutcome as a number).
struct GridTrialMoves {
  std::uint64_t steps = 0;
  int outcome = 0;
};
// The estimate of trials in trial order (their moves, and the formed, capped, stuck counts).
GridEstimate estimate_of_trials(const std::vector<GridTrialMoves>& trials);

struct GridObjectiveOptions {
  std::size_t trials = 200;
  std::uint64_t seed = 1;
  std::uint64_t max_steps = 1'000'000;
  int threads = 1;
};

class GridObjective {
 public:
  GridObjective(const rules::RuleSet& rules, const core::Pattern& pattern, const GridObjectiveOptions& options);
  const GridObjectiveOptions& options() const { return options_; }
  // The moves of every trial under `policy` (null: uniform), in trial order.
  std::vector<double> trial_moves(const rules::Policy* policy, GridEstimate* estimate = nullptr) const;
  GridEstimate evaluate(const rules::Policy* policy) const;
  // Trial i alone (0 <= i < options().trials), on the calling thread.
  GridTrialMoves trial(const rules::Policy* policy, std::size_t i) const;

 private:
  const rules::RuleSet& rules_;
  const core::Pattern& pattern_;
  GridObjectiveOptions options_;
  std::vector<std::uint64_t> seeds_;
  std::vector<std::vector<core::Cell>> starts_;
};

}  // namespace swarmform::optimise
