// Speed of the continuous simulator: simulated seconds per wall second.
//  - Sim9: the 9-robot triangle with the paper-literal configuration; Sim9Robust with the
//    default profile "robust" (goal >= 10,000x real time).
//  - Sim1000: 1,000 robots on a jittered 40 x 25 lattice, baseline rules (goal >= 100x);
//    Sim1000_10Hz the same with 10 Hz controllers and a 0.05 s world step; Sim1000Robust
//    the same scene with the robust profile's mechanics.
// Trial ends are recorded but do not stop the run, so every iteration simulates the same span.
#include <benchmark/benchmark.h>

#include "core/pattern_file.hpp"
#include "sim/continuous/placement.hpp"
#include "sim/continuous/sim_trial.hpp"
#include "sim/continuous/simulation.hpp"
#include "unique/auto_exempt.hpp"

using namespace swarmform::support;
using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::sim;
using namespace swarmform::sim::continuous;

namespace {

Pattern bundled(const std::string& name) {
  return load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + name + ".txt", Layout::moore()).pattern;
}

void run_span(benchmark::State& state, const SimConfig& config, const std::shared_ptr<const RuleSet>& rules,
              const std::vector<Vec2>& start, double span) {
  double simulated = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    Simulation sim(config, rules, start, seed++);
    sim.set_stop_at_end(false);
    sim.advance_to(span);
    simulated += sim.time();
    benchmark::DoNotOptimize(sim.stats().actions_started);
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_Sim9(benchmark::State& state) {
  SimConfig config;
  config.time_limit = 1e9;
  const Pattern pattern = bundled("triangle9");
  auto rules = sim_rules(pattern, config);
  Rng rng(7);
  const auto start = place_robots(config, pattern.size(), rng).positions;
  run_span(state, config, rules, start, 200.0);
}
BENCHMARK(BM_Sim9)->Unit(benchmark::kMillisecond);

void BM_Sim9Robust(benchmark::State& state) {
  SimConfig config = sim_profile("robust");
  config.time_limit = 1e9;
  const Pattern pattern = bundled("triangle9");
  // The profile's "exempt": "auto", resolved as swarmform sim does.
  SimConfig plain = config;
  plain.exempt = "";
  std::string ids;
  for (auto s : swarmform::unique::auto_exempt(*sim_rules(pattern, plain), pattern).exempt) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(s);
  }
  config.exempt = ids;
  auto rules = sim_rules(pattern, config);
  Rng rng(7);
  const auto start = place_robots(config, pattern.size(), rng).positions;
  run_span(state, config, rules, start, 200.0);
}
BENCHMARK(BM_Sim9Robust)->Unit(benchmark::kMillisecond);

void sim1000(benchmark::State& state, SimConfig config, double span = 5.0) {
  config.time_limit = 1e9;
  config.variant = "baseline";
  config.placement.kind = "pattern";
  config.placement.jitter = 0.05;
  for (int y = 0; y < 25; ++y)
    for (int x = 0; x < 40; ++x) config.placement.cells.push_back({x, y});
  auto rules = sim_rules(bundled("triangle9"), config);
  Rng rng(7);
  const auto start = place_robots(config, 1000, rng).positions;
  run_span(state, config, rules, start, span);
}
void BM_Sim1000(benchmark::State& state) { sim1000(state, SimConfig{}); }
BENCHMARK(BM_Sim1000)->Unit(benchmark::kMillisecond);

// The same scene with slower clocks: controllers at 10 Hz, world step 0.05 s.
void BM_Sim1000_10Hz(benchmark::State& state) {
  SimConfig config;
  config.controller_rate_hz = 10;
  config.dt = 0.05;
  sim1000(state, config);
}
BENCHMARK(BM_Sim1000_10Hz)->Unit(benchmark::kMillisecond);

void BM_Sim1000Robust(benchmark::State& state) {
  SimConfig config = sim_profile("robust");
  config.exempt = "";  // baseline rules have no exemption list
  sim1000(state, config);
}
BENCHMARK(BM_Sim1000Robust)->Unit(benchmark::kMillisecond);

// The same without the separation forensics' history (what keeping it costs).
void BM_Sim1000RobustNoHistory(benchmark::State& state) {
  SimConfig config = sim_profile("robust");
  config.exempt = "";
  config.forensics_window = 0;
  sim1000(state, config);
}
BENCHMARK(BM_Sim1000RobustNoHistory)->Unit(benchmark::kMillisecond);

void BM_Sim1000RobustLong(benchmark::State& state) {
  SimConfig config = sim_profile("robust");
  config.exempt = "";
  sim1000(state, config, 40.0);
}
BENCHMARK(BM_Sim1000RobustLong)->Unit(benchmark::kMillisecond);

}  // namespace
