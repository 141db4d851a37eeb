#include "sim/continuous/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/rotation.hpp"
#include "sim/continuous/formed_check.hpp"
#include "sim/continuous/pattern_controller.hpp"
#include "support/huge_pages.hpp"

namespace swarmform::sim::continuous {

using rules::RuleSet;

const char* to_string(SimOutcome o) {
  switch (o) {
    case SimOutcome::running: return "running";
    case SimOutcome::formed: return "formed";
    case SimOutcome::separated: return "separated";
    case SimOutcome::collision: return "collision";
    case SimOutcome::time_limit: return "time_limit";
  }
  return "?";
}

namespace {

std::vector<std::unique_ptr<Controller>> pattern_controllers(const SimConfig& c, const std::shared_ptr<const RuleSet>& rules,
                                                             std::size_t n,
                                                             const std::shared_ptr<const rules::Policy>& policy) {
  std::vector<std::unique_ptr<Controller>> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(std::make_unique<PatternController>(rules, c, policy));
  return out;
}

}  // namespace

MotionModel motion_model(const SimConfig& c) {
  MotionModel m;
  m.k_v = c.k_v;
  m.v_max = c.v_max;
  m.per_axis = c.saturation == "per_axis";
  m.stepped = c.dynamics == "stepped";
  m.step = 1.0 / c.controller_rate_hz;
  // The shortest period a robot's clock can draw (rate spread, then jitter).
  m.tick_min = (1.0 - c.controller_jitter) / (c.controller_rate_hz * (1.0 + c.controller_rate_spread));
  m.world_step = c.dt;
  return m;
}

Simulation::Simulation(const SimConfig& config, std::shared_ptr<const RuleSet> rules, std::vector<Vec2> start,
                       std::uint64_t seed, std::shared_ptr<const rules::Policy> policy)
    : Simulation(config, rules, start, seed, pattern_controllers(config, rules, start.size(), policy)) {}

Simulation::Simulation(const SimConfig& config, std::shared_ptr<const RuleSet> rules, std::vector<Vec2> start,
                       std::uint64_t seed, std::vector<std::unique_ptr<Controller>> controllers)
    : config_(config),
      rules_(std::move(rules)),
      world_(std::move(start), motion_model(config), config.rho_sensor + 2 * motion_model(config).speed_bound() * config.dt),
      sensor_(config.rho_sensor),
      controllers_(std::move(controllers)) {
  Rng master(seed);
  const std::size_t n = world_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double rate = config_.controller_rate_hz * (1 + config_.controller_rate_spread * master.uniform(-1, 1));
    period_.push_back(1.0 / rate);
    clock_rng_.emplace_back(master.next());
    controllers_[i]->init(master.next(), 0.0);
    ticks_.push({master.uniform(0, period_[i]), static_cast<std::uint32_t>(i)});
  }
  // The sensing errors draw from streams of their own (never from `master`), so a trial
  // without noise is the same trial bit for bit.
  noise_ = {config_.noise_range_sd, config_.noise_bearing_sd_deg, config_.noise_miss_probability,
            config_.noise_acting_flip_probability};
  if (noise_.any())
    for (std::size_t i = 0; i < n; ++i) noise_rng_.emplace_back(noise_seed(seed, i));
  stats_.min_distance = std::numeric_limits<double>::infinity();
  if (config_.forensics_window > 0) {
    const std::size_t slots = static_cast<std::size_t>(std::ceil(config_.forensics_window / config_.dt - 1e-9)) + 1;
    history_time_.assign(slots, 0.0);
    history_positions_ = support::large_vector<Vec2>(slots * n);
    history_acting_ = support::large_vector<unsigned char>(slots * n);
  }
  // Sensing queries and the world steps' pair pass use neighbour lists; ticks come at most
  // dt after a world step. 0.3 m of skin lasts at least 5 steps at v_max = 1 m/s, dt = 0.02 s.
  world_.track_pairs(config_.rho_sensor, 0.3, config_.dt * (1 + 1e-9));
  world_step(0.0);
}

