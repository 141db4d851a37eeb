#include "global/pattern_graph.hpp"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <stdexcept>

#include "support/huge_pages.hpp"
#include "support/parallel.hpp"

namespace swarmform::global {

using support::for_each_chunk;
using core::ActionMask;
using core::ActionSpace;
using core::Cell;
using core::Layout;
using core::Offset;
using core::State;
using rules::RuleSet;

namespace {

constexpr std::size_t kChunk = 2048;
constexpr std::size_t kMaxViolationsKept = 10;
#ifdef NDEBUG
constexpr bool kRecheckMoves = false;
#else
constexpr bool kRecheckMoves = true;
#endif

// Builds the edges of a range of nodes; one per worker chunk.
class EdgeBuilder {
 public:
  EdgeBuilder(const ArrangementSpace& space, const RuleSet& rules) : space_(space), rules_(rules) {
    const Layout& L = rules.layout();
    int reach = 0, move = 0;
    for (auto o : L.offsets()) reach = std::max({reach, std::abs(o.x), std::abs(o.y)});
    for (auto m : rules.actions().moves()) move = std::max({move, std::abs(m.x), std::abs(m.y)});
    margin_ = reach + move;
    side_ = space.box_side() + 2 * margin_;
    occupant_.assign(static_cast<std::size_t>(side_) * side_, 0);
    for (int k = 0; k < L.size(); ++k) link_steps_.push_back(step(L.offset(k)));
    for (auto o : link_neighbour_offsets(L)) neighbour_steps_.push_back(step(o));
    for (int a = 0; a < rules.actions().size(); ++a) action_steps_.push_back(step(rules.actions().move(a)));
    cells_.resize(static_cast<std::size_t>(space.robots()));
    moved_.resize(cells_.size());
    index_.resize(cells_.size());
    component_.resize(cells_.size());
    adjacency_.resize(cells_.size());
  }

  struct Result {
    std::vector<GraphEdge> edges;
    std::vector<std::uint32_t> degree;
    std::vector<std::uint8_t> active;
    std::vector<EdgeViolation> violations;
    std::uint64_t violation_count = 0, collision_count = 0;
    std::uint64_t checked_moves = 0, rechecked_moves = 0;
  };

  void build(std::size_t begin, std::size_t end, Result& out) {
    const int n = space_.robots();
    const ActionSpace& A = rules_.actions();
    const Layout& L = rules_.layout();
    for (std::size_t node = begin; node < end; ++node) {
      const std::size_t before = out.edges.size();
      space_.decode(space_.key(node), cells_.data());
      for (int i = 0; i < n; ++i) {
        index_[i] = grid(cells_[i]);
        occupant_[index_[i]] = static_cast<std::int16_t>(i + 1);
      }
      compute_adjacency();
      // The node's key is normalised (smallest x and y are 0); the smallest x of the others
      // when robot r leaves is 0 unless r is the only robot at x = 0 (then the next smallest).
      const ArrangementKey node_key = space_.key(node);
      const int box = space_.box_side();
      int at_x0 = 0, at_y0 = 0, next_x = box, next_y = box;
      for (int i = 0; i < n; ++i) {
        if (cells_[i].x == 0) ++at_x0; else next_x = std::min(next_x, cells_[i].x);
        if (cells_[i].y == 0) ++at_y0; else next_y = std::min(next_y, cells_[i].y);
      }
      int active = 0;
      for (int r = 0; r < n; ++r) {
        const int others_min_x = cells_[r].x == 0 && at_x0 == 1 ? next_x : 0;
        const int others_min_y = cells_[r].y == 0 && at_y0 == 1 ? next_y : 0;
        State s = 0;
        for (int k = 0; k < L.size(); ++k)
          if (occupant_[index_[r] + link_steps_[k]]) s |= L.bit(k);
        const ActionMask mask = rules_.actions_of(s);
        if (!mask) continue;
        ++active;
        const int components = components_without(r);
        for (int a = 0; a < A.size(); ++a) {
          if (!(mask >> a & 1)) continue;
          const int target = index_[r] + action_steps_[a];
          ++out.checked_moves;
          const char* problem = nullptr;
          if (occupant_[target]) {
            problem = "target occupied";
            ++out.collision_count;
          } else if (!touches_all_components(target, r, components)) {
            problem = "swarm disconnected";
          }
          if (problem) {
            if (out.violations.size() < kMaxViolationsKept)
              out.violations.push_back({static_cast<std::uint32_t>(node), r, a, problem});
            ++out.violation_count;
            continue;
          }
          if (kRecheckMoves) {
            // Debug builds: the component check is checked again by a plain flood fill of the
            // arrangement after the move (docs/reliability.md, "Invariants").
            if (!connected_after(r, target))
              throw std::logic_error("G_P: a move the component check passed disconnects the swarm");
            ++out.rechecked_moves;
          }
          std::optional<ArrangementKey> key;
          int bit = 0;
          if (space_.up_to_turns()) {
            // Without North the target is the class of the arrangement after the move.
            for (int i = 0; i < n; ++i) moved_[i] = cells_[i];
            moved_[r] = cells_[r] + A.move(a);
            key = space_.node_key(moved_.data(), n, nullptr, r, &bit);
            if (!key) throw std::logic_error("G_P: a connected arrangement does not fit the node box");
          } else {
            // The target's key from the node's: the mover's bit cleared, the rest translated
            // so that the smallest x and y are 0 again (a shift of the row-major bits, valid
            // because every cell stays inside the box: the arrangement after a safe move is
            // connected), and the mover's new bit set. Debug builds compare it with encode().
            const Cell to = cells_[r] + A.move(a);
            const int min_x = std::min(others_min_x, to.x), min_y = std::min(others_min_y, to.y);
            const int shift = min_y * box + min_x;
            ArrangementKey k = node_key & ~(ArrangementKey{1} << (cells_[r].y * box + cells_[r].x));
            k = shift >= 0 ? k >> shift : k << -shift;
            bit = (to.y - min_y) * box + (to.x - min_x);
            key = k | ArrangementKey{1} << bit;
            if (kRecheckMoves) {
              for (int i = 0; i < n; ++i) moved_[i] = cells_[i];
              moved_[r] = to;
              if (space_.encode(moved_.data(), n) != key)
                throw std::logic_error("G_P: the incremental key of a move differs from the arrangement's");
            }
          }
          keys_.push_back(*key);
          out.edges.push_back({0, static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(ArrangementSpace::robot_at_bit(*key, bit)),
                               static_cast<std::uint8_t>(a)});
        }
      }
      for (int i = 0; i < n; ++i) occupant_[index_[i]] = 0;
      // The targets are looked up for several nodes at once (find_many overlaps more of
      // the hash index's cache misses than one node's few edges give it).
      if (keys_.size() >= kLookupBatch) resolve(out);
      out.degree.push_back(static_cast<std::uint32_t>(out.edges.size() - before));
      out.active.push_back(static_cast<std::uint8_t>(active));
    }
    resolve(out);
  }

