#include "sim/continuous/world.hpp"

#include <cmath>

namespace swarmform {

World::World(std::vector<Vec2> start, double k_v, double v_max, double grid_cell)
    : k_v_(k_v), v_max_(v_max), grid_cell_(grid_cell) {
  motion_.resize(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) motion_[i].p0 = start[i];
  acting_.assign(start.size(), 0);
  rebase(0);
}

Vec2 World::position_at(std::size_t i, double t) const {
  const Motion& m = motion_[i];
  const double tau = t - m.t0;
  const double decay = -std::expm1(-k_v_ * tau) / k_v_;  // (1 - e^{-k tau}) / k
  return m.p0 + tau * m.command + decay * (m.v0 - m.command);
}

Vec2 World::velocity_at(std::size_t i, double t) const {
  const Motion& m = motion_[i];
  return m.command + std::exp(-k_v_ * (t - m.t0)) * (m.v0 - m.command);
}

void World::set_command(std::size_t i, double t, Vec2 v_cmd, bool acting) {
  Motion& m = motion_[i];
  const Vec2 p = position_at(i, t), v = velocity_at(i, t);
  m.t0 = t;
  m.p0 = p;
  m.v0 = v;
  m.command = clamp_length(v_cmd, v_max_);
  acting_[i] = acting ? 1 : 0;
}

void World::rebase(double t) {
  indexed_.resize(motion_.size());
  for (std::size_t i = 0; i < motion_.size(); ++i) {
    Motion& m = motion_[i];
    const Vec2 p = position_at(i, t), v = velocity_at(i, t);
    m.t0 = t;
    m.p0 = p;
    m.v0 = v;
    indexed_[i] = p;
  }
  index_time_ = t;
  grid_.build(indexed_, grid_cell_);
}

}  // namespace swarmform
