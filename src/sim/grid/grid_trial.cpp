#include "sim/grid/grid_trial.hpp"

namespace swarmform::sim::grid {

using core::Cell;
using core::Pattern;
using rules::RuleSet;

const char* to_string(GridOutcome o) {
  switch (o) {
    case GridOutcome::formed: return "formed";
    case GridOutcome::stuck: return "stuck";
    case GridOutcome::capped: return "capped";
    case GridOutcome::collision: return "collision";
    case GridOutcome::separated: return "separated";
  }
  return "?";
}

namespace {

// Nobody active: formed when the arrangement is the pattern (then every robot is in a
// desired state, so the cells are compared only in that case), stuck otherwise.
GridOutcome settled(const GridWorld& world, const Pattern& desired) {
  return world.all_desired() && world.is_formed(desired) ? GridOutcome::formed : GridOutcome::stuck;
}

}  // namespace

GridTrialResult run_grid_trial(const RuleSet& rules, const Pattern& desired, const std::vector<Cell>& start,
                               std::uint64_t seed, const GridTrialOptions& options) {
  GridWorld world(rules, start, options.full_checks, options.headings);
  world.set_policy(options.policy);
  GridRng rng(seed);
  GridTrialResult result;
  if (world.is_formed(desired)) {
    result.outcome = GridOutcome::formed;
  } else if (options.noise.any()) {
    // Rounds of noisy readings until nobody can move in the true arrangement (the ground truth:
    // formed or stuck), the cap, or (unsafe_moves "end") the first unsafe move.
    GridRng noise_rng(noise_seed(seed));
    const bool end_on_unsafe = options.noise.unsafe_moves == "end";
    while (result.rounds < options.max_steps && !world.active().empty()) {
      ++result.rounds;
      const NoisyStep s = world.noisy_step(rng, noise_rng, options.noise);
      if (s.kind == NoisyStep::Kind::moved) {
        result.misread_moves += s.misread ? 1 : 0;
        if (options.trace)
          options.trace->move(world.steps(), {static_cast<std::size_t>(s.move.robot), s.move.from, s.move.to, s.move.action});
      } else if (s.kind == NoisyStep::Kind::would_collide) {
        ++result.would_collide;
        if (end_on_unsafe) {
          result.outcome = GridOutcome::collision;
          break;
        }
      } else if (s.kind == NoisyStep::Kind::would_separate) {
        ++result.would_separate;
        if (end_on_unsafe) {
          result.outcome = GridOutcome::separated;
          break;
        }
      }
    }
  } else if (!options.trace) {
    world.run(rng, options.max_steps);
  } else {
    GridMove m;
    while (world.steps() < options.max_steps && world.step(rng, &m))
      options.trace->move(world.steps(), {static_cast<std::size_t>(m.robot), m.from, m.to, m.action});
  }
  if (world.separated()) result.outcome = GridOutcome::separated;
  const bool ended_unsafe = result.outcome == GridOutcome::collision || result.outcome == GridOutcome::separated;
  if (result.outcome != GridOutcome::formed && !ended_unsafe)
    result.outcome = world.active().empty() ? settled(world, desired) : GridOutcome::capped;
  result.steps = world.steps();
  result.final_cells = world.positions();
  result.checked_moves = world.checked_moves();
  result.globally_checked_moves = world.globally_checked_moves();
  if (!world.separated() && !world.connected()) throw SimulationBug("grid simulator bug: the swarm is not connected at the end of a trial");
  if (options.trace) options.trace->end(to_string(result.outcome), result.steps, result.final_cells);
  return result;
}

}  // namespace swarmform::sim::grid
