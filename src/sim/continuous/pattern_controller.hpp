#pragma once
// The paper's controller (Algorithm 1, docs/method.md §9) on top of the shared RuleSet, with the
// switches of docs/sim.md ("Profiles and switches") for the mechanisms the paper leaves open.
//
// Phases:
//  - quiet: aligning. The robot may start an action when it sees no motion (robots acting
//    within range, or only its state's robots with motion_check "state"), its sensed state is
//    active and (with action_clearance) every neighbour is farther than rho_safe, and
//      - action_timing "paper": no motion was seen for t_adj1;
//      - action_timing "slots": its private counter (period slot_period, random phase) is
//        below slot_window. Seeing motion sets the counter to slot_reset and holds it there
//        (with slot_backoff, slot_reset minus a uniform draw in [0, slot_backoff), drawn
//        when the robot starts seeing motion).
//    It then picks a uniformly random action of actions_of(state), or with a policy
//    (docs/optimise.md) one drawn by the policy's probabilities for the sensed state.
//  - acting:
//      - action_kind "target": commanded velocity v_action towards the target point, fixed
//        when the action started (own position + rho_des * move, so 1 m for N/E/S/W and
//        sqrt(2) m diagonally); completed within action_tolerance of the target (or past it);
//      - action_kind "push": the command push_gain * move (per axis, then bounded) for
//        push_duration, and with slots only while the counter is in its window.
//    Interrupted at the first tick that sees motion or (with action_clearance) a neighbour
//    nearer than rho_safe, or (keep_links > 0, a safeguard beyond the paper) when a robot that
//    will neighbour the target is farther than keep_links or no longer sensed. Those robots
//    are the state robots whose lattice cell is next to the target's when the action starts;
//    the mover finds them again by where it saw them (its odometry plus their offset), which
//    needs no identities: they hold still while it moves.
//  - settling ("paper" timing only): after an action (completed or interrupted) align for
//    t_adj2, then quiet.
// Aligning means the alignment law while no motion is seen; while motion is seen a robot that
// is not acting itself holds still (zero commanded velocity).
#include <memory>
#include <vector>

#include "rules/policy.hpp"
#include "rules/rule_set.hpp"
#include "sim/continuous/alignment_law.hpp"
#include "sim/continuous/controller.hpp"
#include "sim/continuous/rng.hpp"
#include "sim/continuous/sim_config.hpp"

namespace swarmform::sim::continuous {

class PatternController final : public Controller {
 public:
  enum class Phase : unsigned char { quiet, acting, settling };

  // `policy`: the action probabilities (null: uniform, docs/method.md §8).
  PatternController(std::shared_ptr<const rules::RuleSet> rules, const SimConfig& config,
                    std::shared_ptr<const rules::Policy> policy = nullptr);
  void init(std::uint64_t seed, double time) override;
  ActuatorCommand control_step(const SensorReading& reading, ControlEvent* event) override;
  void reset() override;

  Phase phase() const { return phase_; }
  int action() const { return action_; }  // the action being executed (-1 none)
  Vec2 target() const { return target_; }
  // The slot counter at time t, in [0, slot_period) (action_timing "slots").
  double slot_counter(double t) const;
  // Where the robots that will neighbour the target were seen (odometry frame).
  const std::vector<Vec2>& kept_links() const { return kept_; }
  // Whether one of them is farther than keep_links or not sensed (false when keep_links is 0).
  bool kept_link_lost(const SensorReading& reading) const;

 private:
  ActuatorCommand align(const SensorReading& reading, bool motion) const;
  bool motion_seen(const SensorReading& reading) const;
  ActuatorCommand action_command() const;

  std::shared_ptr<const rules::RuleSet> rules_;
  std::shared_ptr<const rules::Policy> policy_;
  AlignmentLaw law_;
  double rho_des_, rho_safe_, t_adj1_, t_adj2_, v_action_, tolerance_;
  bool slots_, push_, state_motion_, overflow_, clearance_;
  double slot_period_, slot_window_, slot_reset_, slot_backoff_, push_gain_, push_duration_, link_guard_, keep_links_;
  std::vector<Vec2> kept_;
  std::uint64_t seed_ = 0;
  double init_time_ = 0;
  Rng rng_{0};
  Phase phase_ = Phase::quiet;
  double quiet_since_ = 0;   // last time a neighbour was seen acting (or the phase began)
  double settle_until_ = 0;
  int action_ = -1;
  double action_start_ = 0;
  Vec2 target_, direction_;
  // Slot counter: its value was slot_value_ at slot_time_ (it then runs with time, modulo
  // the period).
  double slot_value_ = 0, slot_time_ = 0;
  bool motion_before_ = false;  // motion was seen at the previous tick (slot_backoff)
};

}  // namespace swarmform::sim::continuous