double Simulation::next_period(std::uint32_t robot) {
  return period_[robot] * (1 + config_.controller_jitter * clock_rng_[robot].uniform(-1, 1));
}

SimFrame Simulation::frame() const {
  SimFrame f;
  f.time = now_;
  for (std::size_t i = 0; i < world_.size(); ++i) {
    f.positions.push_back(world_.position_at(i, now_));
    f.acting.push_back(world_.acting(i) ? 1 : 0);
    f.states.push_back(sensor_.state_of(world_, i, now_));
  }
  return f;
}

bool Simulation::states_formed_now() const {
  for (std::size_t i = 0; i < world_.size(); ++i)
    if (world_.acting(i)) return false;
  for (std::size_t i = 0; i < world_.size(); ++i)
    if (!rules_->is_desired(sensor_.state_of(world_, i, now_))) return false;
  return true;
}

bool Simulation::positions_formed_now() const {
  if (rules_->no_north()) {
    const auto positions = world_.indexed_positions();
    for (const auto& p : core::distinct_turns(*pattern_))
      if (positions_are_pattern(positions, config_.rho_des, p, config_.formed_tolerance)) return true;
    return false;
  }
  return positions_are_pattern(world_.indexed_positions(), config_.rho_des, *pattern_, config_.formed_tolerance);
}

void Simulation::set_headings(std::vector<int> headings) {
  if (!headings.empty() && !rules_->no_north()) throw std::invalid_argument("sim: robot headings need rules without North");
  if (!headings.empty() && headings.size() != world_.size()) throw std::invalid_argument("sim: one heading per robot");
  for (int& h : headings) h = ((h % 4) + 4) % 4;
  headings_ = std::move(headings);
}

void Simulation::end(SimOutcome outcome, double t) {
  if (stats_.outcome != SimOutcome::running) return;
  stats_.outcome = outcome;
  stats_.end_time = t;
  ended_ = true;
}

