#include "unique/arrangement_search.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "support/input_error.hpp"
#include "support/progress.hpp"
#include "unique/cap_bound.hpp"
#include "unique/search_progress.hpp"

namespace swarmform::unique {

using support::InputError;
using support::Progress;
using core::Cell;
using core::Layout;
using core::Offset;
using core::Pattern;
using core::State;

namespace {

// What the search knows about a grid cell.
constexpr std::uint8_t kUnknown = 0, kOccupied = 1, kEmpty = 2;
// Layouts up to this many links get a table from (known-occupied, known-empty) links to
// the static states that agree with them: 3^|L| index entries.
constexpr int kMaxTableLinks = 10;
// Work is split into at least this many subtrees (independent of --threads, so that the
// order of the arrangements is the same for any thread count).
constexpr std::size_t kTargetTasks = 4096;
// A static set this small is also kept as a sorted list for the generic candidate scan.
constexpr std::uint64_t kMaxListedStates = std::uint64_t{1} << 20;
// The largest cap smallest_cap looks for: a frontier robot's share of the closing bound is at
// most kCapSearchSize + 1. Under the presets the smallest cap has 3 robots (0.1 ms to find);
// for a static set with no cap of 5 the look takes 17 ms (6: 140 ms).
constexpr int kCapSearchSize = 5;

// One decision of the search: the robot on `cell` takes local state `state`, and the
// reverse-only cells (cells that see it but that it does not see) are occupied as `reverse`.
struct Decision {
  int cell = 0;
  State state = 0;
  State reverse = 0;
};

// The static states that agree with (known-occupied O, known-empty E) links: the range
// states[start[i] .. start[i+1]) for index i = sum over links of 3^k (O) or 2*3^k (E) (a link
// is unknown, occupied or empty), each range sorted by (popcount, id).
struct CandidateTable {
  std::vector<std::uint32_t> start;  // size 3^L + 1
  std::vector<State> states;
  // Per index: the fewest new robots a candidate adds (the first one's links beyond O), so
  // that the search does not count bits per frontier robot (the default x86-64 target has no
  // popcount instruction); 0 for an empty range, which the search tests first.
  std::vector<std::uint8_t> fewest_new;
};

// Everything the searchers share, read-only.
struct SearchPlan {
  int links = 0;
  State full = 0;
  int reverse_links = 0;          // offsets -l with l in L and -l not in L
  std::vector<int> delta;         // grid index delta per layout link, then per reverse offset
  std::size_t robots = 0;
  int width = 0, height = 0, x_min = 0, y_min = 0;
  int origin = 0;
  std::vector<std::uint8_t> initial;
  const StaticSet* statics = nullptr;
  bool table = false;
  std::vector<std::uint32_t> ternary;      // per link mask m: sum of 3^k over its links k
  CandidateTable main;                     // every static state
  std::size_t index(State occupied, State empty) const { return ternary[occupied] + 2 * ternary[empty]; }
  bool has_list = false;
  std::vector<State> list;
  std::vector<int> desired_cells;          // grid indices of the desired pattern, or empty
  bool turns = false;                      // classes under quarter turns (no North)
  // Up to turns by root class (docs/unique.md "Without North"): the root robot is one of the
  // arrangement's smallest class (class_key), turned so that its state is the class's
  // representative, at the origin of a box reaching `span` every way.
  bool by_class = false;
  std::vector<State> root_states;              // per static class, by ascending class_key: its representative
  std::vector<std::uint64_t> root_keys;        // their class keys
  std::vector<CandidateTable> class_tables;    // per class: the static states whose class key is >= its key
  std::vector<std::uint8_t> after_origin;      // per grid cell: 1 when it comes after the origin in Cell order
  std::vector<Cell> desired_smallest_turn;     // with turns: the desired pattern's smallest turn (sorted cells)
  int desired_width = 0, desired_height = 0;
  std::vector<std::uint64_t> key_of;           // by root class: class_key of every state
  std::shared_ptr<const core::StateRotation> rotation;

