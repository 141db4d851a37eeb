#pragma once
// Gradient descent on the exact objective (docs/optimise.md): a softmax parameterisation
// with a floor, pi(s, a) = f + (1 - k f) softmax(theta_s)(a) (k allowed actions of s, f the
// minimum probability), so every probability stays at least f and the reachable
// arrangements, and every guarantee of global, unique and prove, are those of the rules.
// Each iteration: the adjoint gradient (one forward and one transposed solve), an RMS-scaled
// descent direction, and a backtracking step (each trial step one forward solve), accepted
// only when the objective decreases.
#include <functional>
#include <string>
#include <vector>

#include "optimise/exact_objective.hpp"
#include "rules/policy.hpp"

namespace swarmform::optimise {

struct DescentOptions {
  int max_iterations = 100;
  double tolerance = 1e-4;  // stop when an accepted step improves the objective by less (relative)
  double step = 1.0;        // first step, in units of the scaled direction (about logits)
  int max_halvings = 10;
};

struct IterationRecord {
  int iteration = 0;
  double objective = 0;
  double step = 0;
  int trial_steps = 0;  // forward solves of this iteration's line search
  int forward_iterations = 0, adjoint_iterations = 0;
  double seconds = 0;   // of the whole iteration
  double gradient_norm = 0;  // infinity norm of dJ/dtheta
};

struct DescentResult {
  std::vector<double> probabilities;  // flat (PolicyLayout order)
  ExactValue before, after;
  std::vector<IterationRecord> log;
  std::string stop;  // why it stopped
};

// The softmax map and its inverse for the parameters of `layout` with floor f.
std::vector<double> probabilities_of(const PolicyLayout& layout, const std::vector<double>& theta, double floor);
std::vector<double> logits_of(const PolicyLayout& layout, const std::vector<double>& probabilities, double floor);
// dJ/dtheta from dJ/dpi (the chain rule of the map above).
std::vector<double> logit_gradient(const PolicyLayout& layout, const std::vector<double>& theta,
                                   const std::vector<double>& dpi, double floor);

// Minimises the objective from the start probabilities. `progress` is called after every
// iteration (also the 0th, the start); `checkpoint` with the probabilities of every accepted
// iteration (the command writes its output there, so a run can be resumed from it).
DescentResult descend(ExactObjective& objective, const std::vector<double>& start, double floor,
                      const DescentOptions& options, const std::function<void(const IterationRecord&)>& progress,
                      const std::function<void(const std::vector<double>&)>& checkpoint);

}  // namespace swarmform::optimise
