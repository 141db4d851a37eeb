#include "sim/grid/grid_world.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <set>

#include <fmt/format.h>

#include "rules/movers.hpp"
#include "support/input_error.hpp"

namespace swarmform::sim::grid {

namespace {
// Debug builds check the whole swarm's connectivity after every move (docs/reliability.md).
#ifdef NDEBUG
constexpr bool kCheckEveryMoveGlobally = false;
#else
constexpr bool kCheckEveryMoveGlobally = true;
#endif
}  // namespace

using support::InputError;
using core::ActionMask;
using core::ActionSpace;
using core::Cell;
using core::Layout;
using core::Pattern;
using core::State;
using core::state_at;
using rules::Behaviour;
using rules::RuleSet;
using rules::eligible_mover_at;
using rules::eligible_mover_count;

namespace {

// Layouts up to this many links remember the local check in flat arrays.
constexpr int kMaxCachedLinks = 16;

}  // namespace

std::string arrangement_ascii(const std::vector<Cell>& cells) {
  if (cells.empty()) return "";
  std::set<Cell> occupied(cells.begin(), cells.end());
  int min_x = cells[0].x, max_x = min_x, min_y = cells[0].y, max_y = min_y;
  for (auto c : cells) {
    min_x = std::min(min_x, c.x), max_x = std::max(max_x, c.x);
    min_y = std::min(min_y, c.y), max_y = std::max(max_y, c.y);
  }
  std::string out;
  for (int y = max_y; y >= min_y; --y) {
    for (int x = min_x; x <= max_x; ++x) out += occupied.count({x, y}) ? '#' : '.';
    out += '\n';
  }
  return out;
}

std::string arrangement_rows(const std::vector<Cell>& cells) {
  std::string art = arrangement_ascii(cells);
  if (!art.empty()) art.pop_back();
  std::replace(art.begin(), art.end(), '\n', '/');
  return art;
}

GridWorld::GridWorld(const RuleSet& rules, const std::vector<Cell>& start, bool full_checks, std::vector<int> headings)
    : rules_(&rules),
      full_checks_(full_checks),
      local_check_(rules.layout(), rules.actions()),
      pos_(start),
      heading_(std::move(headings)) {
  const Layout& layout = rules.layout();
  const ActionSpace& actions = rules.actions();
  if (start.empty()) throw InputError("grid: the start arrangement holds no robot");
  if (!heading_.empty()) {
    if (!rules.no_north()) throw std::invalid_argument("grid: robot headings need rules without North");
    if (heading_.size() != start.size()) throw std::invalid_argument("grid: one heading per robot");
    for (int& h : heading_) h = ((h % 4) + 4) % 4;
    rotation_ = rules.rotation();
  }
  {
    std::set<Cell> seen;
    for (auto c : start)
      if (!seen.insert(c).second)
        throw InputError(fmt::format("grid: two robots start on the same cell ({}, {})", c.x, c.y));
  }
  reach_ = std::max(1, layout.reach());
  for (auto m : actions.moves()) reach_ = std::max({reach_, std::abs(m.x), std::abs(m.y)});
  // A connected swarm spans at most (N-1)*reach+1 cells; the margin lets it drift a while
  // before the window is recentred.
  const int span = static_cast<int>(start.size() - 1) * reach_ + 1;
  const int margin = std::max(16 * reach_, span / 2);
  width_ = height_ = span + 2 * margin;
  grid_.assign(static_cast<std::size_t>(width_) * height_, -1);
  edge_.assign(grid_.size(), 0);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) edge_[static_cast<std::size_t>(x + y * width_)] = near_window_edge(x, y);
  if (heading_.empty() && layout.size() <= kCopiedLinks) {
    table_.resize(static_cast<std::size_t>(layout.full_mask()) + 1);
    for (State s = 0; s < table_.size(); ++s) table_[s] = rules.actions_of(s);
  }
  for (auto m : actions.moves()) move_cell_.push_back(m);
  for (auto o : layout.offsets()) {
    link_delta_.push_back(o.x + o.y * width_);
    link_bit_.push_back(layout.bit(static_cast<int>(link_bit_.size())));
  }
  symmetric_layout_ = layout.symmetric();
  default_path_ = symmetric_layout_ && layout.size() == 8 && !table_.empty();
  if (default_path_)
    for (ActionMask m : table_) active_of_.push_back(m != 0);
  if (symmetric_layout_) {
    // State bit i (link size-1-i) holds a robot that sees the cell by the link of -offset.
    for (int i = 0; i < layout.size(); ++i) {
      const Cell o = layout.offsets()[static_cast<std::size_t>(layout.link_of_bit(i))];
      watch_bit_.push_back(std::uint64_t{1} << layout.link_of(Cell{-o.x, -o.y}));
    }
    if (layout.size() <= kCopiedLinks) {
      watch_.resize(static_cast<std::size_t>(layout.full_mask()) + 1);
      for (State s = 0; s < watch_.size(); ++s)
        for (State rest = s; rest; rest &= rest - 1) watch_[s] |= watch_bit_[static_cast<std::size_t>(std::countr_zero(rest))];
    }
  } else {
    seen_by_.assign(grid_.size(), 0);
  }
  for (auto m : actions.moves()) {
    move_delta_.push_back(m.x + m.y * width_);
    const int back = layout.link_of(Cell{-m.x, -m.y});
    sees_back_.push_back(back >= 0 ? std::uint64_t{1} << back : 0);
  }
  const std::size_t n = start.size();
  idx_.assign(n, -1);
  state_.assign(n, 0);
  mask_.assign(n, 0);
  slot_.assign(n, -1);
  recentres_ = 0;
  recentre();
  recentres_ = 0;
  if (!connected())
    throw InputError(fmt::format("grid: the start arrangement is not connected under layout {}:\n{}", layout.name(),
                                 arrangement_ascii(start)));
  for (std::size_t r = 0; r < n; ++r) {
    state_[r] = scan(idx_[r]);
    refresh(static_cast<int>(r));
  }
  if (layout.size() <= kMaxCachedLinks && actions.size() <= 32)
    local_memo_.assign(static_cast<std::size_t>(layout.full_mask()) + 1, 0);
}

