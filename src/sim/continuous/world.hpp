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
//
// The stepped model (MotionModel::stepped) is the authors' particle agent instead: at each
// of the robot's ticks, with h its fixed step, a = k_v (v_cmd - v), v <- a h and
// p <- p + v h + a h^2 / 2; between ticks the robot stays where it is.
#include <utility>
#include <vector>

#include "sim/continuous/neighbour_grid.hpp"
#include "sim/continuous/vec2.hpp"

namespace swarmform::sim::continuous {

struct MotionModel {
  double k_v = 15;           // 1/s
  double v_max = 1;          // m/s, bound of the command (its length, or each axis)
  bool per_axis = false;     // bound each axis instead of the length
  bool stepped = false;      // the stepped update instead of the exact solution
  double step = 0;           // s, h of the stepped update
  double tick_min = 0;       // s, shortest time between two ticks of a robot (stepped)
  double world_step = 0.02;  // s, the shortest interval the neighbour lists are checked over
  // An upper bound on any robot's displacement over an interval of at least world_step,
  // divided by the interval: the speed the neighbour lists rely on.
  double speed_bound() const;
  // An upper bound on any robot's displacement over any interval of length at most L
  // (stepped: the ticks such an interval can hold times the largest jump of one tick).
  double displacement_bound(double L) const;
  // Stepped: the largest move of one tick.
  double largest_jump() const;
};

class World {
 public:
  World(std::vector<Vec2> start, double k_v, double v_max, double grid_cell);
  World(std::vector<Vec2> start, const MotionModel& model, double grid_cell);

  std::size_t size() const { return motion_.size(); }
  Vec2 position_at(std::size_t i, double t) const;
  Vec2 velocity_at(std::size_t i, double t) const;
  Vec2 command_of(std::size_t i) const { return stepped_ ? step_command_[i] : motion_[i].command; }
  bool acting(std::size_t i) const { return acting_[i] != 0; }
  // One flag per robot (1: acting), and how many are set.
  const std::vector<unsigned char>& acting_flags() const { return acting_; }
  std::size_t acting_count() const { return acting_count_; }
  // The speed bound the neighbour lists use (v_max for the exact model).
  double v_max() const { return v_max_; }

  // From time t on, robot i tracks v_cmd (bounded to v_max) and shows `acting`.
  void set_command(std::size_t i, double t, Vec2 v_cmd, bool acting);
  // Restarts every robot's motion at t and rebuilds the neighbour index there.
  void rebase(double t);
  double index_time() const { return index_time_; }
  // Positions at index_time().
  const std::vector<Vec2>& indexed_positions() const { return indexed_; }