 private:
  static constexpr std::size_t kLookupBatch = 256;

  // Sets the targets of the last keys_.size() edges of `out` (keys_ holds their keys in order).
  void resolve(Result& out) {
    if (keys_.empty()) return;
    found_.resize(keys_.size());
    space_.find_many(keys_.data(), keys_.size(), found_.data());
    const std::size_t first = out.edges.size() - keys_.size();
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      if (found_[k] == ArrangementSpace::kMissing)
        throw std::logic_error("G_P: a connected arrangement is missing from the node index");
      out.edges[first + k].target = found_[k];
    }
    keys_.clear();
  }

  int step(Offset o) const { return o.y * side_ + o.x; }
  int grid(Cell c) const { return (c.y + margin_) * side_ + (c.x + margin_); }

  // The robots linked to each robot, as bit masks (once per node).
  void compute_adjacency() {
    const int n = space_.robots();
    for (int i = 0; i < n; ++i) {
      std::uint32_t mask = 0;
      for (int d : neighbour_steps_) {
        const int j = occupant_[index_[i] + d];
        if (j) mask |= 1u << (j - 1);
      }
      adjacency_[i] = mask;
    }
  }

  // The connected components of the swarm without robot `removed`, as masks; returns how many.
  int components_without(int removed) {
    const int n = space_.robots();
    std::uint32_t rest = ((1u << n) - 1) & ~(1u << removed);
    int count = 0;
    while (rest) {
      std::uint32_t component = rest & (~rest + 1), frontier = component;
      while (frontier) {
        std::uint32_t grown = 0;
        for (std::uint32_t f = frontier; f; f &= f - 1) grown |= adjacency_[std::countr_zero(f)];
        grown &= rest & ~component;
        component |= grown;
        frontier = grown;
      }
      component_[count++] = component;
      rest &= ~component;
    }
    return count;
  }

  // Whether the swarm is connected with robot `mover` moved to grid index `target`, by a flood
  // fill over the occupancy grid (independent of the adjacency masks and components above).
  bool connected_after(int mover, int target) {
    const int n = space_.robots();
    occupant_[index_[mover]] = 0;
    occupant_[target] = static_cast<std::int16_t>(mover + 1);
    std::uint32_t reached = 1u << mover;
    flood_.assign(1, target);
    while (!flood_.empty()) {
      const int at = flood_.back();
      flood_.pop_back();
      for (int d : neighbour_steps_) {
        const int j = occupant_[at + d];
        if (j && !(reached >> (j - 1) & 1)) {
          reached |= 1u << (j - 1);
          flood_.push_back(at + d);
        }
      }
    }
    occupant_[target] = 0;
    occupant_[index_[mover]] = static_cast<std::int16_t>(mover + 1);
    return reached == (n == 32 ? ~0u : (1u << n) - 1);
  }

