// Grid world speed: steps per second on one core (goal: >= 5 million for triangle9 baseline).
// A trial that forms is restarted from a fresh random start; that cost is included.
#include <string>

#include <benchmark/benchmark.h>

#include "core/pattern_file.hpp"
#include "sim/grid/grid_start.hpp"
#include "sim/grid/grid_world.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::sim::grid;

namespace {

void run(benchmark::State& bench, const std::string& pattern_name, const std::string& variant) {
  const Layout layout = Layout::moore();
  const auto file = load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + pattern_name + ".txt", layout);
  const RuleSet rules(layout, ActionSpace::moore(), file.pattern.desired_states(layout), Behaviour::from_preset(variant));
  GridRng rng(12345);
  auto start = [&] { return random_connected_start(layout, file.pattern.size(), &file.pattern, rng); };
  GridWorld world(rules, start());
  std::uint64_t steps = 0, restarts = 0;
  // Trials step by GridWorld::run; a call that ends with the world done counts as a step
  // here (as a call of step() that returns false would).
  for (auto _ : bench) {
    for (std::uint64_t left = 1000; left > 0;) {
      left -= world.run(rng, world.steps() + left);
      if (left > 0) {
        world = GridWorld(rules, start());
        ++restarts;
        --left;
      }
    }
    steps += 1000;
  }
  bench.SetItemsProcessed(static_cast<std::int64_t>(steps));
  bench.counters["restarts"] = static_cast<double>(restarts);
}

void BM_GridTriangle9Baseline(benchmark::State& s) { run(s, "triangle9", "baseline"); }
void BM_GridTriangle9Alt4(benchmark::State& s) { run(s, "triangle9", "alt4"); }
void BM_GridHexagonAlt3(benchmark::State& s) { run(s, "hexagon", "alt3"); }
void BM_GridTriangle25Baseline(benchmark::State& s) { run(s, "triangle25", "baseline"); }

}  // namespace

BENCHMARK(BM_GridTriangle9Baseline);
BENCHMARK(BM_GridTriangle9Alt4);
BENCHMARK(BM_GridHexagonAlt3);
BENCHMARK(BM_GridTriangle25Baseline);