  // The closing bound (docs/unique.md): smallest_cap of the static set, 0 when the bound is
  // off (layouts that are not symmetric or reach beyond one cell, or without the table).
  int cap_min = 0;
  int least_width = 0, least_height = 0;  // ArrangementSearchOptions::least_width, least_height
  Cell cell_of(int index) const { return {index % width + x_min, index / width + y_min}; }
  // The order of the classes for the root: most links first, then the representative's id.
  std::uint64_t class_key(State s) const {
    if (!key_of.empty()) return key_of[s];
    const State rep = rotation->representative(s);
    return (static_cast<std::uint64_t>(links - std::popcount(rep)) << links) | rep;
  }
  int index_of(Cell c) const { return (c.y - y_min) * width + (c.x - x_min); }
};

std::uint64_t binomial_sum(int n, int r) {
  // sum_{k=0..r} C(n,k), saturating.
  std::uint64_t total = 0, c = 1;
  for (int k = 0; k <= r && k <= n; ++k) {
    total += c;
    if (total > (std::uint64_t{1} << 62)) return total;
    c = c * static_cast<std::uint64_t>(n - k) / static_cast<std::uint64_t>(k + 1);
  }
  return total;
}

// The candidate table of `states` (sorted by popcount, stably).
CandidateTable make_table(int links, State full, const std::vector<std::uint32_t>& ternary,
                          const std::vector<State>& states) {
  CandidateTable t;
  std::size_t index_count = 1;
  for (int k = 0; k < links; ++k) index_count *= 3;
  auto for_each_index = [&](State s, auto&& f) {
    const State outside = full & ~s;
    for (State o = s;; o = (o - 1) & s) {
      for (State e = outside;; e = (e - 1) & outside) {
        f(static_cast<std::size_t>(ternary[o] + 2 * ternary[e]));
        if (e == 0) break;
      }
      if (o == 0) break;
    }
  };
  std::vector<std::uint32_t> count(index_count + 1, 0);
  for (State s : states) for_each_index(s, [&](std::size_t i) { ++count[i + 1]; });
  for (std::size_t i = 0; i < index_count; ++i) count[i + 1] += count[i];
  t.start = count;
  t.states.resize(count[index_count]);
  for (State s : states) for_each_index(s, [&](std::size_t i) { t.states[count[i]++] = s; });
  t.fewest_new.assign(index_count, 0);
  for (std::size_t i = 0; i < index_count; ++i) {
    if (t.start[i] == t.start[i + 1]) continue;
    int occupied = 0;  // base-3 digits of i equal to 1: the known-occupied links
    for (std::size_t rest = i; rest > 0; rest /= 3) occupied += rest % 3 == 1;
    t.fewest_new[i] = static_cast<std::uint8_t>(std::popcount(t.states[t.start[i]]) - occupied);
  }
  return t;
}

// `turns`: count classes under quarter turns; `by_class`: by root class (layouts of at most
// kMaxTableLinks links), else by keeping one turn per class at the leaves.
SearchPlan make_plan(const Layout& layout, const StaticSet& statics, std::size_t robots, const Pattern* desired,
                     bool turns = false, bool by_class = false) {
  SearchPlan p;
  p.turns = turns;
  p.by_class = turns && by_class && layout.size() <= kMaxTableLinks;
  if (p.by_class) {
    p.rotation = std::make_shared<const core::StateRotation>(layout, core::ActionSpace::for_layout(layout));
    p.links = layout.size();
    std::vector<std::uint64_t> keys(std::size_t{1} << p.links);
    for (State s = 0; s < (State{1} << p.links); ++s) keys[s] = p.class_key(s);
    p.key_of = std::move(keys);
  }
  p.links = layout.size();
  p.full = layout.full_mask();
  p.robots = robots;
  p.statics = &statics;
  std::vector<Offset> look = layout.offsets();
  for (auto o : layout.offsets())
    if (!layout.contains(-o)) look.push_back(-o);
  p.reverse_links = static_cast<int>(look.size()) - p.links;

  // The first robot is the row-major first cell (northernmost, then westernmost) at the
  // origin; every robot is within (N-1)*reach of it, and at or after it in row-major order.
  const int reach = layout.reach();
  const int span = static_cast<int>(robots - 1) * reach;
  p.x_min = -span - reach;
  p.y_min = -span - reach;
  p.width = 2 * (span + reach) + 1;
  p.height = p.by_class ? p.width : span + 2 * reach + 1;
  for (auto o : look) p.delta.push_back(o.y * p.width + o.x);
  p.initial.assign(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height), kEmpty);
  for (int y = -span; y <= (p.by_class ? span : 0); ++y)
    for (int x = -span; x <= span; ++x)
      if (p.by_class || y < 0 || x >= 0) p.initial[static_cast<std::size_t>(p.index_of({x, y}))] = kUnknown;
  p.origin = p.index_of({0, 0});
  p.initial[static_cast<std::size_t>(p.origin)] = kOccupied;
  if (p.by_class) {
    p.after_origin.assign(p.initial.size(), 0);
    for (std::size_t i = 0; i < p.initial.size(); ++i)
      p.after_origin[i] = p.cell_of(static_cast<int>(i)) > Cell{0, 0};
  }

  std::vector<State> by_size = statics.list();
  if (p.links <= kMaxTableLinks) {
    std::stable_sort(by_size.begin(), by_size.end(),
                     [](State a, State b) { return std::popcount(a) < std::popcount(b); });
    p.ternary.assign(std::size_t{1} << p.links, 0);
    for (State m = 1; m < (State{1} << p.links); ++m) {
      const int low = std::countr_zero(m);
      std::uint32_t power = 1;
      for (int k = 0; k < low; ++k) power *= 3;
      p.ternary[m] = p.ternary[m & (m - 1)] + power;
    }
    p.main = make_table(p.links, p.full, p.ternary, by_size);
    p.table = true;
    if (p.by_class) {
      for (State s : by_size) p.root_states.push_back(p.rotation->representative(s));
      std::sort(p.root_states.begin(), p.root_states.end(),
                [&](State a, State b) { return p.class_key(a) < p.class_key(b); });
      p.root_states.erase(std::unique(p.root_states.begin(), p.root_states.end()), p.root_states.end());
      for (State r : p.root_states) {
        const std::uint64_t key = p.class_key(r);
        p.root_keys.push_back(key);
        std::vector<State> allowed;
        for (State s : by_size)
          if (p.class_key(s) >= key) allowed.push_back(s);
        p.class_tables.push_back(make_table(p.links, p.full, p.ternary, allowed));
      }
    }
  } else if (statics.size() <= kMaxListedStates) {
    p.list = std::move(by_size);
    p.has_list = true;
  }
  // With caps of one robot the shares are at most 1 (every partial arrangement of an
  // all-static set can be finished, say): the bound would cost more than it cuts.
  if (p.table && layout.symmetric() && reach == 1) {
    const int cap = smallest_cap(layout, statics, kCapSearchSize);
    p.cap_min = cap >= 2 ? cap : 0;
  }

  if (desired && desired->size() == robots) {
    const Cell first = desired->cells().front();
    for (auto c : desired->cells()) p.desired_cells.push_back(p.index_of(c - first));
    if (p.turns) {
      p.desired_width = desired->width();
      p.desired_height = desired->height();
      for (const Pattern& t : core::distinct_turns(*desired))
        if (p.desired_smallest_turn.empty() || t.cells() < p.desired_smallest_turn) p.desired_smallest_turn = t.cells();
    }
  }
  return p;
}

struct TaskResult {
  std::uint64_t count = 0;
  std::uint64_t fixed = 0;
  std::uint64_t nodes = 0;
  bool desired_found = false;
  std::vector<Pattern> kept;
  std::vector<int> orbit_sizes;
};

// Only the first max_kept arrangements in task order are returned. Once the finished tasks
// 0..p-1 together hold that many, the tasks from p on need keep none: they are told so when
// they start, and those already finished drop theirs. The result is the same; the memory
// holds about max_kept arrangements per worker instead of per task.
class KeptBudget {
 public:
  // `stop` (may be null) is set once the first max_kept are known (stop_once_kept).
  KeptBudget(std::vector<TaskResult>& results, std::size_t max_kept, std::atomic<bool>* stop = nullptr)
      : results_(results), max_kept_(max_kept), done_(results.size(), 0), stop_(stop) {}
  std::size_t keep_for(std::size_t task) const {
    return task >= cutoff_.load(std::memory_order_acquire) ? 0 : max_kept_;
  }
  // The arrangements kept by the tasks before `task` when every one of them is done (0 when
  // some are not: a lower bound either way).
  std::size_t kept_before(std::size_t task) {
    std::lock_guard<std::mutex> lock(mutex_);
    return prefix_ == task ? kept_ : 0;
  }
  void finished(std::size_t task) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_[task] = 1;
    while (prefix_ < done_.size() && done_[prefix_]) kept_ += results_[prefix_++].kept.size();
    if (cutoff_.load() == kNone && kept_ >= max_kept_) {
      cutoff_.store(prefix_, std::memory_order_release);
      if (stop_ && prefix_ < done_.size()) *stop_ = true;  // the subtrees not done are past the cutoff
      for (std::size_t t = prefix_; t < done_.size(); ++t)
        if (done_[t]) drop(t);
    } else if (task >= cutoff_.load()) {
      drop(task);
    }
  }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  void drop(std::size_t t) {
    std::vector<Pattern>().swap(results_[t].kept);
    std::vector<int>().swap(results_[t].orbit_sizes);
  }
  std::vector<TaskResult>& results_;
  const std::size_t max_kept_;
  std::mutex mutex_;
  std::vector<char> done_;
  std::size_t prefix_ = 0, kept_ = 0;
  std::atomic<std::size_t> cutoff_{kNone};
  std::atomic<bool>* stop_;
};

