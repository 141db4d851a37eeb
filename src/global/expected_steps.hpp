#pragma once
// The exact expected number of steps to form the pattern (docs/method.md §8 and §11) under the
// behaviour's random choices: each step a uniformly random eligible mover, then a uniformly
// random action of it. Without no-repeat the chain state is the arrangement; with no-repeat
// it is (arrangement, the last mover's robot number), and eligible_movers decides who may
// move. The hitting times solve (I - P) h = 1 on the states that form the pattern with
// probability 1 (BiCGSTAB with a symmetric SOR split preconditioner, states in
// node order, one per orbit of the pattern's symmetries that map the chain onto itself);
// every other state has infinite expected time.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "global/pattern_graph.hpp"
#include "global/reachability.hpp"
#include "rules/behaviour.hpp"
#include "rules/policy.hpp"

namespace swarmform::global {

struct ExpectedStepsOptions {
  double tolerance = 1e-9;  // relative residual ||1 - (I-P)h|| / ||1|| on the transient states
  int max_iterations = 5000;
  // Relaxation factor omega of the preconditioner's sweeps, in (0, 2): 1 is symmetric
  // Gauss-Seidel, above 1 symmetric over-relaxation (docs/global.md, "Solving (I - P) h = 1":
  // the default was chosen by measured iterations and seconds on the bundled chains).
  double relaxation = kDefaultRelaxation;
  static constexpr double kDefaultRelaxation = 1.3;
  // One unknown per orbit of the pattern's symmetries that map the chain onto itself
  // (docs/global.md, "Lumping by the pattern's symmetry"); false: one per state.
  bool use_symmetry = true;
  int threads = 1;
  // The probability of every edge of G_P given that its mover moves (docs/optimise.md: a
  // policy's probability of the edge's action in the mover's state), indexed like the
  // graph's edges. Null: uniform over each mover's actions (docs/method.md §8), bit for bit
  // the chain without a policy.
  std::shared_ptr<const std::vector<double>> edge_probability;
  // Progress of the solve, for lines on stderr: a stage note ("chain of N states built"), and
  // each solver iteration with its relative residual. Unset: silent. They do not change the
  // result.
  std::function<void(const std::string& stage)> on_stage;
  std::function<void(int iteration, double relative_residual)> on_iteration;
};

struct ExpectedSteps {
  static constexpr double kInfinite = std::numeric_limits<double>::infinity();
  bool no_repeat = false;
  rules::Behaviour behaviour;  // whose eligible_movers picks the first mover of a start
  int slots = 1;                  // chain states per arrangement (1, or the robot count)
  std::uint32_t pattern_node = 0;
  std::vector<double> h;          // per chain state (node * slots + last mover); inf when infinite
  std::uint64_t chain_states = 0;      // nodes * slots
  std::uint64_t transient_states = 0;  // unknowns of the linear system
  std::uint64_t infinite_states = 0;   // chain states that may never form the pattern
  std::uint64_t unreaching_states = 0; // chain states with no path at all to the pattern
  // The symmetries the solve used, identity first (one: none), and its unknowns: one per
  // orbit of transient states (per orbit of nodes, times the slots it has unknown).
  std::vector<std::string> symmetries{"identity"};
  std::uint64_t solved_states = 0;
  int iterations = 0;
  double relaxation = 1;  // the options' relaxation factor
  double residual = 0;  // relative, recomputed from scratch at the end
  bool converged = false;
  double seconds = 0;
  std::size_t memory_bytes = 0;
  std::shared_ptr<const std::vector<double>> edge_probability;  // as in the options

  // The expected steps from an arrangement before any robot has moved (no last mover).
  double from_start(const PatternGraph& graph, std::uint32_t node) const;
};

ExpectedSteps solve_expected_steps(const PatternGraph& graph, const Reachability& reach, const rules::Behaviour& behaviour,
                                   const ExpectedStepsOptions& options);

// The probability of each edge of G_P under a policy (its action's probability in the
// mover's state), for ExpectedStepsOptions::edge_probability.
std::vector<double> edge_probabilities(const PatternGraph& graph, const core::Layout& layout,
                                       const rules::Policy& policy, int threads);

// Probability of each arrangement under the growth process of docs/method.md §8 (start with one robot,
// add one at a uniformly random empty cell linked to the group until N), exact.
std::vector<double> growth_distribution(const core::Layout& layout, const ArrangementSpace& space);

}  // namespace swarmform::global
