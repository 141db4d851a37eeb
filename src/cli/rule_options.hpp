#pragma once
// The options every rule-using subcommand shares: pattern, layout, actions, behaviour
// preset and the separate rules (rules::RuleSpec turns them into the one RuleSet).
#include <CLI/CLI.hpp>

#include "core/pattern.hpp"
#include "rules/rule_spec.hpp"

namespace swarmform::cli {

// `spec` with `--exempt auto` replaced by the list unique::auto_exempt finds for `pattern`
// (the line it prints goes to stderr); any other spec is returned as it is.
rules::RuleSpec resolve_auto_exempt(rules::RuleSpec spec, const core::Pattern& pattern, int threads = 1);

// The rule options of a subcommand: a rules::RuleSpec filled by CLI11.
struct RuleOptions : rules::RuleSpec {
  // Adds --layout, --actions, --variant and the rule options to a subcommand.
  void add_to(CLI::App& command);
  // The rules, with --exempt auto resolved.
  rules::RuleSet build_rules(const core::Pattern& pattern) const {
    return resolve_auto_exempt(*this, pattern).build_rules(pattern);
  }
};

}  // namespace swarmform::cli