bool GridWorld::near_window_edge(int x, int y) const {
  return x < reach_ || y < reach_ || x >= width_ - reach_ || y >= height_ - reach_;
}

bool GridWorld::near_edge(Cell c) const { return near_window_edge(c.x - origin_.x, c.y - origin_.y); }

void GridWorld::recentre() {
  int min_x = pos_[0].x, max_x = min_x, min_y = pos_[0].y, max_y = min_y;
  for (auto c : pos_) {
    min_x = std::min(min_x, c.x), max_x = std::max(max_x, c.x);
    min_y = std::min(min_y, c.y), max_y = std::max(max_y, c.y);
  }
  for (int i : idx_)
    if (i >= 0) grid_[i] = -1;
  std::fill(seen_by_.begin(), seen_by_.end(), 0);  // empty under a symmetric layout
  origin_ = {min_x - (width_ - (max_x - min_x + 1)) / 2, min_y - (height_ - (max_y - min_y + 1)) / 2};
  for (std::size_t r = 0; r < pos_.size(); ++r) {
    idx_[r] = index_of(pos_[r]);
    grid_[idx_[r]] = static_cast<int>(r);
    if (!symmetric_layout_) mark_seen(idx_[r]);
  }
  ++recentres_;
}

void GridWorld::mark_seen(int index) {
  for (std::size_t k = 0; k < link_delta_.size(); ++k)
    seen_by_[static_cast<std::size_t>(index + link_delta_[k])] |= std::uint64_t{1} << k;
}

State GridWorld::scan(int index) const {
  State s = 0;
  for (std::size_t k = 0; k < link_delta_.size(); ++k)  // without a branch per link
    s |= link_bit_[k] & (State{0} - static_cast<State>(grid_[index + link_delta_[k]] >= 0));
  return s;
}

ActionMask GridWorld::own_actions(int robot, State world_state) const {
  if (heading_.empty()) return rules_->actions_of(world_state);
  return rules_->actions_of(rotation_->turn(world_state, -heading_[robot]));
}

ActionMask GridWorld::world_actions(int robot) const {
  if (heading_.empty()) return kept_actions(robot);
  return rotation_->turn_actions(mask_[robot], heading_[robot]);
}

inline void GridWorld::set_actions(int robot, ActionMask mask) {
  mask_[robot] = mask;
  if ((mask != 0) != (slot_[robot] >= 0)) flip_activity(robot);
}

