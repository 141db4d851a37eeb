#include "global/expected_steps.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "global/chain_symmetry.hpp"
#include "global/sgs_solver.hpp"
#include "rules/movers.hpp"
#include "support/huge_pages.hpp"
#include "support/limit_error.hpp"
#include "support/parallel.hpp"

namespace swarmform::global {

using support::for_each_chunk;
using core::Cell;
using core::Layout;
using rules::Behaviour;
using rules::eligible_movers;

namespace {

constexpr std::size_t kNodeChunk = 4096;

// The chain's transition structure on top of G_P: for chain state (x, m) the eligible movers
// (a bit mask over robot numbers, from eligible_movers) and the successor states.
class Chain {
  struct ChainEdge {
    std::uint32_t successor;
    std::uint8_t mover;
    std::uint8_t actions;  // of that mover in this node
  };

 public:
  Chain(const PatternGraph& g, const Behaviour& behaviour, int threads, const std::vector<double>* edge_probability)
      : g_(g), slots_(behaviour.no_repeat ? g.space().robots() : 1), threads_(threads),
        allow_self_loops_(g.space().up_to_turns()), probability_(edge_probability) {
    const std::size_t n = g.node_count();
    eligible_.assign(n * slots_, 0);
    for_each_chunk(n, kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
      std::vector<int> active;
      for (std::size_t x = begin; x < end; ++x) {
        active.clear();
        for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e)
          if (active.empty() || active.back() != g.edge(e).mover) active.push_back(g.edge(e).mover);
        // eligible_movers' rule through its list-free form (rules/movers.hpp): no list is
        // built for each of the 8.5 M states of a 9-robot no-repeat chain.
        for (int m = 0; m < slots_; ++m) {
          int last_slot = -1;
          if (slots_ > 1)
            for (std::size_t k = 0; k < active.size(); ++k)
              if (active[k] == m) last_slot = static_cast<int>(k);
          std::uint16_t mask = 0;
          const std::size_t count = rules::eligible_mover_count(active.size(), last_slot, behaviour);
          for (std::size_t k = 0; k < count; ++k)
            mask |= static_cast<std::uint16_t>(1u << rules::eligible_mover_at(active, last_slot, behaviour, k));
          eligible_[x * slots_ + m] = mask;
        }
      }
    });
  }

  int slots() const { return slots_; }
  std::size_t states() const { return eligible_.size(); }
  const std::vector<std::uint16_t>& eligible_masks() const { return eligible_; }
  std::uint16_t eligible(std::size_t state) const { return eligible_[state]; }
  std::size_t successor(const GraphEdge& e) const {
    return static_cast<std::size_t>(e.target) * slots_ + (slots_ == 1 ? 0 : e.moved_to);
  }

