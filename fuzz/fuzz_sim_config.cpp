// Fuzz target: the continuous simulator's JSON configuration (`sim --config`,
// sim/continuous/sim_config; docs/reliability.md). An accepted configuration written back as
// JSON reads as the same configuration.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_common.hpp"
#include "sim/continuous/sim_config.hpp"

using namespace swarmform;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = nlohmann::json::parse(fuzz::as_text(data, size), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;  // not JSON: support::read_json_file's InputError
  return fuzz::rejecting_bad_input([&] {
    const auto config = sim::continuous::SimConfig::from_json(j, "fuzz");
    config.validate("fuzz");
    const auto written = config.to_json();
    FUZZ_CHECK(sim::continuous::SimConfig::from_json(written, "written").to_json() == written);
  });
}
