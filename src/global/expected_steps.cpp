#include "global/expected_steps.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numeric>

#include "global/parallel.hpp"
#include "rules/movers.hpp"

namespace swarmform {

namespace {

constexpr std::size_t kNodeChunk = 4096;
constexpr std::size_t kVectorChunk = 1 << 16;
constexpr int kMaxRobots = 16;

// The chain's transition structure on top of G_P: for chain state (x, m) the eligible movers
// (a bit mask over robot numbers, from eligible_movers) and the successor states.
class Chain {
 public:
  Chain(const PatternGraph& g, const Behaviour& behaviour, int threads)
      : g_(g), slots_(behaviour.no_repeat ? g.space().robots() : 1), threads_(threads) {
    const std::size_t n = g.node_count();
    eligible_.assign(n * slots_, 0);
    start_eligible_.assign(n, 0);
    for_each_chunk(n, kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
      std::vector<int> active;
      for (std::size_t x = begin; x < end; ++x) {
        active.clear();
        for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e)
          if (active.empty() || active.back() != g.edge(e).mover) active.push_back(g.edge(e).mover);
        auto mask_of = [&](int last) {
          std::uint16_t mask = 0;
          for (int r : eligible_movers(active, last, behaviour)) mask |= static_cast<std::uint16_t>(1u << r);
          return mask;
        };
        start_eligible_[x] = mask_of(-1);
        for (int m = 0; m < slots_; ++m) eligible_[x * slots_ + m] = slots_ == 1 ? mask_of(-1) : mask_of(m);
      }
    });
  }

  int slots() const { return slots_; }
  std::size_t states() const { return eligible_.size(); }
  std::uint16_t eligible(std::size_t state) const { return eligible_[state]; }
  std::uint16_t start_eligible(std::size_t node) const { return start_eligible_[node]; }
  std::size_t successor(const GraphEdge& e) const {
    return static_cast<std::size_t>(e.target) * slots_ + (slots_ == 1 ? 0 : e.moved_to);
  }

  // mean[r] = average of v over robot r's actions in node x; returns the movers' mask.
  std::uint16_t mover_means(std::size_t x, const double* v, double* mean) const {
    std::uint16_t movers = 0;
    auto e = g_.edge_begin(x);
    const auto end = g_.edge_end(x);
    while (e < end) {
      const int r = g_.edge(e).mover;
      double sum = 0;
      int count = 0;
      for (; e < end && g_.edge(e).mover == r; ++e, ++count) sum += v[successor(g_.edge(e))];
      mean[r] = sum / count;
      movers |= static_cast<std::uint16_t>(1u << r);
    }
    return movers;
  }

  static double eligible_mean(std::uint16_t mask, const double* mean) {
    double sum = 0;
    for (std::uint16_t m = mask; m; m &= m - 1) sum += mean[std::countr_zero(m)];
    return sum / std::popcount(mask);
  }

  // out = (I - P) v on the unknown states, 0 elsewhere.
  void apply(const std::vector<std::uint8_t>& unknown, const std::vector<double>& v, std::vector<double>& out) const {
    for_each_chunk(g_.node_count(), kNodeChunk, threads_, [&](std::size_t, std::size_t begin, std::size_t end) {
      double mean[kMaxRobots];
      for (std::size_t x = begin; x < end; ++x) {
        const std::size_t base = x * slots_;
        bool any = false;
        for (int m = 0; m < slots_; ++m) {
          out[base + m] = 0;
          any |= unknown[base + m] != 0;
        }
        if (!any) continue;
        mover_means(x, v.data(), mean);
        for (int m = 0; m < slots_; ++m)
          if (unknown[base + m]) out[base + m] = v[base + m] - eligible_mean(eligible_[base + m], mean);
      }
    });
  }

  // Solves (I - L) z = r, L the part of P on states earlier in `order`: one Gauss-Seidel
  // sweep from z = 0. Sequential, so it does not depend on the thread count.
  void forward_sweep(const std::vector<std::uint32_t>& order, const std::vector<std::uint8_t>& unknown,
                     const std::vector<double>& r, std::vector<double>& z) const {
    std::fill(z.begin(), z.end(), 0.0);
    double mean[kMaxRobots];
    for (auto x : order) {
      const std::size_t base = static_cast<std::size_t>(x) * slots_;
      mover_means(x, z.data(), mean);
      for (int m = 0; m < slots_; ++m)
        if (unknown[base + m]) z[base + m] = r[base + m] + eligible_mean(eligible_[base + m], mean);
    }
  }