  // Lays the unknowns out in `order` (position-major, so a sweep walks memory in order and
  // nodes near each other in that order sit near each other) and splits every
  // node's edges into those to earlier positions (the lower part L of P in the Gauss-Seidel
  // order) and the rest (U). Edges to states that are not unknown (the pattern, value 0) are
  // dropped; each edge keeps its mover's action count.
  //
  // With a symmetry (docs/global.md, "Lumping by the pattern's symmetry") `order` holds
  // only representatives, and an edge's target state is replaced by its representative's
  // (the robot renumbered): the chain that moves to the representative after every step,
  // whose expected steps are those of the chain. A move onto an image of the node itself
  // goes into the node's diagonal block.
  void split(const std::vector<std::uint32_t>& order, const std::vector<std::uint8_t>& unknown_by_node,
             const ChainSymmetry& symmetry) {
    const std::size_t n = g_.node_count();
    const bool lumped = !symmetry.representative.empty();
    const int robots = g_.space().robots();
    order_ = order;
    const std::size_t P = order.size();
    position_.assign(n, kNoPosition);
    for (std::size_t i = 0; i < P; ++i) position_[order[i]] = static_cast<std::uint32_t>(i);
    unknown_.assign(P * slots_, 0);
    compact_eligible_.assign(P * slots_, 0);
    eligible_count_.assign(P * slots_, 0);
    begin_.assign(P + 1, 0);
    middle_.assign(P, 0);
    edges_.clear();
    edges_.reserve(g_.edge_count());
    support::advise_huge_pages(edges_);
    weights_.clear();
    if (probability_) weights_.reserve(g_.edge_count());
    for (std::size_t i = 0; i < P; ++i) {
      const std::size_t x = order[i];
      for (int m = 0; m < slots_; ++m) {
        unknown_[i * slots_ + m] = unknown_by_node[x * slots_ + m];
        compact_eligible_[i * slots_ + m] = eligible_[x * slots_ + m];
        eligible_count_[i * slots_ + m] = static_cast<std::uint8_t>(std::popcount(eligible_[x * slots_ + m]));
      }
      begin_[i] = edges_.size();
      std::uint8_t count[kMaxChainRobots] = {};
      for (auto e = g_.edge_begin(x); e < g_.edge_end(x); ++e) ++count[g_.edge(e).mover];
      // One pass over the node's edges: those to earlier positions go straight to edges_,
      // the others wait in upper_ and follow them (the order of two passes, one lookup of
      // each target's position).
      upper_.clear();
      upper_weights_.clear();
      for (auto e = g_.edge_begin(x); e < g_.edge_end(x); ++e) {
        const GraphEdge& ge = g_.edge(e);
        std::uint32_t target = ge.target;
        int last = slots_ == 1 ? 0 : ge.moved_to;
        if (lumped) {
          if (slots_ > 1) last = symmetry.robot[static_cast<std::size_t>(target) * robots + last];
          target = symmetry.representative[target];
        }
        const std::uint32_t to = position_[target];
        if (to == kNoPosition) continue;
        if (to == i) {
          // A move onto the node itself: without North a move that turns the arrangement
          // into a rotation of itself, with a symmetry one onto an image of it; these go
          // into the node's diagonal block. With North and no image, a translate of itself.
          if (!allow_self_loops_ && ge.target == x) {
            self_loops_ = true;
            continue;
          }
          if (unknown_by_node[successor(ge)]) self_edges_.push_back({e, last});
          continue;
        }
        const std::size_t succ = static_cast<std::size_t>(to) * slots_ + last;
        if (!unknown_by_node[successor(ge)]) continue;
        const ChainEdge ce{static_cast<std::uint32_t>(succ), ge.mover, count[ge.mover]};
        if (to < i) {
          edges_.push_back(ce);
          if (probability_) weights_.push_back((*probability_)[e]);
        } else {
          upper_.push_back(ce);
          if (probability_) upper_weights_.push_back((*probability_)[e]);
        }
      }
      middle_[i] = edges_.size();
      edges_.insert(edges_.end(), upper_.begin(), upper_.end());
      weights_.insert(weights_.end(), upper_weights_.begin(), upper_weights_.end());
      for (auto [e, last] : self_edges_)
        add_diagonal(i, x, g_.edge(e).mover, last, count, probability_ ? (*probability_)[e] : 0.0);
      self_edges_.clear();
    }
    begin_[P] = edges_.size();
    finish_diagonal();
  }

  std::size_t compact_states() const { return unknown_.size(); }
  const std::vector<std::uint8_t>& unknown() const { return unknown_; }
  // The compact index of a chain state (node * slots + m), or kNoPosition.
  std::size_t compact_index(std::size_t state) const {
    const std::uint32_t p = position_[state / slots_];
    return p == kNoPosition ? kNoPosition : static_cast<std::size_t>(p) * slots_ + state % slots_;
  }

  // part = 0: L v, 1: U v, 2: P v, for the slots of position i (compact vectors).
  // The arithmetic is fixed (docs/global.md): per mover the sum of its edges' values in edge
  // order, divided by its action count; per slot the sum of its eligible movers' terms in
  // ascending mover order (with no-repeat: the sum over all the slots' movers, less the movers
  // the slot does not count, in ascending order), divided by their number.
  void rows(std::size_t i, int part, const double* v, double* out) const {
    double sum[kMaxChainRobots] = {};
    double count[kMaxChainRobots];
    std::fill(count, count + kMaxChainRobots, 1.0);
    const std::uint64_t from = part == 1 ? middle_[i] : begin_[i];
    const std::uint64_t to = part == 0 ? middle_[i] : begin_[i + 1];
    if (weights_.empty()) {
      for (auto e = from; e < to; ++e) {
        sum[edges_[e].mover] += v[edges_[e].successor];
        count[edges_[e].mover] = edges_[e].actions;
      }
      for (int r = 0; r < kMaxChainRobots; ++r) sum[r] /= count[r];
    } else {
      // A policy: each edge weighs its action's probability (docs/optimise.md).
      for (auto e = from; e < to; ++e) sum[edges_[e].mover] += weights_[e] * v[edges_[e].successor];
    }
    const std::size_t base = i * slots_;
    const std::uint16_t* mask = compact_eligible_.data() + base;
    if (slots_ == 1) {
      double total = 0;
      for (std::uint16_t k = mask[0]; k; k &= k - 1) total += sum[std::countr_zero(k)];
      out[0] = mask[0] ? total / eligible_count_[base] : 0.0;
      return;
    }
    // With no-repeat every slot (last mover) counts nearly the same movers, all of `any` but
    // the last mover, or all: each slot's sum is the sum over `any` less the movers it does
    // not count (usually none or one), not a sum of its own (9 movers x 9 slots).
    std::uint16_t any = 0;
    for (int m = 0; m < slots_; ++m) any |= mask[m];
    double all = 0;
    for (std::uint16_t k = any; k; k &= k - 1) all += sum[std::countr_zero(k)];
    for (int m = 0; m < slots_; ++m) {
      double total = all;
      for (auto k = static_cast<std::uint16_t>(any & ~mask[m]); k; k &= k - 1) total -= sum[std::countr_zero(k)];
      out[m] = mask[m] ? total / eligible_count_[base + m] : 0.0;
    }
  }

