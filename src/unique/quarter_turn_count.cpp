#include "unique/quarter_turn_count.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "support/input_error.hpp"

namespace swarmform::unique {

namespace {

using core::Cell;

// One kind of centre: the turn is about a cell (0, 0) or about the corner (1/2, 1/2) shared by
// the cells (0, 0), (0, 1), (1, 0), (1, 1). The turn is clockwise, (x, y) -> (y, -x) about it.
struct Centre {
  bool corner = false;
  Cell turn(Cell c) const { return corner ? Cell{c.y, 1 - c.x} : Cell{c.y, -c.x}; }
};

// The cells within `half` of the centre (each coordinate), their orbits under the turn, and the
// graph in which two orbits are joined when a cell of one is linked to a cell of the other.
class OrbitGraph {
 public:
  OrbitGraph(const core::Layout& layout, Centre centre, int half) : layout_(layout), centre_(centre) {
    lo_ = centre.corner ? 1 - half : -half;
    hi_ = half;
    margin_ = layout.reach();
    stride_ = hi_ - lo_ + 1 + 2 * margin_;
    orbit_of_.assign(static_cast<std::size_t>(stride_) * static_cast<std::size_t>(stride_), -1);
    // The centre cell first (orbit 0), so that the sets holding it are those rooted at it.
    std::vector<Cell> order;
    if (!centre.corner) order.push_back({0, 0});
    for (int y = lo_; y <= hi_; ++y)
      for (int x = lo_; x <= hi_; ++x) order.push_back({x, y});
    for (const Cell first : order) {
      if (orbit_of_[index(first)] >= 0) continue;
      std::vector<Cell> orbit{first};
      for (Cell c = centre.turn(first); !(c == first); c = centre.turn(c)) orbit.push_back(c);
      const int id = static_cast<int>(orbits_.size());
      for (Cell c : orbit) orbit_of_[index(c)] = id;
      orbits_.push_back(std::move(orbit));
    }
    joined_.resize(orbits_.size());
    for (std::size_t a = 0; a < orbits_.size(); ++a) {
      const Cell p = orbits_[a].front();
      for (const core::Offset o : layout.offsets()) {
        const Cell q = p + o;
        if (!inside(q)) continue;
        const int b = orbit_of_[index(q)];
        if (b != static_cast<int>(a) && std::find(joined_[a].begin(), joined_[a].end(), b) == joined_[a].end())
          joined_[a].push_back(b);
      }
      std::sort(joined_[a].begin(), joined_[a].end());
    }
    occupied_.assign(orbit_of_.size(), 0);
    // The orbit at each link of each orbit's first cell (-1: outside the region).
    around_.resize(orbits_.size());
    for (std::size_t a = 0; a < orbits_.size(); ++a)
      for (int k = 0; k < layout.size(); ++k) {
        const Cell q = orbits_[a].front() + layout.offset(k);
        around_[a].push_back(inside(q) ? orbit_of_[index(q)] : -1);
      }
  }

  std::size_t size() const { return orbits_.size(); }
  const std::vector<int>& joined(int orbit) const { return joined_[static_cast<std::size_t>(orbit)]; }
  int links() const { return layout_.size(); }
  const std::vector<int>& around(int orbit) const { return around_[static_cast<std::size_t>(orbit)]; }
  // The orbit of the centre cell (-1 about a corner).
  int centre_orbit() const { return centre_.corner ? -1 : 0; }

  // The cells of these orbits: connected, and every robot's state static. (Pattern::states and
  // is_connected say the same, but build and sort a pattern: this runs for millions of sets.)
  bool all_static_and_connected(const std::vector<int>& chosen, const StaticSet& statics) {
    cells_.clear();
    for (int a : chosen)
      for (Cell c : orbits_[static_cast<std::size_t>(a)]) {
        cells_.push_back(c);
        occupied_[index(c)] = 1;
      }
    bool ok = true;
    for (Cell c : cells_) {
      core::State s = 0;
      for (int k = 0; k < layout_.size(); ++k)
        if (occupied_[index(c + layout_.offset(k))]) s |= layout_.bit(k);
      if (!statics.contains(s)) {
        ok = false;
        break;
      }
    }
    if (ok) ok = connected();
    for (Cell c : cells_) occupied_[index(c)] = 0;
    return ok;
  }

