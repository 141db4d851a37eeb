#pragma once
// G_P (docs/method.md §11): one node per connected arrangement, one edge per safe action of every
// active robot. Each edge is checked while it is built: the target cell is empty and the
// whole swarm is connected afterwards.
#include <cstdint>
#include <string>
#include <vector>

#include "global/arrangement_space.hpp"
#include "rules/rule_set.hpp"

namespace swarmform::global {

// Robots of a node are numbered in its key's bit order (see ArrangementSpace::decode).
struct GraphEdge {
  std::uint32_t target = 0;   // node after the move
  std::uint8_t mover = 0;     // robot that moves (in the source node's numbering)
  std::uint8_t moved_to = 0;  // that robot's number in the target node
  std::uint8_t action = 0;    // action index in the rule set's action space
};

struct EdgeViolation {
  std::uint32_t node = 0;
  int mover = 0;
  int action = 0;
  std::string reason;  // "target occupied" or "swarm disconnected"
};

class PatternGraph {
 public:
  // Edges of a node are grouped by mover, movers ascending, actions ascending.
  PatternGraph(const ArrangementSpace& space, const rules::RuleSet& rules, int threads);

  const ArrangementSpace& space() const { return *space_; }
  std::size_t node_count() const { return space_->size(); }
  std::size_t edge_count() const { return edges_.size(); }
  std::uint64_t edge_begin(std::size_t node) const { return offsets_[node]; }
  std::uint64_t edge_end(std::size_t node) const { return offsets_[node + 1]; }
  const GraphEdge& edge(std::uint64_t e) const { return edges_[e]; }
  int active_robots(std::size_t node) const { return active_[node]; }
  const std::vector<EdgeViolation>& violations() const { return violations_; }
  std::uint64_t violation_count() const { return violation_count_; }
  std::uint64_t collision_count() const { return collision_count_; }  // of which: target occupied
  // Every move an active robot's rules allow, checked safe (target empty, swarm connected
  // after it) before it becomes an edge: edge_count() + violation_count() (docs/reliability.md).
  std::uint64_t checked_moves() const { return checked_moves_; }
  // Of those, the moves checked again by a plain BFS on the cells (debug builds: all; release: 0).
  std::uint64_t rechecked_moves() const { return rechecked_moves_; }
  // Local states of a node's robots, in its numbering.
  std::vector<core::State> states(std::size_t node, const core::Layout& layout) const;

  // Incoming edges (edge ids), built on first use.
  struct Incoming {
    std::vector<std::uint64_t> offsets;
    std::vector<std::uint32_t> source;
    std::vector<std::uint32_t> edge;
  };
  const Incoming& incoming() const;

  std::size_t memory_bytes() const;

 private:
  const ArrangementSpace* space_;
  std::vector<std::uint64_t> offsets_;
  std::vector<GraphEdge> edges_;
  std::vector<std::uint8_t> active_;
  std::vector<EdgeViolation> violations_;  // the first few
  std::uint64_t violation_count_ = 0, collision_count_ = 0;
  std::uint64_t checked_moves_ = 0, rechecked_moves_ = 0;
  mutable Incoming incoming_;
  mutable bool incoming_built_ = false;
};

}  // namespace swarmform::global
