// swarmform optimise (docs/optimise.md): policies, the exact objective against a dense solve
// built from cell lists, the adjoint gradient against finite differences, the descent.
#include <map>
#include <random>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/pattern.hpp"
#include "optimise/exact_objective.hpp"
#include "optimise/optimiser.hpp"
#include "pattern_rows.hpp"
#include "rules/movers.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"
#include "support/input_error.hpp"
#include "support/limit_error.hpp"

using namespace swarmform::core;
using namespace swarmform::rules;
using namespace swarmform::optimise;

namespace {

Pattern parse_rows(const std::vector<std::string>& rows) { return swarmform::testing::pattern_rows(rows); }

const Pattern& triangle4() {
  static const Pattern p = parse_rows({".#.", "###"});
  return p;
}

RuleSet rules_for(const Pattern& p, const std::string& preset) {
  const Layout layout = Layout::moore();
  return RuleSet(layout, ActionSpace::for_layout(layout), p.desired_states(layout), Behaviour::from_preset(preset));
}

// A random policy with every probability at least `floor`.
Policy random_policy(const RuleSet& rules, std::uint64_t seed, double floor = 1e-3) {
  Policy p = Policy::uniform(rules);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (State s : p.states()) {
    std::vector<double> w(p.actions(s).size());
    double sum = 0;
    for (auto& x : w) sum += (x = u(rng));
    for (auto& x : w) x = floor + (1 - floor * static_cast<double>(w.size())) * x / sum;
    p.set(s, w);
  }
  return p;
}

// Brute force, independent of G_P: every arrangement by growing cell lists.
std::set<std::vector<Cell>> brute_force_arrangements(const Layout& layout, int n) {
  std::set<std::vector<Cell>> level{{Cell{0, 0}}};
  for (int size = 1; size < n; ++size) {
    std::set<std::vector<Cell>> next;
    for (const auto& cells : level)
      for (auto c : cells)
        for (auto o : layout.offsets())
          for (auto d : {c + o, c - o}) {
            if (std::find(cells.begin(), cells.end(), d) != cells.end()) continue;
            auto grown = cells;
            grown.push_back(d);
            next.insert(Pattern(grown).cells());
          }
    level = std::move(next);
  }
  return level;
}

// The chain of docs/method.md §8 with the policy's action probabilities, dense, from cell
// lists (states: arrangement and last mover's index in Pattern order, or -1), solved by
// Gaussian elimination. h per start arrangement (no last mover).
std::map<std::vector<Cell>, double> dense_expected_moves(const RuleSet& rules, const Pattern& pattern,
                                                        const Policy& policy) {
  const int n = static_cast<int>(pattern.size());
  const auto all = brute_force_arrangements(rules.layout(), n);
  const bool no_repeat = rules.behaviour().no_repeat;
  std::map<std::pair<std::vector<Cell>, int>, int> index;
  std::vector<std::pair<std::vector<Cell>, int>> states;
  for (const auto& cells : all)
    for (int m = -1; m < (no_repeat ? n : 0); ++m) {
      index[{cells, m}] = static_cast<int>(states.size());
      states.push_back({cells, m});
    }
  const int size = static_cast<int>(states.size());
  std::vector<std::vector<double>> a(size, std::vector<double>(size + 1, 0.0));
  for (int s = 0; s < size; ++s) {
    a[s][s] = 1;
    const auto& [cells, last] = states[s];
    if (cells == pattern.cells()) continue;
    a[s][size] = 1;
    const auto st = Pattern(cells).states(rules.layout());
    std::vector<int> active;
    for (int i = 0; i < n; ++i)
      if (rules.is_active(st[i])) active.push_back(i);
    const auto movers = eligible_movers(active, last, rules.behaviour());
    for (int r : movers) {
      const ActionMask mask = rules.actions_of(st[r]);
      for (int act = 0; act < rules.actions().size(); ++act) {
        if (!(mask >> act & 1)) continue;
        auto moved = cells;
        moved[r] = cells[r] + rules.actions().move(act);
        const Pattern q(moved);
        int arrived = -1;
        if (no_repeat) {
          int min_x = moved[0].x, min_y = moved[0].y;
          for (auto c : moved) {
            min_x = std::min(min_x, c.x);
            min_y = std::min(min_y, c.y);
          }
          const Cell at{moved[r].x - min_x, moved[r].y - min_y};
          arrived = static_cast<int>(std::find(q.cells().begin(), q.cells().end(), at) - q.cells().begin());
        }
        a[s][index.at({q.cells(), arrived})] -= policy.probability(st[r], act) / static_cast<double>(movers.size());
      }
    }
  }
  for (int col = 0; col < size; ++col) {
    int pivot = col;
    for (int r = col + 1; r < size; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    std::swap(a[col], a[pivot]);
    for (int r = 0; r < size; ++r) {
      if (r == col || a[r][col] == 0) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c <= size; ++c) a[r][c] -= f * a[col][c];
    }
  }
  std::map<std::vector<Cell>, double> h;
  for (int s = 0; s < size; ++s)
    if (states[s].second == -1) h[states[s].first] = a[s][size] / a[s][s];
  return h;
}

}  // namespace

