// Speed goals of `swarmform global`: triangle9 baseline build + reachability
// < 5 s and < 2 GiB; exact expected steps for triangle9 under baseline and alt1 < 60 s and
// < 4 GiB each (alt1 < 10 s, the next goal); the whole analysis of 10 robots (block2x5
// baseline: enumerate, build, reachability, expected steps) < 60 s and < 8 GiB on one
// thread. Peak memory: run under /usr/bin/time -v.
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

void BM_BuildAndReachability(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto s = setup(name, preset);
  for (auto _ : state) {
    const auto space =
        ArrangementSpace::enumerate(s.rules.layout(), static_cast<int>(s.pattern.size()), s.rules.no_north());
    const PatternGraph g(space, s.rules, threads_from(state));
    const auto reach = analyse_reachability(g, *space.find(*space.node_key(s.pattern.cells())));
    benchmark::DoNotOptimize(reach.reaching);
    state.counters["nodes"] = static_cast<double>(space.size());
    state.counters["edges"] = static_cast<double>(g.edge_count());
    state.counters["MiB"] = static_cast<double>(space.memory_bytes() + g.memory_bytes()) / 1048576.0;
  }
}

void BM_ExpectedSteps(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto s = setup(name, preset);
  const auto space =
      ArrangementSpace::enumerate(s.rules.layout(), static_cast<int>(s.pattern.size()), s.rules.no_north());
  const PatternGraph g(space, s.rules, threads_from(state));
  const auto reach = analyse_reachability(g, *space.find(*space.node_key(s.pattern.cells())));
  for (auto _ : state) {
    ExpectedStepsOptions options;
    options.threads = threads_from(state);
    const auto steps = solve_expected_steps(g, reach, s.rules.behaviour(), options);
    state.counters["chain_states"] = static_cast<double>(steps.chain_states);
    state.counters["iterations"] = steps.iterations;
    state.counters["residual"] = steps.residual;
    state.counters["solver_MiB"] = static_cast<double>(steps.memory_bytes) / 1048576.0;
  }
}

// The whole analysis as `swarmform global P` runs it on one thread, without the averages.
void BM_WholeAnalysis(benchmark::State& state, const std::string& name, const std::string& preset) {
  const auto s = setup(name, preset);
  for (auto _ : state) {
    const auto space =
        ArrangementSpace::enumerate(s.rules.layout(), static_cast<int>(s.pattern.size()), s.rules.no_north());
    const PatternGraph g(space, s.rules, threads_from(state));
    const auto reach = analyse_reachability(g, *space.find(*space.node_key(s.pattern.cells())));
    ExpectedStepsOptions options;
    options.threads = threads_from(state);
    const auto steps = solve_expected_steps(g, reach, s.rules.behaviour(), options);
    state.counters["nodes"] = static_cast<double>(space.size());
    state.counters["edges"] = static_cast<double>(g.edge_count());
    state.counters["iterations"] = steps.iterations;
    state.counters["graph_MiB"] = static_cast<double>(space.memory_bytes() + g.memory_bytes()) / 1048576.0;
    state.counters["solver_MiB"] = static_cast<double>(steps.memory_bytes) / 1048576.0;
  }
}

}  // namespace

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
