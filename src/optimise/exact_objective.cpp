#include "optimise/exact_objective.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "global/global_analysis.hpp"
#include "global/sgs_solver.hpp"
#include "rules/movers.hpp"
#include "support/input_error.hpp"
#include "support/limit_error.hpp"
#include "support/parallel.hpp"

namespace swarmform::optimise {

using core::Pattern;
using core::State;
using global::GlobalOptions;
using global::GlobalResult;
using rules::Policy;
using rules::RuleSet;
using support::InputError;
using support::LimitError;

PolicyLayout PolicyLayout::of(const Policy& policy) {
  PolicyLayout l;
  l.offset.push_back(0);
  for (State s : policy.states()) {
    l.states.push_back(s);
    l.offset.push_back(l.offset.back() + static_cast<std::uint32_t>(policy.actions(s).size()));
  }
  return l;
}

std::vector<double> PolicyLayout::flatten(const Policy& policy) const {
  std::vector<double> flat;
  flat.reserve(size());
  for (State s : states)
    for (double p : policy.probabilities(s)) flat.push_back(p);
  return flat;
}

Policy PolicyLayout::policy(const Policy& base, const std::vector<double>& flat) const {
  Policy p = base;
  for (std::size_t i = 0; i < states.size(); ++i)
    p.set(states[i], std::vector<double>(flat.begin() + offset[i], flat.begin() + offset[i + 1]));
  return p;
}

namespace {

constexpr std::size_t kRowChunk = 4096;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A chain with explicit transitions (rows = unknowns in Gauss-Seidel order), split per row
// into the entries to earlier rows (L) and the rest (U), with the operator interface of
// global::solve_sgs_bicgstab. value[k] is the transition probability of entry k.
struct SplitMatrix {
  std::vector<std::uint64_t> begin, middle;  // per row; begin has rows + 1
  std::vector<std::uint32_t> column;
  std::vector<double> value;
  int threads = 1;

  std::size_t size() const { return middle.size(); }
  double sum(std::uint64_t from, std::uint64_t to, const double* v) const {
    double s = 0;
    for (auto k = from; k < to; ++k) s += value[k] * v[column[k]];
    return s;
  }
  void backward_sweep(const std::vector<double>& r, std::vector<double>& z) const {
    for (std::size_t i = size(); i-- > 0;) z[i] = r[i] + sum(middle[i], begin[i + 1], z.data());
  }
  void forward_sweep(const std::vector<double>& r, std::vector<double>& z) const {
    for (std::size_t i = 0; i < size(); ++i) z[i] = r[i] + sum(begin[i], middle[i], z.data());
  }
  void forward_sweep_of_difference(const std::vector<double>& w, const std::vector<double>& t,
                                   std::vector<double>& z) const {
    for (std::size_t i = 0; i < size(); ++i) z[i] = w[i] - t[i] + sum(begin[i], middle[i], z.data());
  }
  void residual_product(const std::vector<double>& v, std::vector<double>& out) const {
    support::for_each_chunk(size(), kRowChunk, threads, [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) out[i] = v[i] - sum(begin[i], begin[i + 1], v.data());
    });
  }
};

// The implicit store (docs/optimise.md, "The chain's store"): only the edges of G_P, per
// arrangement (position in Gauss-Seidel order), each with its successor's row, its mover and
// its parameter; the rows of an arrangement are its `slots` chain states (one per last mover,
// plus, with no-repeat, the row before its first move), each with the mask of its eligible
// movers. A transition (row of last mover m) -> successor by edge e has probability
// p(param e) / |movers(m)| when e's mover is in movers(m). With `transposed` the object is
// the operator of the adjoint solve, (I - P)^T, in the same Gauss-Seidel order: its lower
// part is U^T and its upper part L^T, so its sweeps push each finished row's values along
// the forward edges (a column-oriented triangular solve); its products are sequential, so
// they do not depend on the thread count.
struct ImplicitChain {
  struct Edge {
    std::uint32_t successor;  // row
    std::uint8_t mover;
    std::uint16_t param;
  };
  static constexpr int kMovers = 16;
  int slots = 1;
  std::vector<std::uint64_t> begin, middle;  // per position; begin has positions + 1
  std::vector<Edge> edges;
  std::vector<std::uint16_t> mask;    // per row: eligible movers (0 when the row is not an unknown)
  const std::vector<double>* p = nullptr;  // the flat probabilities
  int threads = 1;
  bool transposed = false;