  // Asks the memory for the values row `i`'s `part` will read, a few rows before it is
  // reached: with no-repeat (slots > 1) a row computes long enough to hide the scattered
  // loads of the next ones. (Measured, docs/benchmarks.md: it helps there, and costs more
  // than it saves on the one-slot chains.)
  void prefetch_row(std::size_t i, int part, const double* v) const {
    if (slots_ == 1) return;
    const std::uint64_t from = part == 1 ? middle_[i] : begin_[i];
    const std::uint64_t to = part == 0 ? middle_[i] : begin_[i + 1];
    for (auto e = from; e < to; ++e) __builtin_prefetch(v + edges_[e].successor);
  }
  static constexpr std::size_t kPrefetchRows = 2;

  // out = w - part(v) on the unknown states, 0 elsewhere (part 2, w = v: (I - P) v;
  // part 1: w - U v).
  void apply(int part, const std::vector<double>& w, const std::vector<double>& v, std::vector<double>& out) const {
    for_each_chunk(order_.size(), kNodeChunk, threads_, [&](std::size_t, std::size_t begin, std::size_t end) {
      double row[kMaxChainRobots];
      double diag[kMaxChainRobots];
      for (std::size_t i = begin; i < end; ++i) {
        const std::size_t base = i * slots_;
        rows(i, part, v.data(), row);
        for (int m = 0; m < slots_; ++m) out[base + m] = unknown_[base + m] ? w[base + m] - row[m] : 0.0;
        if (part == 2 && !diagonal_of_.empty() && diagonal_of_[i] != kNoPosition) {
          multiply_diagonal(i, v.data() + base, diag);
          for (int m = 0; m < slots_; ++m)
            if (unknown_[base + m]) out[base + m] -= diag[m];
        }
      }
    });
  }

  // Solves (I - L) z = r: one Gauss-Seidel sweep from z = 0 in order, touching only the L
  // edges. Sequential, so it does not depend on the thread count.
  void forward_sweep(const std::vector<double>& r, std::vector<double>& z) const {
    double row[kMaxChainRobots];
    for (std::size_t i = 0; i < order_.size(); ++i) {
      const std::size_t base = i * slots_;
      if (i + kPrefetchRows < order_.size()) prefetch_row(i + kPrefetchRows, 0, z.data());
      rows(i, 0, z.data(), row);
      for (int m = 0; m < slots_; ++m) z[base + m] = unknown_[base + m] ? r[base + m] + row[m] : 0.0;
      if (!diagonal_of_.empty()) solve_diagonal(i, z.data() + base);
      relax(z.data() + base);
    }
  }

  // Solves (I - U) z = r: one backward Gauss-Seidel sweep (last position first), touching
  // only the U edges.
  void backward_sweep(const std::vector<double>& r, std::vector<double>& z) const {
    double row[kMaxChainRobots];
    for (std::size_t i = order_.size(); i-- > 0;) {
      const std::size_t base = i * slots_;
      if (i >= kPrefetchRows) prefetch_row(i - kPrefetchRows, 1, z.data());
      rows(i, 1, z.data(), row);
      for (int m = 0; m < slots_; ++m) z[base + m] = unknown_[base + m] ? r[base + m] + row[m] : 0.0;
      if (!diagonal_of_.empty()) solve_diagonal(i, z.data() + base);
      relax(z.data() + base);
    }
  }

  // z = (I - L)^-1 (w - t): the forward sweep of a difference.
  // With a diagonal block S (D = I - S): z = (D - L)^-1 (w - D t).
  void forward_sweep_of_difference(const std::vector<double>& w, const std::vector<double>& t,
                                   std::vector<double>& z) const {
    double row[kMaxChainRobots];
    double diag[kMaxChainRobots];
    for (std::size_t i = 0; i < order_.size(); ++i) {
      const std::size_t base = i * slots_;
      if (i + kPrefetchRows < order_.size()) prefetch_row(i + kPrefetchRows, 0, z.data());
      rows(i, 0, z.data(), row);
      for (int m = 0; m < slots_; ++m)
        z[base + m] = unknown_[base + m] ? w[base + m] - difference_weight_ * t[base + m] + row[m] : 0.0;
      if (!diagonal_of_.empty() && diagonal_of_[i] != kNoPosition) {
        multiply_diagonal(i, t.data() + base, diag);
        for (int m = 0; m < slots_; ++m)
          if (unknown_[base + m]) z[base + m] += difference_weight_ * diag[m];
        solve_diagonal(i, z.data() + base);
      }
      relax(z.data() + base);
    }
  }