 private:
  const PatternGraph& g_;
  int slots_;
  int threads_;
  std::vector<std::uint16_t> eligible_;
  std::vector<std::uint16_t> start_eligible_;
};

// Sum of a[i] * b[i] in fixed chunks added in order: the same whatever the thread count.
double dot(const std::vector<double>& a, const std::vector<double>& b, int threads) {
  const std::size_t chunks = (a.size() + kVectorChunk - 1) / kVectorChunk;
  std::vector<double> partial(chunks, 0.0);
  for_each_chunk(a.size(), kVectorChunk, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    double s = 0;
    for (std::size_t i = begin; i < end; ++i) s += a[i] * b[i];
    partial[c] = s;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

// Chain states that can reach `targets` (reverse search over the chain's transitions).
std::vector<std::uint8_t> can_reach(const PatternGraph& g, const Chain& chain, std::vector<std::uint8_t> marked) {
  const auto& in = g.incoming();
  const int slots = chain.slots();
  std::vector<std::size_t> queue;
  for (std::size_t s = 0; s < marked.size(); ++s)
    if (marked[s]) queue.push_back(s);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t y = queue[head] / slots;
    const int j = static_cast<int>(queue[head] % slots);
    for (auto k = in.offsets[y]; k < in.offsets[y + 1]; ++k) {
      const GraphEdge& e = g.edge(in.edge[k]);
      if (slots > 1 && e.moved_to != j) continue;
      const std::size_t base = static_cast<std::size_t>(in.source[k]) * slots;
      for (int m = 0; m < slots; ++m)
        if (!marked[base + m] && (chain.eligible(base + m) >> e.mover & 1)) {
          marked[base + m] = 1;
          queue.push_back(base + m);
        }
    }
  }
  return marked;
}

}  // namespace