  std::size_t positions() const { return middle.size(); }
  std::size_t size() const { return mask.size(); }

  // part 0: L v, 1: U v, 2: P v for the rows of position i.
  void rows(std::size_t i, int part, const double* v, double* out) const {
    double sum[kMovers] = {};
    const auto from = part == 1 ? middle[i] : begin[i];
    const auto to = part == 0 ? middle[i] : begin[i + 1];
    const double* prob = p->data();
    for (auto e = from; e < to; ++e) sum[edges[e].mover] += prob[edges[e].param] * v[edges[e].successor];
    const std::size_t base = i * slots;
    for (int m = 0; m < slots; ++m) {
      const std::uint16_t k = mask[base + m];
      double total = 0;
      for (std::uint16_t b = k; b; b &= b - 1) total += sum[std::countr_zero(b)];
      out[m] = k ? total / std::popcount(k) : 0.0;
    }
  }
  // Per mover: the sum of z over the rows of position i where it is eligible, each divided by
  // that row's eligible movers.
  void gather(std::size_t i, const double* z, double* out) const {
    std::fill(out, out + kMovers, 0.0);
    const std::size_t base = i * slots;
    for (int m = 0; m < slots; ++m) {
      const std::uint16_t k = mask[base + m];
      if (!k || z[base + m] == 0) continue;
      const double share = z[base + m] / std::popcount(k);
      for (std::uint16_t b = k; b; b &= b - 1) out[std::countr_zero(b)] += share;
    }
  }
  // out[successor] += sign * p * zs[mover] over the edges [from, to).
  void push(std::uint64_t from, std::uint64_t to, const double* zs, double sign, double* out) const {
    const double* prob = p->data();
    for (auto e = from; e < to; ++e) out[edges[e].successor] += sign * prob[edges[e].param] * zs[edges[e].mover];
  }
  void masked_copy(const std::vector<double>& r, std::vector<double>& z) const {
    for (std::size_t j = 0; j < size(); ++j) z[j] = mask[j] ? r[j] : 0.0;
  }