inline void GridWorld::flip_activity(int robot) {
  if (slot_[robot] < 0) {
    slot_[robot] = static_cast<int>(active_.size());
    active_.push_back(robot);
  } else {
    const int slot = slot_[robot];
    const int moved = active_.back();
    active_[slot] = moved;
    slot_[moved] = slot;
    active_.pop_back();
    slot_[robot] = -1;
  }
}

inline bool GridWorld::locally_connected(State s, int action) {
  if (!local_memo_.empty()) {
    const std::uint64_t memo = local_memo_[s];
    if (memo >> action & 1) return memo >> (32 + action) & 1;
  }
  return check_locally(s, action);
}

bool GridWorld::check_locally(State s, int action) {
  const bool ok = local_check_.connected(s, action);
  if (!local_memo_.empty()) local_memo_[s] |= (std::uint64_t{1} | std::uint64_t{ok} << 32) << action;
  return ok;
}

namespace {

// Set bits of a 32-bit mask (no libgcc call on targets without a popcount instruction).
inline int bit_count(ActionMask m) {
  m = m - ((m >> 1) & 0x55555555u);
  m = (m & 0x33333333u) + ((m >> 2) & 0x33333333u);
  return static_cast<int>((((m + (m >> 4)) & 0x0f0f0f0fu) * 0x01010101u) >> 24);
}

// kth_bit[m][k]: the index of the k-th set bit (from 0) of the byte m; count[m] its set bits.
struct KthBitTable {
  unsigned char at[256][8] = {};
  unsigned char count[256] = {};
  constexpr KthBitTable() {
    for (int m = 0; m < 256; ++m) {
      int k = 0;
      for (int b = 0; b < 8; ++b)
        if (m >> b & 1) at[m][k++] = static_cast<unsigned char>(b);
      count[m] = static_cast<unsigned char>(k);
    }
  }
};
constexpr KthBitTable kKthBit;

// The index of the k-th set bit (from 0) of m; m has more than k set bits.
inline int kth_set_bit(ActionMask m, std::uint64_t k) {
  int base = 0;
  while (true) {
    const unsigned byte = m & 0xffu;
    const auto here = static_cast<std::uint64_t>(kKthBit.count[byte]);
    if (k < here) return base + kKthBit.at[byte][k];
    k -= here;
    m >>= 8;
    base += 8;
  }
}

}  // namespace

template <int Links, bool Symmetric>
inline bool GridWorld::step_with(GridRng& rng, GridMove* move) {
  if (active_.empty() || separated_) return false;
  const Behaviour& behaviour = rules_->behaviour();
  const int last_slot = last_mover_ >= 0 ? slot_[last_mover_] : -1;
  const std::size_t count = eligible_mover_count(active_.size(), last_slot, behaviour);
  const int robot = eligible_mover_at(active_, last_slot, behaviour, rng.below(count));
  ActionMask mask = Links > 0 ? table_[state_[robot]] : mask_[robot];
  int own = -1;
  if (policy_ && !policy_->uniform_at(state_[robot])) {
    // Inverse-CDF draw of the policy's probabilities (53 random bits).
    const auto& p = policy_->probabilities(state_[robot]);
    const auto& a = policy_->actions(state_[robot]);
    double u = static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
    own = a.back();
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      if (u < p[i]) {
        own = a[i];
        break;
      }
      u -= p[i];
    }
  } else {
    const int choices = mask < 256 ? kKthBit.count[mask] : bit_count(mask);
    own = kth_set_bit(mask, rng.below(static_cast<std::uint64_t>(choices)));
  }
  // The robot picks an action in its own frame; it moves by that action turned into the world's.
  const bool turned = Links == 0 && !heading_.empty();  // (the default path has no headings)
  const GridMove m = apply_with<Links, Symmetric>(robot, turned ? rotation_->turn_action(own, heading_[robot]) : own);
  if (move) *move = m;
  return true;
}