  // Calls f(j, offset) for every robot j != i within r of robot i at time t (t >= index_time()),
  // offset = p_j(t) - p_i(t). With track_pairs(r, ...) on, j comes in increasing index order
  // (as a plain scan would give them), from the neighbour lists.
  template <class F>
  void for_each_within(std::size_t i, double t, double r, F&& f) const {
    for_each_within(i, t, r, t == index_time_ ? indexed_[i] : position_at(i, t), f);
  }
  // The same given p_i = position_at(i, t).
  template <class F>
  void for_each_within(std::size_t i, double t, double r, Vec2 p_i, F&& f) const {
    if (r == pair_radius_) {
      const double r2 = r * r;
      if (t == index_time_) {  // at a world step every position is already known
        const Vec2 p = indexed_[i];
        for (std::uint32_t k = list_start_[i]; k < list_start_[i + 1]; ++k) {
          const std::uint32_t j = list_[k];
          const Vec2 d = indexed_[j] - p;
          if (norm2(d) <= r2) f(static_cast<std::size_t>(j), d);
        }
        return;
      }
      const Vec2 p = p_i;
      if (stepped_ && tau_indexed_ok(t)) {  // robots hold still between their ticks
        for (std::uint32_t k = list_start_[i]; k < list_start_[i + 1]; ++k) {
          const std::uint32_t j = list_[k];
          const Vec2 d = held_[j] - p;
          if (norm2(d) <= r2) f(static_cast<std::size_t>(j), d);
        }
        return;
      }
      // Robots that have not ticked since the last rebase share one segment start, so their
      // decay factor is computed once (the same arithmetic as position_at: bit-equal).
      const double tau_indexed = t - index_time_;
      const double decay_indexed = decay_of(tau_indexed);
      auto visit = [&](std::uint32_t j) {
        const Motion& m = motion_[j];
        const Vec2 d = (m.t0 == index_time_ ? position_with(m, tau_indexed, decay_indexed) : position_at(j, t)) - p;
        if (norm2(d) <= r2) f(static_cast<std::size_t>(j), d);
      };
      if (tau_indexed <= pair_max_step_) {
        for (std::uint32_t k = list_start_[i]; k < list_start_[i + 1]; ++k) visit(list_[k]);
      } else {  // beyond what the lists are valid for (not reached by Simulation): scan all
        for (std::uint32_t j = 0; j < motion_.size(); ++j)
          if (j != i) visit(j);
      }
      return;
    }
    if (t == index_time_) {
      const Vec2 p = indexed_[i];
      grid_.for_each_candidate(p, r, [&](std::uint32_t j) {
        if (j == i) return;
        const Vec2 d = indexed_[j] - p;
        if (norm2(d) <= r * r) f(static_cast<std::size_t>(j), d);
      });
      return;
    }
    const Vec2 p = p_i;
    // Since the index was built each robot moved at most v_max (t - index_time).
    const double drift = 2 * v_max_ * (t - index_time_);
    const double coarse = r + drift;
    const Vec2 pi = indexed_[i];
    grid_.for_each_candidate_point(pi, coarse, indexed_, [&](std::uint32_t j, Vec2 pj) {
      if (j == i) return;
      if (norm2(pj - pi) > coarse * coarse) return;
      const Vec2 d = position_at(j, t) - p;
      if (norm2(d) <= r * r) f(static_cast<std::size_t>(j), d);
    });
  }
  // Calls f(i, j, squared distance) once for every pair within r (r <= grid_cell) at
  // index_time(), i and j in no particular order. With track_pairs(r, ...) on, from the pair
  // list.
  template <class F>
  void for_each_pair_within_squared(double r, F&& f) const {
    if (r == pair_radius_) {
      const double r2 = r * r;
      for (const auto& [i, j] : pairs_) {
        const double d2 = norm2(indexed_[j] - indexed_[i]);
        if (d2 <= r2) f(static_cast<std::size_t>(i), static_cast<std::size_t>(j), d2);
      }
      return;
    }
    if (pair_radius_ >= 0) {  // the grid is not kept up to date then: plain scan
      const double r2 = r * r;
      for (std::size_t i = 0; i < indexed_.size(); ++i)
        for (std::size_t j = i + 1; j < indexed_.size(); ++j) {
          const double d2 = norm2(indexed_[j] - indexed_[i]);
          if (d2 <= r2) f(i, j, d2);
        }
      return;
    }
    grid_.for_each_pair(indexed_, r, [&](std::uint32_t i, std::uint32_t j, double d2) {
      f(static_cast<std::size_t>(i), static_cast<std::size_t>(j), d2);
    });
  }
  // Calls f(i, j, distance) once for every pair within r (r <= grid_cell) at index_time().
  template <class F>
  void for_each_pair_within(double r, F&& f) const {
    for_each_pair_within_squared(r, [&](std::size_t i, std::size_t j, double d2) { f(i, j, std::sqrt(d2)); });
  }
  // From now on keep neighbour lists (Verlet lists) for queries of radius r: the pairs within
  // r + skin when the lists were built, rebuilt at a rebase once a robot could have brought a
  // pair from beyond r + skin to within r before max_step after it. Since no robot is faster
  // than v_max, they then hold every pair within r at any time up to max_step after a rebase.
  // Replaces the grid for that radius.
  void track_pairs(double r, double skin, double max_step);
  // The pair list (i < j) of track_pairs, and a number that changes whenever it is rebuilt.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& listed_pairs() const { return pairs_; }
  std::uint64_t pairs_version() const { return pairs_version_; }

 private:
  struct Motion {
    double t0 = 0;
    Vec2 p0, v0, command;
  };
  bool tau_indexed_ok(double t) const { return t - index_time_ <= pair_max_step_; }
  // (1 - e^{-k_v tau}) / k_v.
  double decay_of(double tau) const;
  // The position tau after the segment start, given decay_of(tau).
  static Vec2 position_with(const Motion& m, double tau, double decay) {
    if (tau == 0) return m.p0;
    return m.p0 + tau * m.command + decay * (m.v0 - m.command);
  }
  std::vector<Motion> motion_;
  std::vector<unsigned char> acting_;
  std::size_t acting_count_ = 0;
  void set_acting(std::size_t i, bool acting) {
    const unsigned char a = acting ? 1 : 0;
    acting_count_ += a;
    acting_count_ -= acting_[i];
    acting_[i] = a;
  }
  std::vector<Vec2> indexed_;
  NeighbourGrid grid_;
  // Pair (Verlet) lists for one radius, see track_pairs.
  double pair_radius_ = -1, pair_skin_ = 0, pair_max_step_ = 0;
  double step_displacement_ = 0;  // a robot's largest displacement within pair_max_step_
  std::uint64_t pairs_version_ = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;  // i < j
  std::vector<std::uint32_t> list_start_, list_;  // per robot its list candidates, by index
  std::vector<Vec2> pairs_built_at_;  // positions when pairs_ was built
  NeighbourGrid pair_grid_;
  std::vector<std::uint32_t> fill_;  // build_pairs' scratch
  void build_pairs();
  double index_time_ = 0;
  MotionModel model_;
  double k_v_, v_max_, grid_cell_;
  bool stepped_ = false;
  std::vector<Vec2> step_velocity_, step_command_;  // stepped model: v and the last command
  std::vector<Vec2> held_;  // stepped model: where each robot holds still (its segment's p0)
  Vec2 bounded(Vec2 v_cmd) const;
};

}  // namespace swarmform::sim::continuous
