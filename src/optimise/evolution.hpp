#pragma once
// The evolutionary search of the PageRank method (docs/optimise.md, "Objective pagerank"),
// as the authors ran it for their stochastic policies: a population of genomes (one weight
// in [0, 1] per (state, allowed action), normalised per state); every generation keeps the
// best 30 % (elite), lets each of the best 40 % mate with a random partner among them (the
// child is the fitness-weighted mean of the two) and mutates random members of the elite
// (30 %: a random number of genes, up to 10 % of them, redrawn uniformly in [0, 1]). The
// policy of a genome q is p = f + (1 - k f) q (k allowed actions, f the floor), so every
// probability stays at least f. Seeded; fitness evaluations may run on several threads,
// the result does not depend on how many.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optimise/exact_objective.hpp"

namespace swarmform::optimise {

struct EvolutionOptions {
  int population = 20;
  int generations = 1000;
  double elite = 0.3, parents = 0.4, mutants = 0.3;  // shares of the population
  double mutation_rate = 0.1;                        // most genes a mutation redraws (share)
  std::uint64_t seed = 1;
  int threads = 1;
};

struct GenerationRecord {
  int generation = 0;  // 0: the initial population
  double best = 0, mean = 0, stddev = 0;
  double seconds = 0;
};

struct EvolutionResult {
  std::vector<double> probabilities;  // flat, of the best genome ever
  double start_fitness = 0, best_fitness = 0;
  std::vector<GenerationRecord> log;
  // False when the generation fitness stopped the search (evolve_generations): then `log`
  // holds the generations done and `stopped_at` the one whose fitness is not known yet.
  bool finished = true;
  int stopped_at = -1;
};

// The fitness of one generation's candidates (flat probabilities), in order, all at once (so
// that an objective can spread them over threads, ranks or shards: docs/cluster.md); nullopt
// stops the search before that generation. Generation 0's first candidate is the start.
using GenerationFitness = std::function<std::optional<std::vector<double>>(
    int generation, const std::vector<std::vector<double>>& candidates)>;

// The genome of flat probabilities and back (floor f).
std::vector<double> genome_of(const PolicyLayout& layout, const std::vector<double>& probabilities, double floor);
std::vector<double> probabilities_of_genome(const PolicyLayout& layout, const std::vector<double>& genome, double floor);

// Maximises `fitness` (of flat probabilities; must be >= 0) from `start`. Only the blocks
// (states) with mutable[block] set are changed. `progress` is called after every generation
// (also the initial population).
EvolutionResult evolve(const PolicyLayout& layout, const std::vector<double>& start, double floor,
                       const std::vector<std::uint8_t>& mutable_blocks,
                       const std::function<double(const std::vector<double>&)>& fitness,
                       const EvolutionOptions& options, const std::function<void(const GenerationRecord&)>& progress);

// The same search with the fitness of each generation taken at once: with the same fitness
// values, the same candidates and the same result as evolve (options.threads is not used).
EvolutionResult evolve_generations(const PolicyLayout& layout, const std::vector<double>& start, double floor,
                                   const std::vector<std::uint8_t>& mutable_blocks, const GenerationFitness& fitness,
                                   const EvolutionOptions& options,
                                   const std::function<void(const GenerationRecord&)>& progress);

}  // namespace swarmform::optimise
