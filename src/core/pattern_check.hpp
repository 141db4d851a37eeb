#pragma once
// The checks a pattern file's robots pass (core/pattern_file), for cells that come from
// elsewhere: a run directory's manifest (docs/reliability.md). A manifest is the user's file,
// so a broken one is an InputError, never a crash or a pattern no file could describe.
#include <string>
#include <vector>

#include "core/cell.hpp"
#include "core/layout.hpp"
#include "core/pattern.hpp"

namespace swarmform::core {

// At least 2 and at most PatternLimits::kMaxRobots robots on distinct cells, spanning at most
// kMaxColumns x kMaxRows cells, connected under `layout`; InputError "WHAT: ..." otherwise.
Pattern checked_pattern(const std::vector<Cell>& cells, const Layout& layout, const std::string& what);

}  // namespace swarmform::core
