#pragma once
// The local state class (desired / blocked / active) of every robot in every frame of a
// trace, computed with the one RuleSet from the trace header's pattern, layout and behaviour.
#include <string>
#include <vector>

#include "rules/rule_set.hpp"
#include "sim/runner/trace_reader.hpp"

namespace swarmform::report {

// One character per robot: 'd' desired, 'b' blocked, 'a' active, 'n' no neighbour (a lone
// robot's empty state is not in S).
char class_code(const rules::RuleSet& rules, core::State s);

// The rules the trace ran under. Grid: header "layout", "behaviour", "desired" (else the
// pattern's desired states). Continuous: header "layout" or config "layout" (default moore),
// config "behaviour" or "variant" (default alt4, the continuous simulator's default rules),
// desired states from the header pattern. Throws InputError naming the trace.
rules::RuleSet rules_for_trace(const sim::Trace& trace);

struct TraceClasses {
  std::vector<std::string> per_frame;  // per_frame[f][i]: class code of robot i at frame f
  std::string rules_label;             // e.g. "moore, baseline"
};

// Grid: the states are computed from the positions; continuous: from the frames' state ids.
TraceClasses classify_trace(const sim::Trace& trace, const rules::RuleSet& rules);

}  // namespace swarmform::report