  // The sweeps of symmetric SOR with relaxation factor omega (docs/global.md, "Solving
  // (I - P) h = 1"): (D/omega - L) and (D/omega - U) in place of (D - L) and (D - U), so each
  // row's new value is omega times the Gauss-Seidel one, and the Eisenstat product takes
  // (2/omega - 1) D t. omega = 1 is symmetric Gauss-Seidel, bit for bit.
  void set_relaxation(double omega) {
    omega_ = omega;
    difference_weight_ = 2.0 / omega - 1.0;
  }

  // The operator interface of solve_sgs_bicgstab.
  std::size_t size() const { return compact_states(); }
  void residual_product(const std::vector<double>& v, std::vector<double>& out) const { apply(2, v, v, out); }

  bool has_self_loops() const { return self_loops_; }
  bool has_diagonal() const { return !diagonal_of_.empty(); }

  std::size_t memory_bytes() const {
    return eligible_.capacity() * 2 + compact_eligible_.capacity() * 2 + eligible_count_.capacity() + unknown_.capacity() +
           edges_.capacity() * sizeof(ChainEdge) + weights_.capacity() * 8 + begin_.capacity() * 8 + middle_.capacity() * 8 +
           order_.capacity() * 4 + position_.capacity() * 4;
  }

  static constexpr std::uint32_t kNoPosition = 0xFFFFFFFFu;

 private:
  // The diagonal block of position i: S[m][m'] is the probability of moving from (node, m)
  // to (node, m') (docs/global.md, without North). Built densely, slots x slots, for the few
  // positions that have such moves; the sweeps solve (I - S) z_i = rhs there.
  void add_diagonal(std::size_t i, std::size_t x, int mover, int to, const std::uint8_t* count,
                    double action_probability) {
    if (diagonal_of_.empty()) diagonal_of_.assign(order_.size(), kNoPosition);
    const std::size_t cells = static_cast<std::size_t>(slots_) * slots_;
    if (diagonal_of_[i] == kNoPosition) {
      diagonal_of_[i] = static_cast<std::uint32_t>(diagonal_.size() / cells);
      diagonal_.resize(diagonal_.size() + cells, 0.0);
    }
    double* S = diagonal_.data() + static_cast<std::size_t>(diagonal_of_[i]) * cells;
    for (int m = 0; m < slots_; ++m) {
      const std::uint16_t mask = eligible_[x * slots_ + m];
      if (!unknown_[i * slots_ + m] || !(mask >> mover & 1)) continue;
      S[m * slots_ + to] += probability_ ? action_probability / std::popcount(mask)
                                         : 1.0 / std::popcount(mask) / count[mover];
    }
  }

  // Replaces every block S by (I - S)^-1 (Gauss-Jordan with partial pivoting; the rows of
  // states that are not unknown are the identity, so they stay 0).
  void finish_diagonal() {
    if (diagonal_of_.empty()) return;
    const int n = slots_;
    const std::size_t cells = static_cast<std::size_t>(n) * n;
    multiplier_ = diagonal_;
    for (std::size_t b = 0; b * cells < diagonal_.size(); ++b) {
      double* S = diagonal_.data() + b * cells;
      std::vector<double> a(cells), inv(cells, 0.0);
      for (int r = 0; r < n; ++r) {
        inv[static_cast<std::size_t>(r) * n + r] = 1;
        for (int c = 0; c < n; ++c) a[static_cast<std::size_t>(r) * n + c] = (r == c ? 1.0 : 0.0) - S[r * n + c];
      }
      for (int c = 0; c < n; ++c) {
        int pivot = c;
        for (int r = c + 1; r < n; ++r)
          if (std::abs(a[static_cast<std::size_t>(r) * n + c]) > std::abs(a[static_cast<std::size_t>(pivot) * n + c]))
            pivot = r;
        if (pivot != c)
          for (int k = 0; k < n; ++k) {
            std::swap(a[static_cast<std::size_t>(c) * n + k], a[static_cast<std::size_t>(pivot) * n + k]);
            std::swap(inv[static_cast<std::size_t>(c) * n + k], inv[static_cast<std::size_t>(pivot) * n + k]);
          }
        const double d = a[static_cast<std::size_t>(c) * n + c];
        for (int k = 0; k < n; ++k) {
          a[static_cast<std::size_t>(c) * n + k] /= d;
          inv[static_cast<std::size_t>(c) * n + k] /= d;
        }
        for (int r = 0; r < n; ++r) {
          const double f = a[static_cast<std::size_t>(r) * n + c];
          if (r == c || f == 0) continue;
          for (int k = 0; k < n; ++k) {
            a[static_cast<std::size_t>(r) * n + k] -= f * a[static_cast<std::size_t>(c) * n + k];
            inv[static_cast<std::size_t>(r) * n + k] -= f * inv[static_cast<std::size_t>(c) * n + k];
          }
        }
      }
      std::copy(inv.begin(), inv.end(), S);
    }
  }