// Shared by the workers: the arrangements found and the nodes searched so far (for
// progress) and the stop flag.
struct RunControl {
  std::atomic<std::uint64_t> found{0};
  std::atomic<std::uint64_t> nodes{0};  // the split's, every 65,536 of a worker's, each subtree's rest
  std::atomic<bool> stop{false};
  // stop_once_kept: the last task still needed (the first max_kept lie in it and before it);
  // the searchers of later tasks stop. No limit until a task holds enough.
  bool stop_once_kept = false;
  std::atomic<std::size_t> last_needed{std::numeric_limits<std::size_t>::max()};
  void need_no_task_after(std::size_t task) {
    for (std::size_t now = last_needed.load(); task < now && !last_needed.compare_exchange_weak(now, task);) {
    }
  }
  bool stop_at_counter_example = false;
  std::uint64_t stop_after_found = 0;  // > 0: stop once this many arrangements are found
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  Progress* progress = nullptr;
  SearchProgressNote* progress_note = nullptr;  // progress's note, in nodes (search_progress.hpp)
  std::function<void()> on_tick;                 // after every 65,536 nodes of a worker (SubtreeSearch::run)
  std::string note() {
    const std::uint64_t n = nodes.load(std::memory_order_relaxed);
    return progress_note ? progress_note->note(found.load(std::memory_order_relaxed), n, n) : std::string();
  }
};

class Searcher {
 public:
  Searcher(const SearchPlan& plan, RunControl* control = nullptr)
      : p_(plan), buffers_(plan.robots + 2), control_(control) {
    open_.resize(plan.robots + 1);  // the frontier never holds more than every robot
    reset();
  }

  // Every decision path of length `depth` (or shorter, ending in a complete arrangement).
  std::vector<std::vector<Decision>> collect(std::size_t depth) {
    reset();
    std::vector<std::vector<Decision>> tasks;
    tasks_ = &tasks;
    collect_depth_ = depth;
    nodes_ = 0;
    dfs();
    tasks_ = nullptr;
    return tasks;
  }

  // Nodes expanded by the last collect() or run().
  std::uint64_t nodes() const { return nodes_; }

  // `task`, `kept_before`: the task's index and the arrangements kept before it (for
  // stop_once_kept: the task stops once those and its own make max_kept).
  void run(const std::vector<Decision>& prefix, std::size_t max_kept, TaskResult& out, std::size_t task = 0,
           std::size_t kept_before = 0) {
    reset();
    task_ = task;
    kept_before_ = kept_before;
    if (p_.by_class && !prefix.empty())
      set_root_class(static_cast<std::size_t>(
          std::find(p_.root_states.begin(), p_.root_states.end(), prefix.front().state) - p_.root_states.begin()));
    for (const Decision& d : prefix) {
      const auto it = std::find(frontier_.begin(), frontier_.end(), d.cell);
      remove_frontier(static_cast<std::size_t>(it - frontier_.begin()));
      apply(d);
    }
    out_ = &out;
    max_kept_ = max_kept;
    nodes_ = 0;
    dfs();
    out.nodes += nodes_;
    if (control_) control_->nodes.fetch_add(nodes_ & 0xffff, std::memory_order_relaxed);  // the rest of tick()'s
    out_ = nullptr;
  }

 private:
  void set_root_class(std::size_t c) {
    t_ = &p_.class_tables[c];
    root_state_ = p_.root_states[c];
    root_key_ = p_.root_keys[c];
    root_chosen_ = true;
  }

  void reset() {
    t_ = &p_.main;
    root_state_ = 0;
    root_chosen_ = false;
    grid_ = p_.initial;
    trail_.clear();
    frontier_.assign(1, p_.origin);
    placed_.assign(1, p_.origin);
    path_.clear();
  }

  void masks(int cell, State& occupied, State& empty) const {
    occupied = empty = 0;
    const std::uint8_t* g = grid_.data() + cell;
    for (int k = 0; k < p_.links; ++k) {
      const std::uint8_t st = g[p_.delta[static_cast<std::size_t>(k)]];
      const State bit = State{1} << (p_.links - 1 - k);
      if (st == kOccupied) occupied |= bit;
      else if (st == kEmpty) empty |= bit;
    }
  }

  bool exists_candidate(State occupied, State empty, std::size_t remaining) const {
    const State free = p_.full & ~(occupied | empty);
    for (State sub = free;; sub = (sub - 1) & free) {
      if (static_cast<std::size_t>(std::popcount(sub)) <= remaining && p_.statics->contains(occupied | sub))
        return true;
      if (sub == 0) return false;
    }
  }