void Simulation::world_step(double t) {
  now_ = t;
  world_.rebase(t);
  // Smallest distance, collisions and the sensing graph's components in one pass over the
  // listed pairs (world.hpp: they include every pair within sensing range). The square root
  // is taken of the smallest squared distance only (sqrt is monotone and correctly rounded:
  // the same value as the smallest root). The components can only change when the set of
  // pairs within range does: each listed pair's "within" flag is kept, and the union-find
  // runs only when a flag flipped or the list was rebuilt. Once the outcome is decided (runs
  // that go on past their end) the components cannot change it and are not computed.
  const double r2 = config_.rho_sensor * config_.rho_sensor;
  const auto& pairs = world_.listed_pairs();
  // Only a link that broke can split the sensing graph: links that formed can only join
  // parts, so while it is in one piece (components_.count == 1) they need no union-find. After
  // a rebuild of the list every flag starts again, so the union-find runs then.
  bool changed = false;
  if (world_.pairs_version() != within_version_) {
    within_version_ = world_.pairs_version();
    within_.assign(pairs.size(), 0);
    changed = true;
  }
  double nearest2 = std::numeric_limits<double>::infinity();
  const std::vector<Vec2>& p = world_.indexed_positions();
  unsigned char broke = 0, formed = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const double d2 = norm2(p[pairs[k].second] - p[pairs[k].first]);
    const unsigned char within = d2 <= r2 ? 1 : 0;
    if (within) nearest2 = std::min(nearest2, d2);
    broke |= within_[k] & (within ^ 1);
    formed |= within & (within_[k] ^ 1);
    within_[k] = within;
  }
  changed = changed || broke || (formed && components_.count != 1);
  const bool decided = stats_.outcome != SimOutcome::running;
  if (!decided && changed) {
    components_.reset(world_.size());
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (within_[k]) components_.join(pairs[k].first, pairs[k].second);
  }
  const double nearest = std::sqrt(nearest2);
  stats_.min_distance = std::min(stats_.min_distance, nearest);
  if (nearest < config_.collision_radius) end(SimOutcome::collision, t);
  // With separation_check_interval, a split ends the trial only if it is there at a check (at
  // multiples of the interval), as in the authors' simulator; the components are kept up to
  // date at every step all the same.
  bool check_separation = true;
  if (config_.separation_check_interval > 0) {
    check_separation = t + 1e-9 >= (separation_checks_ + 1) * config_.separation_check_interval;
    if (check_separation) separation_checks_ = std::floor((t + 1e-9) / config_.separation_check_interval);
  }
  if (!decided && check_separation && components_.count > 1 && stats_.outcome == SimOutcome::running) {
    if (!history_time_.empty()) stats_.separation = separation_record(t);
    end(SimOutcome::separated, t);
  }
  if (!history_time_.empty() && !decided) record_step(t);
  if (stats_.outcome == SimOutcome::running) {
    // Two criteria (docs/sim.md, "Formed means formed"): the sensed states (every robot in a
    // desired state, none acting) and, on top, the positions (the pattern within
    // formed_tolerance). Each must hold for t_settle; the trial ends on the configured one.
    const bool states = states_formed_now();
    if (states) {
      if (states_since_ < 0) states_since_ = t;
      if (stats_.states_formed_time < 0 && t - states_since_ >= config_.t_settle - 1e-9)
        stats_.states_formed_time = states_since_;
    } else {
      states_since_ = -1;
    }
    const bool by_positions = config_.formed_criterion == "positions" && pattern_;
    const bool formed = states && (!by_positions || positions_formed_now());
    if (formed) {
      if (formed_since_ < 0) formed_since_ = t;
      if (t - formed_since_ >= config_.t_settle - 1e-9) {
        stats_.formed_time = formed_since_;
        end(SimOutcome::formed, t);
      }
    } else {
      formed_since_ = -1;
    }
  }
  if (frame_sink_ && t >= next_frame_ - 1e-9) {
    emit_frame();
    next_frame_ += config_.frame_interval;
  }
  if (t >= config_.time_limit - 1e-9) end(SimOutcome::time_limit, t);
}

void Simulation::record_step(double t) {
  const std::size_t n = world_.size();
  history_time_[history_next_] = t;
  std::copy(world_.indexed_positions().begin(), world_.indexed_positions().end(),
            history_positions_.begin() + static_cast<std::ptrdiff_t>(history_next_ * n));
  std::copy(world_.acting_flags().begin(), world_.acting_flags().end(),
            history_acting_.begin() + static_cast<std::ptrdiff_t>(history_next_ * n));
  history_next_ = (history_next_ + 1) % history_time_.size();
  history_size_ = std::min(history_size_ + 1, history_time_.size());
}

SeparationRecord Simulation::separation_record(double t) {
  SeparationRecord r;
  r.time = t;
  const std::vector<Vec2>& p = world_.indexed_positions();
  // The previous step's positions (the break happened since).
  const std::size_t n = world_.size();
  const Vec2* before = history_size_ > 0 ? history_positions_.data() + history_slot_back(1) * n : nullptr;
  const double range2 = config_.rho_sensor * config_.rho_sensor;
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  for (const auto& [i, j] : world_.listed_pairs()) {
    if (components_.find(i) == components_.find(j)) continue;
    const double now2 = norm2(p[j] - p[i]);
    if (before && norm2(before[j] - before[i]) > range2) continue;
    if (now2 < best) {
      best = now2;
      r.robot_a = i;
      r.robot_b = j;
      found = true;
    }
  }
  if (!found) {  // no history: the nearest pair across the parts
    for (std::uint32_t i = 0; i < world_.size(); ++i)
      for (std::uint32_t j = i + 1; j < world_.size(); ++j)
        if (components_.find(i) != components_.find(j) && norm2(p[j] - p[i]) < best) {
          best = norm2(p[j] - p[i]);
          r.robot_a = i;
          r.robot_b = j;
        }
  }
  std::vector<unsigned char> acted(world_.size(), 0);
  for (std::size_t k = history_size_; k > 0; --k) {  // oldest first
    const std::size_t slot = history_slot_back(k);
    const Vec2* positions = history_positions_.data() + slot * n;
    const unsigned char* acting = history_acting_.data() + slot * n;
    r.history_time.push_back(history_time_[slot]);
    r.history_length.push_back(norm(positions[r.robot_b] - positions[r.robot_a]));
    for (std::size_t i = 0; i < n; ++i) acted[i] |= acting[i];
  }
  r.history_time.push_back(t);
  r.history_length.push_back(norm(p[r.robot_b] - p[r.robot_a]));
  for (std::uint32_t i = 0; i < world_.size(); ++i) {
    if (world_.acting(i)) {
      r.acting_at_break.push_back(i);
      acted[i] = 1;
    }
    if (acted[i]) r.acted_in_window.push_back(i);
    if (components_.find(i) == components_.find(r.robot_a)) r.part_of_a.push_back(i);
  }
  return r;
}