  // A row's new values times the relaxation factor (nothing when it is 1).
  void relax(double* z) const {
    if (omega_ == 1.0) return;
    for (int m = 0; m < slots_; ++m) z[m] *= omega_;
  }

  // z_i <- (I - S_i)^-1 z_i at a position with a diagonal block.
  void solve_diagonal(std::size_t i, double* z) const {
    if (diagonal_of_[i] == kNoPosition) return;
    const std::size_t cells = static_cast<std::size_t>(slots_) * slots_;
    const double* inv = diagonal_.data() + static_cast<std::size_t>(diagonal_of_[i]) * cells;
    double in[kMaxChainRobots];
    std::copy(z, z + slots_, in);
    for (int m = 0; m < slots_; ++m) {
      double sum = 0;
      for (int k = 0; k < slots_; ++k) sum += inv[m * slots_ + k] * in[k];
      z[m] = sum;
    }
  }

  // out = S_i v_i.
  void multiply_diagonal(std::size_t i, const double* v, double* out) const {
    const std::size_t cells = static_cast<std::size_t>(slots_) * slots_;
    const double* S = multiplier_.data() + static_cast<std::size_t>(diagonal_of_[i]) * cells;
    for (int m = 0; m < slots_; ++m) {
      double sum = 0;
      for (int k = 0; k < slots_; ++k) sum += S[m * slots_ + k] * v[k];
      out[m] = sum;
    }
  }

  const PatternGraph& g_;
  int slots_;
  int threads_;
  double omega_ = 1.0;              // relaxation factor of the sweeps
  double difference_weight_ = 1.0;  // 2 / omega - 1
  std::vector<std::uint16_t> eligible_;
  std::vector<std::uint32_t> order_, position_;
  std::vector<std::uint8_t> unknown_;
  std::vector<std::uint16_t> compact_eligible_;
  std::vector<std::uint8_t> eligible_count_;  // popcount of compact_eligible_ (the divisor of a slot's sum)
  std::vector<ChainEdge> edges_;
  std::vector<ChainEdge> upper_;             // split's scratch: a node's edges to later positions
  std::vector<double> upper_weights_;        // their weights, with a policy
  // split's scratch: a node's G_P edges onto itself (or an image of itself), with the slot
  // they lead to.
  std::vector<std::pair<std::uint64_t, int>> self_edges_;
  std::vector<double> weights_;  // per chain edge, with a policy
  std::vector<std::uint64_t> begin_, middle_;
  bool self_loops_ = false;
  bool allow_self_loops_ = false;
  const std::vector<double>* probability_ = nullptr;  // per G_P edge; null: uniform
  std::vector<std::uint32_t> diagonal_of_;  // per position: its block, or kNoPosition (empty: none at all)
  std::vector<double> diagonal_;            // (I - S)^-1 per block
  std::vector<double> multiplier_;          // S per block
};

// Chain states that can reach a `marked` state: the least fixed point of "marked, or some
// eligible mover has a move onto a state that can", found by sweeps over the nodes in `order`
// (every node with a state that may be marked) until a sweep marks nothing new. A sweep reads each open node's out-edges once, in a run,
// and the marks of their targets (a 16-bit mask per node, small enough to stay in cache): in
// order of G_P distance to the pattern nearly every state is marked in the first sweep, so
// this beats a reverse search, which jumps to a scattered incoming edge, its source's
// eligible movers and its marks for every edge.
std::vector<std::uint8_t> can_reach(const PatternGraph& g, const Chain& chain, const std::vector<std::uint32_t>& order,
                                    std::vector<std::uint8_t> marked) {
  const int slots = chain.slots();
  const std::size_t n = g.node_count();
  std::vector<std::uint16_t> done(n, 0), open(n, 0);
  bool any = false;
  for (std::size_t s = 0; s < marked.size(); ++s) {
    if (!marked[s]) continue;
    done[s / slots] = static_cast<std::uint16_t>(done[s / slots] | 1u << (s % slots));
    any = true;
  }
  if (!any) return marked;
  // The slots that a move can mark: those with an eligible mover.
  for (std::size_t x = 0; x < n; ++x) {
    std::uint16_t mask = 0;
    for (int m = 0; m < slots; ++m)
      if (chain.eligible(x * slots + m)) mask = static_cast<std::uint16_t>(mask | 1u << m);
    open[x] = static_cast<std::uint16_t>(mask & ~done[x]);
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (const std::uint32_t x : order) {
      if (!open[x]) continue;
      std::uint16_t movers = 0;  // robots with a move onto a marked state
      for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e) {
        const GraphEdge& ge = g.edge(e);
        if (done[ge.target] >> (slots == 1 ? 0 : ge.moved_to) & 1)
          movers = static_cast<std::uint16_t>(movers | 1u << ge.mover);
      }
      if (!movers) continue;
      std::uint16_t fresh = 0;
      for (std::uint16_t k = open[x]; k; k &= k - 1) {
        const int m = std::countr_zero(k);
        if (chain.eligible(x * slots + m) & movers) fresh = static_cast<std::uint16_t>(fresh | 1u << m);
      }
      if (!fresh) continue;
      done[x] = static_cast<std::uint16_t>(done[x] | fresh);
      open[x] = static_cast<std::uint16_t>(open[x] & ~fresh);
      changed = true;
    }
  }
  for (std::size_t s = 0; s < marked.size(); ++s) marked[s] = done[s / slots] >> (s % slots) & 1;
  return marked;
}

