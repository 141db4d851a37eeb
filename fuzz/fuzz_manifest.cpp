// Fuzz target: run directory manifests as `--resume` reads them (sim/grid/grid_batch and
// sim/continuous/sim_batch; docs/reliability.md). The first byte picks a grid or a sim
// manifest; the rest is manifest.json. An accepted grid configuration written back reads as
// the same configuration.
#include <nlohmann/json.hpp>

#include "core/pattern_file.hpp"
#include "fuzz/fuzz_common.hpp"
#include "sim/continuous/sim_batch.hpp"
#include "sim/grid/grid_batch.hpp"

using namespace swarmform;

namespace {

// The rule options name layouts up to moore:2; a larger layout is valid but slow to tabulate
// (seconds), which the fuzzer would report as a hang, so such inputs are left out here.
bool small_layout(const nlohmann::json& rules) {
  if (!rules.is_object() || !rules.contains("layout")) return true;
  const auto& layout = rules["layout"];
  if (!layout.is_string()) return true;
  const auto name = layout.get<std::string>();
  return name == "moore" || name == "vonneumann" || name == "von-neumann" || name == "moore:1" ||
         (name.starts_with("offsets:") && name.size() < 64);
}

void check_pattern(const core::Pattern& p, const core::Layout& layout) {
  FUZZ_CHECK(p.size() >= 2 && p.size() <= core::PatternLimits::kMaxRobots);
  FUZZ_CHECK(p.is_connected(layout));
  FUZZ_CHECK(static_cast<std::size_t>(p.width()) <= core::PatternLimits::kMaxColumns);
  FUZZ_CHECK(static_cast<std::size_t>(p.height()) <= core::PatternLimits::kMaxRows);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool grid = data[0] & 1;
  const auto manifest = nlohmann::json::parse(fuzz::as_text(data + 1, size - 1), nullptr, false);
  if (manifest.is_discarded() || !manifest.is_object()) return 0;  // read_manifest's InputError
  const auto* configuration = manifest.contains("configuration") ? &manifest["configuration"] : nullptr;
  if (configuration && configuration->is_object()) {
    for (const char* key : {"rule_options", "rules"})
      if (configuration->contains(key) && !small_layout((*configuration)[key])) return 0;
  }
  return fuzz::rejecting_bad_input([&] {
    if (grid) {
      const auto c = sim::grid::GridBatchConfig::from_manifest(manifest, "fuzz");
      check_pattern(c.desired, c.rules->layout());
      FUZZ_CHECK(c.rules.has_value());
      if (c.start) FUZZ_CHECK(c.start->size() == c.desired.size());
      nlohmann::json again = manifest;
      again["configuration"] = c.configuration();
      const auto c2 = sim::grid::GridBatchConfig::from_manifest(again, "written");
      FUZZ_CHECK(c2.configuration() == again["configuration"]);
    } else {
      if (!configuration) return;  // the CLI's manifest.at("configuration") fails first: covered by its test
      const auto setup = sim::continuous::sim_setup_from_configuration(*configuration, "fuzz");
      check_pattern(setup.pattern, core::Layout::moore());
      FUZZ_CHECK(setup.rules != nullptr);
    }
  });
}
