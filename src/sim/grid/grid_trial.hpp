#pragma once
// One grid trial (docs/method.md §8), reusable outside the batch runner: e.g. Monte Carlo runs from a
// fixed start to compare with exact expected steps.
#include <cstdint>
#include <string>
#include <vector>

#include "core/pattern.hpp"
#include "rules/rule_set.hpp"
#include "sim/grid/grid_world.hpp"
#include "sim/runner/trace_writer.hpp"
#include "support/seeds.hpp"

namespace swarmform::sim::grid {

// collision: only with sensing errors and unsafe_moves "end" (docs/noise.md); separated: the
// same, or a move the rules allow under a layout that is not symmetric (docs/method.md §3.2).
enum class GridOutcome { formed, stuck, capped, collision, separated };
const char* to_string(GridOutcome o);

struct GridTrialOptions {
  std::uint64_t max_steps = 10'000'000;
  bool full_checks = false;          // verify everything from scratch after every step (slow)
  GridTraceWriter* trace = nullptr;  // every move and the end record (header written by its owner)
  // Without North: robot i's heading in quarter turns (see GridWorld); empty: all North.
  std::vector<int> headings;
  // The action probabilities (docs/optimise.md); null: uniform (docs/method.md §8).
  const rules::Policy* policy = nullptr;
  // Sensing errors (docs/noise.md); none: the noiseless step rule above, bit for bit. With
  // errors every step is a round of readings (GridWorld::noisy_step), max_steps caps the
  // rounds, and `steps` counts the moves made.
  GridSensingNoise noise;
};

struct GridTrialResult {
  GridOutcome outcome = GridOutcome::capped;
  std::uint64_t steps = 0;
  std::vector<core::Cell> final_cells;  // robot i's last cell
  std::uint64_t checked_moves = 0, globally_checked_moves = 0;  // GridWorld's counts
  // With sensing errors: rounds of readings, moves refused (or ending the trial) because they
  // were unsafe in the true arrangement, and moves made from a misread state.
  std::uint64_t rounds = 0, would_collide = 0, would_separate = 0, misread_moves = 0;
};

// Runs from `start` with the step rule of docs/method.md §8, random numbers from GridRng(seed), until
// the arrangement is `desired` (formed; without North in any rotation), nobody is active (stuck) or max_steps moves
// (capped). A start that already is the pattern is formed after 0 steps. The swarm's
// connectivity is also checked by BFS at the end (SimulationBug when broken).
GridTrialResult run_grid_trial(const rules::RuleSet& rules, const core::Pattern& desired, const std::vector<core::Cell>& start,
                               std::uint64_t seed, const GridTrialOptions& options = {});

// The random numbers of a trial's random start, kept apart from those of its moves.
inline std::uint64_t start_seed(std::uint64_t trial_seed) { return support::splitmix64(trial_seed ^ 0x5354415254ULL); }
// The random numbers of a trial's sensing errors, apart from those of its start and its moves.
inline std::uint64_t noise_seed(std::uint64_t trial_seed) { return support::splitmix64(trial_seed ^ 0x4e4f495345ULL); }

}  // namespace swarmform::sim::grid