// The relative residual ||1 - (I - P) h|| / ||1|| of the chain's equations on every unknown
// state, from G_P's edges (not from the lumped system that gave h).
double chain_residual(const PatternGraph& g, const Chain& chain, const std::vector<std::uint8_t>& unknown,
                      const std::vector<double>& h, const std::vector<double>* probability, int threads) {
  const int slots = chain.slots();
  const std::size_t nodes = g.node_count();
  std::vector<double> partial((nodes + kNodeChunk - 1) / kNodeChunk, 0.0);
  std::vector<std::uint64_t> counted(partial.size(), 0);
  for_each_chunk(nodes, kNodeChunk, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    double squares = 0;
    for (std::size_t x = begin; x < end; ++x) {
      double term[kMaxChainRobots] = {};
      for (auto e = g.edge_begin(x); e < g.edge_end(x);) {
        const int r = g.edge(e).mover;
        double sum = 0;
        int count = 0;
        for (; e < g.edge_end(x) && g.edge(e).mover == r; ++e, ++count) {
          const GraphEdge& ge = g.edge(e);
          const std::size_t t = static_cast<std::size_t>(ge.target) * slots + (slots == 1 ? 0 : ge.moved_to);
          if (unknown[t]) sum += (probability ? (*probability)[e] : 1.0) * h[t];
        }
        term[r] = probability ? sum : sum / count;
      }
      for (int m = 0; m < slots; ++m) {
        const std::size_t s = x * slots + m;
        if (!unknown[s]) continue;
        const std::uint16_t mask = chain.eligible(s);
        double total = 0;
        for (std::uint16_t k = mask; k; k &= k - 1) total += term[std::countr_zero(k)];
        const double residual = 1 - h[s] + (mask ? total / std::popcount(mask) : 0.0);
        squares += residual * residual;
        ++counted[c];
      }
    }
    partial[c] = squares;
  });
  const double n = static_cast<double>(std::accumulate(counted.begin(), counted.end(), std::uint64_t{0}));
  return n == 0 ? 0.0 : std::sqrt(std::accumulate(partial.begin(), partial.end(), 0.0) / n);
}

}  // namespace