TEST(Policy, UniformIsUniformAndRoundTripsThroughBothFormats) {
  const RuleSet rules = rules_for(triangle4(), "baseline");
  const Policy u = Policy::uniform(rules);
  EXPECT_TRUE(u.is_uniform());
  const Policy back = parse_policy(policy_json(u).dump(), "u.json", rules);
  EXPECT_TRUE(back.is_uniform());
  const Policy p = random_policy(rules, 7);
  EXPECT_FALSE(p.is_uniform());
  for (const auto& text : {policy_json(p).dump(), write_policy_table(p)}) {
    const Policy q = parse_policy(text, "p", rules);
    for (State s : p.states()) EXPECT_EQ(q.probabilities(s), p.probabilities(s)) << s;
  }
}

TEST(Policy, BadFilesNameTheState) {
  const RuleSet rules = rules_for(triangle4(), "baseline");
  const Policy u = Policy::uniform(rules);
  const State s = u.states().front();
  const auto& a = u.actions(s);
  auto line = [&](const std::vector<double>& p) {
    std::string t = fmt::format("{}", s);
    for (std::size_t i = 0; i < a.size(); ++i) t += fmt::format(" {}:{:.17g}", a[i], p[i]);
    return t + "\n";
  };
  std::vector<double> zero(a.size(), 1.0 / static_cast<double>(a.size() - 1));
  zero[0] = 0;
  std::vector<double> short_sum(a.size(), 0.5 / static_cast<double>(a.size()));
  auto message = [&](const std::string& text) {
    try {
      parse_policy(text, "bad.txt", rules);
    } catch (const swarmform::support::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(line(zero)).find("state " + std::to_string(s) + ": probability 0"), std::string::npos)
      << message(line(zero));
  EXPECT_NE(message(line(short_sum)).find("state " + std::to_string(s) + ": the probabilities sum to"), std::string::npos)
      << message(line(short_sum));
  // A state that is not active (the desired state of the top robot).
  const State desired = rules.desired().front();
  EXPECT_NE(message(std::to_string(desired) + " 0:1\n").find("state " + std::to_string(desired) + " is not an active state"),
            std::string::npos);
}

TEST(ExactObjective, AgreesWithDenseSolveUnderRandomPolicies) {
  for (const std::string preset : {"baseline", "alt1", "alt4"}) {
    const RuleSet rules = rules_for(triangle4(), preset);
    const Policy p = random_policy(rules, 11);
    const auto dense = dense_expected_moves(rules, triangle4(), p);
    // Uniform average over the other arrangements, and the line of 4.
    double sum = 0;
    int count = 0;
    for (const auto& [cells, h] : dense)
      if (cells != triangle4().cells()) {
        sum += h;
        ++count;
      }
    const double line = dense.at(Pattern({{0, 0}, {1, 0}, {2, 0}, {3, 0}}).cells());
    for (const std::string kind : {"uniform", "line"})
    for (const std::string store : {"explicit", "implicit"}) {
      StartSpec start;
      start.kind = kind;
      ExactOptions options;
      options.store = store;
      ExactObjective objective(rules, triangle4(), start, options);
      const auto v = objective.evaluate(objective.layout().flatten(p), false);
      ASSERT_TRUE(v.converged);
      const double expect = kind == "uniform" ? sum / count : line;
      EXPECT_NEAR(v.objective, expect, 1e-8 * expect) << preset << " " << kind;
      EXPECT_NEAR(v.uniform, sum / count, 1e-8 * expect) << preset;
      ASSERT_TRUE(v.line.has_value());
      EXPECT_NEAR(*v.line, line, 1e-8 * line) << preset;
    }
  }
}

TEST(ExactObjective, AdjointGradientEqualsFiniteDifferences) {
  for (const std::string store : {"explicit", "implicit"})
  for (const std::string preset : {"baseline", "alt1"}) {
    SCOPED_TRACE(store);
    const RuleSet rules = rules_for(triangle4(), preset);
    ExactOptions options;
    options.tolerance = 1e-14;
    options.store = store;
    ExactObjective objective(rules, triangle4(), StartSpec{}, options);
    ASSERT_EQ(objective.store(), store);
    const auto& layout = objective.layout();
    const double floor = 1e-3;
    const auto theta = logits_of(layout, layout.flatten(random_policy(rules, 5)), floor);
    const auto v = objective.evaluate(probabilities_of(layout, theta, floor), true);
    const auto g = logit_gradient(layout, theta, v.gradient, floor);
    double scale = 0;
    for (double x : g) scale = std::max(scale, std::abs(x));
    ASSERT_GT(scale, 0);
    const double eps = 1e-4;
    for (std::size_t j = 0; j < theta.size(); ++j) {
      auto up = theta, down = theta;
      up[j] += eps;
      down[j] -= eps;
      const double fd = (objective.evaluate(probabilities_of(layout, up, floor), false).objective -
                         objective.evaluate(probabilities_of(layout, down, floor), false).objective) /
                        (2 * eps);
      EXPECT_NEAR(g[j], fd, 1e-6 * scale) << preset << " parameter " << j;
    }
  }
}

const Pattern& hexagon() {
  static const Pattern p = parse_rows({".#.", "#.#", "#.#", ".#."});
  return p;
}

// The implicit store (edges of G_P, transitions recomputed per product, the transposed
// products by scattering) gives the objective, the reported starts and the gradient of the
// explicit store, on triangle4 and the hexagon under a baseline and a no-repeat preset; and
// the same values with 1 and 3 threads.
TEST(ExactObjective, ImplicitStoreEqualsExplicitStore) {
  struct Case {
    const Pattern* pattern;
    std::string preset;
  };
  for (const Case& c : {Case{&triangle4(), "baseline"}, Case{&triangle4(), "alt1"}, Case{&triangle4(), "alt4"},
                        Case{&hexagon(), "baseline"}, Case{&hexagon(), "alt1"}}) {
    SCOPED_TRACE(c.preset + (c.pattern == &hexagon() ? " hexagon" : " triangle4"));
    const RuleSet rules = rules_for(*c.pattern, c.preset);
    const Policy p = random_policy(rules, 23);
    ExactOptions options;
    options.tolerance = c.pattern == &hexagon() ? 1e-11 : 1e-13;  // what the solver attains here
    options.store = "explicit";
    ExactObjective e(rules, *c.pattern, StartSpec{}, options);
    options.store = "implicit";
    ExactObjective i(rules, *c.pattern, StartSpec{}, options);
    options.threads = 3;
    ExactObjective i3(rules, *c.pattern, StartSpec{}, options);
    ASSERT_EQ(e.store(), "explicit");
    ASSERT_EQ(i.store(), "implicit");
    EXPECT_EQ(e.entries(), i.entries());
    EXPECT_EQ(e.unknowns(), i.unknowns());
    EXPECT_GT(i.stored_edges(), 0u);
    EXPECT_LT(i.stored_edges(), i.entries() + 1);
    const auto flat = e.layout().flatten(p);
    const auto ve = e.evaluate(flat, true), vi = i.evaluate(flat, true), vi3 = i3.evaluate(flat, true);
    ASSERT_TRUE(ve.converged && vi.converged);
    EXPECT_NEAR(vi.objective, ve.objective, 1e-8 * ve.objective);
    EXPECT_NEAR(vi.growth, ve.growth, 1e-8 * ve.growth);
    EXPECT_NEAR(vi.uniform, ve.uniform, 1e-8 * ve.uniform);
    ASSERT_TRUE(vi.line && ve.line);
    EXPECT_NEAR(*vi.line, *ve.line, 1e-8 * *ve.line);
    double scale = 0;
    for (double g : ve.gradient) scale = std::max(scale, std::abs(g));
    ASSERT_GT(scale, 0);
    ASSERT_EQ(vi.gradient.size(), ve.gradient.size());
    for (std::size_t j = 0; j < ve.gradient.size(); ++j) {
      EXPECT_NEAR(vi.gradient[j], ve.gradient[j], 1e-8 * scale) << "parameter " << j;
      EXPECT_NEAR(i.visits()[j], e.visits()[j], 1e-8 * (1 + std::abs(e.visits()[j]))) << "parameter " << j;
    }
    EXPECT_EQ(vi.objective, vi3.objective);
    EXPECT_EQ(vi.gradient, vi3.gradient);
  }
}

TEST(ExactObjective, AutoStoreChoosesImplicitBeyondTheLimit) {
  const RuleSet rules = rules_for(triangle4(), "alt1");
  ExactOptions options;
  options.max_entries = 10;
  EXPECT_EQ(ExactObjective(rules, triangle4(), StartSpec{}, options).store(), "implicit");
  options.store = "explicit";
  EXPECT_THROW(ExactObjective(rules, triangle4(), StartSpec{}, options), swarmform::support::LimitError);
  options.max_entries = 40'000'000;
  options.store = "auto";
  EXPECT_EQ(ExactObjective(rules, triangle4(), StartSpec{}, options).store(), "explicit");
}

TEST(ExactObjective, DescentNeverWorseThanUniformAndIndependentOfThreads) {
  std::vector<double> results[2];
  for (int t = 0; t < 2; ++t) {
    const RuleSet rules = rules_for(triangle4(), "baseline");
    ExactOptions options;
    options.threads = t == 0 ? 1 : 3;
    ExactObjective objective(rules, triangle4(), StartSpec{}, options);
    const auto& layout = objective.layout();
    DescentOptions d;
    d.max_iterations = 15;
    const auto r = descend(objective, layout.flatten(Policy::uniform(rules)), 1e-3, d, nullptr, nullptr);
    EXPECT_LT(r.after.objective, r.before.objective);
    EXPECT_LT(r.after.objective, 0.9 * r.before.objective);  // clearly faster on triangle4
    for (std::size_t i = 1; i < r.log.size(); ++i) EXPECT_LT(r.log[i].objective, r.log[i - 1].objective);
    for (double p : r.probabilities) EXPECT_GE(p, 1e-3 * (1 - 1e-12));
    results[t] = r.probabilities;
  }
  EXPECT_EQ(results[0], results[1]);
}
