#include "sim/continuous/alignment_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/continuous/sensor.hpp"
#include "sim/continuous/sim_config.hpp"

namespace swarmform::sim::continuous {

RadialLaw::RadialLaw(double k_r, double k_a, double rho_des) : k_r_(k_r), k_a_(k_a) {
  // v_r(rho_des) = 0  <=>  sigmoid(k_a (rho_des - rho_s)) = k_r / rho_des.
  const double sigma = k_r / rho_des;
  saturated_ = sigma >= 1.0 - 1e-12;
  rho_s_ = saturated_ ? -std::numeric_limits<double>::infinity()
                      : rho_des - std::log(sigma / (1.0 - sigma)) / k_a;
}

double RadialLaw::speed(double rho) const {
  const double attraction = saturated_ ? 1.0 : 1.0 / (1.0 + std::exp(-k_a_ * (rho - rho_s_)));
  return -k_r_ / rho + attraction;
}

AlignmentLaw::AlignmentLaw(const SimConfig& c)
    : cardinal_(c.k_r, c.k_a, c.rho_des),
      diagonal_(c.k_r, c.k_a, std::numbers::sqrt2 * c.rho_des),
      v_b_(c.v_b),
      rho_nearest_(c.rho_align_nearest),
      state_set_(c.alignment_set == "state"),
      mean_(c.alignment_mean),
      overflow_(c.state_north_overflow),
      rho_far_(c.rho_align_far),
      rho_sensor_(c.rho_sensor),
      barrier_gain_(c.range_barrier_gain),
      barrier_start_(c.range_barrier_start) {
  bool seen[4] = {false, false, false, false};
  for (double deg : c.beta_des_deg) {
    beta_des_.push_back(deg * std::numbers::pi / 180.0);
    beta_diagonal_.push_back(deg == 45 || deg == 135);
    seen[static_cast<int>(deg / 45)] = true;
  }
  all_bearings_ = seen[0] && seen[1] && seen[2] && seen[3];
  // 2 beta = 0, 90, 180, 270 degrees.
  const double s2[4] = {0, 1, 0, -1}, c2[4] = {1, 0, -1, 0};
  for (int k = 0; k < 4; ++k) {
    sin2_[k] = s2[k];
    cos2_[k] = c2[k];
  }
}

double AlignmentLaw::closest_bearing(double bearing, bool* diagonal) const {
  double best = beta_des_[0], best_gap = 10;
  bool best_diagonal = beta_diagonal_[0];
  for (std::size_t k = 0; k < beta_des_.size(); ++k) {
    // Angular gap modulo pi, in [0, pi/2].
    double gap = std::fmod(std::abs(bearing - beta_des_[k]), std::numbers::pi);
    if (gap > std::numbers::pi / 2) gap = std::numbers::pi - gap;
    if (gap < best_gap - 1e-12) {
      best_gap = gap;
      best = beta_des_[k];
      best_diagonal = beta_diagonal_[k];
    }
  }
  if (diagonal) *diagonal = best_diagonal;
  return best;
}

inline Vec2 AlignmentLaw::term_with(Vec2 offset, double rho, int k) const {
  const double s = offset.x / rho, c = offset.y / rho;  // sin, cos of the bearing
  double v_r = (k % 2 == 1 ? diagonal_ : cardinal_).speed(rho);
  // The range barrier (a safeguard, docs/sim.md): stronger attraction near the sensing range.
  if (barrier_gain_ > 0 && rho > barrier_start_)
    v_r += barrier_gain_ * (rho - barrier_start_) / std::max(rho_sensor_ - rho, 1e-6);
  // u(2b - beta) via angle differences: sin(2b - beta), cos(2b - beta).
  const double sin_m = sin2_[k] * c - cos2_[k] * s, cos_m = cos2_[k] * c + sin2_[k] * s;
  return {(v_r + v_b_) * s - v_b_ * sin_m, (v_r + v_b_) * c - v_b_ * cos_m};
}

Vec2 AlignmentLaw::term(Vec2 offset) const {
  const double rho = norm(offset);
  if (rho <= 0) return {};
  const double beta = std::atan2(offset.x, offset.y);
  const double b = closest_bearing(beta, nullptr);
  const int k = static_cast<int>(std::lround(b / (std::numbers::pi / 4))) % 4;
  return term_with(offset, rho, k);
}

Vec2 AlignmentLaw::term(Vec2 offset, double rho, int sector) const {
  if (rho <= 0) return {};
  if (!all_bearings_) return term(offset);
  return term_with(offset, rho, sector % 4);  // sector k is centred on 45k degrees
}

Vec2 AlignmentLaw::command(const std::vector<SensedNeighbour>& neighbours) const {
  if (neighbours.empty()) return {};
  std::size_t closest = 0;
  for (std::size_t k = 1; k < neighbours.size(); ++k)
    if (neighbours[k].distance < neighbours[closest].distance) closest = k;
  const auto& c = neighbours[closest];
  if (c.distance < rho_nearest_) return term(c.offset, c.distance, c.sector);
  Vec2 v;
  if (all_bearings_) {  // term(n.offset, n.distance, n.sector), inlined
    for (auto& n : neighbours)
      v += n.distance > 0 ? term_with(n.offset, n.distance, n.sector % 4) : Vec2{};
    return v;
  }
  for (auto& n : neighbours) v += term(n.offset, n.distance, n.sector);
  return v;
}

Vec2 AlignmentLaw::command(const SensorReading& r) const {
  if (rho_far_ > 0 && !r.neighbours.empty()) {
    std::size_t farthest = 0;
    for (std::size_t k = 1; k < r.neighbours.size(); ++k)
      if (r.neighbours[k].distance > r.neighbours[farthest].distance) farthest = k;
    const auto& f = r.neighbours[farthest];
    bool near_one = false;
    for (auto& n : r.neighbours) near_one = near_one || n.distance < rho_nearest_;
    if (f.distance > rho_far_ && !near_one) return term(f.offset, f.distance, f.sector);
  }
  if (!state_set_ && !mean_) {
    // command(neighbours) without its search for the closest unless it matters: that one
    // alone counts only when nearer than rho_align_nearest, and the reading has the
    // smallest distance.
    if (r.neighbours.empty()) return {};
    if (r.nearest_distance < rho_nearest_) return command(r.neighbours);
    Vec2 v;
    if (all_bearings_) {
      for (auto& n : r.neighbours) v += n.distance > 0 ? term_with(n.offset, n.distance, n.sector % 4) : Vec2{};
      return v;
    }
    for (auto& n : r.neighbours) v += term(n.offset, n.distance, n.sector);
    return v;
  }
  if (r.neighbours.empty()) return {};
  std::size_t closest = 0;
  for (std::size_t k = 1; k < r.neighbours.size(); ++k)
    if (r.neighbours[k].distance < r.neighbours[closest].distance) closest = k;
  const auto& c = r.neighbours[closest];
  if (c.distance < rho_nearest_) return term(c.offset, c.distance, c.sector);
  Vec2 v;
  int count = 0;
  auto add = [&](const SensedNeighbour& n) {
    if (n.distance <= 0) return;
    // term(n.offset, n.distance, n.sector), inlined where the sector gives the bearing.
    v += all_bearings_ ? term_with(n.offset, n.distance, n.sector % 4) : term(n.offset);
    ++count;
  };
  if (state_set_) {
    for (int k : r.nearest)
      if (k >= 0) add(r.neighbours[static_cast<std::size_t>(k)]);
    if (overflow_)
      for (std::size_t i = 0; i < r.neighbours.size(); ++i)
        if (north_overflow(r, i)) add(r.neighbours[i]);
  } else {
    for (auto& n : r.neighbours) add(n);
  }
  if (mean_ && count > 0) v = (1.0 / count) * v;
  return v;
}

Vec2 AlignmentLaw::command(const std::vector<Vec2>& offsets) const {
  if (offsets.empty()) return {};
  std::size_t closest = 0;
  for (std::size_t k = 1; k < offsets.size(); ++k)
    if (norm2(offsets[k]) < norm2(offsets[closest])) closest = k;
  if (norm(offsets[closest]) < rho_nearest_) return term(offsets[closest]);
  Vec2 v;
  for (auto o : offsets) v += term(o);
  return v;
}

}  // namespace swarmform::sim::continuous