  void generic_candidates(State occupied, State empty, std::size_t remaining, std::vector<State>& out) const {
    out.clear();
    const State free = p_.full & ~(occupied | empty);
    const int f = std::popcount(free);
    const int r = static_cast<int>(std::min<std::size_t>(remaining, static_cast<std::size_t>(f)));
    if (p_.has_list && p_.list.size() < binomial_sum(f, r)) {
      for (State s : p_.list)
        if ((s & occupied) == occupied && !(s & empty) &&
            static_cast<std::size_t>(std::popcount(s & ~occupied)) <= remaining)
          out.push_back(s);
      return;
    }
    State position[64];
    int n = 0;
    for (State m = free; m; m &= m - 1) position[n++] = m & (~m + 1);
    for (int k = 0; k <= r; ++k) {
      // Every k-subset of the free links (Gosper's hack over n positions).
      if (k == 0) {
        if (p_.statics->contains(occupied)) out.push_back(occupied);
        continue;
      }
      const std::uint64_t limit = std::uint64_t{1} << n;
      for (std::uint64_t comb = (std::uint64_t{1} << k) - 1; comb < limit;) {
        State s = occupied;
        for (std::uint64_t c = comb; c; c &= c - 1) s |= position[std::countr_zero(c)];
        if (p_.statics->contains(s)) out.push_back(s);
        const std::uint64_t low = comb & (~comb + 1);
        const std::uint64_t ripple = comb + low;
        comb = ripple | (((comb ^ ripple) >> 2) / low);
      }
    }
  }

  void remove_frontier(std::size_t pos) {
    frontier_[pos] = frontier_.back();
    frontier_.pop_back();
  }
  void restore_frontier(std::size_t pos, int cell) {
    if (pos == frontier_.size()) {
      frontier_.push_back(cell);
    } else {
      frontier_.push_back(frontier_[pos]);
      frontier_[pos] = cell;
    }
  }

  void set_cell(int index, bool occupied) {
    std::uint8_t& st = grid_[static_cast<std::size_t>(index)];
    if (st != kUnknown) return;  // already known, and the decision agrees with it
    st = occupied ? kOccupied : kEmpty;
    trail_.push_back(index);
    if (occupied) {
      frontier_.push_back(index);
      placed_.push_back(index);
    }
  }

  void apply(const Decision& d) {
    for (int k = 0; k < p_.links; ++k)
      set_cell(d.cell + p_.delta[static_cast<std::size_t>(k)], (d.state >> (p_.links - 1 - k)) & 1);
    for (int i = 0; i < p_.reverse_links; ++i)
      set_cell(d.cell + p_.delta[static_cast<std::size_t>(p_.links + i)], (d.reverse >> i) & 1);
  }

  void undo(std::size_t trail_mark, std::size_t frontier_mark, std::size_t placed_mark) {
    while (trail_.size() > trail_mark) {
      grid_[static_cast<std::size_t>(trail_.back())] = kUnknown;
      trail_.pop_back();
    }
    frontier_.resize(frontier_mark);
    placed_.resize(placed_mark);
  }

  bool occupied_at(const std::vector<int>& cells) const {
    return std::all_of(cells.begin(), cells.end(), [&](int i) { return grid_[static_cast<std::size_t>(i)] == kOccupied; });
  }

  // By root class: whether this placement is its class's canonical one. Every robot of the
  // root's class, turned so that its state is the root's, gives a placement of the same class
  // with that robot at the origin; the canonical one has the smallest sorted cell list.
  // When it is canonical, `symmetries` is the number of turns that map the arrangement onto
  // itself (1, 2 or 4): the placements equal to this one.
  bool canonical_placement(int& symmetries) {
    own_.assign(cells_.begin(), cells_.end());
    std::sort(own_.begin(), own_.end());
    symmetries = 1;
    for (std::size_t r = 0; r < placed_.size(); ++r) {
      State occupied, empty;
      masks(placed_[r], occupied, empty);
      if (p_.class_key(occupied) != root_key_) continue;
      for (int k = 0; k < 4; ++k) {
        if ((r == 0 && k == 0) || p_.rotation->turn(occupied, k) != root_state_) continue;
        other_.clear();
        for (Cell c : cells_) other_.push_back(core::turn(c - cells_[r], k));
        std::sort(other_.begin(), other_.end());
        if (other_ < own_) return false;
        if (other_ == own_) ++symmetries;
      }
    }
    return true;
  }

  // Up to turns, at a leaf: turn k of cells_, normalised as a Pattern is (smallest x and y 0,
  // sorted), into turns_[k].
  void turn_cells(int k) {
    auto& t = turns_[static_cast<std::size_t>(k)];
    t.clear();
    int min_x = std::numeric_limits<int>::max(), min_y = min_x;
    for (Cell c : cells_) {
      const Cell d = core::turn(c, k);
      t.push_back(d);
      min_x = std::min(min_x, d.x);
      min_y = std::min(min_y, d.y);
    }
    for (Cell& d : t) d = {d.x - min_x, d.y - min_y};
    std::sort(t.begin(), t.end());
  }

  // With turns_[0..3] filled: how many are distinct; `smallest` is set to the first smallest.
  int leaf_turns(int& smallest) const {
    int orbit = 0;
    smallest = 0;
    for (int k = 0; k < 4; ++k) {
      const auto& t = turns_[static_cast<std::size_t>(k)];
      bool seen = false;
      for (int j = 0; j < k && !seen; ++j) seen = turns_[static_cast<std::size_t>(j)] == t;
      if (!seen) ++orbit;
      if (t < turns_[static_cast<std::size_t>(smallest)]) smallest = k;
    }
    return orbit;
  }

  void leaf_up_to_turns() {
    TaskResult& out = *out_;
    cells_.clear();
    for (int i : placed_) cells_.push_back(p_.cell_of(i));
    const bool stopping = control_ && control_->stop_at_counter_example;
    bool counted = true;  // this leaf stands for its class
    bool turned = false;  // turns_ filled
    int orbit = 0;
    if (p_.by_class) {
      int symmetries = 1;
      counted = canonical_placement(symmetries);
      if (!counted && !stopping) return;
      orbit = 4 / symmetries;
    } else {
      // The leaf filter: counted when no turn is smaller.
      ++out.fixed;
      turn_cells(0);
      for (int k = 1; k < 4; ++k) {
        turn_cells(k);
        if (turns_[static_cast<std::size_t>(k)] < turns_[0]) {
          counted = false;
          if (!stopping) return;
        }
      }
      turned = true;
    }
    // The desired pattern counts in any turn (compare the smallest turns); only an arrangement
    // with its bounding box can be it.
    int min_x = std::numeric_limits<int>::max(), min_y = min_x, max_x = std::numeric_limits<int>::min(), max_y = max_x;
    for (Cell c : cells_) {
      min_x = std::min(min_x, c.x);
      max_x = std::max(max_x, c.x);
      min_y = std::min(min_y, c.y);
      max_y = std::max(max_y, c.y);
    }
    const int w = max_x - min_x + 1, h = max_y - min_y + 1;
    const bool maybe_desired = !p_.desired_cells.empty() && ((w == p_.desired_width && h == p_.desired_height) ||
                                                             (w == p_.desired_height && h == p_.desired_width));
    if (!turned && (maybe_desired || !counted || out.kept.size() < max_kept_)) {
      for (int k = 0; k < 4; ++k) turn_cells(k);
      turned = true;
    }
    int smallest = 0;
    if (turned) orbit = leaf_turns(smallest);
    const auto& shown = turns_[static_cast<std::size_t>(smallest)];
    const bool desired = maybe_desired && shown == p_.desired_smallest_turn;
    if (!counted && (desired || !stopping)) return;
    // Each class once; it is shown in its turn with the smallest sorted cell list.
    if (p_.by_class) out.fixed += static_cast<std::uint64_t>(orbit);
    ++out.count;
    if (control_) control_->found.fetch_add(1, std::memory_order_relaxed);
    if (desired) out.desired_found = true;
    if (out.kept.size() < max_kept_) {
      out.kept.emplace_back(shown);
      out.orbit_sizes.push_back(orbit);
      kept_one();
    }
    if (!desired && stopping) {
      control_->stop = true;
      stopped_ = true;
    }
  }

