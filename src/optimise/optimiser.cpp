#include "optimise/optimiser.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace swarmform::optimise {

namespace {

// Probabilities this close to the floor map to this logit gap below the largest.
constexpr double kSmallest = 1e-300;
constexpr double kEpsilon = 1e-300;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::vector<double> probabilities_of(const PolicyLayout& layout, const std::vector<double>& theta, double floor) {
  std::vector<double> p(theta.size());
  for (std::size_t i = 0; i < layout.states.size(); ++i) {
    const auto b = layout.offset[i], e = layout.offset[i + 1];
    const double k = static_cast<double>(e - b);
    const double top = *std::max_element(theta.begin() + b, theta.begin() + e);
    double z = 0;
    for (auto j = b; j < e; ++j) z += std::exp(theta[j] - top);
    for (auto j = b; j < e; ++j) p[j] = floor + (1 - k * floor) * std::exp(theta[j] - top) / z;
  }
  return p;
}

std::vector<double> logits_of(const PolicyLayout& layout, const std::vector<double>& p, double floor) {
  std::vector<double> theta(p.size());
  for (std::size_t i = 0; i < layout.states.size(); ++i) {
    const auto b = layout.offset[i], e = layout.offset[i + 1];
    const double k = static_cast<double>(e - b);
    const double scale = 1 - k * floor;
    for (auto j = b; j < e; ++j)
      theta[j] = scale > 0 ? std::log(std::max(kSmallest, (p[j] - floor) / scale)) : 0.0;
  }
  return theta;
}

std::vector<double> logit_gradient(const PolicyLayout& layout, const std::vector<double>& theta,
                                   const std::vector<double>& dpi, double floor) {
  std::vector<double> g(theta.size(), 0.0);
  const auto p = probabilities_of(layout, theta, floor);
  for (std::size_t i = 0; i < layout.states.size(); ++i) {
    const auto b = layout.offset[i], e = layout.offset[i + 1];
    const double k = static_cast<double>(e - b);
    const double scale = 1 - k * floor;
    if (scale <= 0) continue;
    // sigma_j = (p_j - f) / scale; dpi_j/dtheta_l = scale sigma_j (delta_jl - sigma_l).
    double mean = 0;
    for (auto j = b; j < e; ++j) mean += (p[j] - floor) / scale * dpi[j];
    for (auto j = b; j < e; ++j) g[j] = (p[j] - floor) * (dpi[j] - mean);
  }
  return g;
}

DescentResult descend(ExactObjective& objective, const std::vector<double>& start, double floor,
                      const DescentOptions& options, const std::function<void(const IterationRecord&)>& progress,
                      const std::function<void(const std::vector<double>&)>& checkpoint) {
  const PolicyLayout& layout = objective.layout();
  DescentResult result;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<double> theta = logits_of(layout, start, floor);
  std::vector<double> p = probabilities_of(layout, theta, floor);
  ExactValue current = objective.evaluate(p, true);
  result.before = current;
  auto norm = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  std::vector<double> g = logit_gradient(layout, theta, current.gradient, floor);
  IterationRecord rec{0, current.objective, 0, 0, current.forward_iterations, current.adjoint_iterations, since(t0),
                      norm(g)};
  result.log.push_back(rec);
  if (progress) progress(rec);
  std::vector<double> rms(g.size(), 0.0);
  for (std::size_t j = 0; j < g.size(); ++j) rms[j] = g[j] * g[j];
  double step = options.step;
  result.stop = "iteration limit";
  for (int it = 1; it <= options.max_iterations; ++it) {
    t0 = std::chrono::steady_clock::now();
    // RMS-scaled direction (per parameter, a running mean of its squared gradient).
    std::vector<double> dir(g.size(), 0.0);
    for (std::size_t j = 0; j < g.size(); ++j) dir[j] = -g[j] / (std::sqrt(rms[j]) + kEpsilon);
    bool accepted = false;
    int trials = 0;
    std::vector<double> theta_new(theta.size()), p_new;
    ExactValue trial;
    for (int h = 0; h <= options.max_halvings; ++h, step *= 0.5) {
      for (std::size_t j = 0; j < theta.size(); ++j) theta_new[j] = theta[j] + step * dir[j];
      p_new = probabilities_of(layout, theta_new, floor);
      // The first trial step is usually taken: its gradient comes with it.
      trial = objective.evaluate(p_new, h == 0);
      ++trials;
      if (std::isfinite(trial.objective) && trial.objective < current.objective) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      result.stop = "no descent step found (line search exhausted)";
      break;
    }
    const double improvement = (current.objective - trial.objective) / current.objective;
    theta = theta_new;
    p = p_new;
    current = trial.gradient.empty() ? objective.evaluate(p, true) : trial;
    g = logit_gradient(layout, theta, current.gradient, floor);
    for (std::size_t j = 0; j < g.size(); ++j) rms[j] = 0.9 * rms[j] + 0.1 * g[j] * g[j];
    rec = {it, current.objective, step, trials, current.forward_iterations, current.adjoint_iterations, since(t0),
           norm(g)};
    result.log.push_back(rec);
    if (progress) progress(rec);
    if (checkpoint) checkpoint(p);
    step = std::min(step * 1.5, 64 * options.step);
    if (improvement < options.tolerance) {
      result.stop = fmt::format("relative improvement {:.3g} below the tolerance {:g}", improvement, options.tolerance);
      break;
    }
  }
  result.probabilities = p;
  result.after = current;
  return result;
}

}  // namespace swarmform::optimise
