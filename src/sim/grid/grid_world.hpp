#pragma once
// The discrete grid world of docs/method.md §8: robots on the unbounded grid, one robot moves per step.
//
// Kept incrementally: a dense occupancy grid (a window that is recentred when a robot nears
// its edge), each robot's local state and allowed actions, and the active robots as an array
// with swap-remove (O(1) uniform choice). A move changes only the states of robots whose
// layout holds the old or the new cell; only those are updated. Under a symmetric layout
// they are the robots the mover senses at its old cell (its old state) and at its new one
// (its new state), so no bookkeeping is needed to find them; under a layout that is not
// symmetric every cell keeps the links by which robots see it (bit k: a robot at cell -
// offset k), updated in the layout's cells around the old and the new cell. Actions come
// from the rules' table, drawn with precomputed bit selection.
//
// Every move is checked: the target is empty (collision) and the mover's prior neighbours
// plus the mover at its new cell are connected (the local separation check, done by an
// independent BFS on the cells and remembered per state and action). With full checks on,
// every step also recomputes every state from scratch and checks global connectivity by
// BFS; so does every step of a debug build (NDEBUG unset). A failed check throws
// SimulationBug with the arrangement. The checks are counted (docs/reliability.md).
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/cell.hpp"
#include "core/pattern.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"
#include "sim/grid/grid_rng.hpp"
#include "sim/grid/local_check.hpp"

namespace swarmform::sim::grid {

// A broken invariant of the simulator (a bug, never bad input).
class SimulationBug : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

struct GridMove {
  int robot = -1;
  core::Cell from, to;
  int action = -1;
};

// Sensing errors of the grid world (docs/noise.md): per reading, each link of the layout is
// misread independently, an occupied one as empty with probability misread_occupied, an
// empty one as occupied with probability misread_empty.
struct GridSensingNoise {
  double misread_occupied = 0;
  double misread_empty = 0;
  // A move that is unsafe in the true arrangement (its target is occupied, or it disconnects
  // the swarm): "refuse" (the world refuses it and counts it; the robot stays) or "end" (it
  // happens: the trial ends as a collision or a separation).
  std::string unsafe_moves = "refuse";
  bool any() const { return misread_occupied > 0 || misread_empty > 0; }
  // InputError naming the key (probabilities in [0, 1], unsafe_moves refuse or end).
  void validate(const std::string& where) const;
};

// A reading of `truth` with each link of `link_bits` (in that order: one draw from `rng` per
// link whose probability is non-zero) misread as `noise` says.
core::State misread_state(core::State truth, const std::vector<core::State>& link_bits, const GridSensingNoise& noise,
                          GridRng& rng);

// One step of the noisy world (GridWorld::noisy_step).
struct NoisyStep {
  enum class Kind { moved, idle, would_collide, would_separate } kind = Kind::idle;
  GridMove move;         // the move made or refused (idle: none)
  bool misread = false;  // the mover's reading differed from its true state
};

class GridWorld {
 public:
  // `start`: distinct cells (robot i starts at start[i]). Throws InputError when cells
  // repeat or the arrangement is not connected. `rules` must outlive the world.
  // `headings` (rules without North only, docs/method.md §10): robot i's own North is the world
  // direction turned by headings[i] quarter turns clockwise; it senses its state and chooses
  // its action in that frame. Empty: every robot's frame is the world's.
  GridWorld(const rules::RuleSet& rules, const std::vector<core::Cell>& start, bool full_checks = false,
            std::vector<int> headings = {});

  std::size_t size() const { return pos_.size(); }
  const rules::RuleSet& rules() const { return *rules_; }
  const std::vector<core::Cell>& positions() const { return pos_; }
  core::Cell position(int robot) const { return pos_[robot]; }
  core::State state(int robot) const { return state_[robot]; }
  const std::vector<core::State>& states() const { return state_; }
  // The active robots (any order); empty when nobody can move.
  const std::vector<int>& active() const { return active_; }
  bool is_active(int robot) const { return slot_[robot] >= 0; }
  int last_mover() const { return last_mover_; }
  // Each robot's heading in quarter turns (empty: all North).
  const std::vector<int>& headings() const { return heading_; }
  // The actions robot `robot` may take, as world actions.
  core::ActionMask world_actions(int robot) const;
  std::uint64_t steps() const { return steps_; }
  std::uint64_t recentres() const { return recentres_; }
  // Moves that passed the collision and local separation checks (every move made).
  std::uint64_t checked_moves() const { return checked_moves_; }
  // Of those, the moves after which the whole swarm was checked connected by BFS (full
  // checks, or a debug build).
  std::uint64_t globally_checked_moves() const { return globally_checked_moves_; }

