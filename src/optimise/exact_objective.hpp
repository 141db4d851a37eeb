#pragma once
// The exact objective of docs/optimise.md: the expected number of moves to form the pattern
// under a stochastic policy, from a start distribution, on the Markov chain of the global
// analysis (docs/global.md, docs/method.md §8 and §11), and its exact gradient by the adjoint
// method: with h = (I - P)^-1 1 and J = w^T h, lambda = (I - P)^-T w and
// dJ/dpi(s, a) = sum over the chain's transitions t of action a in state s of
// lambda(from t) * (1 / eligible movers there) * h(to t). Both solves use the solver of
// global (global/sgs_solver.hpp) in the same breadth-first order.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/pattern.hpp"
#include "global/expected_steps.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::optimise {

// The start distribution the objective averages over (docs/global.md: growth, uniform,
// the line of N robots, or one arrangement).
struct StartSpec {
  std::string kind = "growth";       // growth, uniform, line, file
  std::optional<core::Pattern> arrangement;  // for "file"
  std::string source;
};

struct ExactOptions {
  double tolerance = 1e-10;  // relative residual of both solves
  int max_iterations = 5000;
  int threads = 1;
  // Most stored chain transitions of the explicit store (forward and transposed); beyond it
  // the explicit chain does not fit (support::LimitError).
  std::uint64_t max_entries = 40'000'000;
  // How the chain is held (docs/optimise.md, "The chain's store"): "explicit" (every
  // transition of the chain, forward and transposed), "implicit" (only the edges of G_P, 8
  // bytes each; every product recomputes the transitions of each arrangement from its edges
  // and the eligible movers of each last mover, the transposed products by scattering), or
  // "auto": explicit when it fits under max_entries, implicit otherwise.
  std::string store = "auto";
};

// The policy's parameters: one probability per (active state, allowed action), states
// ascending, actions ascending within a state.
struct PolicyLayout {
  std::vector<core::State> states;
  std::vector<std::uint32_t> offset;  // per state of `states`, into the flat vector; offset.back() = total
  static PolicyLayout of(const rules::Policy& policy);
  std::size_t size() const { return offset.back(); }
  std::size_t actions(std::size_t i) const { return offset[i + 1] - offset[i]; }
  std::vector<double> flatten(const rules::Policy& policy) const;
  // Writes flat probabilities into a copy of `base` (min probability of the base).
  rules::Policy policy(const rules::Policy& base, const std::vector<double>& flat) const;
};

struct ExactValue {
  double objective = 0;       // expected moves from the start distribution
  double growth = 0, uniform = 0;  // the same averaged over the growth and uniform starts
  std::optional<double> line;      // from the line of N robots, when it is an arrangement
  std::optional<double> start;     // from the --start FILE arrangement
  std::vector<double> gradient;    // dJ/dpi, flat (empty unless asked)
  int forward_iterations = 0, adjoint_iterations = 0;
  double forward_residual = 0, adjoint_residual = 0;
  bool converged = false;
  double seconds = 0;
};

class ExactObjective {
 public:
  // Builds G_P, checks that the objective is finite (InputError when the start
  // distribution puts weight on an arrangement that may never form the pattern: no policy
  // with positive probabilities changes that) and stores the chain's transitions.
  ExactObjective(const rules::RuleSet& rules, const core::Pattern& pattern, const StartSpec& start,
                 const ExactOptions& options);
  ~ExactObjective();
  ExactObjective(const ExactObjective&) = delete;
  ExactObjective& operator=(const ExactObjective&) = delete;

  const PolicyLayout& layout() const;
  // The chain: nodes of G_P, unknowns, stored transitions, how many states of the start
  // distribution have weight.
  std::uint64_t nodes() const;
  std::uint64_t unknowns() const;
  std::uint64_t entries() const;
  // "explicit" or "implicit": the store chosen; for the implicit one, the edges of G_P kept.
  const std::string& store() const;
  std::uint64_t stored_edges() const;
  double setup_seconds() const;
  // Per parameter: the expected number of times its (state, action) is taken from the
  // start distribution under the last policy evaluated with its gradient.
  const std::vector<double>& visits() const;

  // The objective (and its gradient when asked) for flat probabilities.
  ExactValue evaluate(const std::vector<double>& probabilities, bool gradient);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmform::optimise
