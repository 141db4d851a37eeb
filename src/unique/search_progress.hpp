#pragma once
// Progress of a long uniqueness search in search nodes rather than subtrees (docs/unique.md,
// "Progress"). The subtrees are very uneven (on triangle25 under alt3 the first ones take
// minutes, most take milliseconds), so an ETA from the share of subtrees done was off by a
// factor of 50; the nodes done against Knuth's estimate of the whole tree are a fairer gauge.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace swarmform::unique {

// The note a progress line shows after its subtree counts. Thread-safe.
class SearchProgressNote {
 public:
  // `estimate` gives Knuth's estimate of the nodes to report against. It is called at most
  // once, by the first note asked for a second or more after construction, so that short
  // searches do not pay for it; null: counts only.
  explicit SearchProgressNote(std::function<double()> estimate);
  // nodes_done counts every finished subtree, nodes_here those this process searched (less
  // after a resume); the time is since construction.
  std::string note(std::uint64_t arrangements, std::uint64_t nodes_done, std::uint64_t nodes_here);

  // The text, e.g. "4327 arrangements; 72.9 M of ~39.0 G nodes (estimate), eta ~12 min":
  // the eta is elapsed * (estimate - done) / here, given only while done is below the
  // estimate (past it, "beyond the estimate" instead); estimate <= 0: counts only.
  static std::string format(double estimate, std::uint64_t arrangements, std::uint64_t nodes_done,
                            std::uint64_t nodes_here, double elapsed_seconds);

 private:
  std::function<double()> estimate_of_;
  std::chrono::steady_clock::time_point start_;
  std::once_flag once_;
  std::atomic<double> estimate_{0};
};

// 1234 -> "1.2 k", 72891686 -> "72.9 M" (one decimal, k M G T).
std::string short_count(double n);
// 42 -> "42 s", 600 -> "10 min", 7200 -> "2.0 h".
std::string short_duration(double seconds);

}  // namespace swarmform::unique