  // One step (docs/method.md §8): a uniformly random eligible mover (behaviour's no-repeat rule), then
  // a uniformly random action of its allowed set. Returns false (and does nothing) when no
  // robot is active or the swarm has separated.
  // With a policy (set_policy) the action is drawn with the policy's probabilities
  // (docs/optimise.md); in a state where the policy is uniform the draw is the uniform one,
  // so a uniform policy gives the same trials bit for bit.
  bool step(GridRng& rng, GridMove* move = nullptr);
  // Steps until no robot is active, the swarm has separated or steps() reaches `max_steps`
  // (the same steps and draws as calling step() that often, without a call per step).
  // Returns the number of steps made.
  std::uint64_t run(GridRng& rng, std::uint64_t max_steps);
  // A step with sensing errors (docs/noise.md): every robot takes a reading (its true state
  // with each link misread as `noise` says, draws from `noise_rng`); the robots whose reading
  // allows an action are the candidates; a uniformly random eligible candidate (no-repeat
  // rule of the behaviour) takes a uniformly random action allowed in its reading (draws from
  // `rng`). A move unsafe in the true arrangement is not made (would_collide,
  // would_separate); idle: no reading allowed an action. Safe moves are made with every
  // check that does not assume the rules (the target is empty, the swarm stays connected).
  NoisyStep noisy_step(GridRng& rng, GridRng& noise_rng, const GridSensingNoise& noise);
  // The policy must outlive the world and be for its rules; null: uniform.
  void set_policy(const rules::Policy* policy) { policy_ = policy; }
  // Moves `robot` by `action` (which must be allowed in its state), with every check.
  GridMove apply(int robot, int action);

  // The last move split the swarm (possible only under a layout that is not symmetric,
  // docs/method.md §3.2): the world makes no more steps.
  bool separated() const { return separated_; }

  bool all_desired() const;
  // The arrangement equals `desired` up to translation (and, without North, rotation).
  bool is_formed(const core::Pattern& desired) const;
  core::Pattern arrangement() const { return core::Pattern(pos_); }

  // From-scratch checks (slow): states, active set and grid agree with the positions, and
  // the swarm is connected (unless it has separated()). Throws SimulationBug.
  void verify() const;
  bool connected() const;

 private:
  [[noreturn, gnu::cold]] void bug(const std::string& what, const GridMove& move) const;
  int index_of(core::Cell c) const { return (c.x - origin_.x) + (c.y - origin_.y) * width_; }
  bool near_edge(core::Cell c) const;
  bool near_window_edge(int x, int y) const;  // window coordinates
  void recentre();
  core::State scan(int index) const;
  // The actions of robot `robot` in its own frame, from its world state.
  core::ActionMask own_actions(int robot, core::State world_state) const;
  // The actions of robot `robot` in its kept state (own frame).
  core::ActionMask actions_now(int robot) const {
    return !table_.empty() ? table_[state_[robot]] : own_actions(robot, state_[robot]);
  }
  void refresh(int robot) { set_actions(robot, actions_now(robot)); }
  // The robot's allowed actions (own frame) as kept: the table's row on the default path.
  core::ActionMask kept_actions(int robot) const {
    return default_path_ ? table_[state_[robot]] : mask_[robot];
  }
  // Keeps `mask` as the robot's allowed actions and its place in the active list.
  void set_actions(int robot, core::ActionMask mask);
  void flip_activity(int robot);  // joins or leaves the active list (swap-remove)
  bool locally_connected(core::State s, int action);
  bool check_locally(core::State s, int action);  // the memo's miss
  // Moves `robot` by world action `action` (the checks are the caller's) and updates the states.
  void commit(int robot, int action, const GridMove& move);
  // step, apply and commit for a layout of `Links` links (0: any number), so that the loops
  // over the links of the default layout unroll with constant bits. step_with inlines the
  // rest: one function per step, without the calls' register saves. Links = 8 is the default
  // path (default_path_): a symmetric layout of 8 links, the actions' table, no headings.
  // `Symmetric`: the layout is symmetric (symmetric_layout_), so the robots that see a cell are
  // read off the state of the robot there (watchers_of) and no seen_by_ words are kept.
  // Calls body.template operator()<Links, Symmetric>() for this world's path: the one place
  // that picks it.
  template <class Body>
  decltype(auto) on_path(Body&& body) {
    if (!symmetric_layout_) return body.template operator()<0, false>();
    if (default_path_) return body.template operator()<8, true>();
    return body.template operator()<0, true>();
  }
  template <int Links, bool Symmetric>
  [[gnu::always_inline]] bool step_with(GridRng& rng, GridMove* move);
  template <int Links, bool Symmetric>
  std::uint64_t run_with(GridRng& rng, std::uint64_t max_steps);
  template <int Links, bool Symmetric>
  [[gnu::always_inline]] GridMove apply_with(int robot, int action);
  template <int Links, bool Symmetric>
  [[gnu::always_inline]] void commit_with(int robot, int action, const GridMove& move);
  // commit's work: the move and the states it changes.
  template <int Links, bool Symmetric>
  [[gnu::always_inline]] void move_and_update(int robot, int action, const GridMove& move);
  // scan() with the bits of a layout of `Links` links as constants (0: scan()).
  template <int Links>
  core::State scan_with(int index) const {
    if constexpr (Links == 0) {
      return scan(index);
    } else {
      // The empty cells from the sign bits (an empty cell holds -1), complemented once.
      const int* around = grid_.data() + index;
      core::State empty = 0;
      for (int k = 0; k < Links; ++k)
        empty |= static_cast<core::State>(static_cast<std::uint32_t>(around[link_delta_[k]]) >> 31) << (Links - 1 - k);
      return ~empty & ((core::State{1} << Links) - 1);
    }
  }
  // Symmetric layouts: the robots that see the cell of a robot in state `s`, as a seen_by_
  // word (bit k: the robot at cell - offset k).
  std::uint64_t watchers_of(core::State s) const {
    if (!watch_.empty()) return watch_[s];
    std::uint64_t w = 0;
    for (; s; s &= s - 1) w |= watch_bit_[static_cast<std::size_t>(std::countr_zero(s))];
    return w;
  }