 private:
  bool inside(Cell c) const { return c.x >= lo_ && c.x <= hi_ && c.y >= lo_ && c.y <= hi_; }
  std::size_t index(Cell c) const {
    return static_cast<std::size_t>(c.x - lo_ + margin_) + static_cast<std::size_t>(c.y - lo_ + margin_) * static_cast<std::size_t>(stride_);
  }
  // Every cell reached from the first through links (either robot seeing the other).
  bool connected() {
    std::vector<Cell> stack{cells_.front()};
    occupied_[index(cells_.front())] = 2;
    std::size_t reached = 1;
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (const core::Offset o : layout_.offsets())
        for (const Cell d : {c + o, c - o})
          if (occupied_[index(d)] == 1) {
            occupied_[index(d)] = 2;
            ++reached;
            stack.push_back(d);
          }
    }
    return reached == cells_.size();
  }

  const core::Layout& layout_;
  Centre centre_;
  int lo_ = 0, hi_ = 0, margin_ = 0, stride_ = 0;
  std::vector<int> orbit_of_;
  std::vector<std::vector<Cell>> orbits_;
  std::vector<std::vector<int>> joined_, around_;
  std::vector<std::uint8_t> occupied_;  // 1: a robot; 2: a robot reached (connected)
  std::vector<Cell> cells_;
};

// Every set of `size` orbits joined in the orbit graph whose first orbit (by index) is `root`,
// each once (Redelmeier's method: an orbit leaves the untried list for good once tried). A
// branch ends early when some chosen orbit's cell can no longer be static: no static state lies
// between its neighbours chosen so far and those still possible (chosen, or not yet excluded:
// an orbit tried in this branch and left out, before the root, or outside the region never
// comes). The orbits' cells are turns of each other, so one cell per orbit is checked.
class JoinedSets {
 public:
  // `feasible` (empty: no early end): the bits [lo * 2^L + hi], L links, set when a static state
  // s has lo within s within hi.
  // `stop`: once true (set by the leaf), every branch ends.
  JoinedSets(const OrbitGraph& graph, int size, const std::vector<bool>& feasible, const bool& stop)
      : graph_(graph), size_(size), feasible_(feasible), stop_(stop), status_(graph.size(), kFree) {}
  // `barred`: an orbit never taken (-1: none).
  template <class Leaf>
  void from(int root, int barred, Leaf&& leaf) {
    std::fill(status_.begin(), status_.end(), kFree);
    for (int v = 0; v < root; ++v) status_[static_cast<std::size_t>(v)] = kOut;
    if (barred >= 0) status_[static_cast<std::size_t>(barred)] = kOut;
    root_ = root;
    status_[static_cast<std::size_t>(root)] = kPending;
    extend({root}, leaf);
  }

 private:
  enum : std::uint8_t { kFree, kPending, kChosen, kOut };

  template <class Leaf>
  void extend(std::vector<int> untried, Leaf& leaf) {
    const std::vector<int> entry = untried;
    while (!untried.empty() && !stop_) {
      const int u = untried.back();
      untried.pop_back();
      chosen_.push_back(u);
      status_[static_cast<std::size_t>(u)] = kChosen;
      if (static_cast<int>(chosen_.size()) == size_) {
        leaf(chosen_);
      } else if (can_be_static()) {
        std::vector<int> next = untried;
        const std::size_t first_added = next.size();
        for (int v : graph_.joined(u))
          if (status_[static_cast<std::size_t>(v)] == kFree) {
            status_[static_cast<std::size_t>(v)] = kPending;
            next.push_back(v);
          }
        std::vector<int> added(next.begin() + static_cast<std::ptrdiff_t>(first_added), next.end());
        extend(std::move(next), leaf);
        for (int v : added) status_[static_cast<std::size_t>(v)] = kFree;
      }
      chosen_.pop_back();
      status_[static_cast<std::size_t>(u)] = kOut;  // left out of the rest of this branch
    }
    for (int v : entry) status_[static_cast<std::size_t>(v)] = kPending;  // the caller's list again
  }