  // Forward: z = (I - L)^-1 r (positions ascending); transposed: z = (I - U^T)^-1 r.
  void forward_sweep(const std::vector<double>& r, std::vector<double>& z) const {
    if (transposed) {
      masked_copy(r, z);
      push_sweep(z, true);
      return;
    }
    double row[kMovers + 1];
    for (std::size_t i = 0; i < positions(); ++i) {
      rows(i, 0, z.data(), row);
      const std::size_t base = i * slots;
      for (int m = 0; m < slots; ++m) z[base + m] = mask[base + m] ? r[base + m] + row[m] : 0.0;
    }
  }
  void backward_sweep(const std::vector<double>& r, std::vector<double>& z) const {
    if (transposed) {
      masked_copy(r, z);
      push_sweep(z, false);
      return;
    }
    double row[kMovers + 1];
    for (std::size_t i = positions(); i-- > 0;) {
      rows(i, 1, z.data(), row);
      const std::size_t base = i * slots;
      for (int m = 0; m < slots; ++m) z[base + m] = mask[base + m] ? r[base + m] + row[m] : 0.0;
    }
  }
  void forward_sweep_of_difference(const std::vector<double>& w, const std::vector<double>& t,
                                   std::vector<double>& z) const {
    if (transposed) {
      for (std::size_t j = 0; j < size(); ++j) z[j] = mask[j] ? w[j] - t[j] : 0.0;
      push_sweep(z, true);
      return;
    }
    double row[kMovers + 1];
    for (std::size_t i = 0; i < positions(); ++i) {
      rows(i, 0, z.data(), row);
      const std::size_t base = i * slots;
      for (int m = 0; m < slots; ++m) z[base + m] = mask[base + m] ? w[base + m] - t[base + m] + row[m] : 0.0;
    }
  }
  // z holds the right-hand side; each position, once final, pushes its values along its U
  // edges (ascending: the transposed forward sweep) or its L edges (descending: backward).
  void push_sweep(std::vector<double>& z, bool ascending) const {
    double zs[kMovers];
    const std::size_t n = positions();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = ascending ? k : n - 1 - k;
      gather(i, z.data(), zs);
      if (ascending) push(middle[i], begin[i + 1], zs, 1.0, z.data());
      else push(begin[i], middle[i], zs, 1.0, z.data());
    }
  }
  void residual_product(const std::vector<double>& v, std::vector<double>& out) const {
    if (transposed) {
      masked_copy(v, out);
      double vs[kMovers];
      for (std::size_t i = 0; i < positions(); ++i) {
        gather(i, v.data(), vs);
        push(begin[i], begin[i + 1], vs, -1.0, out.data());
      }
      return;
    }
    support::for_each_chunk(positions(), kRowChunk, threads, [&](std::size_t, std::size_t b, std::size_t e) {
      double row[kMovers + 1];
      for (std::size_t i = b; i < e; ++i) {
        rows(i, 2, v.data(), row);
        const std::size_t base = i * slots;
        for (int m = 0; m < slots; ++m) out[base + m] = mask[base + m] ? v[base + m] - row[m] : 0.0;
      }
    });
  }
  std::size_t memory_bytes() const {
    return edges.capacity() * sizeof(Edge) + (begin.capacity() + middle.capacity()) * 8 + mask.capacity() * 2;
  }
};

}  // namespace

struct ExactObjective::Impl {
  ExactOptions options;
  PolicyLayout layout;
  std::uint64_t nodes = 0;
  double setup_seconds = 0;
  // Forward chain: per entry its parameter; per row the factor 1 / (eligible movers).
  SplitMatrix forward, adjoint;
  std::vector<std::uint32_t> param;      // per forward entry
  std::vector<double> row_factor;        // per row
  std::vector<std::uint64_t> transposed_of;  // per adjoint entry: its forward entry
  // The implicit store (store == "implicit"): the chain and its transpose share the edges.
  std::string store = "explicit";
  ImplicitChain implicit;  // its `transposed` flag is set for the adjoint solve
  std::vector<double> probabilities;
  // Start weights per row (the objective's), and the rows of the reported starts.
  std::vector<double> weight;
  std::vector<std::pair<std::uint32_t, double>> growth_rows, uniform_rows;
  std::optional<std::uint32_t> line_row, start_row;
  bool line_is_pattern = false, start_is_pattern = false;
  std::vector<double> visits;
  std::uint64_t entries = 0;  // the chain's transitions (to transient states)

  void set_values(const std::vector<double>& p) {
    for (std::size_t i = 0; i < forward.size(); ++i)
      for (auto k = forward.begin[i]; k < forward.begin[i + 1]; ++k) forward.value[k] = row_factor[i] * p[param[k]];
    for (std::size_t k = 0; k < adjoint.value.size(); ++k) adjoint.value[k] = forward.value[transposed_of[k]];
  }
};

ExactObjective::~ExactObjective() = default;
const PolicyLayout& ExactObjective::layout() const { return impl_->layout; }
std::uint64_t ExactObjective::nodes() const { return impl_->nodes; }
std::uint64_t ExactObjective::unknowns() const {
  if (impl_->store == "implicit") {
    std::uint64_t n = 0;
    for (auto k : impl_->implicit.mask) n += k != 0;
    return n;
  }
  return impl_->forward.size();
}
std::uint64_t ExactObjective::entries() const { return impl_->entries; }
const std::string& ExactObjective::store() const { return impl_->store; }
std::uint64_t ExactObjective::stored_edges() const { return impl_->implicit.edges.size(); }
double ExactObjective::setup_seconds() const { return impl_->setup_seconds; }
const std::vector<double>& ExactObjective::visits() const { return impl_->visits; }

