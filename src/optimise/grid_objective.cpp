#include "optimise/grid_objective.hpp"

#include <cmath>

#include "sim/grid/grid_rng.hpp"
#include "sim/grid/grid_start.hpp"
#include "sim/grid/grid_trial.hpp"
#include "sim/runner/headings.hpp"
#include "support/parallel.hpp"
#include "support/seeds.hpp"

namespace swarmform::optimise {

using sim::grid::GridOutcome;
using sim::grid::GridRng;

GridEstimate estimate_of(const std::vector<double>& moves) {
  GridEstimate e;
  e.trials = moves.size();
  if (moves.empty()) return e;
  double sum = 0;
  for (double m : moves) sum += m;
  e.mean = sum / static_cast<double>(moves.size());
  if (moves.size() > 1) {
    double sq = 0;
    for (double m : moves) sq += (m - e.mean) * (m - e.mean);
    e.standard_error = std::sqrt(sq / static_cast<double>(moves.size() - 1) / static_cast<double>(moves.size()));
  }
  return e;
}

GridEstimate estimate_of_trials(const std::vector<GridTrialMoves>& trials) {
  std::vector<double> moves;
  moves.reserve(trials.size());
  for (const auto& t : trials) moves.push_back(static_cast<double>(t.steps));
  GridEstimate e = estimate_of(moves);
  for (const auto& t : trials) {
    e.formed += t.outcome == static_cast<int>(GridOutcome::formed);
    e.capped += t.outcome == static_cast<int>(GridOutcome::capped);
    e.stuck += t.outcome == static_cast<int>(GridOutcome::stuck);
  }
  return e;
}

GridObjective::GridObjective(const rules::RuleSet& rules, const core::Pattern& pattern,
                             const GridObjectiveOptions& options)
    : rules_(rules), pattern_(pattern), options_(options) {
  for (std::size_t i = 0; i < options.trials; ++i) {
    const std::uint64_t seed = support::trial_seed(options.seed, i);
    GridRng start_rng(sim::grid::start_seed(seed));
    seeds_.push_back(seed);
    starts_.push_back(
        sim::grid::random_connected_start(rules.layout(), pattern.size(), &pattern, start_rng, rules.no_north()));
  }
}

GridTrialMoves GridObjective::trial(const rules::Policy* policy, std::size_t i) const {
  sim::grid::GridTrialOptions o;
  o.max_steps = options_.max_steps;
  o.policy = policy;
  if (rules_.no_north()) o.headings = sim::robot_headings(starts_[i].size(), seeds_[i]);
  const auto r = sim::grid::run_grid_trial(rules_, pattern_, starts_[i], seeds_[i], o);
  return {r.steps, static_cast<int>(r.outcome)};
}

std::vector<double> GridObjective::trial_moves(const rules::Policy* policy, GridEstimate* estimate) const {
  std::vector<GridTrialMoves> trials(seeds_.size());
  support::for_each_chunk(seeds_.size(), 1, options_.threads, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) trials[i] = trial(policy, i);
  });
  if (estimate) *estimate = estimate_of_trials(trials);
  std::vector<double> moves;
  for (const auto& t : trials) moves.push_back(static_cast<double>(t.steps));
  return moves;
}

GridEstimate GridObjective::evaluate(const rules::Policy* policy) const {
  GridEstimate e;
  trial_moves(policy, &e);
  return e;
}

}  // namespace swarmform::optimise