  const rules::RuleSet* rules_;
  bool full_checks_;
  int reach_ = 1;                 // largest offset of a link or a move
  int width_ = 0, height_ = 0;
  core::Cell origin_;                   // the absolute cell of grid index 0
  std::vector<int> grid_;         // robot index or -1
  // Per cell, bit k: a robot at cell - link_delta_[k] (it sees the cell by link k). Kept
  // only under a layout that is not symmetric (empty otherwise: watchers_of).
  std::vector<std::uint64_t> seen_by_;
  std::vector<char> edge_;        // per cell: within reach_ of the window's edge
  // actions_of by state id, copied for layouts up to kCopiedLinks links without headings (else empty).
  std::vector<core::ActionMask> table_;
  static constexpr int kCopiedLinks = 12;
  std::vector<core::Cell> move_cell_;        // each action's offset
  LocalSeparationCheck local_check_;
  void mark_seen(int index);  // a robot at `index`: set its bit in the cells it sees
  std::vector<std::ptrdiff_t> link_delta_;  // grid index offset of each link
  std::vector<core::State> link_bit_;
  // Symmetric layouts: per state bit i, the seen_by_ bit of the robot it senses (the link of
  // minus the bit's offset); watch_: watchers_of by state for layouts up to kCopiedLinks links.
  std::vector<std::uint64_t> watch_bit_;
  std::vector<std::uint64_t> watch_;
  std::vector<int> move_delta_;   // grid index offset of each action
  // Per action: the bit of seen_by_ by which the mover sees its old cell from the new one (0: it does not).
  std::vector<std::uint64_t> sees_back_;
  std::vector<core::Cell> pos_;
  std::vector<int> idx_;          // grid index of each robot
  std::vector<core::State> state_;
  // Allowed actions of each robot's state, in its own frame; not kept on the default path
  // (kept_actions).
  std::vector<core::ActionMask> mask_;
  std::vector<unsigned char> active_of_;  // default path: per state, 1 when it allows an action
  std::vector<int> heading_;      // quarter turns per robot (empty: all North)
  const core::StateRotation* rotation_ = nullptr;
  const rules::Policy* policy_ = nullptr;
  std::vector<int> active_;
  std::vector<int> slot_;         // index in active_, or -1
  int last_mover_ = -1;
  bool symmetric_layout_ = true;
  bool default_path_ = false;     // step_with<8, true> applies
  bool separated_ = false;
  std::uint64_t steps_ = 0;
  std::uint64_t recentres_ = 0;
  std::uint64_t checked_moves_ = 0, globally_checked_moves_ = 0;
  // Local separation check per state, filled on first use: bit a whether action a was
  // checked, bit 32 + a its result.
  std::vector<std::uint64_t> local_memo_;
};

// ASCII art of an arbitrary set of cells ('#' robot), North row first.
std::string arrangement_ascii(const std::vector<core::Cell>& cells);
// The same, rows joined with '/' (one CSV-friendly field).
std::string arrangement_rows(const std::vector<core::Cell>& cells);

}  // namespace swarmform::sim::grid
