#pragma once
// The one definition of the rules (SPEC 3-4) that every part of swarmform uses: for each
// local state, its class (desired / blocked / active) and the actions the behaviour allows.
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/action_space.hpp"
#include "core/layout.hpp"
#include "rules/behaviour.hpp"
#include "rules/safety.hpp"

namespace swarmform {

enum class StateClass : unsigned char { desired, blocked, active };
const char* to_string(StateClass c);

class RuleSet {
 public:
  // Layouts up to this many links get a full table of every state; larger ones are
  // computed on demand.
  static constexpr int kMaxTabulatedLinks = 24;

  RuleSet(Layout layout, ActionSpace actions, std::vector<State> desired, Behaviour behaviour);
  // Rules read from a table (e.g. a swarmulator rule file): states not listed have no action.
  static RuleSet from_table(Layout layout, ActionSpace actions, std::vector<State> desired,
                            const std::vector<std::pair<State, ActionMask>>& table);

  const Layout& layout() const { return safety_->layout(); }
  const ActionSpace& actions() const { return safety_->actions(); }
  const SafetyModel& safety() const { return *safety_; }
  const Behaviour& behaviour() const { return behaviour_; }
  const std::vector<State>& desired() const { return desired_; }
  const std::vector<State>& exempt() const { return exempt_; }
  bool tabulated() const { return !table_.empty(); }
  bool imported() const { return imported_; }

  // The actions the behaviour allows in s (empty for desired and blocked states).
  ActionMask actions_of(State s) const {
    if (!table_.empty()) return table_[s];
    return compute_actions(s);
  }
  bool is_desired(State s) const;
  bool is_active(State s) const { return actions_of(s) != 0; }
  bool is_static(State s) const { return !is_active(s); }
  StateClass state_class(State s) const {
    if (is_desired(s)) return StateClass::desired;
    return is_active(s) ? StateClass::active : StateClass::blocked;
  }

  // Every state of S (ids 1 .. 2^|L|-1) in a class. Needs a tabulated layout.
  std::vector<State> states_of_class(StateClass c) const;
  std::vector<State> static_states() const;

 private:
  RuleSet(std::shared_ptr<const SafetyModel> safety, std::vector<State> desired, Behaviour behaviour);
  ActionMask compute_actions(State s) const;
  ActionMask behaviour_filter(State s, ActionMask safe) const;

  std::shared_ptr<const SafetyModel> safety_;
  std::vector<State> desired_;  // sorted
  Behaviour behaviour_;
  std::vector<State> exempt_;   // sorted
  std::vector<ActionMask> table_;  // indexed by state id when tabulated
  std::unordered_map<State, ActionMask> imported_table_;
  bool imported_ = false;
};

}  // namespace swarmform
