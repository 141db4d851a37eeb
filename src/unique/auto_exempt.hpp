#pragma once
// `--exempt auto` (docs/rules.md, "Exempt until unique"): grow the exemption list of a
// behaviour until the desired pattern is the only all-static arrangement. Each round runs the
// uniqueness search and exempts the state that is blocked now, would be active if exempt, and
// occurs in the most other all-static arrangements (ties: the smallest id). Exempting a state
// only gives it actions, so the static set shrinks and no new arrangement can appear.
#include <string>
#include <vector>

#include "core/pattern.hpp"
#include "core/state.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::unique {

struct AutoExemptResult {
  std::vector<core::State> exempt;  // the list found (the behaviour's own list first)
  bool unique = false;              // the desired pattern is then the only all-static arrangement
  int rounds = 0;                   // uniqueness searches run
  std::vector<std::size_t> rivals;  // other all-static arrangements before each round's choice
};

// `rules` must be derived (not imported) and use require_cardinal or cardinal_connected, else
// exempting changes nothing (InputError).
AutoExemptResult auto_exempt(const rules::RuleSet& rules, const core::Pattern& desired, int threads = 1);

// One line for stderr and manifests: "--exempt auto: 162,25,76 (unique after 3 searches)".
std::string describe(const AutoExemptResult& result);

}  // namespace swarmform::unique
