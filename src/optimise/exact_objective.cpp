#include "optimise/exact_objective.hpp"

#include <algorithm>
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
  // Start weights per row (the objective's), and the rows of the reported starts.
  std::vector<double> weight;
  std::vector<std::pair<std::uint32_t, double>> growth_rows, uniform_rows;
  std::optional<std::uint32_t> line_row, start_row;
  bool line_is_pattern = false, start_is_pattern = false;
  std::vector<double> visits;

  void set_values(const std::vector<double>& p) {
    for (std::size_t i = 0; i < forward.size(); ++i)
      for (auto k = forward.begin[i]; k < forward.begin[i + 1]; ++k) forward.value[k] = row_factor[i] * p[param[k]];
    for (std::size_t k = 0; k < adjoint.value.size(); ++k) adjoint.value[k] = forward.value[transposed_of[k]];
  }
};

ExactObjective::~ExactObjective() = default;
const PolicyLayout& ExactObjective::layout() const { return impl_->layout; }
std::uint64_t ExactObjective::nodes() const { return impl_->nodes; }
std::uint64_t ExactObjective::unknowns() const { return impl_->forward.size(); }
std::uint64_t ExactObjective::entries() const { return impl_->forward.value.size(); }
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

  // Rows: the transient chain states in breadth-first node order, then (no-repeat) one row
  // per arrangement before its first move.
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::uint32_t> row_of(steps.chain_states, kNone), start_row_of(m.nodes, kNone);
  std::uint32_t rows = 0;
  for (auto x : r.reach.bfs_order)
    for (int s = 0; s < slots; ++s) {
      const std::size_t cs = static_cast<std::size_t>(x) * slots + s;
      if (x != pattern_node && std::isfinite(steps.h[cs])) row_of[cs] = rows++;
    }
  for (std::uint32_t x = 0; x < m.nodes; ++x) {
    if (x == pattern_node) continue;
    if (!no_repeat) {
      start_row_of[x] = row_of[x];
    } else if (std::isfinite(steps.from_start(graph, x))) {
      start_row_of[x] = rows++;
    }
  }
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

  // The transitions: for every row, every edge of an eligible mover to a transient state.
  std::uint64_t entries = 0;
  for (std::uint32_t x = 0; x < m.nodes; ++x) entries += graph.edge_end(x) - graph.edge_begin(x);
  entries *= no_repeat ? static_cast<std::uint64_t>(slots) + 1 : 1;  // a bound
  m.forward.begin.assign(rows + 1, 0);
  m.forward.middle.assign(rows, 0);
  m.row_factor.assign(rows, 0.0);
  // Row contents built per node, then placed in row order.
  struct Pending {
    std::uint32_t column, param;
  };
  std::vector<std::vector<Pending>> row_entries(rows);
  std::vector<std::uint32_t> rank(rules.layout().full_mask() + 1, 0);
  std::vector<std::uint32_t> state_index(rules.layout().full_mask() + 1, kNone);
  for (std::size_t i = 0; i < m.layout.states.size(); ++i) state_index[m.layout.states[i]] = static_cast<std::uint32_t>(i);
  std::uint64_t stored = 0;
  std::vector<int> active;
  for (std::uint32_t x = 0; x < m.nodes; ++x) {
    if (x == pattern_node || graph.edge_begin(x) == graph.edge_end(x)) continue;
    const auto states = graph.states(x, rules.layout());
    active.clear();
    for (auto e = graph.edge_begin(x); e < graph.edge_end(x); ++e)
      if (active.empty() || active.back() != graph.edge(e).mover) active.push_back(graph.edge(e).mover);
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
  (void)entries;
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
  m.set_values(p);
  const int threads = std::max(1, m.options.threads);
  ExactValue v;
  const std::vector<double> ones(m.forward.size(), 1.0);
  auto h = global::solve_sgs_bicgstab(m.forward, ones, m.options.tolerance, m.options.max_iterations, threads);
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
    auto lambda = global::solve_sgs_bicgstab(m.adjoint, m.weight, m.options.tolerance, m.options.max_iterations, threads);
    v.adjoint_iterations = lambda.iterations;
    v.adjoint_residual = lambda.residual;
    v.converged = v.converged && lambda.converged;
    v.gradient.assign(p.size(), 0.0);
    m.visits.assign(p.size(), 0.0);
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
