// Fuzz target: trace files (sim/runner/trace_reader, what `view` reads; docs/reliability.md).
// An accepted grid trace replays to distinct cells; a continuous one has finite frames in
// time order.
#include <algorithm>
#include <cmath>

#include "fuzz/fuzz_common.hpp"
#include "sim/runner/trace_reader.hpp"

using namespace swarmform;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::rejecting_bad_input([&] {
    const sim::Trace t = sim::parse_trace(fuzz::as_text(data, size), "fuzz");
    FUZZ_CHECK(t.robots >= 1);
    if (t.kind == "grid") {
      auto cells = t.grid_positions(t.moves.size());
      FUZZ_CHECK(cells.size() == t.robots);
      std::sort(cells.begin(), cells.end());
      FUZZ_CHECK(std::adjacent_find(cells.begin(), cells.end()) == cells.end());
    } else {
      FUZZ_CHECK(t.kind == "continuous" && !t.frames.empty());
      for (std::size_t k = 0; k < t.frames.size(); ++k) {
        FUZZ_CHECK(t.frames[k].pos.size() == t.robots);
        if (k) FUZZ_CHECK(t.frames[k].t >= t.frames[k - 1].t);
        for (const auto& p : t.frames[k].pos) FUZZ_CHECK(std::isfinite(p[0]) && std::isfinite(p[1]));
      }
    }
  });
}