ExpectedSteps solve_expected_steps(const PatternGraph& g, const Reachability& reach, const Behaviour& behaviour,
                                   const ExpectedStepsOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const int threads = std::max(1, options.threads);
  if (options.edge_probability && options.edge_probability->size() != g.edge_count())
    throw std::invalid_argument("solve_expected_steps: edge_probability does not match the graph");
  if (!(options.relaxation > 0 && options.relaxation < 2))
    throw std::invalid_argument("solve_expected_steps: the relaxation factor must be in (0, 2)");
  Chain chain(g, behaviour, threads, options.edge_probability.get());
  ExpectedSteps result;
  result.no_repeat = behaviour.no_repeat;
  result.behaviour = behaviour;
  result.edge_probability = options.edge_probability;
  result.slots = chain.slots();
  result.pattern_node = reach.pattern_node;
  const std::size_t states = chain.states();
  result.chain_states = states;
  const int slots = chain.slots();
  auto stage = [&](const std::string& text) {
    if (options.on_stage) options.on_stage(text);
  };
  stage(fmt::format("chain of {} states built; finding the states that may never form the pattern", states));

  // Finite expected time <=> no reachable chain state is cut off from the pattern.
  std::vector<std::uint8_t> target(states, 0);
  for (int m = 0; m < slots; ++m) target[static_cast<std::size_t>(reach.pattern_node) * slots + m] = 1;
  // The sweeps' order: reachability's breadth-first order from the pattern (nearest in G_P
  // first). A node that cannot reach the pattern in G_P has every chain state cut off, so
  // neither search has anything to mark there and it is left out.
  const std::vector<std::uint32_t>& by_distance = reach.bfs_order;
  const auto reaching = can_reach(g, chain, by_distance, target);
  std::vector<std::uint8_t> cut_off(states, 0);
  for (std::size_t s = 0; s < states; ++s) {
    cut_off[s] = !reaching[s];
    result.unreaching_states += cut_off[s];
  }
  const auto infinite = can_reach(g, chain, by_distance, std::move(cut_off));
  std::vector<std::uint8_t> unknown(states, 0);
  for (std::size_t s = 0; s < states; ++s) {
    result.infinite_states += infinite[s];
    unknown[s] = !infinite[s] && !target[s];
    result.transient_states += unknown[s];
  }

  // The pattern's symmetries that map the chain onto itself: one unknown per orbit.
  ChainSymmetry symmetry;
  if (options.use_symmetry) {
    stage("looking for symmetries of the chain");
    symmetry = chain_symmetry(g, reach.pattern_node,
                              ChainView{slots, &chain.eligible_masks(), &unknown, options.edge_probability.get()},
                              threads);
  }
  const bool lumped = symmetry.order() > 1;
  result.symmetries = symmetry.names;

  // Gauss-Seidel order: the nodes' own order (their keys ascending: arrangements that share
  // their upper rows next to each other), with a symmetry the representatives only.
  // Measured against breadth-first order from the pattern (docs/benchmarks.md): as many
  // iterations, closer successors.
  std::vector<std::uint32_t> order;
  for (std::uint32_t x = 0; x < g.node_count(); ++x) {
    if (lumped && symmetry.representative[x] != x) continue;
    bool any = false;
    for (int m = 0; m < slots; ++m) any |= unknown[static_cast<std::size_t>(x) * slots + m] != 0;
    if (any) order.push_back(x);
  }
  chain.split(order, unknown, symmetry);
  const std::size_t size = chain.compact_states();
  const auto& known = chain.unknown();
  std::vector<double> b(size, 0.0);
  for (std::size_t i = 0; i < size; ++i) b[i] = known[i] ? 1.0 : 0.0;
  if (chain.has_self_loops())
    throw support::LimitError(
        "global: an action moves the swarm onto a translate of itself (a move as long as the swarm); the "
        "expected-steps solver does not handle such self-loops (use --no-expected)");

  // The solver of docs/global.md (global/sgs_solver.hpp), on the chain's operator.
  result.memory_bytes = 9 * size * sizeof(double) + chain.memory_bytes();  // b and the solver's 8 vectors
  result.solved_states = static_cast<std::uint64_t>(std::count(known.begin(), known.end(), std::uint8_t{1}));
  // With a symmetry the lumped system's residual is that of the chain's equations on the
  // representatives; the chain's residual weighs each by its orbit (at most the group's
  // order), so the lumped solve aims that much lower, and the chain's residual is
  // recomputed from scratch on every state at the end.
  const double tolerance =
      lumped ? options.tolerance * std::sqrt(static_cast<double>(result.transient_states) /
                                             (static_cast<double>(symmetry.order()) * result.solved_states))
             : options.tolerance;
  stage(fmt::format("{} unknowns in Gauss-Seidel order{}; iterating to a relative residual below {:g}", size,
                    lumped ? fmt::format(" (one per orbit of a symmetry group of order {})", symmetry.order()) : "",
                    options.tolerance));
  chain.set_relaxation(options.relaxation);
  SgsSolve solved = solve_sgs_bicgstab(chain, b, tolerance, options.max_iterations, threads, options.on_iteration);
  const std::vector<double>& x = solved.x;
  result.iterations = solved.iterations;
  result.relaxation = options.relaxation;
  result.residual = solved.residual;
  result.converged = solved.converged;

  // Every chain state takes its solved value (node by node: one lookup of the representative's
  // position per node, its slots next to each other).
  const int robots = g.space().robots();
  result.h = support::large_vector(states, 0.0);
  for_each_chunk(g.node_count(), kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t node = begin; node < end; ++node) {
      const std::size_t first = node * slots;
      const std::size_t solved_node = lumped ? symmetry.representative[node] : node;
      const std::size_t base = chain.compact_index(solved_node * slots);
      for (int m = 0; m < slots; ++m) {
        const std::size_t s = first + m;
        if (infinite[s]) {
          result.h[s] = ExpectedSteps::kInfinite;
        } else if (unknown[s]) {
          const int last = lumped && slots > 1 ? symmetry.robot[node * robots + m] : m;
          result.h[s] = x[base + last];
        }
      }
    }
  });
  if (lumped) {
    result.residual = chain_residual(g, chain, unknown, result.h, options.edge_probability.get(), threads);
    result.converged = result.residual < options.tolerance;
    if (solved.converged && !result.converged) {
      // The lumped system met its target but the chain's equations do not: the bound on the
      // orbits was not enough (or the symmetry check let a non-symmetry through). Solve again
      // with one unknown per state rather than report a solve that missed.
      stage(fmt::format("the lumped solution's residual on the whole chain is {:.2e}; solving again without lumping",
                        result.residual));
      ExpectedStepsOptions plain = options;
      plain.use_symmetry = false;
      ExpectedSteps again = solve_expected_steps(g, reach, behaviour, plain);
      again.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      return again;
    }
    if (options.on_iteration) options.on_iteration(result.iterations, result.residual);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

double ExpectedSteps::from_start(const PatternGraph& g, std::uint32_t node) const {
  if (node == pattern_node) return 0;
  if (g.active_robots(node) == 0) return kInfinite;
  if (slots == 1) return h[node];
  // The first mover: eligible_movers with no last mover yet.
  double mean[kMaxChainRobots];
  std::vector<int> active;
  auto e = g.edge_begin(node);
  const auto end = g.edge_end(node);
  while (e < end) {
    const int r = g.edge(e).mover;
    double sum = 0;
    int count = 0;
    for (; e < end && g.edge(e).mover == r; ++e, ++count)
      sum += (edge_probability ? (*edge_probability)[e] : 1.0) *
             h[static_cast<std::size_t>(g.edge(e).target) * slots + g.edge(e).moved_to];
    mean[r] = edge_probability ? sum : sum / count;
    active.push_back(r);
  }
  const auto movers = eligible_movers(active, -1, behaviour);
  double total = 0;
  for (int r : movers) total += mean[r];
  return 1 + total / static_cast<double>(movers.size());
}

std::vector<double> edge_probabilities(const PatternGraph& g, const Layout& layout, const rules::Policy& policy,
                                       int threads) {
  std::vector<double> p(g.edge_count(), 0.0);
  for_each_chunk(g.node_count(), kNodeChunk, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t x = begin; x < end; ++x) {
      if (g.edge_begin(x) == g.edge_end(x)) continue;
      const auto states = g.states(x, layout);
      for (auto e = g.edge_begin(x); e < g.edge_end(x); ++e)
        p[e] = policy.probability(states[g.edge(e).mover], g.edge(e).action);
    }
  });
  return p;
}

