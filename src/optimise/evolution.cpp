#include "optimise/evolution.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "support/parallel.hpp"
#include "support/seeds.hpp"
#include "support/xoshiro256.hpp"

namespace swarmform::optimise {

namespace {

class Random {
 public:
  explicit Random(std::uint64_t seed)
      : core_(support::splitmix64(seed), support::splitmix64(seed + 1), support::splitmix64(seed + 2),
              support::splitmix64(seed + 3)) {}
  double uniform() { return static_cast<double>(core_.next() >> 11) * 0x1.0p-53; }
  // Uniform in [0, n), n >= 1 (rejection: unbiased).
  std::size_t below(std::size_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do x = core_.next();
    while (x >= limit);
    return static_cast<std::size_t>(x % n);
  }

 private:
  support::Xoshiro256 core_;
};

struct Member {
  std::vector<double> genome;
  double fitness = 0;
};

void normalise(const PolicyLayout& layout, std::vector<double>& g) {
  for (std::size_t b = 0; b < layout.states.size(); ++b) {
    double sum = 0;
    for (auto j = layout.offset[b]; j < layout.offset[b + 1]; ++j) sum += g[j];
    const auto k = static_cast<double>(layout.actions(b));
    for (auto j = layout.offset[b]; j < layout.offset[b + 1]; ++j) g[j] = sum > 0 ? g[j] / sum : 1.0 / k;
  }
}

}  // namespace

std::vector<double> genome_of(const PolicyLayout& layout, const std::vector<double>& p, double floor) {
  std::vector<double> g(p.size());
  for (std::size_t b = 0; b < layout.states.size(); ++b) {
    const double k = static_cast<double>(layout.actions(b));
    for (auto j = layout.offset[b]; j < layout.offset[b + 1]; ++j) g[j] = std::max(0.0, (p[j] - floor) / (1 - k * floor));
  }
  normalise(layout, g);
  return g;
}

std::vector<double> probabilities_of_genome(const PolicyLayout& layout, const std::vector<double>& g, double floor) {
  std::vector<double> p(g.size());
  for (std::size_t b = 0; b < layout.states.size(); ++b) {
    const double k = static_cast<double>(layout.actions(b));
    for (auto j = layout.offset[b]; j < layout.offset[b + 1]; ++j) p[j] = floor + (1 - k * floor) * g[j];
  }
  return p;
}

EvolutionResult evolve(const PolicyLayout& layout, const std::vector<double>& start, double floor,
                       const std::vector<std::uint8_t>& mutable_blocks,
                       const std::function<double(const std::vector<double>&)>& fitness,
                       const EvolutionOptions& options, const std::function<void(const GenerationRecord&)>& progress) {
  // The candidates of a generation on the threads, each on its own (the result does not
  // depend on how many).
  const GenerationFitness batch = [&](int, const std::vector<std::vector<double>>& candidates) {
    std::vector<double> f(candidates.size());
    support::for_each_chunk(candidates.size(), 1, options.threads, [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) f[i] = fitness(candidates[i]);
    });
    return std::optional<std::vector<double>>(std::move(f));
  };
  return evolve_generations(layout, start, floor, mutable_blocks, batch, options, progress);
}

