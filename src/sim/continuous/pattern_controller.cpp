#include "sim/continuous/pattern_controller.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace swarmform::sim::continuous {

using core::ActionMask;
using core::Offset;
using rules::RuleSet;

PatternController::PatternController(std::shared_ptr<const RuleSet> rules, const SimConfig& c,
                                     std::shared_ptr<const rules::Policy> policy)
    : rules_(std::move(rules)),
      policy_(std::move(policy)),
      law_(c),
      rho_des_(c.rho_des),
      rho_safe_(c.rho_safe),
      t_adj1_(c.t_adj1),
      t_adj2_(c.t_adj2),
      v_action_(c.v_action),
      tolerance_(c.action_tolerance),
      slots_(c.action_timing == "slots"),
      push_(c.action_kind == "push"),
      state_motion_(c.motion_check == "state"),
      overflow_(c.state_north_overflow),
      clearance_(c.action_clearance),
      slot_period_(c.slot_period),
      slot_window_(c.slot_window),
      slot_reset_(c.slot_reset),
      slot_backoff_(c.slot_backoff),
      push_gain_(c.push_gain),
      push_duration_(c.push_duration),
      link_guard_(c.link_guard),
      keep_links_(c.keep_links) {}

void PatternController::init(std::uint64_t seed, double time) {
  seed_ = seed;
  init_time_ = time;
  reset();
}

void PatternController::reset() {
  rng_ = Rng(seed_);
  phase_ = Phase::quiet;
  quiet_since_ = init_time_;
  settle_until_ = init_time_;
  action_ = -1;
  action_start_ = init_time_;
  target_ = direction_ = {};
  kept_.clear();
  // The slot counter starts at a uniformly random phase (drawn only when slots are on, so
  // that the paper-timing controller's random choices are unchanged).
  slot_time_ = init_time_;
  slot_value_ = slots_ ? rng_.uniform(0, slot_period_) : 0;
  motion_before_ = false;
}

double PatternController::slot_counter(double t) const {
  return std::fmod(slot_value_ + (t - slot_time_), slot_period_);
}

bool PatternController::kept_link_lost(const SensorReading& r) const {
  if (keep_links_ <= 0) return false;
  // A robot is found again within this distance of where it was seen.
  constexpr double kMatch = 0.5;
  for (const Vec2& p : kept_) {
    double best = kMatch;
    double distance = 0;
    for (const auto& n : r.neighbours) {
      const double d = norm(r.odometry + n.offset - p);
      if (d < best) {
        best = d;
        distance = n.distance;
      }
    }
    if (best >= kMatch || distance > keep_links_) return true;
  }
  return false;
}

bool PatternController::motion_seen(const SensorReading& r) const {
  if (!state_motion_) return r.any_acting;
  if (r.state_acting) return true;
  if (overflow_ && r.any_acting)
    for (std::size_t i = 0; i < r.neighbours.size(); ++i)
      if (r.neighbours[i].acting && north_overflow(r, i)) return true;
  return false;
}

ActuatorCommand PatternController::align(const SensorReading& reading, bool motion) const {
  // Algorithm 1 adjusts only while no neighbour acts; otherwise the robot holds still, so
  // that it does not follow the mover.
  if (motion) return {{0, 0}, false};
  Vec2 v = law_.command(reading);
  if (link_guard_ > 0) {
    // Never away from a stretched link: remove the command's component away from every
    // neighbour farther than link_guard (twice, as removing one can add to another).
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& n : reading.neighbours) {
        if (n.distance <= link_guard_) continue;
        const Vec2 u = (1.0 / n.distance) * n.offset;
        const double toward = dot(v, u);
        if (toward < 0) v = v - toward * u;
      }
  }
  return {v, false};
}

ActuatorCommand PatternController::action_command() const {
  if (push_) return {push_gain_ * direction_, true};
  return {};
}

