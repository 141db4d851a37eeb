#pragma once
// `swarmform global` as a library call: enumerate, build G_P, check it, analyse
// reachability and (optionally) solve for the exact expected steps (the reports are in
// global_output).
#include <memory>
#include <optional>
#include <string>

#include "core/pattern.hpp"
#include "global/expected_steps.hpp"
#include "global/pattern_graph.hpp"
#include "global/reachability.hpp"

namespace swarmform::global {

struct GlobalOptions {
  bool expected_steps = true;
  ExpectedStepsOptions solver;
  int threads = 1;
  std::optional<core::Pattern> start;  // a start arrangement for the expected steps
  std::string start_source;
  std::size_t show = 5;          // most arrangements drawn per list
  bool progress = false;         // one line on stderr as each step starts and ends
};

struct GlobalTimings {
  double enumerate = 0, build = 0, reachability = 0, growth = 0;
};

struct GlobalResult {
  std::unique_ptr<ArrangementSpace> space;  // on the heap: the graph points at it
  std::unique_ptr<PatternGraph> graph;
  Reachability reach;
  std::optional<ExpectedSteps> steps;
  std::optional<std::uint32_t> start_node;
  // The straight West-East line of N robots (the line start of docs/global.md), when it is a
  // connected arrangement under the layout.
  std::optional<std::uint32_t> line_node;
  // The desired pattern turned or mirrored (core::grid_symmetries, identity left out), each
  // distinct image that is not the pattern itself once, with its node.
  struct Image {
    std::string relation;  // "the desired pattern rotated 180 degrees", ...
    std::uint32_t node = 0;
  };
  std::vector<Image> images;
  // Averages of the expected steps over start distributions (no last mover yet), over the
  // arrangements other than the desired pattern.
  struct Average {
    double mean = 0;                  // infinite when some start has positive weight and is infinite
    double finite_mean = 0;           // over the starts with finite expected steps
    std::uint64_t starts = 0;         // starts with positive weight
    std::uint64_t infinite_starts = 0;
    double infinite_weight = 0;       // probability of an infinite start
  };
  std::optional<Average> uniform, growth;
  GlobalTimings timings;
  bool all_edges_safe() const { return graph->violation_count() == 0; }
  bool pattern_only_static() const { return reach.static_nodes.size() == 1; }
  bool all_reach() const { return reach.unreachable == 0; }
};

// How a global analysis ended. `solver_limit`: the expected-steps solve did not converge
// within bounds the user did not choose (the default --max-iterations and --tolerance): a
// limit of swarmform, not an answer. With bounds the user chose, not converging is a check
// that failed.
enum class GlobalOutcome { holds, fails, solver_limit };
GlobalOutcome global_outcome(const GlobalResult& result, bool solver_bounds_from_user);

// Throws InputError when the start is not an arrangement of the pattern's size, and
// support::LimitError when the expected-steps solver cannot handle the chain.
GlobalResult run_global_analysis(const rules::RuleSet& rules, const core::Pattern& pattern, const GlobalOptions& options);

}  // namespace swarmform::global