template <int Links, bool Symmetric>
inline GridMove GridWorld::apply_with(int robot, int action) {
  const GridMove move{robot, pos_[robot], pos_[robot] + move_cell_[static_cast<std::size_t>(action)], action};
  const State old_state = state_[robot];
  if (!((Links > 0 ? table_[state_[robot]] : world_actions(robot)) >> action & 1)) bug("the action is not allowed in the mover's state", move);
  int a = idx_[robot];
  int b = a + move_delta_[action];
  if (grid_[b] >= 0) bug(fmt::format("collision: the target cell holds robot {}", grid_[b]), move);
  if (!locally_connected(old_state, action))
    bug("separation: the mover's prior neighbours and the mover are not connected after the move", move);
  commit_with<Links, Symmetric>(robot, action, move);
  return move;
}

template <int Links, bool Symmetric>
inline void GridWorld::move_and_update(int robot, int action, const GridMove& move) {
  const int links = Links > 0 ? Links : static_cast<int>(link_delta_.size());
  const std::ptrdiff_t* delta = link_delta_.data();
  const State* bit = link_bit_.data();
  int* grid = grid_.data();
  State* state = state_.data();
  // actions_now's lookup with the table's address held for the whole move (7 % fewer
  // instructions per step than asking the vector each time).
  const ActionMask* table = table_.empty() ? nullptr : table_.data();
  ActionMask* mask = mask_.data();
  // A robot's new actions are kept at once; whether it turns active or idle is noted and
  // applied to the active list after all updates, in the same order (so the list, and every
  // later draw, is the one of updating it robot by robot): the update loops then have no
  // branch on that outcome, which the processor cannot predict.
  int flipped[2 * core::Layout::kMaxLinks + 1];
  int flips = 0;
  // The default path keeps no masks (kept_actions): whether a robot is active is a byte of
  // its state (active_of_), so an update is two byte loads.
  const unsigned char* active_of = active_of_.data();
  auto update = [&](int q, State before) {
    flipped[flips] = q;
    if constexpr (Links > 0) {
      flips += active_of[before] ^ active_of[state[q]];
    } else {
      const ActionMask now = table ? table[state[q]] : own_actions(q, state[q]);
      flips += (now != 0) != (mask[q] != 0);
      mask[q] = now;
    }
  };
  int a = idx_[robot];
  int b = a + move_delta_[action];
  const State old_state = state[robot];
  const bool at_edge = edge_[static_cast<std::size_t>(b)];
  grid[a] = -1;
  grid[b] = robot;
  pos_[robot] = move.to;
  idx_[robot] = b;
  std::uint64_t* seen_by = seen_by_.data();
  if constexpr (!Symmetric)
    for (int k = 0; k < links; ++k) seen_by[a + delta[k]] &= ~(std::uint64_t{1} << k);
  if (!at_edge) {
    if constexpr (!Symmetric)
      for (int k = 0; k < links; ++k) seen_by[b + delta[k]] |= std::uint64_t{1} << k;
  } else {  // the cells around b may leave the window: recentre() places them all again
    recentre();
    a = index_of(move.from);
    b = idx_[robot];
  }
  // The robots that see a cell, bit k for the one at cell - offset k. Under a symmetric
  // layout they are the robots the cell's robot senses (the mover's old and new state;
  // the mover itself is in neither, b was empty before and the mover is not at a now);
  // otherwise the kept words.
  const State mine = Symmetric ? scan_with<Links>(b) : scan(b);
  const std::uint64_t watch_a = Symmetric ? watchers_of(old_state) : seen_by[a] & ~sees_back_[static_cast<std::size_t>(action)];
  const std::uint64_t watch_b = Symmetric ? watchers_of(mine) : seen_by[b];
  // Robots whose layout holds the old cell lose it, those whose layout holds the new one
  // gain it; each in increasing link order (the order of the updates fixes the active
  // list's order, and so every later draw).
  for (std::uint64_t seen = watch_a; seen; seen &= seen - 1) {
    const int k = std::countr_zero(seen);
    const int q = grid[a - delta[k]];
    const State before = state[q];
    state[q] = before & ~bit[k];
    update(q, before);
  }
  for (std::uint64_t seen = watch_b; seen; seen &= seen - 1) {
    const int k = std::countr_zero(seen);
    const int q = grid[b - delta[k]];
    const State before = state[q];
    state[q] = before | bit[k];
    update(q, before);
  }
  state[robot] = mine;
  update(robot, old_state);
  for (int i = 0; i < flips; ++i) flip_activity(flipped[i]);
}

void GridWorld::commit(int robot, int action, const GridMove& move) {
  on_path([&]<int Links, bool Symmetric>() { commit_with<Links, Symmetric>(robot, action, move); });
}

