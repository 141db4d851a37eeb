#pragma once
// The grid objective's evolutionary search beyond one process (docs/cluster.md, "optimise"):
// each generation's evaluations, one task per (candidate, trial) pair, spread over threads
// and MPI ranks (support::run_tasks), and optionally kept in a step directory shared by K
// shards (`--shard I/K --run-dir DIR`). Every generation depends on the fitness of the one
// before (common random numbers: every candidate on the same trials), so shards are not
// independent: shard I evaluates the tasks t with t mod K = I - 1 of the first generation that
// is not complete, writes them to DIR/gen-<g>/shard-<I>.txt, and a generation is complete
// when all K shares are there. Every invocation replays the search from the start with the
// fitness of the complete generations (no trial is run twice), so the result, whatever the
// split, is that of one process: the fitness of a candidate is 1 / (its mean moves over the
// trials, summed in trial order).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimise/evolution.hpp"
#include "optimise/grid_objective.hpp"
#include "rules/policy.hpp"
#include "support/shard.hpp"

namespace swarmform::optimise {

// The estimates of `policies` on the objective's trials, every (policy, trial) pair a task
// over the threads and ranks. Every rank calls it (collectively); the estimates are the
// root's (other ranks get an empty list).
std::vector<GridEstimate> evaluate_over_ranks(const GridObjective& objective,
                                              const std::vector<const rules::Policy*>& policies, int threads);

struct GridStepOptions {
  std::filesystem::path dir;            // the step directory
  std::optional<support::Shard> shard;  // none: finish only (every generation must be complete)
  double wait_seconds = 0;              // how long to wait for the other shards of a generation
  nlohmann::json configuration;         // what makes two invocations parts of one search
  bool quiet = false;
};

// The step directory of a sharded search (root only; other ranks follow the root's decisions).
class GridStepDirectory {
 public:
  // Creates DIR with its manifest.json (configuration, shard count; a new directory without a
  // shard is a run of one shard) or checks that DIR holds this search: InputError naming
  // the first field of the configuration that differs, or the other shard count.
  explicit GridStepDirectory(const GridStepOptions& options);
  std::size_t shard_count() const { return count_; }
  // The shard this invocation evaluates: the given one; without one, 1/1 in a run of one shard.
  std::optional<support::Shard> shard() const { return shard_; }
  const GridStepOptions& options() const { return options_; }

  struct Status {
    std::vector<std::size_t> missing;   // shard indices without a share of the generation
    std::vector<GridTrialMoves> tasks;  // every task's result, when none is missing
  };
  // Generation g with `tasks` tasks whose candidates hash to `candidates`: InputError naming
  // the file when a share is of another generation, shard count or candidates, doubled (a file
  // that holds another shard's share), cut short, or has tasks that are not its shard's.
  Status status(int generation, std::size_t tasks, std::uint64_t candidates) const;
  // Writes this shard's share of generation g (atomically: a killed writer leaves no share).
  void write_share(int generation, std::size_t tasks, std::uint64_t candidates,
                   const std::vector<std::pair<std::size_t, GridTrialMoves>>& results) const;

 private:
  std::filesystem::path share_path(int generation, std::size_t shard) const;
  GridStepOptions options_;
  std::size_t count_ = 1;
  std::optional<support::Shard> shard_;
};

// A hash of a generation's candidates (their probabilities' bits), written with each share.
std::uint64_t candidates_hash(const std::vector<std::vector<double>>& candidates);

// The generation fitness of the grid objective for evolve_generations: 1 / mean moves of each
// candidate (1 when the mean is 0), every (candidate, trial) a task over threads and ranks;
// with `steps` (root), through the step directory: nullopt when this shard's share of the
// current generation is written and another shard's is still missing after the wait. Every
// rank calls it with the same candidates; each gets the root's fitness values.
GenerationFitness grid_generation_fitness(const GridObjective& objective,
                                          const std::function<rules::Policy(const std::vector<double>&)>& policy_of,
                                          int threads, const GridStepDirectory* steps);

}  // namespace swarmform::optimise
