// Fuzz target: swarmulator rule tables (rules/rule_table_file, `--import`; docs/reliability.md).
// The text is read for the moore layout and actions and made into a rule set for a fixed
// pattern, as `--import` does; an accepted table written back reads as the same table.
#include <string>

#include "core/action_space.hpp"
#include "core/layout.hpp"
#include "core/pattern_file.hpp"
#include "fuzz/fuzz_common.hpp"
#include "rules/rule_set.hpp"
#include "rules/rule_table_file.hpp"

using namespace swarmform;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const core::Layout layout = core::Layout::moore();
  static const core::ActionSpace actions = core::ActionSpace::moore();
  static const core::Pattern pattern = core::parse_pattern_text(".#.\n###\n", "triangle4").pattern;
  const bool no_north = data[0] & 1;
  const auto text = fuzz::as_text(data + 1, size - 1);
  return fuzz::rejecting_bad_input([&] {
    const auto table = rules::parse_swarmulator_table(text, "fuzz", layout, actions);
    for (const auto& [state, mask] : table) {
      FUZZ_CHECK(state >= 1 && state <= layout.full_mask());
      FUZZ_CHECK(mask != 0 && mask < (core::ActionMask{1} << actions.size()));
    }
    const auto rules = rules::RuleSet::from_table(layout, actions, pattern.desired_states(layout), table, no_north);
    const std::string written = rules::write_swarmulator_table(rules);
    const auto again = rules::parse_swarmulator_table(written, "written", layout, actions);
    const auto rules2 = rules::RuleSet::from_table(layout, actions, pattern.desired_states(layout), again, no_north);
    for (core::State s = 1; s <= layout.full_mask(); ++s) FUZZ_CHECK(rules.actions_of(s) == rules2.actions_of(s));
  });
}