std::vector<double> growth_distribution(const Layout& layout, const ArrangementSpace& space) {
  const auto neighbours = link_neighbour_offsets(layout);
  int reach = 0;
  for (auto o : neighbours) reach = std::max({reach, std::abs(o.x), std::abs(o.y)});
  // Arrangements whose grown keys are looked up together (find_many overlaps the lookups'
  // cache misses); the additions into q are then made in the order of the plain loop (x
  // ascending, each x's perimeter cells in sorted order), so every sum is the same.
  constexpr std::size_t kBatch = 512;
  std::vector<double> p{1.0};
  ArrangementSpace level = ArrangementSpace::enumerate(layout, 1, space.up_to_turns());
  for (int n = 1; n < space.robots(); ++n) {
    ArrangementSpace next =
        n + 1 == space.robots() ? space : ArrangementSpace::enumerate(layout, n + 1, space.up_to_turns());
    std::vector<double> q(next.size(), 0.0);
    // Cells of a level-n arrangement lie in [0, box)^2; its perimeter within reach of that.
    const int side = level.box_side() + 2 * reach;
    auto at = [&](Cell c) { return static_cast<std::size_t>(c.y + reach) * side + (c.x + reach); };
    std::vector<std::uint8_t> mark(static_cast<std::size_t>(side) * side, 0);  // 1 cell, 2 perimeter
    std::vector<Cell> cells(static_cast<std::size_t>(n) + 1), perimeter;
    std::vector<ArrangementKey> keys;
    std::vector<std::uint32_t> found, grown_count;
    std::vector<double> share;
    for (std::size_t first = 0; first < level.size(); first += kBatch) {
      const std::size_t last = std::min(level.size(), first + kBatch);
      keys.clear();
      grown_count.clear();
      share.clear();
      for (std::size_t x = first; x < last; ++x) {
        level.decode(level.key(x), cells.data());
        for (int i = 0; i < n; ++i) mark[at(cells[i])] = 1;
        perimeter.clear();
        for (int i = 0; i < n; ++i)
          for (auto o : neighbours) {
            const Cell d = cells[i] + o;
            if (!mark[at(d)]) {
              mark[at(d)] = 2;
              perimeter.push_back(d);
            }
          }
        for (int i = 0; i < n; ++i) mark[at(cells[i])] = 0;
        for (auto d : perimeter) mark[at(d)] = 0;
        std::sort(perimeter.begin(), perimeter.end());
        for (auto d : perimeter) {
          cells[n] = d;
          const auto key = next.node_key(cells.data(), n + 1);
          if (!key) throw std::logic_error("growth: a connected arrangement does not fit the node box");
          keys.push_back(*key);
        }
        grown_count.push_back(static_cast<std::uint32_t>(perimeter.size()));
        share.push_back(p[x] / static_cast<double>(perimeter.size()));
      }
      found.resize(keys.size());
      next.find_many(keys.data(), keys.size(), found.data());
      std::size_t k = 0;
      for (std::size_t b = 0; b < grown_count.size(); ++b)
        for (std::uint32_t g = 0; g < grown_count[b]; ++g, ++k) {
          if (found[k] == ArrangementSpace::kMissing)
            throw std::logic_error("growth: a connected arrangement is missing from the node index");
          q[found[k]] += share[b];
        }
    }
    p = std::move(q);
    level = std::move(next);
  }
  return p;
}

}  // namespace swarmform::global