ActuatorCommand PatternController::control_step(const SensorReading& r, ControlEvent* event) {
  if (event) *event = ControlEvent::none;
  const double t = r.time;
  const bool motion = motion_seen(r);
  if (motion) {
    quiet_since_ = t;
    if (slots_) {
      // The back-off is drawn once per stretch of seen motion (only when on, so that the
      // controller's other draws are unchanged without it).
      if (slot_backoff_ <= 0) slot_value_ = slot_reset_;
      else if (!motion_before_) slot_value_ = slot_reset_ - slot_backoff_ * rng_.uniform01();
      slot_time_ = t;
    }
  }
  motion_before_ = motion;

  if (phase_ == Phase::acting) {
    bool done;
    ActuatorCommand going;
    if (push_) {
      done = t - action_start_ >= push_duration_ || (slots_ && slot_counter(t) >= slot_window_);
      going = action_command();
    } else {
      const Vec2 to_target = target_ - r.odometry;
      done = norm(to_target) <= tolerance_ || dot(to_target, direction_) <= 0;
      if (!done) going = {(v_action_ / norm(to_target)) * to_target, true};
    }
    const bool interrupted = motion || (clearance_ && r.nearest_distance < rho_safe_) || kept_link_lost(r);
    if (!done && !interrupted) return going;
    if (event) *event = done && !interrupted ? ControlEvent::action_completed : ControlEvent::action_interrupted;
    action_ = -1;
    if (slots_) {
      phase_ = Phase::quiet;
    } else {
      phase_ = Phase::settling;
      settle_until_ = t + t_adj2_;
    }
    return align(r, motion);
  }

  if (phase_ == Phase::settling) {
    if (t < settle_until_) return align(r, motion);
    phase_ = Phase::quiet;
    // The quiet wait of t_adj1 starts when the settling ends (Algorithm 1 aligns for t_adj1
    // at the top of its loop, after the t_adj2 alignment).
    if (quiet_since_ < t) quiet_since_ = t;
  }

  // Quiet.
  const bool may_start = slots_ ? slot_counter(t) < slot_window_ : t - quiet_since_ >= t_adj1_;
  if (!motion && may_start && (!clearance_ || r.nearest_distance > rho_safe_)) {
    const ActionMask actions = rules_->actions_of(r.state);
    if (actions != 0) {
      if (policy_ && !policy_->uniform_at(r.state)) {
        // The policy's probabilities, by the inverse CDF of one uniform draw (where the
        // policy is uniform the draw below is kept, so a uniform policy file changes nothing).
        const auto& p = policy_->probabilities(r.state);
        const auto& a = policy_->actions(r.state);
        double u = rng_.uniform01();
        action_ = a.back();
        for (std::size_t i = 0; i + 1 < a.size(); ++i) {
          if (u < p[i]) {
            action_ = a[i];
            break;
          }
          u -= p[i];
        }
      } else {
        // A uniformly random allowed action: the k-th set bit.
        auto k = static_cast<int>(rng_.below(static_cast<std::uint64_t>(std::popcount(actions))));
        ActionMask rest = actions;
        while (k-- > 0) rest &= rest - 1;
        action_ = std::countr_zero(rest);
      }
      const Offset move = rules_->actions().move(action_);
      direction_ = Vec2{static_cast<double>(move.x), static_cast<double>(move.y)};
      target_ = r.odometry + rho_des_ * direction_;
      kept_.clear();
      if (keep_links_ > 0) {
        // The state robots whose lattice cell will be next to the mover's.
        for (int k : r.nearest) {
          if (k < 0) continue;
          const Vec2 o = r.neighbours[static_cast<std::size_t>(k)].offset;
          const double dx = std::round(o.x / rho_des_) - move.x, dy = std::round(o.y / rho_des_) - move.y;
          if (std::max(std::abs(dx), std::abs(dy)) == 1) kept_.push_back(r.odometry + o);
        }
      }
      action_start_ = t;
      phase_ = Phase::acting;
      if (event) *event = ControlEvent::action_started;
      if (push_) return action_command();
      return {(v_action_ / norm(direction_)) * direction_, true};
    }
  }
  return align(r, motion);
}

}  // namespace swarmform::sim::continuous
