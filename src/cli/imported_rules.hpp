#pragma once
// The rules a proof command works on: derived from the pattern and the behaviour options, or
// read from a swarmulator rule table (--import) with the pattern naming the desired states.
#include <string>

#include <fmt/format.h>

#include "cli/rule_options.hpp"
#include "rules/rule_table_file.hpp"
#include "support/input_error.hpp"
#include "support/text_file.hpp"

namespace swarmform::cli {

inline rules::RuleSet rules_or_import(const RuleOptions& options, const std::string& import_path, const core::Pattern& pattern) {
  if (import_path.empty()) return options.build_rules(pattern);
  if (options.has_behaviour_options())
    throw support::InputError("--import: behaviour options do not apply to an imported rule table");
  const core::Layout layout = options.build_layout();
  const core::ActionSpace actions = options.build_actions(layout);
  const auto text = support::read_text_file(import_path, "rule table");
  auto table = rules::parse_swarmulator_table(text, import_path, layout, actions);
  return rules::RuleSet::from_table(layout, actions, pattern.desired_states(layout), table, options.no_north);
}

}  // namespace swarmform::cli
