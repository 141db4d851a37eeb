#pragma once
// The solver of the expected steps (docs/global.md, "Solving (I - P) h = 1"), for any
// operator that provides its Gauss-Seidel (or SOR) sweeps: BiCGSTAB with a symmetric
// Gauss-Seidel (or SOR) split preconditioner and Eisenstat's trick, restarted until the true
// relative residual ||b - (I-P) x|| / ||b|| is below the tolerance. Used for the chain of
// global (b = 1) and, in docs/optimise.md, for a policy's chain and its transpose (the
// adjoint solve).
//
// The operator `Op` (P = L + U in its Gauss-Seidel order; with SOR, I stands for D / omega
// below) provides:
//   std::size_t size() const
//   void backward_sweep(const vector& r, vector& z) const        // z = (I - U)^-1 r
//   void forward_sweep(const vector& r, vector& z) const         // z = (I - L)^-1 r
//   void forward_sweep_of_difference(const vector& w, const vector& t, vector& z) const
//                                                                // z = (I - L)^-1 (w - t)
//   void residual_product(const vector& v, vector& out) const    // out = (I - P) v
// Everything but the sweeps is in fixed chunks added in order: the result does not depend
// on the thread count.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <vector>

#include "support/huge_pages.hpp"
#include "support/parallel.hpp"

namespace swarmform::global {

struct SgsSolve {
  std::vector<double> x;  // the solution
  int iterations = 0;
  double residual = 0;  // relative, recomputed from scratch with the unpreconditioned operator
  bool converged = false;
};

// Sum of a[i] * b[i] in fixed chunks added in order: the same whatever the thread count.
inline double chunked_dot(const std::vector<double>& a, const std::vector<double>& b, int threads) {
  constexpr std::size_t kVectorChunk = 1 << 16;
  const std::size_t chunks = (a.size() + kVectorChunk - 1) / kVectorChunk;
  std::vector<double> partial(chunks, 0.0);
  support::for_each_chunk(a.size(), kVectorChunk, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    double s = 0;
    for (std::size_t i = begin; i < end; ++i) s += a[i] * b[i];
    partial[c] = s;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

// Called after every iteration with the iteration count and the relative residual: the
// recurrence's estimate inside a restart, the true residual after it (for progress lines;
// it does not change the solve).
using SolveObserver = std::function<void(int iteration, double relative_residual)>;

// Solves (I - P) x = b. `b` must be zero where the operator has no unknown.
template <class Op>
SgsSolve solve_sgs_bicgstab(const Op& chain, const std::vector<double>& b, double tolerance, int max_iterations,
                            int threads, const SolveObserver& observer = {}) {
  const std::size_t size = chain.size();
  SgsSolve result;
  const double b_norm = std::sqrt(chunked_dot(b, b, threads));
  // Symmetric Gauss-Seidel split preconditioning with Eisenstat's trick: with P = L + U
  // (L: edges to earlier positions, U: to later ones), A = I - P = (I-L) + (I-U) - I, so
  //   (I-L)^-1 A (I-U)^-1 w = t + (I-L)^-1 (w - t),  t = (I-U)^-1 w,
  // one backward and one forward sweep: one pass over the edges per product. BiCGSTAB solves
  // that system for u; x = (I-U)^-1 u; the residual reported is that of (I - P) x = b.
  using support::large_vector;
  // Eight vectors: BiCGSTAB's s lives in r (r is not read again before it is replaced by
  // s - omega t), and x = (I-U)^-1 u in `back` (the true residual, the last use of `back`
  // before the solve returns, leaves it there).
  std::vector<double> u = large_vector(size, 0.0), bhat = large_vector(size, 0.0), r = large_vector(size, 0.0),
                      rhat = large_vector(size, 0.0), p = large_vector(size, 0.0), v = large_vector(size, 0.0),
                      t = large_vector(size, 0.0), back = large_vector(size, 0.0);
  // out (never w) holds the forward sweep, then the sum.
  auto product = [&](const std::vector<double>& w, std::vector<double>& out) {
    chain.backward_sweep(w, back);
    chain.forward_sweep_of_difference(w, back, out);
    for (std::size_t i = 0; i < size; ++i) out[i] += back[i];
  };
  auto true_residual = [&] {
    chain.backward_sweep(u, back);
    chain.residual_product(back, t);
    double rr = 0;
    for (std::size_t i = 0; i < size; ++i) rr += (b[i] - t[i]) * (b[i] - t[i]);
    return std::sqrt(rr) / b_norm;
  };
  if (b_norm == 0) {
    result.x = std::move(back);
    result.converged = true;
    return result;
  }
  chain.forward_sweep(b, bhat);
  const double bhat_norm = std::sqrt(chunked_dot(bhat, bhat, threads));
  u = bhat;  // x = one symmetric sweep of b
  double rel = true_residual();
  double inner_tolerance = tolerance * 0.5;
  int it = 0;
  while (rel >= tolerance && it < max_iterations) {
    // (Re)start BiCGSTAB from the current u.
    product(u, t);
    for (std::size_t i = 0; i < size; ++i) r[i] = bhat[i] - t[i];
    rhat = r;
    double rho = 1, alpha = 1, omega = 1;
    std::fill(p.begin(), p.end(), 0.0);
    std::fill(v.begin(), v.end(), 0.0);
    double next_rho = chunked_dot(rhat, r, threads);
    while (it < max_iterations) {
      ++it;
      const double rho_new = next_rho;
      if (rho_new == 0 || !std::isfinite(rho_new)) break;
      const double beta = (rho_new / rho) * (alpha / omega);
      rho = rho_new;
      for (std::size_t i = 0; i < size; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
      product(p, v);
      const double rv = chunked_dot(rhat, v, threads);
      if (rv == 0 || !std::isfinite(rv)) break;
      alpha = rho / rv;
      double ss = 0;
      for (std::size_t i = 0; i < size; ++i) {
        r[i] -= alpha * v[i];  // s
        u[i] += alpha * p[i];
        ss += r[i] * r[i];
      }
      if (std::sqrt(ss) / bhat_norm < inner_tolerance) break;
      product(r, t);
      double tt = 0, ts = 0;
      for (std::size_t i = 0; i < size; ++i) {
        tt += t[i] * t[i];
        ts += t[i] * r[i];
      }
      if (tt == 0) break;
      omega = ts / tt;
      double rr = 0, rhat_r = 0;
      for (std::size_t i = 0; i < size; ++i) {
        u[i] += omega * r[i];
        r[i] -= omega * t[i];
        rr += r[i] * r[i];
        rhat_r += rhat[i] * r[i];
      }
      next_rho = rhat_r;
      if (observer) observer(it, std::sqrt(rr) / bhat_norm);
      if (std::sqrt(rr) / bhat_norm < inner_tolerance || omega == 0) break;
    }
    const double previous = rel;
    rel = true_residual();
    if (observer) observer(it, rel);
    // The true residual is (I - L) times the inner one: tighten the inner target if needed.
    if (rel >= tolerance) inner_tolerance *= std::max(0.01, std::min(0.5, tolerance / rel));
    if (rel >= previous && it >= max_iterations) break;
  }
  result.x = std::move(back);
  result.iterations = it;
  result.residual = rel;
  result.converged = rel < tolerance;
  return result;
}

}  // namespace swarmform::global