  void leaf() {
    TaskResult& out = *out_;
    if (p_.turns) {
      leaf_up_to_turns();
      return;
    }
    ++out.fixed;
    const bool desired = !p_.desired_cells.empty() && occupied_at(p_.desired_cells);
    ++out.count;
    if (control_) control_->found.fetch_add(1, std::memory_order_relaxed);
    if (desired) out.desired_found = true;
    if (out.kept.size() < max_kept_) {
      std::vector<Cell> cells;
      cells.reserve(placed_.size());
      for (int i : placed_) cells.push_back(p_.cell_of(i));
      out.kept.emplace_back(std::move(cells));
      out.orbit_sizes.push_back(1);
      kept_one();
    }
    if (control_ && ((!desired && control_->stop_at_counter_example) ||
                     (control_->stop_after_found > 0 && control_->found.load() >= control_->stop_after_found))) {
      control_->stop = true;
      stopped_ = true;
    }
  }

  // Tries the decision (cell, s) with every consistent occupancy of the reverse-only cells.
  void branch(int cell, State s, std::size_t new_cells, std::size_t remaining) {
    State rev_occupied = 0, rev_unknown = 0;
    for (int i = 0; i < p_.reverse_links; ++i) {
      const std::uint8_t st = grid_[static_cast<std::size_t>(cell + p_.delta[static_cast<std::size_t>(p_.links + i)])];
      if (st == kOccupied) rev_occupied |= State{1} << i;
      else if (st == kUnknown) rev_unknown |= State{1} << i;
    }
    for (State sub = rev_unknown;; sub = (sub - 1) & rev_unknown) {
      if (new_cells + static_cast<std::size_t>(std::popcount(sub)) <= remaining) {
        const Decision d{cell, s, rev_occupied | sub};
        const std::size_t tm = trail_.size(), fm = frontier_.size(), pm = placed_.size();
        apply(d);
        path_.push_back(d);
        dfs();
        if (stopped_) {
          path_.pop_back();
          undo(tm, fm, pm);
          return;
        }
        path_.pop_back();
        undo(tm, fm, pm);
      }
      if (sub == 0) break;
    }
  }

  // Decide the most constrained robot first; a robot with no consistent static state
  // ends this branch at once (false).
  bool select(std::size_t remaining, std::size_t& best, State& best_o, State& best_e) {
    std::uint64_t best_score = ~std::uint64_t{0};
    // The closing bound needs every frontier robot's "needs a new neighbour" (closable()):
    // collected here, without the early stop, when the bound can cut at all.
    const bool bound = p_.cap_min > 0 && frontier_.size() * static_cast<std::size_t>(p_.cap_min) > remaining;
    open_count_ = 0;
    for (std::size_t i = 0; i < frontier_.size(); ++i) {
      State o, e;
      masks(frontier_[i], o, e);
      std::uint64_t score;
      if (p_.table) {
        const std::size_t idx = p_.index(o, e);
        const std::uint32_t b = t_->start[idx], en = t_->start[idx + 1];
        if (b == en || t_->fewest_new[idx] > remaining) return false;
        score = en - b;
        if (bound && t_->fewest_new[idx] > 0) open_[open_count_++] = frontier_[i];
      } else {
        score = static_cast<std::uint64_t>(std::popcount(p_.full & ~(o | e)));
        if (score <= 6 && !exists_candidate(o, e, remaining)) return false;
      }
      if (score < best_score) {
        best_score = score;
        best = i;
        best_o = o;
        best_e = e;
        if (score <= 1 && !bound) break;
      }
    }
    return !bound || closable(remaining);
  }

  // The closing bound (docs/unique.md, "The closing bound"): every frontier robot that needs
  // a new neighbour (no candidate state without one) is next to a component of new robots.
  // A component next to that robot alone holds at least cap_min robots; one that also reaches
  // another frontier robot at distance d holds at least floor((d - 1) / 2) robots within
  // that distance of it, and those balls of different frontier robots do not meet. So the
  // remaining robots must be at least the sum over such robots of min(cap_min,
  // floor((delta - 1) / 2)), delta the distance to the nearest other frontier robot (in
  // cells, Chebyshev). False when they are not. Called by select() with the open robots listed.
  bool closable(std::size_t remaining) const {
    const std::size_t cap = static_cast<std::size_t>(p_.cap_min);
    const std::size_t open = open_count_;
    if (open * cap <= remaining) return true;  // the sum cannot exceed cap per open robot
    std::size_t needed = 0;
    for (std::size_t i = 0; i < open; ++i) {
      const int xi = open_[i] % p_.width, yi = open_[i] / p_.width;
      std::size_t share = cap;
      for (std::size_t j = 0; j < frontier_.size() && share > 0; ++j) {
        if (frontier_[j] == open_[i]) continue;
        const int d = std::max(std::abs(frontier_[j] % p_.width - xi), std::abs(frontier_[j] / p_.width - yi));
        share = std::min(share, static_cast<std::size_t>((d - 1) / 2));
      }
      needed += share;
      if (needed > remaining) return false;
    }
    return true;
  }

