#pragma once
// The attraction-repulsion and bearing alignment law of the paper (section 7, docs/method.md §9).
//
// Per neighbour j at distance rho and bearing beta (clockwise from North):
//   v += (v_r + v_b) u(beta) - v_b u(2 beta_des - beta),   u(b) = (sin b, cos b) = (East, North)
//   v_r = -k_r / rho + 1 / (1 + exp(-k_a (rho - rho_s))),  rho_s such that v_r(rho_des) = 0
// The paper writes the same law with x North, y East (cos for x); in our frame (x East) the
// East component takes sin and the North component cos, which is the same geometric law.
// beta_des is the allowed bearing closest to beta modulo pi; rho_des is sqrt(2) times larger
// on the diagonals. The sum runs over all sensed neighbours unless the closest is nearer
// than rho_align_nearest (the paper's rho_safe): then only that one counts. Two switches
// give the authors' simulator's reading instead: alignment_set "state" uses only the nearest
// robot of each sector (with state_north_overflow, also the N sector's robots west of North,
// as the authors' template does), alignment_mean divides the sum by the number of terms. A safeguard
// beyond the paper, the range barrier, adds range_barrier_gain (rho - start) / (rho_sensor - rho)
// to v_r beyond range_barrier_start.
#include <vector>

#include "sim/continuous/vec2.hpp"

namespace swarmform::sim::continuous {

struct SimConfig;
struct SensedNeighbour;
struct SensorReading;

// v_r as a function of distance, for one desired distance.
class RadialLaw {
 public:
  RadialLaw(double k_r, double k_a, double rho_des);
  double speed(double rho) const;
  double rho_shift() const { return rho_s_; }   // -inf when the sigmoid is saturated
  bool saturated() const { return saturated_; }  // k_r == rho_des: v_r = 1 - k_r / rho

 private:
  double k_r_, k_a_, rho_s_;
  bool saturated_;
};

class AlignmentLaw {
 public:
  explicit AlignmentLaw(const SimConfig& config);
  // The commanded velocity from neighbour offsets (relative positions, any order).
  Vec2 command(const std::vector<Vec2>& offsets) const;
  // The same from a sensor reading's neighbours (uses their sectors; no trigonometry).
  Vec2 command(const std::vector<SensedNeighbour>& neighbours) const;
  // The command for a reading, with the configured alignment set and averaging.
  Vec2 command(const SensorReading& reading) const;
  // One neighbour's term.
  Vec2 term(Vec2 offset) const;
  Vec2 term(Vec2 offset, double rho, int sector) const;
  // The allowed bearing (radians) closest to `bearing` modulo pi, and whether it is diagonal.
  double closest_bearing(double bearing, bool* diagonal) const;

 private:
  RadialLaw cardinal_, diagonal_;
  double v_b_, rho_nearest_;
  bool state_set_ = false, mean_ = false, overflow_ = false;
  double rho_far_ = 0;
  double rho_sensor_ = 0, barrier_gain_ = 0, barrier_start_ = 0;  // the range barrier (gain 0: off)
  std::vector<double> beta_des_;  // radians
  std::vector<bool> beta_diagonal_;
  bool all_bearings_ = false;  // 0, 45, 90, 135 all allowed: the closest is the sector's
  double sin2_[4], cos2_[4];   // sin, cos of 2 beta for beta = 0, 45, 90, 135 deg
  Vec2 term_with(Vec2 offset, double rho, int bearing_index) const;
};

}  // namespace swarmform::sim::continuous