EvolutionResult evolve_generations(const PolicyLayout& layout, const std::vector<double>& start, double floor,
                                   const std::vector<std::uint8_t>& mutable_blocks, const GenerationFitness& fitness,
                                   const EvolutionOptions& options,
                                   const std::function<void(const GenerationRecord&)>& progress) {

  using clock = std::chrono::steady_clock;
  Random rng(options.seed);
  std::vector<std::uint32_t> genes;  // the mutable genes
  for (std::size_t b = 0; b < layout.states.size(); ++b)
    if (mutable_blocks[b] && layout.actions(b) > 1)
      for (auto j = layout.offset[b]; j < layout.offset[b + 1]; ++j) genes.push_back(j);
  const auto population = static_cast<std::size_t>(std::max(options.population, 2));
  const auto share = [&](double s) { return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(s * population - 1e-9))); };
  const std::size_t n_elite = share(options.elite), n_parents = std::min(population, share(options.parents));
  const std::size_t n_mutants = population > n_elite + n_parents ? population - n_elite - n_parents : 0;

  const std::vector<double> start_genome = genome_of(layout, start, floor);
  auto mutate = [&](std::vector<double> g) {
    if (genes.empty()) return g;
    // A random number of genes up to mutation_rate of them (at least one), redrawn.
    const std::size_t r = 1 + rng.below(genes.size());
    const auto m = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options.mutation_rate * static_cast<double>(r))));
    std::vector<std::uint32_t> pick = genes;
    for (std::size_t i = 0; i < m && i < pick.size(); ++i) {  // partial Fisher-Yates: m distinct genes
      std::swap(pick[i], pick[i + rng.below(pick.size() - i)]);
      g[pick[i]] = rng.uniform();
    }
    normalise(layout, g);
    return g;
  };
  EvolutionResult result;
  // The fitness of members[from..] (and first of `first`, when given); false: stopped.
  auto evaluate = [&](int generation, std::vector<Member>& members, std::size_t from,
                      const std::vector<double>* first) {
    std::vector<std::vector<double>> candidates;
    if (first) candidates.push_back(*first);
    for (std::size_t i = from; i < members.size(); ++i)
      candidates.push_back(probabilities_of_genome(layout, members[i].genome, floor));
    const auto f = fitness(generation, candidates);
    if (!f) {
      result.finished = false;
      result.stopped_at = generation;
      return false;
    }
    if (f->size() != candidates.size()) throw std::logic_error("evolve_generations: a fitness per candidate");
    std::size_t k = 0;
    if (first) result.start_fitness = (*f)[k++];
    for (std::size_t i = from; i < members.size(); ++i) members[i].fitness = (*f)[k++];
    return true;
  };
  auto t0 = clock::now();
  auto record = [&](int generation, const std::vector<Member>& pop) {
    GenerationRecord r;
    r.generation = generation;
    double sum = 0, sq = 0;
    r.best = pop.front().fitness;
    for (const auto& m : pop) {
      r.best = std::max(r.best, m.fitness);
      sum += m.fitness;
    }
    r.mean = sum / static_cast<double>(pop.size());
    for (const auto& m : pop) sq += (m.fitness - r.mean) * (m.fitness - r.mean);
    r.stddev = std::sqrt(sq / static_cast<double>(pop.size()));
    r.seconds = std::chrono::duration<double>(clock::now() - t0).count();
    t0 = clock::now();
    result.log.push_back(r);
    if (progress) progress(r);
  };

  // The initial population: mutations of the start (the first member is the start itself,
  // evaluated at the start's own probabilities).
  std::vector<Member> pop(population);
  pop[0].genome = start_genome;
  for (std::size_t i = 1; i < population; ++i) pop[i].genome = mutate(start_genome);
  if (!evaluate(0, pop, 1, &start)) return result;
  pop[0].fitness = result.start_fitness;
  record(0, pop);

  for (int gen = 1; gen <= options.generations; ++gen) {
    std::stable_sort(pop.begin(), pop.end(), [](const Member& a, const Member& b) { return a.fitness > b.fitness; });
    std::vector<Member> next(pop.begin(), pop.begin() + static_cast<std::ptrdiff_t>(n_elite));
    for (std::size_t i = 0; i < n_parents; ++i) {
      const std::size_t j = rng.below(n_parents);
      const double wi = pop[i].fitness, wj = pop[j].fitness;
      Member child;
      child.genome.resize(start.size());
      for (std::size_t k = 0; k < start.size(); ++k)
        child.genome[k] = wi + wj > 0 ? (wi * pop[i].genome[k] + wj * pop[j].genome[k]) / (wi + wj)
                                      : (pop[i].genome[k] + pop[j].genome[k]) / 2;
      normalise(layout, child.genome);
      next.push_back(std::move(child));
    }
    for (std::size_t i = 0; i < n_mutants; ++i) next.push_back({mutate(pop[rng.below(n_elite)].genome), 0});
    if (!evaluate(gen, next, n_elite, nullptr)) return result;
    pop = std::move(next);
    record(gen, pop);
  }
  const auto best = std::max_element(pop.begin(), pop.end(), [](const Member& a, const Member& b) { return a.fitness < b.fitness; });
  if (best->fitness > result.start_fitness) {
    result.probabilities = probabilities_of_genome(layout, best->genome, floor);
    result.best_fitness = best->fitness;
  } else {
    result.probabilities = start;
    result.best_fitness = result.start_fitness;
  }
  return result;
}

}  // namespace swarmform::optimise
