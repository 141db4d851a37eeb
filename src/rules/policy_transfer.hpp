#pragma once
// A policy optimised for one pattern applied to another (docs/optimise.md, transfer): the
// states the file lists that are not active states of these rules (e.g. desired states of
// the larger pattern) are left out; every other state is checked as parse_policy does.
#include <string>
#include <string_view>
#include <vector>

#include "rules/policy.hpp"

namespace swarmform::rules {

Policy transfer_policy(std::string_view text, const std::string& source, const RuleSet& rules,
                       std::vector<core::State>& left_out);

}  // namespace swarmform::rules