  // Whether a robot at grid index `target` is linked to every component of the rest.
  bool touches_all_components(int target, int removed, int components) const {
    std::uint32_t linked = 0;
    for (int d : neighbour_steps_) {
      const int j = occupant_[target + d];
      if (j) linked |= 1u << (j - 1);
    }
    linked &= ~(1u << removed);
    for (int c = 0; c < components; ++c)
      if (!(component_[c] & linked)) return false;
    return true;
  }

  const ArrangementSpace& space_;
  const RuleSet& rules_;
  int margin_ = 0, side_ = 0;
  std::vector<std::int16_t> occupant_;  // robot + 1 at a grid index, 0 empty
  std::vector<int> link_steps_, neighbour_steps_, action_steps_;
  std::vector<Cell> cells_, moved_;
  std::vector<int> index_;
  std::vector<std::uint32_t> adjacency_, component_;
  std::vector<int> flood_;  // grid indices still to visit (connected_after)
  std::vector<ArrangementKey> keys_;  // of this node's edges, looked up together
  std::vector<std::uint32_t> found_;
};

}  // namespace

PatternGraph::PatternGraph(const ArrangementSpace& space, const RuleSet& rules, int threads) : space_(&space) {
  const std::size_t n = space.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<EdgeBuilder::Result> results(chunks);
  for_each_chunk(n, kChunk, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    EdgeBuilder builder(space, rules);
    builder.build(begin, end, results[c]);
  });
  std::size_t total = 0;
  for (auto& r : results) total += r.edges.size();
  edges_.reserve(total);
  support::advise_huge_pages(edges_);
  offsets_.reserve(n + 1);
  active_.reserve(n);
  offsets_.push_back(0);
  for (auto& r : results) {
    edges_.insert(edges_.end(), r.edges.begin(), r.edges.end());
    for (auto d : r.degree) offsets_.push_back(offsets_.back() + d);
    active_.insert(active_.end(), r.active.begin(), r.active.end());
    for (auto& v : r.violations)
      if (violations_.size() < kMaxViolationsKept) violations_.push_back(v);
    violation_count_ += r.violation_count;
    collision_count_ += r.collision_count;
    checked_moves_ += r.checked_moves;
    rechecked_moves_ += r.rechecked_moves;
    r = {};
  }
}

std::vector<State> PatternGraph::states(std::size_t node, const Layout& layout) const {
  const auto cells = space_->cells(node);
  std::vector<State> out;
  for (auto c : cells) {
    State s = 0;
    for (int k = 0; k < layout.size(); ++k)
      if (std::find(cells.begin(), cells.end(), c + layout.offset(k)) != cells.end()) s |= layout.bit(k);
    out.push_back(s);
  }
  return out;
}

const PatternGraph::Incoming& PatternGraph::incoming() const {
  if (incoming_built_) return incoming_;
  const std::size_t n = node_count();
  incoming_.offsets.assign(n + 1, 0);
  for (const auto& e : edges_) ++incoming_.offsets[e.target + 1];
  for (std::size_t i = 0; i < n; ++i) incoming_.offsets[i + 1] += incoming_.offsets[i];
  incoming_.source.reserve(edges_.size());
  incoming_.edge.reserve(edges_.size());
  support::advise_huge_pages(incoming_.source);
  support::advise_huge_pages(incoming_.edge);
  incoming_.source.resize(edges_.size());
  incoming_.edge.resize(edges_.size());
  std::vector<std::uint64_t> fill(incoming_.offsets.begin(), incoming_.offsets.end() - 1);
  for (std::size_t x = 0; x < n; ++x)
    for (auto e = offsets_[x]; e < offsets_[x + 1]; ++e) {
      const auto at = fill[edges_[e].target]++;
      incoming_.source[at] = static_cast<std::uint32_t>(x);
      incoming_.edge[at] = static_cast<std::uint32_t>(e);
    }
  incoming_built_ = true;
  return incoming_;
}

std::size_t PatternGraph::memory_bytes() const {
  std::size_t bytes = offsets_.capacity() * 8 + edges_.capacity() * sizeof(GraphEdge) + active_.capacity();
  if (incoming_built_)
    bytes += incoming_.offsets.capacity() * 8 + incoming_.source.capacity() * 4 + incoming_.edge.capacity() * 4;
  return bytes;
}

}  // namespace swarmform::global
