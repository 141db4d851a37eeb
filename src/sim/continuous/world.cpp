#include "sim/continuous/world.hpp"

#include <algorithm>
#include <cmath>

namespace swarmform::sim::continuous {

double MotionModel::largest_jump() const {
  // v <- alpha (c - v) with alpha = k_v h < 1 keeps |v| <= alpha |c| / (1 - alpha); a tick
  // moves by 1.5 |v| h.
  const double command = per_axis ? std::sqrt(2.0) * v_max : v_max;
  const double alpha = k_v * step;
  const double v = alpha * command / (1 - alpha);
  return 1.5 * v * step;
}

double MotionModel::speed_bound() const {
  // An interval of length L holds at most L / tick_min + 1 ticks.
  if (!stepped) return per_axis ? std::sqrt(2.0) * v_max : v_max;
  return largest_jump() * (1 / tick_min + 1 / world_step);
}

double MotionModel::displacement_bound(double L) const {
  if (!stepped) return speed_bound() * L;
  // At most floor(L / tick_min) + 1 ticks (the factor covers rounding in the tick times).
  return largest_jump() * (std::floor(L / tick_min * (1 + 1e-9)) + 1);
}

World::World(std::vector<Vec2> start, double k_v, double v_max, double grid_cell)
    : World(std::move(start), MotionModel{k_v, v_max}, grid_cell) {}

World::World(std::vector<Vec2> start, const MotionModel& model, double grid_cell)
    : model_(model), k_v_(model.k_v), v_max_(model.v_max), grid_cell_(grid_cell), stepped_(model.stepped) {
  if (model.per_axis || model.stepped) v_max_ = model.speed_bound();
  if (stepped_) {
    step_velocity_.assign(start.size(), Vec2{});
    step_command_.assign(start.size(), Vec2{});
  }
  motion_.resize(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) motion_[i].p0 = start[i];
  if (stepped_) held_ = start;
  acting_.assign(start.size(), 0);
  rebase(0);
}

namespace {

// (1 - e^{-x}) / x for x >= 0. Segments restart every world step, so x = k_v tau is usually
// small: there a Taylor series (terms to x^12; the first omitted term is below 2e-15 for
// x <= 0.5) is several times cheaper than expm1; elsewhere expm1.
double one_minus_exp_over_x(double x) {
  if (x > 0.5 || x < 0) return -std::expm1(-x) / x;
  // sum_{n>=0} (-x)^n / (n+1)!, by Horner.
  static constexpr double inv_fact[13] = {1.0,          1.0 / 2,       1.0 / 6,        1.0 / 24,      1.0 / 120,
                                          1.0 / 720,    1.0 / 5040,    1.0 / 40320,    1.0 / 362880,  1.0 / 3628800,
                                          1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800.0};
  double r = inv_fact[12];
  for (int n = 11; n >= 0; --n) r = inv_fact[n] - x * r;
  return r;
}

}  // namespace

double World::decay_of(double tau) const { return tau * one_minus_exp_over_x(k_v_ * tau); }

Vec2 World::position_at(std::size_t i, double t) const {
  const Motion& m = motion_[i];
  // Stepped: between its ticks a robot holds still (its segment has zero velocity and
  // command, so the exact formula gives p0 plus zeros).
  if (stepped_) return held_[i];
  const double tau = t - m.t0;
  if (tau == 0) return m.p0;
  return position_with(m, tau, decay_of(tau));
}

Vec2 World::velocity_at(std::size_t i, double t) const {
  if (stepped_) return step_velocity_[i];
  const Motion& m = motion_[i];
  return m.command + std::exp(-k_v_ * (t - m.t0)) * (m.v0 - m.command);
}

Vec2 World::bounded(Vec2 v_cmd) const {
  if (!model_.per_axis) return clamp_length(v_cmd, model_.v_max);
  return {std::clamp(v_cmd.x, -model_.v_max, model_.v_max), std::clamp(v_cmd.y, -model_.v_max, model_.v_max)};
}

void World::set_command(std::size_t i, double t, Vec2 v_cmd, bool acting) {
  Motion& m = motion_[i];
  if (stepped_) {
    // One update of the authors' particle: the robot jumps now and then holds still (a
    // segment with zero command and velocity is constant in the exact formula).
    const Vec2 c = bounded(v_cmd), p = position_at(i, t);
    const Vec2 a = model_.k_v * (c - step_velocity_[i]);
    const double h = model_.step;
    const Vec2 v = h * a;
    step_velocity_[i] = v;
    step_command_[i] = c;
    m.t0 = t;
    m.p0 = held_[i] = p + h * v + (0.5 * h * h) * a;
    m.v0 = m.command = Vec2{};
    set_acting(i, acting);
    return;
  }
  const Vec2 p = position_at(i, t), v = velocity_at(i, t);
  m.t0 = t;
  m.p0 = p;
  m.v0 = v;
  m.command = bounded(v_cmd);
  set_acting(i, acting);
}

void World::rebase(double t) {
  indexed_.resize(motion_.size());
  // Most robots have not ticked since the last rebase: their segments start together, so
  // the decay factors are computed once per distinct start (same arithmetic: bit-equal).
  const double tau_indexed = t - index_time_;
  if (stepped_) {  // every segment holds still (position_at)
    for (auto& m : motion_) m.t0 = t;
    indexed_ = held_;
  } else {
    const double decay_indexed = decay_of(tau_indexed), exp_indexed = std::exp(-k_v_ * tau_indexed);
    for (std::size_t i = 0; i < motion_.size(); ++i) {
      Motion& m = motion_[i];
      const bool shared = m.t0 == index_time_;
      const double tau = t - m.t0;
      const Vec2 p = tau == 0 ? m.p0 : position_with(m, tau, shared ? decay_indexed : decay_of(tau));
      const Vec2 v = m.command + (shared ? exp_indexed : std::exp(-k_v_ * tau)) * (m.v0 - m.command);
      m.t0 = t;
      m.p0 = p;
      m.v0 = v;
      indexed_[i] = p;
    }
  }
  index_time_ = t;
  if (pair_radius_ < 0) {
    grid_.build(indexed_, grid_cell_);
    return;
  }
  // A pair now within r was within r + 2 (D + S) when the lists were built, D the largest
  // displacement since and S the largest within max_step after now: rebuild before that can
  // exceed r + skin. The margin covers rounding in the distances.
  const double limit = pair_skin_ / 2 - step_displacement_ - 1e-9;
  for (std::size_t i = 0; i < indexed_.size(); ++i)
    if (norm2(indexed_[i] - pairs_built_at_[i]) > limit * limit) {
      build_pairs();
      break;
    }
}

void World::track_pairs(double r, double skin, double max_step) {
  pair_radius_ = r;
  pair_max_step_ = max_step;
  // The lists must outlast at least one step.
  // The largest displacement of a robot within max_step of a rebase: the speed bound times
  // max_step for the exact model; for the stepped one the ticks that fit in max_step times a
  // tick's largest jump, tighter than the speed bound (a bound over longer intervals).
  step_displacement_ = model_.displacement_bound(max_step);
  pair_skin_ = std::max(skin, 4 * step_displacement_ + 1e-6);
  build_pairs();
}

void World::build_pairs() {
  const double outer = pair_radius_ + pair_skin_;
  pairs_.clear();
  pair_grid_.build(indexed_, outer);
  pair_grid_.for_each_pair(indexed_, outer, [&](std::uint32_t i, std::uint32_t j, double) {
    pairs_.emplace_back(std::min(i, j), std::max(i, j));
  });
  const std::size_t n = indexed_.size();
  list_start_.assign(n + 1, 0);
  for (const auto& [i, j] : pairs_) {
    ++list_start_[i + 1];
    ++list_start_[j + 1];
  }
  for (std::size_t k = 0; k < n; ++k) list_start_[k + 1] += list_start_[k];
  list_.resize(list_start_[n]);
  fill_.assign(list_start_.begin(), list_start_.end() - 1);
  for (const auto& [i, j] : pairs_) {
    list_[fill_[i]++] = j;
    list_[fill_[j]++] = i;
  }
  // Each list in increasing index order (insertion sort: lists are short).
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t* a = list_.data() + list_start_[k];
    const std::size_t len = list_start_[k + 1] - list_start_[k];
    for (std::size_t x = 1; x < len; ++x) {
      const std::uint32_t v = a[x];
      std::size_t y = x;
      for (; y > 0 && a[y - 1] > v; --y) a[y] = a[y - 1];
      a[y] = v;
    }
  }
  pairs_built_at_ = indexed_;
  ++pairs_version_;
}

}  // namespace swarmform::sim::continuous
