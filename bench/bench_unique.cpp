// Speed goals of the uniqueness search (one thread): triangle9 baseline under 50 ms; triangle16 under
// every preset and triangle25 under baseline and alt2 under 10 s each; counting the fixed
// polyplets of 10 robots (--all-static) under 10 s.
#include <benchmark/benchmark.h>

#include "core/pattern_file.hpp"
#include "rules/rule_set.hpp"
#include "unique/uniqueness.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::unique;

namespace {

Pattern bundled(const std::string& name, const Layout& layout) {
  return load_pattern_file(std::string(SWARMFORM_SOURCE_DIR) + "/patterns/" + name + ".txt", layout).pattern;
}

void BM_Unique(benchmark::State& state, const char* pattern_name, const char* preset, bool no_north = false,
               TurnMethod method = TurnMethod::automatic, bool closing_bound = true, bool by_rows = false,
               int threads = 1) {
  const Layout moore = Layout::moore();
  const Pattern pattern = bundled(pattern_name, moore);
  Behaviour behaviour = Behaviour::from_preset(preset);
  behaviour.no_north = no_north;  // docs/method.md §10: the search counts classes under rotation
  const RuleSet rules(moore, ActionSpace::for_layout(moore), pattern.desired_states(moore), behaviour);
  UniqueSearchOptions options;
  options.max_kept = 10;
  options.turn_method = method;
  options.closing_bound = closing_bound;
  options.method = by_rows ? CountMethod::rows : CountMethod::search;  // the count by rows (docs/unique.md), its first 10 found by the search
  options.threads = threads;
  UniqueSearchResult r;
  for (auto _ : state) {
    r = check_uniqueness(rules, pattern, options);
    benchmark::DoNotOptimize(r.count);
  }
  state.counters["arrangements"] = static_cast<double>(r.count);
  state.counters["nodes"] = static_cast<double>(r.nodes);
  state.counters["unique"] = r.outcome == UniqueOutcome::desired_unique ? 1 : 0;
  if (no_north) state.counters["root_class"] = r.by_root_class ? 1 : 0;
  if (by_rows) {
    state.counters["row_states"] = static_cast<double>(r.row_states);
    state.counters["wide_and_tall"] = static_cast<double>(r.wide_and_tall);
  }
}

void all_static(benchmark::State& state, bool by_rows, bool no_north = false) {
  const Layout moore = Layout::moore();
  const StaticSet all = StaticSet::all(moore);
  UniqueSearchOptions options;
  options.robots = static_cast<std::size_t>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  options.max_kept = 0;
  options.method = by_rows ? CountMethod::rows : CountMethod::search;
  options.up_to_turns = no_north;  // the classes under turns (by rows: Burnside's lemma)
  UniqueSearchResult r;
  for (auto _ : state) {
    r = check_uniqueness(moore, all, nullptr, options);
    benchmark::DoNotOptimize(r.count);
  }
  state.counters["arrangements"] = static_cast<double>(r.count);
  state.counters["nodes"] = static_cast<double>(r.nodes);
  if (by_rows) state.counters["row_states"] = static_cast<double>(r.row_states);
}
void BM_AllStatic(benchmark::State& state) { all_static(state, false); }
void BM_AllStaticByRows(benchmark::State& state) { all_static(state, true); }
void BM_AllStaticByRowsNoNorth(benchmark::State& state) { all_static(state, true, true); }

}  // namespace

BENCHMARK_CAPTURE(BM_Unique, triangle9_baseline, "triangle9", "baseline")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_baseline, "triangle16", "baseline")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt1, "triangle16", "alt1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt2, "triangle16", "alt2")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3, "triangle16", "alt3")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt4, "triangle16", "alt4")->Unit(benchmark::kMillisecond)->Iterations(3);
// The same without the closing bound (docs/unique.md), to measure it in the same run.
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3_without_closing_bound, "triangle16", "alt3", false, TurnMethod::automatic, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt4_without_closing_bound, "triangle16", "alt4", false, TurnMethod::automatic, false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
// The same counts by rows, side by side with the search above.
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3_by_rows, "triangle16", "alt3", false, TurnMethod::automatic, true, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt4_by_rows, "triangle16", "alt4", false, TurnMethod::automatic, true, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt2_by_rows, "triangle25", "alt2", false, TurnMethod::automatic, true, true)
    ->Unit(benchmark::kMillisecond);
// Goal: triangle25 under alt3 and alt4 exactly in under 60 s on 2 threads (docs/benchmarks.md:
// 143 s and 197 s, not met). Real time, since 2 threads share the work.
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt3_by_rows_2_threads, "triangle25", "alt3", false, TurnMethod::automatic,
                  true, true, 2)
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt4_by_rows_2_threads, "triangle25", "alt4", false, TurnMethod::automatic,
                  true, true, 2)
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_Unique, triangle25_baseline, "triangle25", "baseline")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt2, "triangle25", "alt2")->Unit(benchmark::kMillisecond);
// Without North (docs/no-north.md): at least as fast as with North on the same pattern.
BENCHMARK_CAPTURE(BM_Unique, triangle9_baseline_no_north, "triangle9", "baseline", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_baseline_no_north, "triangle16", "baseline", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt2_no_north, "triangle16", "alt2", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3_no_north, "triangle16", "alt3", true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt4_no_north, "triangle16", "alt4", true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt2_no_north, "triangle25", "alt2", true)->Unit(benchmark::kMillisecond);
// The classes by rows (Burnside, docs/unique.md "Without North, by rows"), next to the searches
// above and to the counts by rows with North.
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3_no_north_by_rows, "triangle16", "alt3", true, TurnMethod::automatic, true,
                  true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt4_no_north_by_rows, "triangle16", "alt4", true, TurnMethod::automatic, true,
                  true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt2_no_north_by_rows, "triangle25", "alt2", true, TurnMethod::automatic, true,
                  true)
    ->Unit(benchmark::kMillisecond);
// The two methods up to turns, forced (docs/unique.md "Without North"; automatic picks one).
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3_no_north_root_class, "triangle16", "alt3", true, TurnMethod::root_class)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Unique, triangle16_alt3_no_north_leaf_filter, "triangle16", "alt3", true, TurnMethod::leaf_filter)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt2_no_north_root_class, "triangle25", "alt2", true, TurnMethod::root_class)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Unique, triangle25_alt2_no_north_leaf_filter, "triangle25", "alt2", true, TurnMethod::leaf_filter)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
// {N, threads}: the fixed polyplets of N robots (OEIS A006770); goals N = 11 < 10 s, N = 12 < 60 s
// on 2 threads (docs/benchmarks.md). Real time, since 2 threads share the work.
BENCHMARK(BM_AllStatic)->Args({8, 1})->Args({10, 1})->Args({11, 1})->Args({11, 2})->Args({12, 2})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
// The same counts by rows (docs/unique.md, "Counting by rows").
BENCHMARK(BM_AllStaticByRows)->Args({10, 1})->Args({11, 1})->Args({12, 2})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
// The classes of the same polyplets under turns, by rows (docs/unique.md, "Without North, by rows").
BENCHMARK(BM_AllStaticByRowsNoNorth)->Args({10, 1})->Args({11, 1})->Args({12, 2})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