ExpectedSteps solve_expected_steps(const PatternGraph& g, const Reachability& reach, const Behaviour& behaviour,
                                   const ExpectedStepsOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const int threads = std::max(1, options.threads);
  Chain chain(g, behaviour, threads);
  ExpectedSteps result;
  result.no_repeat = behaviour.no_repeat;
  result.slots = chain.slots();
  result.pattern_node = reach.pattern_node;
  const std::size_t states = chain.states();
  result.chain_states = states;
  const int slots = chain.slots();

  // Finite expected time <=> no reachable chain state is cut off from the pattern.
  std::vector<std::uint8_t> target(states, 0);
  for (int m = 0; m < slots; ++m) target[static_cast<std::size_t>(reach.pattern_node) * slots + m] = 1;
  const auto reaching = can_reach(g, chain, target);
  std::vector<std::uint8_t> cut_off(states, 0);
  for (std::size_t s = 0; s < states; ++s) {
    cut_off[s] = !reaching[s];
    result.unreaching_states += cut_off[s];
  }
  const auto infinite = can_reach(g, chain, std::move(cut_off));
  std::vector<std::uint8_t> unknown(states, 0);
  for (std::size_t s = 0; s < states; ++s) {
    result.infinite_states += infinite[s];
    unknown[s] = !infinite[s] && !target[s];
    result.transient_states += unknown[s];
  }

  // Gauss-Seidel order: nodes nearest the pattern first.
  std::vector<std::uint32_t> order;
  for (std::uint32_t x = 0; x < g.node_count(); ++x) {
    bool any = false;
    for (int m = 0; m < slots; ++m) any |= unknown[static_cast<std::size_t>(x) * slots + m] != 0;
    if (any) order.push_back(x);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return reach.distance[a] < reach.distance[b]; });

  std::vector<double> b(states, 0.0);
  for (std::size_t s = 0; s < states; ++s) b[s] = unknown[s] ? 1.0 : 0.0;
  const double b_norm = std::sqrt(dot(b, b, threads));
  std::vector<double> x(states, 0.0), r(states), rhat(states), p(states, 0.0), v(states, 0.0), y(states),
      z(states), t(states), s_vec(states);
  result.memory_bytes = 10 * states * sizeof(double) + states * 4 + order.size() * 4;

  auto true_residual = [&] {
    chain.apply(unknown, x, t);
    for (std::size_t i = 0; i < states; ++i) r[i] = b[i] - t[i];
    return std::sqrt(dot(r, r, threads)) / b_norm;
  };

  if (result.transient_states == 0) {
    result.converged = true;
  } else {
    // Start from one Gauss-Seidel sweep of b.
    chain.forward_sweep(order, unknown, b, x);
    double rel = true_residual();
    int it = 0;
    while (rel >= options.tolerance && it < options.max_iterations) {
      // (Re)start BiCGSTAB from the current x with right preconditioning M^-1 = forward sweep.
      rhat = r;
      double rho = 1, alpha = 1, omega = 1;
      std::fill(p.begin(), p.end(), 0.0);
      std::fill(v.begin(), v.end(), 0.0);
      bool restart = false;
      while (!restart && it < options.max_iterations) {
        ++it;
        const double rho_new = dot(rhat, r, threads);
        if (rho_new == 0 || !std::isfinite(rho_new)) break;
        const double beta = (rho_new / rho) * (alpha / omega);
        rho = rho_new;
        for (std::size_t i = 0; i < states; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
        chain.forward_sweep(order, unknown, p, y);
        chain.apply(unknown, y, v);
        const double rv = dot(rhat, v, threads);
        if (rv == 0 || !std::isfinite(rv)) break;
        alpha = rho / rv;
        for (std::size_t i = 0; i < states; ++i) s_vec[i] = r[i] - alpha * v[i];
        for (std::size_t i = 0; i < states; ++i) x[i] += alpha * y[i];
        if (std::sqrt(dot(s_vec, s_vec, threads)) / b_norm < options.tolerance) {
          r = s_vec;
          restart = true;
          break;
        }
        chain.forward_sweep(order, unknown, s_vec, z);
        chain.apply(unknown, z, t);
        const double tt = dot(t, t, threads);
        if (tt == 0) break;
        omega = dot(t, s_vec, threads) / tt;
        for (std::size_t i = 0; i < states; ++i) x[i] += omega * z[i];
        for (std::size_t i = 0; i < states; ++i) r[i] = s_vec[i] - omega * t[i];
        if (std::sqrt(dot(r, r, threads)) / b_norm < options.tolerance || omega == 0) restart = true;
      }
      rel = true_residual();
    }
    result.iterations = it;
    result.residual = rel;
    result.converged = rel < options.tolerance;
  }

  result.h.assign(states, 0.0);
  for (std::size_t s = 0; s < states; ++s) result.h[s] = infinite[s] ? ExpectedSteps::kInfinite : (unknown[s] ? x[s] : 0.0);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

double ExpectedSteps::from_start(const PatternGraph& g, std::uint32_t node) const {
  if (node == pattern_node) return 0;
  if (g.active_robots(node) == 0) return kInfinite;
  if (slots == 1) return h[node];
  // The first mover is any active robot (no last mover yet).
  double mean[kMaxRobots];
  std::uint16_t movers = 0;
  auto e = g.edge_begin(node);
  const auto end = g.edge_end(node);
  while (e < end) {
    const int r = g.edge(e).mover;
    double sum = 0;
    int count = 0;
    for (; e < end && g.edge(e).mover == r; ++e, ++count)
      sum += h[static_cast<std::size_t>(g.edge(e).target) * slots + g.edge(e).moved_to];
    mean[r] = sum / count;
    movers |= static_cast<std::uint16_t>(1u << r);
  }
  return 1 + Chain::eligible_mean(movers, mean);
}

std::vector<double> growth_distribution(const Layout& layout, const ArrangementSpace& space) {
  const auto neighbours = link_neighbour_offsets(layout);
  std::vector<double> p{1.0};
  ArrangementSpace level = ArrangementSpace::enumerate(layout, 1);
  for (int n = 1; n < space.robots(); ++n) {
    ArrangementSpace next = n + 1 == space.robots() ? space : ArrangementSpace::enumerate(layout, n + 1);
    std::vector<double> q(next.size(), 0.0);
    std::vector<Cell> cells, grown;
    std::vector<Cell> perimeter;
    for (std::size_t x = 0; x < level.size(); ++x) {
      cells = level.cells(x);
      perimeter.clear();
      for (auto c : cells)
        for (auto o : neighbours) {
          const Cell d = c + o;
          if (std::find(cells.begin(), cells.end(), d) == cells.end()) perimeter.push_back(d);
        }
      std::sort(perimeter.begin(), perimeter.end());
      perimeter.erase(std::unique(perimeter.begin(), perimeter.end()), perimeter.end());
      for (auto d : perimeter) {
        grown = cells;
        grown.push_back(d);
        q[*next.find(*next.encode(grown))] += p[x] / static_cast<double>(perimeter.size());
      }
    }
    p = std::move(q);
    level = std::move(next);
  }
  return p;
}

}  // namespace swarmform