template <int Links, bool Symmetric>
inline void GridWorld::commit_with(int robot, int action, const GridMove& move) {
  move_and_update<Links, Symmetric>(robot, action, move);
  last_mover_ = robot;
  ++steps_;
  ++checked_moves_;
  // A robot cannot see one that sees it from outside its own layout, so under a layout that is
  // not symmetric a move the rules allow may split the swarm (docs/method.md §3.2): that is an
  // outcome of the rules (the world stops, separated()), not a bug. Symmetric layouts: the
  // local check above guarantees connectivity, which the checks below test.
  if (!Symmetric && !connected()) {
    separated_ = true;
    return;
  }
  if (full_checks_) {
    try {
      verify();
    } catch (const SimulationBug& e) {
      bug(e.what(), move);
    }
    ++globally_checked_moves_;
  } else if (kCheckEveryMoveGlobally) {
    if (!connected()) bug("separation: the swarm is not connected after the move (global BFS)", move);
    ++globally_checked_moves_;
  }
}

bool GridWorld::step(GridRng& rng, GridMove* move) {
  return on_path([&]<int Links, bool Symmetric>() { return step_with<Links, Symmetric>(rng, move); });
}

GridMove GridWorld::apply(int robot, int action) {
  return on_path([&]<int Links, bool Symmetric>() { return apply_with<Links, Symmetric>(robot, action); });
}

template <int Links, bool Symmetric>
std::uint64_t GridWorld::run_with(GridRng& rng, std::uint64_t max_steps) {
  const std::uint64_t first = steps_;
  while (steps_ < max_steps && step_with<Links, Symmetric>(rng, nullptr)) {
  }
  return steps_ - first;
}

std::uint64_t GridWorld::run(GridRng& rng, std::uint64_t max_steps) {
  return on_path([&]<int Links, bool Symmetric>() { return run_with<Links, Symmetric>(rng, max_steps); });
}

void GridSensingNoise::validate(const std::string& where) const {
  auto probability = [&](double p, const char* key) {
    if (!(p >= 0 && p <= 1))
      throw InputError(fmt::format("{}: \"{}\" must be a probability in [0, 1], not {}", where, key, p));
  };
  probability(misread_occupied, "misread_occupied");
  probability(misread_empty, "misread_empty");
  if (unsafe_moves != "refuse" && unsafe_moves != "end")
    throw InputError(fmt::format("{}: \"unsafe_moves\" is \"{}\"; it must be \"refuse\" or \"end\"", where, unsafe_moves));
}

State misread_state(State truth, const std::vector<State>& link_bits, const GridSensingNoise& noise, GridRng& rng) {
  auto uniform = [&] { return static_cast<double>(rng.next() >> 11) * 0x1.0p-53; };
  State s = truth;
  for (State bit : link_bits) {
    if (truth & bit) {
      if (noise.misread_occupied > 0 && uniform() < noise.misread_occupied) s &= ~bit;
    } else if (noise.misread_empty > 0 && uniform() < noise.misread_empty) {
      s |= bit;
    }
  }
  return s;
}

NoisyStep GridWorld::noisy_step(GridRng& rng, GridRng& noise_rng, const GridSensingNoise& noise) {
  NoisyStep out;
  const std::size_t n = pos_.size();
  std::vector<int> candidates;
  std::vector<ActionMask> masks(n, 0);
  std::vector<State> read(n, 0);
  for (std::size_t r = 0; r < n; ++r) {
    read[r] = misread_state(state_[r], link_bit_, noise, noise_rng);
    masks[r] = own_actions(static_cast<int>(r), read[r]);
    if (masks[r]) candidates.push_back(static_cast<int>(r));
  }
  if (candidates.empty()) return out;
  const auto eligible = rules::eligible_movers(candidates, last_mover_, rules_->behaviour());
  const int robot = eligible[rng.below(eligible.size())];
  ActionMask mask = masks[robot];
  for (auto k = rng.below(static_cast<std::uint64_t>(std::popcount(mask))); k > 0; --k) mask &= mask - 1;
  const int own = std::countr_zero(mask);
  const int action = heading_.empty() ? own : rotation_->turn_action(own, heading_[robot]);
  out.move = {robot, pos_[robot], pos_[robot] + rules_->actions().move(action), action};
  out.misread = read[robot] != state_[robot];
  if (grid_[idx_[robot] + move_delta_[action]] >= 0) {
    out.kind = NoisyStep::Kind::would_collide;
    return out;
  }
  std::vector<Cell> after = pos_;
  after[robot] = out.move.to;
  if (!Pattern(after).is_connected(rules_->layout())) {
    out.kind = NoisyStep::Kind::would_separate;
    return out;
  }
  commit(robot, action, out.move);
  out.kind = NoisyStep::Kind::moved;
  return out;
}