  bool can_be_static() const {
    if (feasible_.empty()) return true;
    const int links = graph_.links();
    for (int a : chosen_) {
      unsigned lo = 0, hi = 0;
      const std::vector<int>& around = graph_.around(a);
      for (int k = 0; k < links; ++k) {
        const int b = around[static_cast<std::size_t>(k)];
        if (b < 0) continue;  // outside the region: never a robot
        const std::uint8_t st = status_[static_cast<std::size_t>(b)];
        const unsigned bit = 1u << (links - 1 - k);  // Layout::bit(k)
        if (st == kChosen) lo |= bit;
        if (st != kOut) hi |= bit;
      }
      if (!feasible_[(static_cast<std::size_t>(lo) << links) | hi]) return false;
    }
    return true;
  }

  const OrbitGraph& graph_;
  int size_ = 0, root_ = 0;
  const std::vector<bool>& feasible_;
  const bool& stop_;
  std::vector<std::uint8_t> status_;
  std::vector<int> chosen_;
};

// The bits [lo * 2^L + hi]: some static state s with lo within s within hi (layouts of at most 8
// links; empty otherwise, and then no branch ends early).
std::vector<bool> between_table(const core::Layout& layout, const StaticSet& statics) {
  const int links = layout.size();
  if (links > 8) return {};
  std::vector<bool> t(std::size_t{1} << (2 * links), false);
  const unsigned full = (1u << links) - 1;
  for (unsigned s = 1; s <= full; ++s) {
    if (!statics.contains(s)) continue;
    // Every lo within s, every hi containing s.
    for (unsigned lo = s;; lo = (lo - 1) & s) {
      const unsigned rest = full & ~s;
      for (unsigned add = rest;; add = (add - 1) & rest) {
        t[(static_cast<std::size_t>(lo) << links) | (s | add)] = true;
        if (add == 0) break;
      }
      if (lo == 0) break;
    }
  }
  return t;
}

}  // namespace

QuarterTurnCount count_quarter_turn_symmetric(const core::Layout& layout, const StaticSet& statics,
                                              std::size_t robots, double max_seconds) {
  const auto start = std::chrono::steady_clock::now();
  if (const std::string why = core::quarter_turn_problem(layout.offsets(), "layout " + layout.name()); !why.empty())
    throw support::InputError("quarter turns: " + why);
  if (const core::State s = first_unturned(layout, statics, 1))
    throw support::InputError(fmt::format("quarter turns: the static set must be closed under them ({} is static, "
                                          "its turn {} is not)",
                                          s, core::turn_state(layout, s, 1)));
  QuarterTurnCount result;
  const int n = static_cast<int>(robots);
  bool stopped = false;  // by max_seconds
  if (n >= 2 && n % 4 <= 1) {
    // A connected arrangement of n robots spans at most (n - 1) reach + 1 columns, and the turn is
    // about the centre of its bounding box: every cell is within half of that of the centre.
    const int half = (n - 1) * layout.reach() / 2 + 1;
    const std::vector<bool> feasible = between_table(layout, statics);
    for (const bool corner : {false, true}) {
      if (corner && n % 4 != 0) continue;  // about a corner every orbit has four cells
      if (stopped) break;
      OrbitGraph graph(layout, Centre{corner}, half);
      const auto leaf = [&](const std::vector<int>& chosen) {
        ++result.candidates;
        if (graph.all_static_and_connected(chosen, statics)) ++result.count;
        if (max_seconds > 0 && (result.candidates & 4095u) == 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= max_seconds)
          stopped = true;
      };
      if (n % 4 == 1) {
        // The centre cell is a robot: the sets of orbits that hold it.
        JoinedSets(graph, 1 + n / 4, feasible, stopped).from(graph.centre_orbit(), -1, leaf);
      } else {
        JoinedSets sets(graph, n / 4, feasible, stopped);
        for (int root = 0; root < static_cast<int>(graph.size()) && !stopped; ++root)
          if (root != graph.centre_orbit()) sets.from(root, graph.centre_orbit(), leaf);
      }
    }
  }
  result.complete = !stopped;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace swarmform::unique