ExactObjective::ExactObjective(const RuleSet& rules, const Pattern& pattern, const StartSpec& start,
                               const ExactOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const auto started = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  m.options = options;
  const Policy uniform = Policy::uniform(rules);
  m.layout = PolicyLayout::of(uniform);
  // The global analysis with the uniform policy: G_P, reachability, the chain's infinite
  // states (the same for every policy with positive probabilities) and the growth starts.
  GlobalOptions g;
  g.threads = options.threads;
  g.solver.tolerance = options.tolerance;
  g.solver.max_iterations = options.max_iterations;
  g.solver.threads = options.threads;
  if (start.arrangement) {
    g.start = *start.arrangement;
    g.start_source = start.source;
  }
  GlobalResult r = global::run_global_analysis(rules, pattern, g);
  const auto& graph = *r.graph;
  const auto& steps = *r.steps;
  m.nodes = graph.node_count();
  const int slots = steps.slots;
  const bool no_repeat = steps.no_repeat;
  const std::uint32_t pattern_node = r.reach.pattern_node;
  const auto growth = global::growth_distribution(rules.layout(), *r.space);

  // Which chain states are transient (finite expected moves, not the pattern): the unknowns.
  auto finite_state = [&](std::uint32_t x, int s) {
    return x != pattern_node && std::isfinite(steps.h[static_cast<std::size_t>(x) * slots + s]);
  };
  auto finite_start = [&](std::uint32_t x) {
    return x != pattern_node && (no_repeat ? std::isfinite(steps.from_start(graph, x)) : finite_state(x, 0));
  };
  // The transitions of the explicit chain: every edge of an eligible mover to a transient
  // state, per row (counted first, to choose the store).
  std::vector<int> active;
  auto active_of = [&](std::uint32_t x) {
    active.clear();
    for (auto e = graph.edge_begin(x); e < graph.edge_end(x); ++e)
      if (active.empty() || active.back() != graph.edge(e).mover) active.push_back(graph.edge(e).mover);
  };
  auto kept = [&](const global::GraphEdge& ge) {
    return ge.target != pattern_node && finite_state(ge.target, slots == 1 ? 0 : ge.moved_to);
  };
  {
    std::uint64_t transitions = 0;
    std::uint64_t per_mover[ImplicitChain::kMovers];
    for (std::uint32_t x = 0; x < m.nodes; ++x) {
      if (x == pattern_node || graph.edge_begin(x) == graph.edge_end(x)) continue;
      active_of(x);
      std::fill(per_mover, per_mover + ImplicitChain::kMovers, 0);
      for (auto e = graph.edge_begin(x); e < graph.edge_end(x); ++e)
        if (kept(graph.edge(e))) ++per_mover[graph.edge(e).mover];
      auto count = [&](int last) {
        for (int r : rules::eligible_movers(active, last, rules.behaviour())) transitions += per_mover[r];
      };
      for (int s = 0; s < slots; ++s)
        if (finite_state(x, s)) count(slots == 1 ? -1 : s);
      if (no_repeat && finite_start(x)) count(-1);
    }
    m.entries = transitions;
  }
  if (options.store == "explicit" || options.store == "auto") {
    if (2 * m.entries > options.max_entries) {
      if (options.store == "explicit")
        throw LimitError(fmt::format(
            "optimise: the chain's transitions do not fit the explicit store ({} forward and transposed, the limit is "
            "{}); the implicit store holds any chain whose G_P fits (--store implicit)",
            2 * m.entries, options.max_entries));
      m.store = "implicit";
    }
  } else if (options.store == "implicit") {
    m.store = "implicit";
  } else {
    throw InputError(fmt::format("optimise: --store {}: use explicit, implicit or auto", options.store));
  }
  const bool implicit = m.store == "implicit";

  // Rows. Explicit: the transient chain states in breadth-first node order, then (no-repeat)
  // one row per arrangement before its first move. Implicit: per arrangement in
  // breadth-first order (those with a transient row) a block of slots rows, the last mover's
  // slots and (no-repeat) one more, before the first move.
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  const int block = implicit ? slots + (no_repeat ? 1 : 0) : 1;
  std::vector<std::uint32_t> row_of(steps.chain_states, kNone), start_row_of(m.nodes, kNone), position_of;
  std::vector<std::uint32_t> order;
  std::uint64_t row_count = 0;
  if (!implicit) {
    for (auto x : r.reach.bfs_order)
      for (int s = 0; s < slots; ++s)
        if (finite_state(x, s)) row_of[static_cast<std::size_t>(x) * slots + s] = static_cast<std::uint32_t>(row_count++);
    for (std::uint32_t x = 0; x < m.nodes; ++x) {
      if (x == pattern_node) continue;
      if (!no_repeat) start_row_of[x] = row_of[x];
      else if (finite_start(x)) start_row_of[x] = static_cast<std::uint32_t>(row_count++);
    }
  } else {
    position_of.assign(m.nodes, kNone);
    for (auto x : r.reach.bfs_order) {
      bool any = finite_start(x);
      for (int s = 0; s < slots; ++s) any = any || finite_state(x, s);
      if (!any) continue;
      position_of[x] = static_cast<std::uint32_t>(order.size());
      order.push_back(x);
    }
    row_count = static_cast<std::uint64_t>(order.size()) * block;
    if (row_count >= kNone) throw LimitError("optimise: more than 2^32 chain states");
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::uint32_t x = order[i];
      const auto base = static_cast<std::uint32_t>(i * block);
      for (int s = 0; s < slots; ++s)
        if (finite_state(x, s)) row_of[static_cast<std::size_t>(x) * slots + s] = base + s;
      if (finite_start(x)) start_row_of[x] = no_repeat ? base + slots : base;
    }
  }
  const auto rows = static_cast<std::uint32_t>(row_count);
  // Start weights.
  auto add_weights = [&](auto&& w, std::vector<std::pair<std::uint32_t, double>>& out, const char* what) {
    double total = 0;
    for (std::uint32_t x = 0; x < m.nodes; ++x) {
      if (x == pattern_node) continue;
      const double wx = w(x);
      if (wx <= 0) continue;
      if (start_row_of[x] == kNone)
        throw InputError(fmt::format(
            "optimise: the {} start puts weight on arrangements that may never form the pattern (infinite expected "
            "moves under every policy with positive probabilities): nothing to optimise",
            what));
      total += wx;
      out.push_back({start_row_of[x], wx});
    }
    for (auto& [row, wx] : out) wx /= total;
  };
  std::vector<std::pair<std::uint32_t, double>> objective_rows;
  auto single = [&](std::optional<std::uint32_t> node, bool& is_pattern, const char* what) -> std::optional<std::uint32_t> {
    if (!node) return std::nullopt;
    if (*node == pattern_node) {
      is_pattern = true;
      return std::nullopt;
    }
    if (start_row_of[*node] == kNone) {
      if (start.kind == what)
        throw InputError(fmt::format("optimise: the {} start may never form the pattern: nothing to optimise", what));
      return std::nullopt;
    }
    return start_row_of[*node];
  };
  m.line_row = single(r.line_node, m.line_is_pattern, "line");
  m.start_row = single(r.start_node, m.start_is_pattern, "file");
  try {
    add_weights([&](std::uint32_t x) { return growth[x]; }, m.growth_rows, "growth");
  } catch (const InputError&) {
    if (start.kind == "growth") throw;
    m.growth_rows.clear();
  }
  try {
    add_weights([&](std::uint32_t x) { return static_cast<double>(r.space->orbit_size(x)); }, m.uniform_rows, "uniform");
  } catch (const InputError&) {
    if (start.kind == "uniform") throw;
    m.uniform_rows.clear();
  }
  if (start.kind == "growth") objective_rows = m.growth_rows;
  else if (start.kind == "uniform") objective_rows = m.uniform_rows;
  else if (start.kind == "line") {
    if (!m.line_row) throw InputError("optimise: --start line: the line of N robots is not a start here");
    objective_rows = {{*m.line_row, 1.0}};
  } else if (start.kind == "file") {
    if (!m.start_row) throw InputError(fmt::format("optimise: --start {}: already the pattern", start.source));
    objective_rows = {{*m.start_row, 1.0}};
  } else {
    throw InputError(fmt::format("optimise: --start {}: not growth, uniform, line or a pattern file", start.kind));
  }
  m.weight.assign(rows, 0.0);
  for (auto [row, wx] : objective_rows) m.weight[row] += wx;

  std::vector<std::uint32_t> state_index(rules.layout().full_mask() + 1, kNone);
  for (std::size_t i = 0; i < m.layout.states.size(); ++i) state_index[m.layout.states[i]] = static_cast<std::uint32_t>(i);
  auto param_of = [&](State s, int action) {
    const auto& acts = uniform.actions(s);
    const auto at = std::find(acts.begin(), acts.end(), action);
    return m.layout.offset[state_index[s]] + static_cast<std::uint32_t>(at - acts.begin());
  };
  if (implicit) {
    if (m.layout.size() > 0xFFFF) throw LimitError("optimise: more than 65535 policy parameters for the implicit store");
    if (slots > ImplicitChain::kMovers) throw LimitError("optimise: more than 16 robots");
    ImplicitChain& c = m.implicit;
    c.slots = block;
    c.mask.assign(rows, 0);
    c.begin.assign(order.size() + 1, 0);
    c.middle.assign(order.size(), 0);
    std::uint64_t kept_edges = 0;
    for (auto x : order)
      for (auto e = graph.edge_begin(x); e < graph.edge_end(x); ++e) kept_edges += kept(graph.edge(e));
    c.edges.reserve(kept_edges);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::uint32_t x = order[i];
      const std::size_t base = i * block;
      active_of(x);
      auto mask_of = [&](int last) {
        std::uint16_t k = 0;
        for (int rb : rules::eligible_movers(active, last, rules.behaviour())) k |= static_cast<std::uint16_t>(1u << rb);
        return k;
      };
      for (int s = 0; s < slots; ++s)
        if (finite_state(x, s)) c.mask[base + s] = mask_of(slots == 1 ? -1 : s);
      if (no_repeat && finite_start(x)) c.mask[base + slots] = mask_of(-1);
      const auto states = graph.states(x, rules.layout());
      c.begin[i] = c.edges.size();
      for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1) c.middle[i] = c.edges.size();
        for (auto e = graph.edge_begin(x); e < graph.edge_end(x); ++e) {
          const auto& ge = graph.edge(e);
          if (!kept(ge)) continue;
          const std::uint32_t to = position_of[ge.target];
          if (to == i) throw LimitError("optimise: an action moves the swarm onto a translate of itself; not supported");
          if ((to < i) != (pass == 0)) continue;
          c.edges.push_back({row_of[static_cast<std::size_t>(ge.target) * slots + (slots == 1 ? 0 : ge.moved_to)],
                             ge.mover, static_cast<std::uint16_t>(param_of(states[ge.mover], ge.action))});
        }
      }
    }
    c.begin[order.size()] = c.edges.size();
    r.graph.reset();
    c.p = &m.probabilities;
    c.threads = std::max(1, options.threads);
    m.setup_seconds = since(started);
    return;
  }
  // The transitions: for every row, every edge of an eligible mover to a transient state.
  m.forward.begin.assign(rows + 1, 0);
  m.forward.middle.assign(rows, 0);
  m.row_factor.assign(rows, 0.0);
  // Row contents built per node, then placed in row order.
  struct Pending {
    std::uint32_t column, param;
  };
  std::vector<std::vector<Pending>> row_entries(rows);
  std::uint64_t stored = 0;
  for (std::uint32_t x = 0; x < m.nodes; ++x) {
    if (x == pattern_node || graph.edge_begin(x) == graph.edge_end(x)) continue;
    const auto states = graph.states(x, rules.layout());
    active_of(x);
    auto fill = [&](std::uint32_t row, int last) {
      const auto movers = rules::eligible_movers(active, last, rules.behaviour());
      m.row_factor[row] = 1.0 / static_cast<double>(movers.size());
      auto& out = row_entries[row];
      for (auto e = graph.edge_begin(x); e < graph.edge_end(x); ++e) {
        const auto& ge = graph.edge(e);
        if (std::find(movers.begin(), movers.end(), ge.mover) == movers.end()) continue;
        const std::size_t succ = static_cast<std::size_t>(ge.target) * slots + (slots == 1 ? 0 : ge.moved_to);
        if (ge.target == pattern_node || row_of[succ] == kNone) continue;  // h = 0 there (infinite: not reached)
        const State s = states[ge.mover];
        const auto& acts = uniform.actions(s);
        const auto at = std::find(acts.begin(), acts.end(), static_cast<int>(ge.action));
        out.push_back({row_of[succ], m.layout.offset[state_index[s]] + static_cast<std::uint32_t>(at - acts.begin())});
        if (row_of[succ] == row)
          throw LimitError("optimise: an action moves the swarm onto a translate of itself; not supported");
      }
      stored += out.size();
      if (2 * stored > options.max_entries)
        throw LimitError(fmt::format(
            "optimise: the chain's transitions do not fit ({}+ forward and transposed, the limit is {}); the exact "
            "objective works for the baseline chain up to 9 robots and the no-repeat chains of smaller swarms",
            2 * stored, options.max_entries));
    };
    for (int s = 0; s < slots; ++s) {
      const std::size_t cs = static_cast<std::size_t>(x) * slots + s;
      if (row_of[cs] != kNone) fill(row_of[cs], slots == 1 ? -1 : s);
    }
    if (no_repeat && start_row_of[x] != kNone) fill(start_row_of[x], -1);
  }
  r.graph.reset();  // the transitions are all that is needed from here on
  m.param.reserve(stored);
  m.forward.column.reserve(stored);
  for (std::uint32_t i = 0; i < rows; ++i) {
    auto& out = row_entries[i];
    m.forward.begin[i] = m.forward.column.size();
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) m.forward.middle[i] = m.forward.column.size();
      for (const auto& p : out)
        if ((p.column < i) == (pass == 0)) {
          m.forward.column.push_back(p.column);
          m.param.push_back(p.param);
        }
    }
    std::vector<Pending>().swap(out);
  }
  m.forward.begin[rows] = m.forward.column.size();
  m.forward.value.assign(m.forward.column.size(), 0.0);
  // The transpose: row j holds the entries (i -> j), split the same way.
  std::vector<std::uint64_t> count(rows + 1, 0);
  for (auto c : m.forward.column) ++count[c + 1];
  m.adjoint.begin.assign(rows + 1, 0);
  for (std::uint32_t j = 0; j < rows; ++j) m.adjoint.begin[j + 1] = m.adjoint.begin[j] + count[j + 1];
  m.adjoint.middle.assign(rows, 0);
  m.adjoint.column.assign(m.forward.column.size(), 0);
  m.transposed_of.assign(m.forward.column.size(), 0);
  // Entries i -> j with i < j are the transpose's L part (earlier rows) and come first: rows
  // i ascending fill them in order.
  std::vector<std::uint64_t> low(rows), high(rows);
  for (std::uint32_t j = 0; j < rows; ++j) low[j] = m.adjoint.begin[j];
  std::vector<std::uint64_t> lower_count(rows, 0);
  for (std::uint32_t i = 0; i < rows; ++i)
    for (auto k = m.forward.begin[i]; k < m.forward.begin[i + 1]; ++k)
      if (i < m.forward.column[k]) ++lower_count[m.forward.column[k]];
  for (std::uint32_t j = 0; j < rows; ++j) {
    m.adjoint.middle[j] = m.adjoint.begin[j] + lower_count[j];
    high[j] = m.adjoint.middle[j];
  }
  for (std::uint32_t i = 0; i < rows; ++i)
    for (auto k = m.forward.begin[i]; k < m.forward.begin[i + 1]; ++k) {
      const std::uint32_t j = m.forward.column[k];
      auto& slot = i < j ? low[j] : high[j];
      m.adjoint.column[slot] = i;
      m.transposed_of[slot] = k;
      ++slot;
    }
  m.adjoint.value.assign(m.adjoint.column.size(), 0.0);
  m.forward.threads = m.adjoint.threads = std::max(1, options.threads);
  m.setup_seconds = since(started);
}