bool GridWorld::all_desired() const {
  for (State s : state_)
    if (!rules_->is_desired(s)) return false;
  return true;
}

bool GridWorld::is_formed(const Pattern& desired) const {
  if (pos_.size() != desired.size()) return false;
  const Pattern here(pos_);
  if (here == desired) return true;
  return rules_->no_north() && core::turn_between(desired, here) >= 0;
}

bool GridWorld::connected() const {
  std::vector<char> reached(pos_.size(), 0);
  std::vector<int> todo{0};
  reached[0] = 1;
  std::size_t count = 1;
  while (!todo.empty()) {
    const int r = todo.back();
    todo.pop_back();
    for (auto d : link_delta_)
      for (int q : {grid_[idx_[r] + d], grid_[idx_[r] - d]})
        if (q >= 0 && !reached[q]) {
          reached[q] = 1;
          ++count;
          todo.push_back(q);
        }
  }
  return count == pos_.size();
}

void GridWorld::verify() const {
  std::size_t occupied = 0;
  for (int g : grid_) occupied += g >= 0;
  if (occupied != pos_.size()) throw SimulationBug(fmt::format("grid holds {} robots, not {}", occupied, pos_.size()));
  std::set<Cell> cells(pos_.begin(), pos_.end());
  if (cells.size() != pos_.size()) throw SimulationBug("two robots share a cell");
  std::size_t active_count = 0;
  for (std::size_t r = 0; r < pos_.size(); ++r) {
    if (idx_[r] != index_of(pos_[r]) || grid_[idx_[r]] != static_cast<int>(r))
      throw SimulationBug(fmt::format("robot {}: grid and position disagree", r));
    if (near_edge(pos_[r])) throw SimulationBug(fmt::format("robot {} is at the edge of the window", r));
    std::uint64_t seen = 0;
    for (std::size_t k = 0; k < link_delta_.size(); ++k)
      if (grid_[idx_[r] - link_delta_[k]] >= 0) seen |= std::uint64_t{1} << k;
    if (seen != (symmetric_layout_ ? watchers_of(state_[r]) : seen_by_[idx_[r]]))
      throw SimulationBug(fmt::format("robot {}: the cell's watchers disagree with the grid", r));
    const State fresh = state_at(rules_->layout(), cells, pos_[r]);
    if (fresh != state_[r])
      throw SimulationBug(fmt::format("robot {}: kept state {} but the arrangement gives {}", r, state_[r], fresh));
    const ActionMask own = own_actions(static_cast<int>(r), fresh);
    const bool act = own != 0;
    if (kept_actions(static_cast<int>(r)) != own || act != (slot_[r] >= 0) ||
        (act && active_[slot_[r]] != static_cast<int>(r)))
      throw SimulationBug(fmt::format("robot {}: kept actions or active flag disagree with state {}", r, fresh));
    active_count += act;
  }
  if (active_count != active_.size()) throw SimulationBug("the active list holds robots that are not active");
  if (!separated_ && !connected()) throw SimulationBug("the swarm is not connected");
}

void GridWorld::bug(const std::string& what, const GridMove& move) const {
  std::string states;
  for (std::size_t r = 0; r < pos_.size(); ++r)
    states += fmt::format("  robot {} at ({}, {}) state {}\n", r, pos_[r].x, pos_[r].y, state_[r]);
  throw SimulationBug(fmt::format(
      "grid simulator bug at step {}: {}\n  move: robot {} from ({}, {}) to ({}, {}) by action {} ({})\n"
      "arrangement:\n{}{}",
      steps_ + 1, what, move.robot, move.from.x, move.from.y, move.to.x, move.to.y, move.action,
      rules_->actions().label(move.action), arrangement_ascii(pos_), states));
}

}  // namespace swarmform::sim::grid
