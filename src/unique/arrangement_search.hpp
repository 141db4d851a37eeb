#pragma once
// The exact search behind `swarmform unique` (docs/method.md §7): every connected arrangement of N
// robots in which every robot's local state lies in a static set, each exactly once up to
// translation. Depth-first, driven by the local states themselves (docs/unique.md).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "core/layout.hpp"
#include "core/pattern.hpp"
#include "unique/static_set.hpp"

namespace swarmform::unique {

// Without North, how each class of arrangements is counted once (docs/unique.md "Without North"):
// root_class searches each class from a robot of its first class of states (layouts of at most
// 10 links; others use leaf_filter); leaf_filter searches every turn of every arrangement, as
// with North, and keeps one turn per class at the leaves; automatic takes the one whose tree
// Knuth's estimate finds smaller. All three give the same classes; the order may differ.
enum class TurnMethod { automatic, root_class, leaf_filter };

struct ArrangementSearchOptions {
  int threads = 1;
  std::size_t max_kept = std::numeric_limits<std::size_t>::max();
  bool progress = false;
  double max_seconds = 0;  // > 0: stop after this long; the result is then incomplete
  // Stop at the first arrangement that is not the desired one (it settles "not unique").
  bool stop_at_counter_example = false;
  // > 0: stop once this many arrangements are found (with one thread: the first ones of the
  // search's order; with North only). The result is then incomplete.
  std::uint64_t stop_after_found = 0;
  // Stop once the first max_kept arrangements of the search's order are known (on any number
  // of threads: the subtrees before them are done, the later ones are abandoned). The result is
  // then incomplete; its arrangements are the whole search's first max_kept.
  bool stop_once_kept = false;
  // Without North (docs/method.md §10): count each class of arrangements under quarter turns
  // and translation once (the static set must be closed under turns).
  bool up_to_turns = false;
  TurnMethod turn_method = TurnMethod::automatic;
  // The closing bound (docs/unique.md): cuts branches whose open frontier robots are too far
  // apart to be served by the robots left. It cuts only branches without an arrangement, so
  // counts and the order of the arrangements are the same without it (for tests, benchmarks).
  bool closing_bound = true;
  // > 0: only arrangements at least this many columns wide (rows tall) are counted, and a branch
  // ends once its robots' bounding box cannot grow to that with the robots left (each new robot
  // is next to one placed, so it widens the box by at most one column and one row). With North
  // only (InputError with up_to_turns). For the row count's arrangements wide and tall.
  int least_width = 0;
  int least_height = 0;
};

struct ArrangementSearchResult {
  std::uint64_t count = 0;              // every arrangement found (incl. the desired one); classes up to turns
  std::uint64_t fixed_count = 0;        // arrangements up to translation only (= count with North)
  std::vector<core::Pattern> arrangements;    // the first max_kept, in a fixed (thread-independent) order
  std::vector<int> orbit_sizes;         // per arrangement: how many arrangements up to translation its class holds
  bool desired_found = false;
  std::uint64_t nodes = 0;              // search nodes visited (one per robot whose state was chosen)
  std::size_t tasks = 0;                // independent subtrees the work was split into
  bool by_root_class = false;           // up to turns: searched by root class (else one turn kept at the leaves)
  bool complete = true;  // false when stopped early (max_seconds, stop_at_counter_example): count is a lower bound
  double seconds = 0;
};

// `desired` may be null (nothing to compare against). Robots must be >= 2 (InputError);
// any layout of at most StaticSet::kMaxLinks links, symmetric or not.
ArrangementSearchResult search_arrangements(const core::Layout& layout, const StaticSet& statics, std::size_t robots,
                                            const core::Pattern* desired, const ArrangementSearchOptions& options);

// The same search cut into its fixed subtrees (the split search_arrangements makes, which does
// not depend on threads), for work spread over shards and MPI ranks (docs/cluster.md): each
// subtree is run on its own, and the results joined in subtree order are search_arrangements'.
struct SubtreeResult {
  std::uint64_t count = 0, fixed_count = 0, nodes = 0;
  bool desired_found = false;
  std::vector<core::Pattern> arrangements;  // the subtree's first max_kept, in search order
  std::vector<int> orbit_sizes;
};

class SubtreeSearch {
 public:
  // The checks of search_arrangements (InputError), then the split.
  SubtreeSearch(const core::Layout& layout, const StaticSet& statics, std::size_t robots, const core::Pattern* desired,
                bool up_to_turns, TurnMethod method = TurnMethod::automatic);
  ~SubtreeSearch();
  SubtreeSearch(const SubtreeSearch&) = delete;
  SubtreeSearch& operator=(const SubtreeSearch&) = delete;
  std::size_t subtrees() const;
  // Runs subtree `index` (thread-safe). `tick`, when given, is called after every
  // kTickNodes nodes of the subtree, on the thread running it, with the arrangements the
  // subtree has found so far (for progress inside long subtrees).
  SubtreeResult run(std::size_t index, std::size_t max_kept,
                    const std::function<void(std::uint64_t found)>& tick = {}) const;
  static constexpr std::uint64_t kTickNodes = 0x10000;
  // Every subtree's result, in subtree order: the whole search (complete; seconds left 0).
  ArrangementSearchResult join(std::vector<SubtreeResult> results, std::size_t max_kept) const;
  // Nodes of the split itself (the search's node count is these plus every subtree's).
  std::uint64_t split_nodes() const;
  // Knuth's estimate of the whole search's nodes (estimate_arrangements on this search's plan),
  // for progress.
  double estimated_nodes(std::size_t probes) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Knuth's estimate of the size of the search (random descents; unbiased, but with a large
// spread when the tree is irregular): how many arrangements and nodes an exact run meets.
struct ArrangementEstimate {
  std::size_t probes = 0;
  double arrangements = 0;
  double arrangements_stderr = 0;
  double nodes = 0;
};
ArrangementEstimate estimate_arrangements(const core::Layout& layout, const StaticSet& statics, std::size_t robots,
                                          std::size_t probes, std::uint64_t seed = 1);
// Probes of the estimate that progress reports use (about 0.3 s on triangle25 under alt4).
inline constexpr std::size_t kProgressEstimateProbes = 100000;

}  // namespace swarmform::unique
