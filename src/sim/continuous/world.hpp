#pragma once
// The ground truth of a continuous simulation: where every robot is, how fast it moves, and
// whether it is visibly executing an action. Controllers never see this directly; they get
// a SensorReading (sensor.hpp).
//
// Robot model: a point mass tracking a commanded velocity, dv/dt = k_v (v_cmd - v), with the
// command held constant between the robot's controller ticks and bounded to |v_cmd| <= v_max.
// For a constant command the motion has a closed form, so it is evaluated exactly at any time:
//   v(t) = c + (v0 - c) e^{-k_v tau},  p(t) = p0 + c tau + (v0 - c)(1 - e^{-k_v tau}) / k_v.
// Hence no integration error, and every robot can be asked where it is at any instant.
#include <vector>

#include "sim/continuous/neighbour_grid.hpp"
#include "sim/continuous/vec2.hpp"

namespace swarmform {

class World {
 public:
  World(std::vector<Vec2> start, double k_v, double v_max, double grid_cell);

  std::size_t size() const { return motion_.size(); }
  Vec2 position_at(std::size_t i, double t) const;
  Vec2 velocity_at(std::size_t i, double t) const;
  Vec2 command_of(std::size_t i) const { return motion_[i].command; }
  bool acting(std::size_t i) const { return acting_[i] != 0; }
  double v_max() const { return v_max_; }

  // From time t on, robot i tracks v_cmd (bounded to v_max) and shows `acting`.
  void set_command(std::size_t i, double t, Vec2 v_cmd, bool acting);
  // Restarts every robot's motion at t and rebuilds the neighbour index there.
  void rebase(double t);
  double index_time() const { return index_time_; }
  // Positions at index_time().
  const std::vector<Vec2>& indexed_positions() const { return indexed_; }

  // Calls f(j, offset) for every robot j != i within r of robot i at time t (t >= index_time()),
  // offset = p_j(t) - p_i(t).
  template <class F>
  void for_each_within(std::size_t i, double t, double r, F&& f) const {
    if (t == index_time_) {  // at a world step every position is already known
      const Vec2 p = indexed_[i];
      grid_.for_each_candidate(p, r, [&](std::uint32_t j) {
        if (j == i) return;
        const Vec2 d = indexed_[j] - p;
        if (norm2(d) <= r * r) f(static_cast<std::size_t>(j), d);
      });
      return;
    }
    const Vec2 p = position_at(i, t);
    // Since the index was built each robot moved at most v_max (t - index_time).
    const double drift = 2 * v_max_ * (t - index_time_);
    const double coarse = r + drift;
    const Vec2 pi = indexed_[i];
    // Robots that have not ticked since the index was built share one segment start, so
    // their decay factor is computed once (the same arithmetic as position_at: bit-equal).
    const double tau_indexed = t - index_time_;
    const double decay_indexed = decay_of(tau_indexed);
    grid_.for_each_candidate_point(pi, coarse, indexed_, [&](std::uint32_t j, Vec2 pj) {
      if (j == i) return;
      if (norm2(pj - pi) > coarse * coarse) return;
      const Motion& m = motion_[j];
      const Vec2 d = (m.t0 == index_time_ ? position_with(m, tau_indexed, decay_indexed) : position_at(j, t)) - p;
      if (norm2(d) <= r * r) f(static_cast<std::size_t>(j), d);
    });
  }
  // Calls f(i, j, squared distance) once for every pair within r (r <= grid_cell) at
  // index_time(), i and j in no particular order.
  template <class F>
  void for_each_pair_within_squared(double r, F&& f) const {
    grid_.for_each_pair(indexed_, r, [&](std::uint32_t i, std::uint32_t j, double d2) {
      f(static_cast<std::size_t>(i), static_cast<std::size_t>(j), d2);
    });
  }
  // Calls f(i, j, distance) once for every pair within r (r <= grid_cell) at index_time(),
  // i and j in no particular order.
  template <class F>
  void for_each_pair_within(double r, F&& f) const {
    grid_.for_each_pair(indexed_, r, [&](std::uint32_t i, std::uint32_t j, double d2) {
      f(static_cast<std::size_t>(i), static_cast<std::size_t>(j), std::sqrt(d2));
    });
  }

 private:
  struct Motion {
    double t0 = 0;
    Vec2 p0, v0, command;
  };
  // (1 - e^{-k_v tau}) / k_v.
  double decay_of(double tau) const;
  // The position tau after the segment start, given decay_of(tau).
  static Vec2 position_with(const Motion& m, double tau, double decay) {
    if (tau == 0) return m.p0;
    return m.p0 + tau * m.command + decay * (m.v0 - m.command);
  }
  std::vector<Motion> motion_;
  std::vector<unsigned char> acting_;
  std::vector<Vec2> indexed_;
  NeighbourGrid grid_;
  double index_time_ = 0;
  double k_v_, v_max_, grid_cell_;
};

}  // namespace swarmform