  // Every decision for the robot on `cell` (for the estimator).
  void decisions(int cell, State o, State e, std::size_t remaining, std::vector<Decision>& out) {
    out.clear();
    std::vector<State> states;
    if (p_.table) {
      const std::size_t idx = p_.index(o, e);
      for (std::uint32_t j = t_->start[idx]; j < t_->start[idx + 1]; ++j) states.push_back(t_->states[j]);
    } else {
      generic_candidates(o, e, remaining, states);
    }
    for (State s : states) {
      const std::size_t new_cells = static_cast<std::size_t>(std::popcount(s & ~o));
      if (new_cells > remaining) continue;
      if (p_.by_class && s == root_state_ && p_.after_origin[static_cast<std::size_t>(cell)]) continue;
      State rev_occupied = 0, rev_unknown = 0;
      for (int i = 0; i < p_.reverse_links; ++i) {
        const std::uint8_t st =
            grid_[static_cast<std::size_t>(cell + p_.delta[static_cast<std::size_t>(p_.links + i)])];
        if (st == kOccupied) rev_occupied |= State{1} << i;
        else if (st == kUnknown) rev_unknown |= State{1} << i;
      }
      for (State sub = rev_unknown;; sub = (sub - 1) & rev_unknown) {
        if (new_cells + static_cast<std::size_t>(std::popcount(sub)) <= remaining)
          out.push_back({cell, s, rev_occupied | sub});
        if (sub == 0) break;
      }
    }
  }

 public:
  // One random descent from the root (Knuth's estimator): the product of the branching
  // factors on the path estimates the tree; adds it to `leaves` when the path ends in an
  // arrangement and to `nodes` for every node on the way.
  template <class Rng>
  void probe(Rng& rng, double& leaves, double& nodes) {
    reset();
    double weight = 1;
    std::vector<Decision> options;
    if (p_.by_class) {
      // The root: one of the classes that fit.
      nodes += 1;
      std::vector<std::size_t> fit;
      for (std::size_t c = 0; c < p_.root_states.size(); ++c)
        if (static_cast<std::size_t>(std::popcount(p_.root_states[c])) <= p_.robots - 1) fit.push_back(c);
      if (fit.empty()) return;
      const std::size_t c = fit[std::uniform_int_distribution<std::size_t>(0, fit.size() - 1)(rng)];
      weight *= static_cast<double>(fit.size());
      set_root_class(c);
      remove_frontier(0);
      apply({p_.origin, p_.root_states[c], 0});
    }
    for (;;) {
      if (frontier_.empty()) {
        if (placed_.size() == p_.robots && extent_reachable(0)) leaves += weight;
        return;
      }
      nodes += weight;
      const std::size_t remaining = p_.robots - placed_.size();
      if (!extent_reachable(remaining)) return;
      std::size_t best = 0;
      State o = 0, e = 0;
      if (!select(remaining, best, o, e)) return;
      const int cell = frontier_[best];
      decisions(cell, o, e, remaining, options);
      if (options.empty()) return;
      remove_frontier(best);
      weight *= static_cast<double>(options.size());
      apply(options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)]);
    }
  }

 private:
  // Every 65536 nodes: progress, and the time limit.
  void tick() {
    if (task_ > control_->last_needed.load(std::memory_order_relaxed)) {  // abandoned: not needed
      stopped_ = true;
      return;
    }
    if (control_->stop.load(std::memory_order_relaxed) || std::chrono::steady_clock::now() >= control_->deadline) {
      control_->stop = true;
      stopped_ = true;
      return;
    }
    control_->nodes.fetch_add(0x10000, std::memory_order_relaxed);
    if (control_->progress) control_->progress->advance(0, control_->note());
    if (control_->on_tick) control_->on_tick();
  }

 public:
  bool stopped() const { return stopped_; }

 private:
  // The bounding box of the placed robots can still grow to the least width and height with
  // `remaining` robots (all of them placed: is that big).
  bool extent_reachable(std::size_t remaining) const {
    if (p_.least_width <= 0 && p_.least_height <= 0) return true;
    int x0 = std::numeric_limits<int>::max(), x1 = std::numeric_limits<int>::min(), y0 = x0, y1 = x1;
    for (int i : placed_) {
      const int x = i % p_.width, y = i / p_.width;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    const int left = static_cast<int>(remaining);
    return x1 - x0 + 1 + left >= p_.least_width && y1 - y0 + 1 + left >= p_.least_height;
  }

  void dfs() {
    if (frontier_.empty()) {
      if (placed_.size() == p_.robots && extent_reachable(0)) {
        if (tasks_) tasks_->push_back(path_);
        else leaf();
      }
      return;
    }
    if (tasks_ && path_.size() == collect_depth_) {
      tasks_->push_back(path_);
      return;
    }
    if (stopped_) return;
    if ((++nodes_ & 0xffff) == 0 && control_) tick();
    const std::size_t remaining = p_.robots - placed_.size();
    if (!extent_reachable(remaining)) return;
    if (p_.by_class && !root_chosen_) {
      // The root: each class's representative in turn, with that class's candidates.
      const int cell = frontier_.front();
      remove_frontier(0);
      for (std::size_t c = 0; c < p_.root_states.size() && !stopped_; ++c) {
        const State s = p_.root_states[c];
        const std::size_t new_cells = static_cast<std::size_t>(std::popcount(s));
        if (new_cells > remaining) continue;
        set_root_class(c);
        branch(cell, s, new_cells, remaining);
      }
      restore_frontier(0, cell);
      return;
    }

    std::size_t best = 0;
    State best_o = 0, best_e = 0;
    if (!select(remaining, best, best_o, best_e)) return;
    const int cell = frontier_[best];
    remove_frontier(best);
    const int occupied_count = std::popcount(best_o);
    if (p_.table) {
      const std::size_t idx = p_.index(best_o, best_e);
      const std::uint32_t b = t_->start[idx], en = t_->start[idx + 1];
      for (std::uint32_t j = b; j < en; ++j) {
        const State s = t_->states[j];
        const std::size_t new_cells = static_cast<std::size_t>(std::popcount(s) - occupied_count);
        if (new_cells > remaining) break;  // ranges are sorted by size
        // By root class: a robot after the origin in the root's state would be a smaller root.
        if (p_.by_class && s == root_state_ && p_.after_origin[static_cast<std::size_t>(cell)]) continue;
        branch(cell, s, new_cells, remaining);
        if (stopped_) break;
      }
    } else {
      std::vector<State>& candidates = buffers_[path_.size()];
      generic_candidates(best_o, best_e, remaining, candidates);
      for (State s : candidates) {
        branch(cell, s, static_cast<std::size_t>(std::popcount(s) - occupied_count), remaining);
        if (stopped_) break;
      }
    }
    restore_frontier(best, cell);
  }

  const SearchPlan& p_;
  const CandidateTable* t_ = nullptr;
  State root_state_ = 0;         // by root class: the root's state and its class key
  std::uint64_t root_key_ = 0;
  bool root_chosen_ = false;
  std::vector<Cell> cells_, own_, other_;  // leaf buffers up to turns
  std::array<std::vector<Cell>, 4> turns_;
  std::vector<std::uint8_t> grid_;
  std::vector<int> trail_, frontier_, placed_;
  // select()'s list for closable(): the frontier robots that need a new neighbour.
  std::vector<int> open_;
  std::size_t open_count_ = 0;
  std::vector<Decision> path_;
  std::vector<std::vector<State>> buffers_;
  std::vector<std::vector<Decision>>* tasks_ = nullptr;
  std::size_t collect_depth_ = 0;
  TaskResult* out_ = nullptr;
  std::size_t max_kept_ = 0;
  std::size_t task_ = 0, kept_before_ = 0;
  std::uint64_t nodes_ = 0;
  RunControl* control_ = nullptr;
  bool stopped_ = false;
  // stop_once_kept: this task and those before it hold the first max_kept, so no later task is
  // needed and this one can stop.
  void kept_one() {
    if (control_ && control_->stop_once_kept && max_kept_ > 0 && kept_before_ + out_->kept.size() >= max_kept_) {
      control_->need_no_task_after(task_);
      stopped_ = true;
    }
  }
};

