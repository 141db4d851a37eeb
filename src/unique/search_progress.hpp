#pragma once
// Progress of a long uniqueness search in search nodes rather than subtrees (docs/unique.md,
// "Progress"). The subtrees are very uneven (on triangle25 under alt3 the first ones take
// minutes, most take milliseconds), so an ETA from the share of subtrees done was off by a
// factor of 50; the nodes done against Knuth's estimate of the whole tree are a fairer gauge.
#include <cstdint>
#include <string>

namespace swarmform::unique {

class SearchProgressNote {
 public:
  // estimated_nodes: Knuth's estimate of the whole search (<= 0: none, counts only).
  explicit SearchProgressNote(double estimated_nodes) : estimated_(estimated_nodes) {}
  double estimated_nodes() const { return estimated_; }
  // The note after the subtree counts, e.g. "4327 arrangements; 72.9 M of ~39.0 G nodes
  // (estimate), eta ~12 min". nodes_done counts every finished subtree, nodes_here those this
  // process searched in elapsed_seconds (less after a resume): the eta is
  // elapsed * (estimate - done) / here, given only while done is below the estimate (past it,
  // "beyond the estimate" instead).
  std::string note(std::uint64_t arrangements, std::uint64_t nodes_done, std::uint64_t nodes_here,
                   double elapsed_seconds) const;

 private:
  double estimated_;
};

// 1234 -> "1.2 k", 72891686 -> "72.9 M" (one decimal, k M G T).
std::string short_count(double n);
// 42 -> "42 s", 600 -> "10 min", 7200 -> "2.0 h".
std::string short_duration(double seconds);

}  // namespace swarmform::unique
