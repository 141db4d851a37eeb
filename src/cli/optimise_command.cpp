// swarmform optimise: faster formation by optimising the robots' action probabilities
// (docs/optimise.md). The work is in src/optimise; this file reads options and prints.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "cli/cli_common.hpp"
#include "cli/command.hpp"
#include "cli/option_checks.hpp"
#include "cli/rule_options.hpp"
#include "core/core_json.hpp"
#include "core/local_state.hpp"
#include "optimise/evolution.hpp"
#include "optimise/exact_objective.hpp"
#include "optimise/grid_objective.hpp"
#include "optimise/grid_search.hpp"
#include "optimise/optimiser.hpp"
#include "optimise/pagerank_objective.hpp"
#include "optimise/policy_summary.hpp"
#include "rules/policy.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"
#include "support/limit_error.hpp"
#include "support/shard.hpp"
#include "support/text_file.hpp"
#include "support/work_pool.hpp"

namespace swarmform::cli {

using core::Layout;
using core::State;
using optimise::DescentOptions;
using optimise::ExactObjective;
using optimise::ExactOptions;
using optimise::ExactValue;
using optimise::IterationRecord;
using optimise::StartSpec;
using rules::Policy;
using rules::RuleSet;
using support::InputError;
using support::write_text_file;
using nlohmann::json;

namespace {

struct OptimiseArgs {
  std::string pattern;
  RuleOptions rules;
  std::string objective = "exact";
  std::string start = "growth";
  double min_probability = Policy::kDefaultMinProbability;
  std::string from;
  std::string out;
  std::string table;
  std::string log;
  std::string format = "text";
  int max_iterations = 100;
  double tolerance = 1e-4;
  double solver_tolerance = 1e-10;
  std::string store = "auto";
  double step = 1.0;
  int threads = 1;
  std::uint64_t seed = 1;
  std::size_t show = 5;
  bool quiet = false;
  // pagerank and grid: the evolutionary search; grid: the Monte Carlo trials.
  int population = 20;
  int generations = 1000;
  std::size_t trials = 200;
  std::uint64_t max_steps = 1'000'000;
  bool no_exact = false;
  // grid beyond one machine (docs/cluster.md): the step directory of shards.
  std::string shard;
  std::string run_dir;
  double wait = 0;
};

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.2f}", v) : "infinite"; }
json number_json(double v) { return std::isfinite(v) ? json(v) : json("infinite"); }



// The exact expected moves of the uniform, the start and the result policy, when the
// chain of the global analysis fits (docs/optimise.md).
struct ExactMeasure {
  bool measured = false;
  std::string why_not;
  ExactValue uniform, from, result;
  std::uint64_t nodes = 0, unknowns = 0, entries = 0;
  std::vector<double> visits;
};

ExactMeasure measure_exact(const RuleSet& rules, const core::Pattern& pattern, const StartSpec& start,
                           const OptimiseArgs& args, const std::vector<std::vector<double>>& policies) {
  ExactMeasure m;
  if (args.no_exact) {
    m.why_not = "not asked (--no-exact)";
    return m;
  }
  ExactOptions eo;
  eo.tolerance = args.solver_tolerance;
  eo.threads = args.threads;
  eo.store = args.store;
  try {
    if (!args.quiet) fmt::print(stderr, "optimise: measuring exactly: building G_P and the chain ...\n");
    ExactObjective objective(rules, pattern, start, eo);
    m.nodes = objective.nodes();
    m.unknowns = objective.unknowns();
    m.entries = objective.entries();
    m.uniform = objective.evaluate(policies[0], false);
    m.from = objective.evaluate(policies[1], false);
    m.result = objective.evaluate(policies[2], true);
    m.visits = objective.visits();
    m.measured = true;
  } catch (const support::LimitError& e) {
    m.why_not = e.what();
  } catch (const InputError& e) {
    m.why_not = e.what();
  }
  return m;
}

// What every objective reports (docs/optimise.md, "Output").
struct Outcome {
  std::string objective;      // exact, pagerank, grid
  std::string description;    // what the objective value is
  double before = 0, after = 0;
  std::string stop;
  std::size_t iterations = 0;
  bool converged = true;
  json iterations_json = json::array();
  json extra = json::object();
  std::vector<std::string> extra_lines;
};

void report(const OptimiseArgs& args, CommandContext& context, const Layout& layout, const RuleSet& rules,
            const core::PatternFile& pattern, const StartSpec& start, const Policy& start_policy, const Policy& best,
            const optimise::PolicyLayout& pl, const std::vector<double>& probabilities, const ExactMeasure& exact,
            const std::vector<double>& weights, const char* weight_name, const Outcome& o) {
  // The floor holds: every probability positive, so the reachable arrangements are those
  // of the rules (docs/optimise.md).
  const double smallest = best.smallest();
  const bool floor_holds = smallest >= args.min_probability * (1 - 1e-12);

  // The states whose policy changed most, weighted by how often they act.
  const auto changes = optimise::changed_states(pl, start_policy, probabilities, weights, args.show);
  const std::string start_name = start.kind == "file" ? start.source : start.kind;

  if (args.format == "json") {
    const json changed = optimise::changes_json(changes, rules, start_policy, best, weight_name);
    json ex = {{"measured", exact.measured}};
    if (exact.measured) {
      ex["start"] = start_name;
      ex["arrangements"] = exact.nodes;
      ex["unknowns"] = exact.unknowns;
      ex["transitions"] = exact.entries;
      ex["uniform_policy"] = optimise::exact_value_json(exact.uniform);
      ex["from_policy"] = optimise::exact_value_json(exact.from);
      ex["result"] = optimise::exact_value_json(exact.result);
    } else {
      ex["why_not"] = exact.why_not;
    }
    json j = {{"pattern_file", pattern.source},
              {"rules", rules::rules_config_json(rules)},
              {"objective", o.objective},
              {"objective_description", o.description},
              {"start", start_name},
              {"min_probability", args.min_probability},
              {"from", args.from.empty() ? json("uniform") : json(args.from)},
              {"seed", args.seed},
              {"parameters", pl.size()},
              {"objective_before", number_json(o.before)},
              {"objective_after", number_json(o.after)},
              {"stop", o.stop},
              {"floor", {{"holds", floor_holds}, {"smallest_probability", smallest}}},
              {"exact", ex},
              {"iterations", o.iterations_json},
              {"changed", changed},
              {"policy", policy_json(best)}};
    for (auto it = o.extra.begin(); it != o.extra.end(); ++it) j[it.key()] = it.value();
    fmt::print("{}\n", j.dump(2));
  } else {
    std::string out = fmt::format("pattern    {}\nrules      {}\n", pattern.source, rules.behaviour().describe(layout));
    out += fmt::format("objective  {}: {}; {} parameters\n", o.objective, o.description, pl.size());
    for (const auto& line : o.extra_lines) out += line + "\n";
    out += fmt::format("before     {}   after {}   ({} {}; stop: {})\n", number(o.before), number(o.after),
                       o.iterations, o.objective == "exact" ? "iterations" : "generations", o.stop);
    if (exact.measured) {
      out += fmt::format("exact      expected moves of each policy (chain of {} arrangements, {} unknowns):\n",
                         exact.nodes, exact.unknowns);
      auto row = [&](const char* name, const ExactValue& v) {
        return fmt::format("  {:<10} growth {:>12}  line {:>12}  uniform average {:>12}\n", name, number(v.growth),
                           v.line ? number(*v.line) : "-", number(v.uniform));
      };
      out += row("uniform", exact.uniform);
      if (!args.from.empty()) out += row("--from", exact.from);
      out += row("optimised", exact.result);
    } else {
      out += fmt::format("exact      not measured: {}\n", exact.why_not);
    }
    out += fmt::format(
        "floor      {} (smallest probability {:.3g}, --min-probability {:g}): every allowed action keeps a positive "
        "probability, so the reachable arrangements, and what global, unique and prove say of them, are unchanged\n",
        floor_holds ? "holds" : "BROKEN", smallest, args.min_probability);
    out += fmt::format("changed    the {} states whose policy changed most (weighted by {}):\n", changes.size(),
                       weight_name);
    for (const auto& c : changes) {
      out += fmt::format("  state {} (total variation {:.3f}, {} {:.4g})\n", c.state, c.total_variation, weight_name,
                         c.weight);
      const auto pic = core::state_picture(layout, c.state);
      const auto& a = best.actions(c.state);
      for (std::size_t k = 0; k < std::max(pic.size(), a.size()); ++k) {
        std::string line = "    " + (k < pic.size() ? pic[k] : std::string(pic[0].size(), ' '));
        if (k < a.size())
          line += fmt::format("   {:<3} {:.3f} -> {:.3f}", rules.actions().label(a[k]),
                              start_policy.probabilities(c.state)[k], best.probabilities(c.state)[k]);
        out += line + "\n";
      }
    }
    if (!args.out.empty()) out += fmt::format("policy     written to {}\n", args.out);
    if (!args.table.empty()) out += fmt::format("table      written to {}\n", args.table);
    fmt::print("{}", out);
  }
  const bool exact_ok = !exact.measured || exact.result.converged;
  context.exit_code = floor_holds && o.converged && exact_ok ? 0 : 1;
}

void run_optimise(const OptimiseArgs& args, CommandContext& context) {
  if (args.objective != "grid" && (!args.shard.empty() || !args.run_dir.empty()))
    throw InputError("optimise: --shard and --run-dir are for --objective grid only (docs/cluster.md)");
  if (!args.shard.empty() && args.run_dir.empty())
    throw InputError("optimise: --shard needs --run-dir DIR (the step directory every shard shares; docs/cluster.md)");
  if (args.objective != "grid" && support::rank_count() > 1)
    throw InputError(fmt::format("optimise: under mpirun only --objective grid spreads over the ranks (not {})",
                                 args.objective));
  const Layout layout = args.rules.build_layout();
  const auto pattern = load_pattern(args.pattern, layout);
  const RuleSet rules = args.rules.build_rules(pattern.pattern);
  Policy base = Policy::uniform(rules);
  base.set_min_probability(args.min_probability, "--min-probability");
  Policy start_policy = args.from.empty() ? base : rules::read_policy_file(args.from, rules, args.min_probability);
  if (start_policy.smallest() < args.min_probability)
    throw InputError(fmt::format("--from {}: a probability is below --min-probability {}", args.from,
                                 args.min_probability));
  start_policy.set_min_probability(args.min_probability, "--min-probability");

  StartSpec start;
  if (args.start == "growth" || args.start == "uniform" || args.start == "line") {
    start.kind = args.start;
  } else {
    const auto file = load_pattern(args.start, layout);
    start.kind = "file";
    start.arrangement = file.pattern;
    start.source = file.source;
  }
  auto write_policy = [&](const Policy& p) {
    if (!args.out.empty()) write_text_file(args.out, policy_json(p).dump(1) + "\n");
    if (!args.table.empty()) write_text_file(args.table, write_policy_table(p));
  };
  std::vector<std::string> log_rows;
  auto write_log = [&](const std::string& header) {
    if (args.log.empty()) return;
    std::string csv = header + "\n";
    for (auto& row : log_rows) csv += row + "\n";
    write_text_file(args.log, csv);
  };

  if (args.objective == "pagerank" || args.objective == "grid") {
    const optimise::PolicyLayout pl = optimise::PolicyLayout::of(base);
    const std::vector<double> from = pl.flatten(start_policy);
    Outcome o;
    o.objective = args.objective;
    optimise::EvolutionOptions eo;
    eo.population = args.population;
    eo.generations = args.generations;
    eo.seed = args.seed;
    eo.threads = args.threads;
    std::vector<std::uint8_t> mutable_blocks(pl.states.size(), 1);
    std::function<double(const std::vector<double>&)> fitness;
    std::optional<optimise::PageRankObjective> pagerank;
    std::optional<optimise::GridObjective> grid;
    if (args.objective == "pagerank") {
      pagerank.emplace(rules, pattern.pattern.size(), pl);
      for (std::size_t b = 0; b < pl.states.size(); ++b) mutable_blocks[b] = pagerank->in_model(b);
      o.description = fmt::format(
          "PageRank fitness of one robot's local state graph (mean PageRank of the {} desired states / mean over the "
          "{} local states of a swarm of {}), maximised by the evolutionary search",
          pagerank->desired().size(), pagerank->states().size(), pattern.pattern.size());
      fitness = [&](const std::vector<double>& p) { return pagerank->evaluate(p).fitness; };
    } else {
      optimise::GridObjectiveOptions go;
      go.trials = args.trials;
      go.seed = args.seed;
      go.max_steps = args.max_steps;
      go.threads = args.threads;
      eo.threads = 1;  // the trials of one evaluation run in parallel instead
      grid.emplace(rules, pattern.pattern, go);
      o.description = fmt::format(
          "grid Monte Carlo mean moves to form over {} fixed trials (seed {}, common random numbers), minimised by "
          "the evolutionary search on the fitness 1 / mean",
          args.trials, args.seed);
    }
    auto progress = [&](const optimise::GenerationRecord& r) {
      const double shown_best = args.objective == "grid" ? 1.0 / r.best : r.best;
      log_rows.push_back(fmt::format("{},{:.17g},{:.17g},{:.17g},{:.3f}", r.generation, shown_best, r.mean, r.stddev,
                                     r.seconds));
      if (!args.quiet)
        fmt::print(stderr, "optimise: generation {:4d}  best {} {:.6g}  population mean fitness {:.6g} (sd {:.3g})  {:.2f} s\n",
                   r.generation, args.objective == "grid" ? "mean moves" : "fitness", shown_best, r.mean, r.stddev,
                   r.seconds);
    };
    std::optional<optimise::GridStepDirectory> steps;
    if (grid && !args.run_dir.empty() && support::is_root()) {
      optimise::GridStepOptions so;
      so.dir = args.run_dir;
      if (!args.shard.empty()) so.shard = support::parse_shard(args.shard);
      so.wait_seconds = args.wait;
      so.quiet = args.quiet;
      // What the search's result depends on (not the exact measure's --start, not --threads).
      so.configuration = {{"pattern", core::pattern_json(pattern.pattern)},
                          {"rules", rules::rules_config_json(rules)},
                          {"from", rules::policy_json(start_policy)},
                          {"min_probability", args.min_probability},
                          {"population", args.population},
                          {"generations", args.generations},
                          {"trials", args.trials},
                          {"seed", args.seed},
                          {"max_steps", args.max_steps}};
      steps.emplace(so);
    }
    const bool root = support::is_root();
    const auto result =
        grid ? optimise::evolve_generations(
                   pl, from, args.min_probability, mutable_blocks,
                   optimise::grid_generation_fitness(
                       *grid, [&](const std::vector<double>& p) { return pl.policy(start_policy, p); }, args.threads,
                       steps ? &*steps : nullptr),
                   eo, root ? std::function<void(const optimise::GenerationRecord&)>(progress) : nullptr)
             : optimise::evolve(pl, from, args.min_probability, mutable_blocks, fitness, eo, progress);
    if (!result.finished) {
      // A shard's share is written and the generation waits for others (docs/cluster.md).
      write_log("generation,best,mean_fitness,sd_fitness,seconds");
      context.exit_code = 0;
      return;
    }
    const Policy best = pl.policy(start_policy, result.probabilities);
    if (grid && !root) {
      // An MPI worker rank: its part of the final measurements, then the root reports.
      optimise::evaluate_over_ranks(*grid, {&start_policy, &best}, args.threads);
      optimise::GridObjectiveOptions vo = grid->options();
      vo.seed = args.seed + 1;
      optimise::evaluate_over_ranks(optimise::GridObjective(rules, pattern.pattern, vo), {&start_policy, &best},
                                    args.threads);
      return;
    }
    write_log("generation,best,mean_fitness,sd_fitness,seconds");
    write_policy(best);
    o.iterations = static_cast<std::size_t>(args.generations);
    o.stop = "generation limit";
    for (const auto& r : result.log)
      o.iterations_json.push_back({{"generation", r.generation},
                                   {"best_fitness", r.best},
                                   {"mean_fitness", r.mean},
                                   {"sd_fitness", r.stddev},
                                   {"seconds", r.seconds}});
    std::vector<double> weights;
    const char* weight_name = "expected_uses";
    if (pagerank) {
      o.before = result.start_fitness;
      o.after = result.best_fitness;
      const auto v0 = pagerank->evaluate(from), v1 = pagerank->evaluate(result.probabilities);
      o.converged = v0.pagerank.converged && v1.pagerank.converged;
      o.extra["local_states"] = pagerank->states().size();
      o.extra["desired_states"] = pagerank->desired().size();
      o.extra["pagerank_iterations"] = v1.pagerank.iterations;
      o.extra["uniform_fitness"] = pagerank->evaluate(pl.flatten(base)).fitness;
      // Weight a state's change by its PageRank (how often the robot is there).
      weights.assign(pl.size(), 0.0);
      std::vector<double> rank_of(static_cast<std::size_t>(layout.full_mask()) + 1, 0.0);
      for (std::size_t i = 0; i < pagerank->states().size(); ++i) rank_of[pagerank->states()[i]] = v1.pagerank.rank[i];
      for (std::size_t b = 0; b < pl.states.size(); ++b)
        for (auto j = pl.offset[b]; j < pl.offset[b + 1]; ++j) weights[j] = rank_of[pl.states[b]] / pl.actions(b);
      weight_name = "pagerank";
    } else {
      // Measured again on fresh trials (seed + 1), so the estimate is not the one the search
      // was selected on.
      const auto searched = optimise::evaluate_over_ranks(*grid, {&start_policy, &best}, args.threads);
      const auto& before = searched[0];
      const auto& after = searched[1];
      o.before = before.mean;
      o.after = after.mean;
      optimise::GridObjectiveOptions vo = grid->options();
      vo.seed = args.seed + 1;
      const auto fresh = optimise::evaluate_over_ranks(optimise::GridObjective(rules, pattern.pattern, vo),
                                                       {&start_policy, &best}, args.threads);
      const auto& cb = fresh[0];
      const auto& ca = fresh[1];
      auto est = [](const optimise::GridEstimate& e) {
        return json{{"mean", e.mean}, {"standard_error", e.standard_error}, {"trials", e.trials},
                    {"formed", e.formed}, {"capped", e.capped}, {"stuck", e.stuck}};
      };
      o.extra["grid"] = {{"trials", args.trials}, {"seed", args.seed}, {"max_steps", args.max_steps},
                         {"before", est(before)}, {"after", est(after)},
                         {"fresh_seed", args.seed + 1}, {"fresh_before", est(cb)}, {"fresh_after", est(ca)}};
      o.extra_lines.push_back(fmt::format("grid       seed {}: {:.2f} +- {:.2f} -> {:.2f} +- {:.2f} moves ({} / {} formed)",
                                          args.seed, before.mean, before.standard_error, after.mean,
                                          after.standard_error, after.formed, after.trials));
      o.extra_lines.push_back(fmt::format(
          "fresh      seed {} (not searched on): {:.2f} +- {:.2f} -> {:.2f} +- {:.2f} moves ({} / {} formed)",
          args.seed + 1, cb.mean, cb.standard_error, ca.mean, ca.standard_error, ca.formed, ca.trials));
      weight_name = "uses";
    }
    const auto exact = measure_exact(rules, pattern.pattern, start, args, {pl.flatten(base), from, result.probabilities});
    if (exact.measured && weights.empty()) weights = exact.visits;
    if (exact.measured && !pagerank) weight_name = "expected_uses";
    report(args, context, layout, rules, pattern, start, start_policy, best, pl, result.probabilities, exact, weights,
           weight_name, o);
    return;
  }
  if (args.objective != "exact")
    throw InputError(fmt::format("optimise: --objective {}: use exact, pagerank or grid", args.objective));

  ExactOptions eo;
  eo.tolerance = args.solver_tolerance;
  eo.threads = args.threads;
  eo.store = args.store;
  if (!args.quiet) fmt::print(stderr, "optimise: building G_P and the chain ...\n");
  ExactObjective objective(rules, pattern.pattern, start, eo);
  const auto& pl = objective.layout();
  if (!args.quiet)
    fmt::print(stderr, "optimise: {} arrangements, {} unknowns, {} transitions ({} store{}), {} parameters ({:.1f} s)\n",
               objective.nodes(), objective.unknowns(), objective.entries(), objective.store(),
               objective.store() == "implicit" ? fmt::format(": {} edges of G_P", objective.stored_edges()) : "",
               pl.size(), objective.setup_seconds());

  // The uniform policy measured the same way, for the comparison.
  const ExactValue uniform_value = objective.evaluate(pl.flatten(base), false);
  const char* log_header = "iteration,objective,step,trial_steps,forward_iterations,adjoint_iterations,seconds,gradient_norm";
  auto progress = [&](const IterationRecord& r) {
    log_rows.push_back(fmt::format("{},{:.17g},{:.6g},{},{},{},{:.3f},{:.6g}", r.iteration, r.objective, r.step,
                                   r.trial_steps, r.forward_iterations, r.adjoint_iterations, r.seconds,
                                   r.gradient_norm));
    write_log(log_header);  // as it goes: an interrupted run keeps its trajectory
    if (!args.quiet)
      fmt::print(stderr, "optimise: iteration {:3d}  expected moves {:.4f}  step {:.3g}  solves {} ({} + {} its)  {:.1f} s\n",
                 r.iteration, r.objective, r.step, r.trial_steps + (r.iteration > 0 ? 1 : 2), r.forward_iterations,
                 r.adjoint_iterations, r.seconds);
  };
  auto checkpoint = [&](const std::vector<double>& flat) { write_policy(pl.policy(start_policy, flat)); };
  DescentOptions d;
  d.max_iterations = args.max_iterations;
  d.tolerance = args.tolerance;
  d.step = args.step;
  const auto result =
      optimise::descend(objective, pl.flatten(start_policy), args.min_probability, d, progress, checkpoint);
  const Policy best = pl.policy(start_policy, result.probabilities);
  write_policy(best);
  write_log(log_header);

  ExactMeasure exact;
  exact.measured = true;
  exact.nodes = objective.nodes();
  exact.unknowns = objective.unknowns();
  exact.entries = objective.entries();
  exact.uniform = uniform_value;
  exact.from = result.before;
  exact.result = result.after;
  Outcome o;
  o.objective = "exact";
  o.description = fmt::format("exact expected moves from the {} start (chain of {} transitions)",
                              start.kind == "file" ? start.source : start.kind, objective.entries());
  o.before = result.before.objective;
  o.after = result.after.objective;
  o.stop = result.stop;
  o.iterations = result.log.size() - 1;
  o.converged = result.after.converged;
  o.extra_lines.push_back(fmt::format("speed-up   {:.2f}x fewer expected moves", result.before.objective / result.after.objective));
  for (const auto& r : result.log)
    o.iterations_json.push_back({{"iteration", r.iteration},
                                 {"objective", r.objective},
                                 {"step", r.step},
                                 {"trial_steps", r.trial_steps},
                                 {"forward_iterations", r.forward_iterations},
                                 {"adjoint_iterations", r.adjoint_iterations},
                                 {"seconds", r.seconds},
                                 {"gradient_norm", r.gradient_norm}});
  // The keys the exact output has always had.
  o.extra["arrangements"] = objective.nodes();
  o.extra["unknowns"] = objective.unknowns();
  o.extra["transitions"] = objective.entries();
  o.extra["setup_seconds"] = objective.setup_seconds();
  o.extra["uniform_policy"] = optimise::exact_value_json(uniform_value);
  o.extra["before"] = optimise::exact_value_json(result.before);
  o.extra["after"] = optimise::exact_value_json(result.after);
  report(args, context, layout, rules, pattern, start, start_policy, best, pl, result.probabilities, exact,
         objective.visits(), "expected_uses", o);
}

}  // namespace

