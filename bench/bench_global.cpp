// Speed goals of `swarmform global`: triangle9 baseline build + reachability
// < 5 s and < 2 GiB; exact expected steps for triangle9 under baseline and alt1 < 60 s and
// < 4 GiB each (alt1 < 10 s, the next goal); the whole analysis of 10 robots (block2x5
// baseline: enumerate, build, reachability, expected steps) < 60 s and < 8 GiB on one
// thread. Peak memory: run under /usr/bin/time -v.
#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/pattern_file.hpp"
#include "global/expected_steps.hpp"
#include "global/pattern_graph.hpp"
#include "global/reachability.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::global;

namespace {

struct Setup {
  RuleSet rules;
  Pattern pattern;
};

// A preset name ending in "-no-north" is that preset without North (docs/method.md §10).
Setup setup(const std::string& name, std::string preset) {
  const Layout layout = Layout::moore();
  auto file = load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + name + ".txt", layout);
  const std::string suffix = "-no-north";
  const bool no_north = preset.size() > suffix.size() && preset.ends_with(suffix);
  if (no_north) preset.resize(preset.size() - suffix.size());
  Behaviour behaviour = Behaviour::from_preset(preset);
  behaviour.no_north = no_north;
  RuleSet rules(layout, ActionSpace::for_layout(layout), file.pattern.desired_states(layout), behaviour);
  return {std::move(rules), file.pattern};
}

int threads_from(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

// Enumerate, build G_P, reachability (the graph keeps a pointer to the space: both on the heap).
struct Analysed {
  std::unique_ptr<ArrangementSpace> space;
  std::unique_ptr<PatternGraph> graph;
  Reachability reach;
};
Analysed analyse(const Setup& s, int threads) {
  Analysed a;
  a.space = std::make_unique<ArrangementSpace>(
      ArrangementSpace::enumerate(s.rules.layout(), static_cast<int>(s.pattern.size()), s.rules.no_north()));
  a.graph = std::make_unique<PatternGraph>(*a.space, s.rules, threads);
  a.reach = analyse_reachability(*a.graph, *a.space->find(*a.space->node_key(s.pattern.cells())));
  return a;
}

void BM_BuildAndReachability(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto s = setup(name, preset);
  for (auto _ : state) {
    const auto a = analyse(s, threads_from(state));
    benchmark::DoNotOptimize(a.reach.reaching);
    state.counters["nodes"] = static_cast<double>(a.space->size());
    state.counters["edges"] = static_cast<double>(a.graph->edge_count());
    state.counters["MiB"] = static_cast<double>(a.space->memory_bytes() + a.graph->memory_bytes()) / 1048576.0;
  }
}

void BM_ExpectedSteps(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto s = setup(name, preset);
  const auto a = analyse(s, threads_from(state));
  for (auto _ : state) {
    ExpectedStepsOptions options;
    options.threads = threads_from(state);
    const auto steps = solve_expected_steps(*a.graph, a.reach, s.rules.behaviour(), options);
    state.counters["chain_states"] = static_cast<double>(steps.chain_states);
    state.counters["iterations"] = steps.iterations;
    state.counters["unknowns"] = static_cast<double>(steps.solved_states);
    state.counters["symmetries"] = static_cast<double>(steps.symmetries.size());
    state.counters["residual"] = steps.residual;
    state.counters["solver_MiB"] = static_cast<double>(steps.memory_bytes) / 1048576.0;
  }
}

// The whole analysis as `swarmform global P` runs it on one thread, without the averages.
void BM_WholeAnalysis(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto s = setup(name, preset);
  for (auto _ : state) {
    const auto a = analyse(s, threads_from(state));
    ExpectedStepsOptions options;
    options.threads = threads_from(state);
    const auto steps = solve_expected_steps(*a.graph, a.reach, s.rules.behaviour(), options);
    state.counters["nodes"] = static_cast<double>(a.space->size());
    state.counters["edges"] = static_cast<double>(a.graph->edge_count());
    state.counters["iterations"] = steps.iterations;
    state.counters["unknowns"] = static_cast<double>(steps.solved_states);
    state.counters["graph_MiB"] = static_cast<double>(a.space->memory_bytes() + a.graph->memory_bytes()) / 1048576.0;
    state.counters["solver_MiB"] = static_cast<double>(steps.memory_bytes) / 1048576.0;
  }
}

// The node index (docs/global.md, "Memory"): a key's node through the open-addressing hash
// table (ArrangementSpace::find_many, batched with prefetch) against a binary search of the
// sorted keys (no memory beyond the keys), for every node's key in a shuffled order (the
// lookups of G_P's build, which look up scattered targets). Items: lookups.
void BM_NodeIndex(benchmark::State& state, bool hashed) {
  const auto space = ArrangementSpace::enumerate(Layout::moore(), 9);
  std::vector<ArrangementKey> keys = space.keys();
  std::mt19937_64 shuffle(7);
  std::shuffle(keys.begin(), keys.end(), shuffle);
  std::vector<std::uint32_t> nodes(keys.size());
  const auto& sorted = space.keys();
  for (auto _ : state) {
    if (hashed) {
      space.find_many(keys.data(), keys.size(), nodes.data());
    } else {
      for (std::size_t i = 0; i < keys.size(); ++i)
        nodes[i] = static_cast<std::uint32_t>(std::lower_bound(sorted.begin(), sorted.end(), keys[i]) - sorted.begin());
    }
    benchmark::DoNotOptimize(nodes.data());
    benchmark::ClobberMemory();
  }
  // Both find every key (a check, not timed).
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (sorted[nodes[i]] != keys[i]) state.SkipWithError("a key was not found");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * keys.size()));
  const std::size_t table_bytes = space.memory_bytes() - keys.size() * sizeof(ArrangementKey);
  state.counters["index_MiB"] = hashed ? static_cast<double>(table_bytes) / 1048576.0 : 0.0;
}

}  // namespace

BENCHMARK_CAPTURE(BM_NodeIndex, hash_table, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_NodeIndex, binary_search, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WholeAnalysis, block2x5_baseline, std::string("block2x5"), std::string("baseline"))
    ->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildAndReachability, triangle9_baseline, std::string("triangle9"), std::string("baseline"))
    ->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ExpectedSteps, triangle9_baseline, std::string("triangle9"), std::string("baseline"))
    ->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ExpectedSteps, triangle9_alt1, std::string("triangle9"), std::string("alt1"))
    ->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
// Without North: the class graph and chain (docs/no-north.md), at least as fast as with North.
BENCHMARK_CAPTURE(BM_BuildAndReachability, triangle9_baseline_no_north, std::string("triangle9"),
                  std::string("baseline-no-north"))
    ->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ExpectedSteps, triangle9_baseline_no_north, std::string("triangle9"),
                  std::string("baseline-no-north"))
    ->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_ExpectedSteps, triangle9_alt1_no_north, std::string("triangle9"), std::string("alt1-no-north"))
    ->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
