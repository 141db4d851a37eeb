#pragma once
// The trace viewer page: a self-contained HTML animation of a grid or continuous trace with
// play / pause, step, scrub, speed, robots coloured by state class, the step or time, and the
// end outcome. Test hooks: window.viewer = {frameCount, frame(), goTo(i), currentPositions(),
// currentClasses(), play(), pause(), isPlaying()}, and data-* attributes on <body>.
#include <string>

#include "report/trace_classes.hpp"
#include "sim/runner/trace_reader.hpp"

namespace swarmform::report {

// The page data: what the viewer script draws (also embedded in the page as JSON).
// `policy` (trace_policy_json, view --policy): the page also shows, beside the scene, the
// probability of each move's action and its state's policy row (grid), or the policy rows of
// the acting robots' states (continuous); window.viewer.policyInfo() returns what it shows.
nlohmann::json view_data(const sim::Trace& trace, const TraceClasses& classes, const nlohmann::json* policy = nullptr);
std::string view_html(const sim::Trace& trace, const TraceClasses& classes, const nlohmann::json* policy = nullptr);

}  // namespace swarmform::report