void register_optimise_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<OptimiseArgs>();
  auto* cmd = app.add_subcommand(
      "optimise",
      "Optimise the robots' action probabilities (a stochastic policy) for faster formation: exact (gradient descent "
      "on the exact expected moves of the global analysis, with its adjoint gradient), pagerank (the authors' local "
      "fitness, evolutionary search) or grid (Monte Carlo, evolutionary search; --shard and mpirun spread it); "
      "docs/optimise.md. Exit 1 when a solve did not converge or a probability fell below --min-probability.");
  add_pattern_argument(*cmd, args->pattern);
  args->rules.add_to(*cmd);
  cmd->add_option("--objective", args->objective,
                  "exact (gradient descent on the exact expected moves), pagerank (the PageRank fitness of one robot's "
                  "local states, evolutionary search) or grid (Monte Carlo mean moves, evolutionary search)")
      ->check(CLI::IsMember({"exact", "pagerank", "grid"}))
      ->capture_default_str();
  cmd->add_option("--population", args->population, "pagerank, grid: population of the evolutionary search")
      ->check(whole_number(2, 100'000))
      ->capture_default_str();
  cmd->add_option("--generations", args->generations, "pagerank, grid: generations of the evolutionary search")
      ->check(whole_number(0, 10'000'000))
      ->capture_default_str();
  cmd->add_option("--trials", args->trials, "grid: Monte Carlo trials per evaluation (the same for every candidate)")
      ->check(whole_number(2, 100'000'000))
      ->capture_default_str();
  cmd->add_option("--max-steps", args->max_steps, "grid: moves after which a trial is capped")
      ->check(whole_number(1))
      ->capture_default_str();
  add_shard_option(*cmd, args->shard)
      ->description(
          "grid: evaluate only shard I of K of each generation (the (candidate, trial) tasks t with t mod K = I-1) in "
          "the step directory --run-dir that the K shards share; the result is one process's (docs/cluster.md)");
  cmd->add_option("--run-dir", args->run_dir,
                  "grid: the step directory of a sharded (or resumable) search: every generation's evaluations, by "
                  "shard (docs/cluster.md)");
  cmd->add_option("--wait", args->wait,
                  "grid, with --shard: seconds to wait for the other shards' shares of a generation before stopping "
                  "(0: stop at once, run again later)")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->add_flag("--no-exact", args->no_exact,
                "pagerank, grid: do not measure the exact expected moves of the policies (the chain of global)");
  cmd->add_option("--start", args->start, "Start distribution: growth, uniform, line, or a pattern FILE")
      ->capture_default_str();
  cmd->add_option("--min-probability", args->min_probability, "Every probability stays at least this")
      ->check(finite_positive())
      ->capture_default_str();
  cmd->add_option("--from", args->from, "Start from this policy file (resume from an --out file)");
  cmd->add_option("--out", args->out, "Write the policy as JSON (after every accepted iteration)");
  cmd->add_option("--table", args->table, "Write the policy as a swarmulator-style table with probabilities");
  cmd->add_option("--log", args->log, "Write one CSV line per iteration");
  cmd->add_option("--format", args->format, "Output: text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Most descent iterations")
      ->check(whole_number(0, 1'000'000))
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "Stop when an iteration improves the objective by less (relative)")
      ->check(finite_at_least(0))
      ->capture_default_str();
  cmd->add_option("--store", args->store,
                  "How the exact objective holds the chain: explicit, implicit (edges of G_P only) or auto (explicit "
                  "when it fits)")
      ->check(CLI::IsMember({"auto", "explicit", "implicit"}));
  cmd->add_option("--solver-tolerance", args->solver_tolerance, "Relative residual of every solve")
      ->check(finite_positive())
      ->capture_default_str();
  cmd->add_option("--step", args->step, "First descent step (RMS-scaled logits)")
      ->check(finite_positive())
      ->capture_default_str();
  add_threads_option(*cmd, args->threads, "Worker threads (results do not depend on it)");
  cmd->add_option("--seed", args->seed, "Seed of the evolutionary search and the grid trials (exact draws none)")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->add_option("--show", args->show, "States drawn in the list of the most changed")
      ->check(whole_number(0))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([args, &context] { run_optimise(*args, context); });
}

}  // namespace swarmform::cli