ArrangementEstimate estimate_plan(const SearchPlan& plan, std::size_t probes, std::uint64_t seed);

}  // namespace

ArrangementEstimate estimate_arrangements(const Layout& layout, const StaticSet& statics, std::size_t robots,
                                          std::size_t probes, std::uint64_t seed) {
  if (robots < 2)
    throw InputError(fmt::format("unique: the number of robots must be at least 2 (got {})", robots));
  return estimate_plan(make_plan(layout, statics, robots, nullptr), probes, seed);
}

namespace {

ArrangementEstimate estimate_plan(const SearchPlan& plan, std::size_t probes, std::uint64_t seed) {
  Searcher searcher(plan);
  std::mt19937_64 rng(seed);
  ArrangementEstimate est;
  est.probes = probes;
  double sum_leaves = 0, sum_sq = 0, sum_nodes = 0;
  for (std::size_t i = 0; i < probes; ++i) {
    double leaves = 0, nodes = 0;
    searcher.probe(rng, leaves, nodes);
    sum_leaves += leaves;
    sum_sq += leaves * leaves;
    sum_nodes += nodes;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, probes));
  est.arrangements = sum_leaves / n;
  est.nodes = sum_nodes / n;
  const double var = std::max(0.0, sum_sq / n - est.arrangements * est.arrangements);
  est.arrangements_stderr = std::sqrt(var / n);
  return est;
}

// The choice of the method up to turns (docs/unique.md "Without North"): Knuth's estimate of
// both trees, from a fixed number of probes with a fixed seed (so the choice, and with it the
// order of the arrangements, does not depend on threads or shards); more probes when the trees
// are large. The leaf filter's tree is the more irregular one and its estimate the lower
// (measured: 0.6 to 0.8 of its size against 0.8 to 1.0 for the root class's), hence the factor.
constexpr std::size_t kChoiceProbes = 1024, kChoiceProbesLarge = 65536;
// Below kSmallTree estimated nodes (milliseconds of search) the leaf filter is taken without
// building the root class's tables.
constexpr double kSmallTree = 1e5, kLargeTree = 2e6, kLeafFilterBias = 1.6;

SearchPlan make_search_plan(const Layout& layout, const StaticSet& statics, std::size_t robots,
                            const Pattern* desired, bool up_to_turns, TurnMethod method) {
  if (!up_to_turns || method == TurnMethod::leaf_filter || layout.size() > kMaxTableLinks)
    return make_plan(layout, statics, robots, desired, up_to_turns, false);
  if (method == TurnMethod::root_class) return make_plan(layout, statics, robots, desired, true, true);
  SearchPlan at_leaves = make_plan(layout, statics, robots, desired, true, false);
  double leaf_nodes = estimate_plan(at_leaves, kChoiceProbes, 1).nodes;
  if (leaf_nodes < kSmallTree) return at_leaves;
  SearchPlan by_class = make_plan(layout, statics, robots, desired, true, true);
  double class_nodes = estimate_plan(by_class, kChoiceProbes, 1).nodes;
  if (std::max(class_nodes, leaf_nodes) > kLargeTree) {
    class_nodes = estimate_plan(by_class, kChoiceProbesLarge, 1).nodes;
    leaf_nodes = estimate_plan(at_leaves, kChoiceProbesLarge, 1).nodes;
  }
  if (class_nodes <= kLeafFilterBias * leaf_nodes) return by_class;
  return at_leaves;
}

void check_search_inputs(const Layout& layout, const StaticSet& statics, std::size_t robots, bool up_to_turns) {
  if (robots < 2)
    throw InputError(fmt::format("unique: the number of robots must be at least 2 (got {})", robots));
  if (robots > 1024) throw InputError(fmt::format("unique: at most 1024 robots (got {})", robots));
  if (statics.links() != layout.size())
    throw InputError(fmt::format("unique: the static set is for {} links but layout {} has {}", statics.links(),
                                 layout.name(), layout.size()));
  if (up_to_turns) {
    // The classes are only meaningful when a turned arrangement is as static as the original.
    const core::StateRotation rotation(layout, core::ActionSpace::for_layout(layout), "--no-north: --layout",
                                       "--no-north: --actions");
    if (statics.size() <= kMaxListedStates)
      for (State s : statics.list())
        if (!statics.contains(rotation.turn(s, 1)))
          throw InputError(fmt::format("unique: without North the static states must be closed under quarter turns, "
                                       "but {} is static and its turn {} is not",
                                       s, rotation.turn(s, 1)));
  }
}

