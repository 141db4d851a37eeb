#include "rules/rule_set.hpp"

#include <algorithm>
#include <bit>

#include <fmt/format.h>

#include "support/input_error.hpp"

namespace swarmform::rules {

using support::InputError;
using core::ActionMask;
using core::ActionSpace;
using core::Layout;
using core::State;

const char* to_string(StateClass c) {
  switch (c) {
    case StateClass::desired: return "desired";
    case StateClass::blocked: return "blocked";
    case StateClass::active: return "active";
  }
  return "?";
}

namespace {

std::vector<State> sorted_unique(std::vector<State> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

void check_ids(const Layout& layout, const std::vector<State>& ids, const char* what) {
  for (auto s : ids)
    if (s > layout.full_mask())
      throw InputError(fmt::format("{}: state id {} does not exist in layout {} (ids go up to {})", what, s,
                                   layout.name(), layout.full_mask()));
}

std::string action_labels(const ActionSpace& actions, ActionMask mask) {
  std::string out;
  for (ActionMask m = mask; m; m &= m - 1) {
    if (!out.empty()) out += ' ';
    out += actions.label(std::countr_zero(m));
  }
  return out;
}

}  // namespace

RuleSet::RuleSet(Layout layout, ActionSpace actions, std::vector<State> desired, Behaviour behaviour)
    : RuleSet(std::make_shared<const SafetyModel>(std::move(layout), std::move(actions)), std::move(desired),
              std::move(behaviour)) {}

RuleSet::RuleSet(std::shared_ptr<const SafetyModel> safety, std::vector<State> desired, Behaviour behaviour)
    : safety_(std::move(safety)), desired_(sorted_unique(std::move(desired))), behaviour_(std::move(behaviour)) {
  const Layout& L = safety_->layout();
  check_ids(L, desired_, "desired states");
  if (behaviour_.max_neighbours && *behaviour_.max_neighbours < 0)
    throw InputError(fmt::format("max-neighbours: {} is negative", *behaviour_.max_neighbours));
  Behaviour with_north = behaviour_;
  with_north.no_north = false;
  north_exempt_ = sorted_unique(exempt_states(with_north, L));
  check_ids(L, north_exempt_, "exempt");
  north_desired_ = desired_;
  exempt_ = north_exempt_;
  if (behaviour_.no_north) {
    // docs/method.md §10: one desired member makes the class desired; the exemption list is
    // closed the same way. Q_safe, the neighbour limit and require-cardinal do not change
    // under a quarter turn, so the table below is then a function of the class.
    rotation_ = std::make_shared<const core::StateRotation>(L, safety_->actions(), "--no-north: --layout",
                                                            "--no-north: --actions");
    desired_ = core::closed_under_turns(L, desired_);
    exempt_ = core::closed_under_turns(L, exempt_);
  }
  if (L.size() <= kMaxTabulatedLinks) {
    table_.assign(static_cast<std::size_t>(L.full_mask()) + 1, 0);
    for (State s = 1; s <= L.full_mask(); ++s) table_[s] = compute_actions(s);
  }
}

RuleSet RuleSet::from_table(Layout layout, ActionSpace actions, std::vector<State> desired,
                            const std::vector<std::pair<State, ActionMask>>& table, bool no_north) {
  Behaviour b;
  b.preset = "imported";
  b.no_north = no_north;
  RuleSet rules(std::make_shared<const SafetyModel>(std::move(layout), std::move(actions)), {}, b);
  rules.desired_ = sorted_unique(std::move(desired));
  check_ids(rules.layout(), rules.desired_, "desired states");
  rules.north_desired_ = rules.desired_;
  if (no_north) rules.desired_ = core::closed_under_turns(rules.layout(), rules.desired_);
  rules.imported_ = true;
  for (auto [s, mask] : table) {
    check_ids(rules.layout(), {s}, "rule table");
    if (mask & ~rules.actions().all())
      throw InputError(fmt::format("rule table: state {} has an action outside 0..{}", s, rules.actions().size() - 1));
    if (rules.is_desired(s) && mask)
      throw InputError(fmt::format("rule table: state {} is desired but has actions", s));
    rules.imported_table_[s] |= mask;
  }
  if (rules.tabulated()) {
    std::fill(rules.table_.begin(), rules.table_.end(), 0);
    for (auto [s, mask] : rules.imported_table_) rules.table_[s] = mask;
  }
  if (no_north) {
    // A robot without North sees only the class: the turn of a state must have the turned actions.
    const core::StateRotation& R = *rules.rotation_;
    for (auto [s, mask] : rules.imported_table_)
      for (int k = 1; k < 4; ++k) {
        const State t = R.turn(s, k);
        if (rules.actions_of(t) != R.turn_actions(mask, k))
          throw InputError(fmt::format(
              "rule table: without North the rules must be a function of the rotation class, but state {} turned "
              "by {} degrees is state {}, which has actions {{{}}} instead of the turned {{{}}}",
              s, core::turn_degrees(k), t, action_labels(rules.actions(), rules.actions_of(t)),
              action_labels(rules.actions(), R.turn_actions(mask, k))));
      }
  }
  return rules;
}

int cardinal_pieces(const Layout& L, State group) {
  int pieces = 0;
  State left = group;
  while (left) {
    // Flood one piece from the highest remaining link.
    State piece = State{1} << (std::bit_width(left) - 1), grown = 0;
    while (piece != grown) {
      grown = piece;
      for (State m = grown; m; m &= m - 1) {
        const int link = L.size() - 1 - std::countr_zero(m);
        piece |= L.cardinal_adjacency(link) & group;
      }
    }
    left &= ~piece;
    ++pieces;
  }
  return pieces;
}

bool RuleSet::is_desired(State s) const { return std::binary_search(desired_.begin(), desired_.end(), s); }

ActionMask RuleSet::compute_actions(State s) const {
  if (imported_) {
    auto it = imported_table_.find(s);
    return it == imported_table_.end() ? 0 : it->second;
  }
  if (s == 0 || is_desired(s)) return 0;
  return behaviour_filter(s, safety_->safe_actions(s));
}

ActionMask RuleSet::behaviour_filter(State s, ActionMask safe) const {
  if (!safe) return 0;
  const Layout& L = layout();
  if (behaviour_.max_neighbours && std::popcount(s) > *behaviour_.max_neighbours) return 0;
  if (behaviour_.cardinal_connected) {
    // docs/rules.md, "alt4c": the group after the move in one piece; an exempt state keeps
    // the moves that leave the fewest pieces.
    const bool exempt = std::binary_search(exempt_.begin(), exempt_.end(), s);
    int best = exempt ? L.size() + 1 : 1;
    ActionMask kept = 0;
    for (ActionMask rest = safe; rest; rest &= rest - 1) {
      const int a = std::countr_zero(rest);
      const int pieces = cardinal_pieces(L, s | L.bit(safety_->target_link(a)));
      if (pieces < best) {
        best = pieces;
        kept = 0;
      }
      if (pieces == best) kept |= ActionMask{1} << a;
    }
    return kept;
  }
  if (behaviour_.require_cardinal && !std::binary_search(exempt_.begin(), exempt_.end(), s)) {
    ActionMask kept = 0;
    for (ActionMask rest = safe; rest; rest &= rest - 1) {
      const int a = std::countr_zero(rest);
      const State group = s | L.bit(safety_->target_link(a));
      bool ok = true;
      for (State m = group; m && ok; m &= m - 1) {
        const int link = L.size() - 1 - std::countr_zero(m);
        ok = (L.cardinal_adjacency(link) & group) != 0;
      }
      if (ok) kept |= ActionMask{1} << a;
    }
    return kept;
  }
  return safe;
}

std::vector<State> RuleSet::states_of_class(StateClass c) const {
  if (!tabulated())
    throw InputError(fmt::format("layout {} has too many states to list ({} links; the limit is {})",
                                 layout().name(), layout().size(), kMaxTabulatedLinks));
  std::vector<State> out;
  for (State s = 1; s <= layout().full_mask(); ++s)
    if (state_class(s) == c) out.push_back(s);
  return out;
}

std::vector<State> RuleSet::static_states() const {
  if (!tabulated())
    throw InputError(fmt::format("layout {} has too many states to list ({} links; the limit is {})",
                                 layout().name(), layout().size(), kMaxTabulatedLinks));
  std::vector<State> out;
  for (State s = 1; s <= layout().full_mask(); ++s)
    if (!table_[s]) out.push_back(s);
  return out;
}

}  // namespace swarmform::rules