void Simulation::controller_tick(std::uint32_t robot, double t) {
  now_ = t;
  sensor_.read_into(world_, robot, t, reading_);
  // What the robot senses, with its errors; the ground truth below and in world_step reads
  // world_ and sensor_.state_of, never reading_.
  if (!noise_rng_.empty()) apply_sensor_noise(noise_, noise_rng_[robot], reading_);
  const int heading = headings_.empty() ? 0 : headings_[robot];
  if (heading != 0) {
    // The robot's own frame: every offset turned back by its heading, binned again.
    for (auto& n : reading_.neighbours) {
      n.offset = turned(n.offset, -heading);
      n.sector = sector_of(n.offset);
    }
    reading_.odometry = turned(reading_.odometry, -heading);
    finish_reading(reading_);
  }
  ControlEvent event = ControlEvent::none;
  ActuatorCommand cmd = controllers_[robot]->control_step(reading_, &event);
  if (heading != 0) cmd.velocity = turned(cmd.velocity, heading);
  world_.set_command(robot, t, cmd.velocity, cmd.acting);
  ++stats_.controller_ticks;
  if (event == ControlEvent::action_started) {
    ++stats_.actions_started;
    if (world_.acting_count() > (world_.acting(robot) ? 1u : 0u)) ++stats_.actions_concurrent;
  }
  if (event == ControlEvent::action_completed) ++stats_.actions_completed;
  if (event == ControlEvent::action_interrupted) ++stats_.actions_interrupted;
}

void Simulation::advance_to(double t_end) {
  const bool limit_reached_before = stats_.outcome == SimOutcome::time_limit;
  if (limit_reached_before) return;
  while (true) {
    if (ended_ && (stop_at_end_ || stats_.outcome == SimOutcome::time_limit)) return;
    if (step_index_ * config_.dt >= config_.time_limit - 1e-9) return;
    const double t_step = static_cast<double>(step_index_ + 1) * config_.dt;
    const Tick tick = ticks_.top();
    if (t_step <= tick.time) {
      if (t_step > t_end) return;
      ++step_index_;
      world_step(t_step);
    } else {
      if (tick.time > t_end) return;
      controller_tick(tick.robot, tick.time);
      ticks_.replace_top({tick.time + next_period(tick.robot), tick.robot});
    }
  }
}

void Simulation::emit_frame() {
  if (now_ == last_frame_time_) return;
  last_frame_time_ = now_;
  frame_sink_(frame());
}

void Simulation::set_frame_sink(std::function<void(const SimFrame&)> sink) {
  frame_sink_ = std::move(sink);
  if (!frame_sink_) return;
  emit_frame();
  next_frame_ = now_ + config_.frame_interval;
}

SimOutcome Simulation::run() {
  advance_to(std::numeric_limits<double>::infinity());
  if (frame_sink_) emit_frame();
  return stats_.outcome;
}

}  // namespace swarmform::sim::continuous