// Split the tree into subtrees: the shallowest depth that gives kTargetTasks of them.
// The nodes above that depth are counted once, from the last split.
std::vector<std::vector<Decision>> split_tasks(const SearchPlan& plan, std::uint64_t& split_nodes) {
  std::vector<std::vector<Decision>> tasks;
  Searcher splitter(plan);
  for (std::size_t depth = 1; depth <= plan.robots; ++depth) {
    tasks = splitter.collect(depth);
    split_nodes = splitter.nodes();
    if (tasks.size() >= kTargetTasks) break;
  }
  return tasks;
}

}  // namespace

ArrangementSearchResult search_arrangements(const Layout& layout, const StaticSet& statics, std::size_t robots,
                                            const Pattern* desired, const ArrangementSearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_search_inputs(layout, statics, robots, options.up_to_turns);
  SearchPlan plan = make_search_plan(layout, statics, robots, desired, options.up_to_turns, options.turn_method);
  if (!options.closing_bound) plan.cap_min = 0;
  if ((options.least_width > 0 || options.least_height > 0) && options.up_to_turns)
    throw support::InputError("the search: a least width or height needs North (arrangements up to turns have none)");
  plan.least_width = options.least_width;
  plan.least_height = options.least_height;

  std::uint64_t split_nodes = 0;
  const std::vector<std::vector<Decision>> tasks = split_tasks(plan, split_nodes);

  std::vector<TaskResult> results(tasks.size());
  // Stopping once it holds the first ones, the search's end is not the tree's: no eta then.
  Progress progress(options.stop_once_kept ? "unique: listing the first arrangements: subtrees" : "unique: subtrees",
                    tasks.size(), !options.progress);
  RunControl control;
  control.progress = &progress;
  control.stop_at_counter_example = options.stop_at_counter_example;
  control.stop_after_found = options.stop_after_found;
  control.stop_once_kept = options.stop_once_kept;
  if (options.max_seconds > 0)
    control.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(options.max_seconds));
  std::atomic<std::size_t> next{0};
  KeptBudget budget(results, options.max_kept, options.stop_once_kept ? &control.stop : nullptr);
  // The note's eta, in nodes against Knuth's estimate, is the fairer one. The estimate has its
  // own searcher and generator: the search is the same with or without it.
  progress.hide_count_eta();
  SearchProgressNote progress_note(
      options.progress && !options.stop_once_kept
          ? std::function<double()>([&] { return estimate_plan(plan, kProgressEstimateProbes, 1).nodes; })
          : nullptr);
  control.progress_note = &progress_note;
  control.nodes = split_nodes;
  auto worker = [&] {
    Searcher searcher(plan, &control);
    for (std::size_t t; !control.stop.load() && (t = next.fetch_add(1)) < tasks.size();) {
      if (t > control.last_needed.load()) break;  // stop_once_kept: the first ones lie before it
      searcher.run(tasks[t], budget.keep_for(t), results[t], t, options.stop_once_kept ? budget.kept_before(t) : 0);
      budget.finished(t);
      if (searcher.stopped()) break;
      progress.advance(1, control.note());
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(std::max<std::size_t>(1, tasks.size()))));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  progress.finish();

  ArrangementSearchResult result;
  result.tasks = tasks.size();
  result.nodes = split_nodes;
  result.by_root_class = plan.by_class;
  result.complete = !control.stop.load() && control.last_needed.load() == std::numeric_limits<std::size_t>::max();
  for (auto& r : results) {
    result.count += r.count;
    result.fixed_count += r.fixed;
    result.nodes += r.nodes;
    result.desired_found = result.desired_found || r.desired_found;
    for (std::size_t i = 0; i < r.kept.size(); ++i) {
      if (result.arrangements.size() >= options.max_kept) break;
      result.arrangements.push_back(std::move(r.kept[i]));
      result.orbit_sizes.push_back(r.orbit_sizes[i]);
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

struct SubtreeSearch::Impl {
  SearchPlan plan;
  std::vector<std::vector<Decision>> tasks;
  std::uint64_t split_nodes = 0;
};

SubtreeSearch::SubtreeSearch(const Layout& layout, const StaticSet& statics, std::size_t robots, const Pattern* desired,
                             bool up_to_turns, TurnMethod method)
    : impl_(std::make_unique<Impl>()) {
  check_search_inputs(layout, statics, robots, up_to_turns);
  impl_->plan = make_search_plan(layout, statics, robots, desired, up_to_turns, method);
  impl_->tasks = split_tasks(impl_->plan, impl_->split_nodes);
}

SubtreeSearch::~SubtreeSearch() = default;

std::size_t SubtreeSearch::subtrees() const { return impl_->tasks.size(); }

std::uint64_t SubtreeSearch::split_nodes() const { return impl_->split_nodes; }

double SubtreeSearch::estimated_nodes(std::size_t probes) const {
  return estimate_plan(impl_->plan, probes, 1).nodes;
}

SubtreeResult SubtreeSearch::run(std::size_t index, std::size_t max_kept,
                                 const std::function<void(std::uint64_t found)>& tick) const {
  static_assert(kTickNodes == 0x10000, "Searcher::tick runs every 65,536 nodes");
  RunControl control;
  if (tick) control.on_tick = [&] { tick(control.found.load(std::memory_order_relaxed)); };
  Searcher searcher(impl_->plan, tick ? &control : nullptr);
  TaskResult r;
  searcher.run(impl_->tasks.at(index), max_kept, r);
  SubtreeResult out;
  out.count = r.count;
  out.fixed_count = r.fixed;
  out.nodes = r.nodes;
  out.desired_found = r.desired_found;
  out.arrangements = std::move(r.kept);
  out.orbit_sizes = std::move(r.orbit_sizes);
  return out;
}

// As search_arrangements joins its tasks' results.
ArrangementSearchResult SubtreeSearch::join(std::vector<SubtreeResult> results, std::size_t max_kept) const {
  ArrangementSearchResult result;
  result.tasks = impl_->tasks.size();
  result.nodes = impl_->split_nodes;
  result.by_root_class = impl_->plan.by_class;
  for (auto& r : results) {
    result.count += r.count;
    result.fixed_count += r.fixed_count;
    result.nodes += r.nodes;
    result.desired_found = result.desired_found || r.desired_found;
    for (std::size_t i = 0; i < r.arrangements.size(); ++i) {
      if (result.arrangements.size() >= max_kept) break;
      result.arrangements.push_back(std::move(r.arrangements[i]));
      result.orbit_sizes.push_back(r.orbit_sizes[i]);
    }
  }
  return result;
}

}  // namespace swarmform::unique
