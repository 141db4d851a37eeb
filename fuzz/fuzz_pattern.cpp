// Fuzz target: pattern files (core/pattern_file; docs/reliability.md). The first byte picks
// the layout the pattern must be connected under; the rest is the file's text.
#include <string>

#include "core/layout.hpp"
#include "core/pattern_file.hpp"
#include "fuzz/fuzz_common.hpp"

using namespace swarmform;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const core::Layout layouts[] = {core::Layout::moore(), core::Layout::von_neumann(), core::Layout::moore(2)};
  const core::Layout& layout = layouts[data[0] % 3];
  const auto text = fuzz::as_text(data + 1, size - 1);
  return fuzz::rejecting_bad_input([&] {
    const core::PatternFile file = core::parse_pattern_text(text, "fuzz", layout);
    const core::Pattern& p = file.pattern;
    FUZZ_CHECK(p.size() >= 2 && p.size() <= core::PatternLimits::kMaxRobots);
    FUZZ_CHECK(file.positions.size() == p.size());
    FUZZ_CHECK(p.first_unconnected(layout) == -1);
    FUZZ_CHECK(p.width() >= 1 && static_cast<std::size_t>(p.width()) <= core::PatternLimits::kMaxColumns);
    FUZZ_CHECK(p.height() >= 1 && static_cast<std::size_t>(p.height()) <= core::PatternLimits::kMaxRows);
    for (const auto& pos : file.positions) FUZZ_CHECK(pos.line >= 1 && pos.column >= 1);
    // The pattern's own drawing reads back as the same pattern.
    FUZZ_CHECK(core::parse_pattern_text(p.ascii(), "ascii", layout).pattern == p);
  });
}