ExactValue ExactObjective::evaluate(const std::vector<double>& p, bool gradient) {
  const auto started = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  if (p.size() != m.layout.size()) throw std::invalid_argument("ExactObjective::evaluate: wrong parameter count");
  const bool implicit = m.store == "implicit";
  if (implicit) m.probabilities = p;
  else m.set_values(p);
  const int threads = std::max(1, m.options.threads);
  ExactValue v;
  const std::size_t size = implicit ? m.implicit.size() : m.forward.size();
  std::vector<double> ones(size, 1.0);
  if (implicit)
    for (std::size_t j = 0; j < size; ++j) ones[j] = m.implicit.mask[j] ? 1.0 : 0.0;
  m.implicit.transposed = false;
  auto h = implicit ? global::solve_sgs_bicgstab(m.implicit, ones, m.options.tolerance, m.options.max_iterations, threads)
                    : global::solve_sgs_bicgstab(m.forward, ones, m.options.tolerance, m.options.max_iterations, threads);
  v.forward_iterations = h.iterations;
  v.forward_residual = h.residual;
  v.converged = h.converged;
  auto mean = [&](const std::vector<std::pair<std::uint32_t, double>>& rows) {
    double s = 0;
    for (auto [row, w] : rows) s += w * h.x[row];
    return rows.empty() ? global::ExpectedSteps::kInfinite : s;
  };
  v.growth = mean(m.growth_rows);
  v.uniform = mean(m.uniform_rows);
  if (m.line_row) v.line = h.x[*m.line_row];
  if (m.line_is_pattern) v.line = 0.0;
  if (m.start_row) v.start = h.x[*m.start_row];
  if (m.start_is_pattern) v.start = 0.0;
  v.objective = global::chunked_dot(m.weight, h.x, threads);
  if (gradient) {
    m.implicit.transposed = true;
    auto lambda = implicit
                      ? global::solve_sgs_bicgstab(m.implicit, m.weight, m.options.tolerance, m.options.max_iterations, threads)
                      : global::solve_sgs_bicgstab(m.adjoint, m.weight, m.options.tolerance, m.options.max_iterations, threads);
    m.implicit.transposed = false;
    v.adjoint_iterations = lambda.iterations;
    v.adjoint_residual = lambda.residual;
    v.converged = v.converged && lambda.converged;
    v.gradient.assign(p.size(), 0.0);
    m.visits.assign(p.size(), 0.0);
    if (implicit) {
      // Per arrangement: lambda of its rows shared out to the eligible movers, then along
      // its edges; sequential in position order.
      const ImplicitChain& c = m.implicit;
      double ls[ImplicitChain::kMovers];
      for (std::size_t i = 0; i < c.positions(); ++i) {
        c.gather(i, lambda.x.data(), ls);
        for (auto e = c.begin[i]; e < c.begin[i + 1]; ++e) {
          const auto& edge = c.edges[e];
          v.gradient[edge.param] += ls[edge.mover] * h.x[edge.successor];
          m.visits[edge.param] += ls[edge.mover] * p[edge.param];
        }
      }
      v.seconds = since(started);
      return v;
    }
    // Sequential in row order: the same sums whatever the thread count.
    for (std::size_t i = 0; i < m.forward.size(); ++i) {
      const double f = lambda.x[i] * m.row_factor[i];
      for (auto k = m.forward.begin[i]; k < m.forward.begin[i + 1]; ++k) {
        v.gradient[m.param[k]] += f * h.x[m.forward.column[k]];
        m.visits[m.param[k]] += lambda.x[i] * m.forward.value[k];
      }
    }
    // visits: the expected number of times each (state, action) is taken from the start
    // distribution (the last move, into the pattern, is not stored and not counted).
  }
  v.seconds = since(started);
  return v;
}

}  // namespace swarmform::optimise
